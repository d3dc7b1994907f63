// The travel of an order and the assignment lower bound on it.
#include <nanoplan/sequencing/travel.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace nanoplan::sequencing {
using matching::Site;

void check_travel_problem(const TravelProblem& p) {
  const auto n = static_cast<std::size_t>(std::max(0, p.precedence.nodes));
  if (p.starts.size() != p.ends.size() || p.starts.size() != n)
    throw std::invalid_argument("TravelProblem: one start and one end per precedence node");
  for (auto [a, b] : p.precedence.arcs)
    if (a < 0 || b < 0 || a >= p.precedence.nodes || b >= p.precedence.nodes)
      throw std::invalid_argument("TravelProblem: a precedence arc names no node");
  auto finite = [](const Site& s) { return std::isfinite(s.x) && std::isfinite(s.y); };
  if (!std::all_of(p.starts.begin(), p.starts.end(), finite) ||
      !std::all_of(p.ends.begin(), p.ends.end(), finite) ||
      (p.robot_start && !finite(*p.robot_start)))
    throw std::invalid_argument("TravelProblem: a site is not finite");
}

namespace {

// The mean of the pushes' displacements (end less start).
Site mean_push(const TravelProblem& p) {
  double x = 0, y = 0;
  for (std::size_t i = 0; i < p.starts.size(); ++i)
    x += p.ends[i].x - p.starts[i].x, y += p.ends[i].y - p.starts[i].y;
  const double n = static_cast<double>(std::max<std::size_t>(1, p.starts.size()));
  return Site{x / n, y / n};
}

// The least-cost assignment of distinct predecessors (row 0: the tip's start `from`, row i + 1:
// the end of push i) to the starts of the pushes, a push never its own predecessor. `free_first`
// makes row 0 cost nothing; otherwise it costs its distance, and a sparse graph may be used.
// `candidates` > 0: the certified sparse graph starting from that many nearest ends per start;
// else the dense solver.
double predecessor_assignment(const TravelProblem& p, const Site& from, bool free_first,
                              int candidates) {
  const int n = static_cast<int>(p.starts.size());
  auto row_site = [&](int r) { return r == 0 ? from : p.ends[r - 1]; };
  auto bound = [&](int r, int c) {
    return r == 0 && free_first ? 0.0 : site_distance(row_site(r), p.starts[c]);
  };
  std::optional<matching::BipartiteGraph> g;
  if (candidates > 0) {
    matching::Layout layout;
    for (int r = 0; r <= n; ++r) layout.objects.push_back(row_site(r));
    layout.destinations = p.starts;
    layout.candidates = candidates;
    // Only each start's nearest ends: the ends' nearest starts doubled the graph and its
    // building without saving rounds (10,000 + 1,000 obstacles: sequencing 734 -> 546 ms, the
    // reference scene 61 -> 45 ms, cups 5,000 2,016 -> 1,988 ms; the same bounds).
    layout.both_ways = false;
    // The starts' candidates are the ends nearest to them moved by the mean push (the mean end
    // less the mean start): where pushes all go one way, the ends nearest to a start are those
    // of the few pushes that end near it, and its predecessor in the bound lies about a push's
    // length away (the corridor of 2,000 across one gap: sequencing 1.8 -> 0.5 s; cups 10,000
    // 1.58 -> 1.45 s; the same where the pushes go every way).
    layout.shift = mean_push(p);
    g.emplace(n + 1, n, bound, matching::AssignmentMode::Maximum, std::move(layout));
  } else {
    g.emplace(n + 1, n, bound, matching::AssignmentMode::Maximum);
  }
  for (int i = 0; i < n; ++i) g->forbid(i + 1, i);
  double sum = 0;
  for (const matching::Match& m : g->assign()) sum += m.cost;
  return sum;
}

}  // namespace

double travel_of(const TravelProblem& p, const std::vector<int>& order) {
  double sum = 0;
  int last = -1;
  for (int i : order) sum += travel_between(p, last, i), last = i;
  return sum;
}

bool keeps_precedence(const PrecedenceGraph& g, const std::vector<int>& order) {
  if (static_cast<int>(order.size()) != g.nodes) return false;
  for (auto [a, b] : g.arcs)
    if (a < 0 || b < 0 || a >= g.nodes || b >= g.nodes) return false;
  std::vector<int> pos(g.nodes, -1);
  for (int k = 0; k < g.nodes; ++k) {
    const int i = order[k];
    if (i < 0 || i >= g.nodes || pos[i] >= 0) return false;
    pos[i] = k;
  }
  return std::all_of(g.arcs.begin(), g.arcs.end(), [&](const std::pair<int, int>& a) {
    return a.first == a.second || pos[a.first] < pos[a.second];
  });
}

double travel_lower_bound(const TravelProblem& p, const TravelBoundOptions& options) {
  check_travel_problem(p);
  if (options.candidates < 1)
    throw std::invalid_argument("travel_lower_bound: candidates must be at least 1");
  const int n = static_cast<int>(p.starts.size());
  if (n == 0 || (n == 1 && !p.robot_start)) return 0;
  if (n <= options.dense_up_to)
    return predecessor_assignment(p, p.robot_start.value_or(Site{}), !p.robot_start, 0);
  const int k = options.candidates;
  if (p.robot_start) return predecessor_assignment(p, *p.robot_start, false, k);
  // A tip placed at `centre` travels at most `reach` to the first push more than a free start.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Site& s : p.starts)
    x0 = std::min(x0, s.x), x1 = std::max(x1, s.x), y0 = std::min(y0, s.y), y1 = std::max(y1, s.y);
  const Site centre{x0 + (x1 - x0) / 2, y0 + (y1 - y0) / 2};
  double reach = 0;
  for (const Site& s : p.starts) reach = std::max(reach, site_distance(centre, s));
  return std::max(0.0, predecessor_assignment(p, centre, false, k) - reach);
}

}  // namespace nanoplan::sequencing
