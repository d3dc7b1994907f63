// Stage 2: the bipartite graph of straight pushes and its Assignment, with lazily tested edges.
// The assignment is solved on the edges' lower bounds (the cost of the straight segment, which no
// safe path undercuts); only the edges it uses are tested, a blocked one is forbidden and the
// solve is repeated warm. The optimum is the one over all tested edges, at a fraction of the tests.
#include "assignment.hpp"

#include <algorithm>
#include <atomic>
#include <future>
#include <limits>
#include <map>
#include <thread>

namespace nanoplan::pipeline {
namespace {

constexpr size_t kPretested = 8;  // nearest objects tested per destination before solving
// The same for a sparse graph, whose rows hold more candidates (measured against 8, back to
// back: cups 10,000 7.29 -> 6.75 s, uniform 10,000 2.51 -> 2.39 s, cups 5,000 + 500 3.83 ->
// 3.74 s; 32: uniform 10,000 2.58 -> 2.81 s)
constexpr size_t kPretestedSparse = 16;
constexpr size_t kAllCandidates = std::numeric_limits<size_t>::max();  // of a sparse row
constexpr size_t kLookahead = 128;  // cheapest alternatives tested when a used edge is blocked
// (measured on the 1000 x 1000 reference scene: 16 -> 1.6 s, 64 -> 0.86 s, 128 -> 0.78 s,
// 256 -> 0.79 s; the tests trade re-solves for cheap safe-segment queries)
constexpr size_t kNearTight = 32;  // sparse graphs: per destination, after a round with changes

// The straight push of object column `c` to destination row `r` is safe (many pushes to one
// destination are blocked by the same few edges, which its hint keeps). Not counted, and safe to
// run on two threads at once for different rows: the C-space's queries are const and each row's
// hint is its own. \pre tp.hints sized.
bool straight_push_open(const Context& ctx, TypeProblem& tp, int c, int r) {
  const Scene& s = ctx.scene();
  return ctx.cspace().segment_is_safe(s.objects[tp.objs[c]].at, s.destinations[tp.dests[r]].at,
                                      tp.hints[static_cast<size_t>(r)]);
}

// straight_push_open, counted.
bool straight_push_is_safe(Context& ctx, TypeProblem& tp, int c, int r) {
  if (tp.hints.empty()) tp.hints.resize(tp.dests.size());
  ++ctx.counters().safe_queries;
  return straight_push_open(ctx, tp, c, r);
}

// Tests the straight push of object column `c` to destination row `r`; blocked edges are
// forbidden unless `keep_blocked` (geodesic mode searches them instead).
bool test_edge(Context& ctx, TypeProblem& tp, int c, int r, bool keep_blocked) {
  if (straight_push_is_safe(ctx, tp, c, r)) {
    tp.graph.confirm(c, r);
    return true;
  }
  if (!keep_blocked) tp.graph.forbid(c, r);
  return false;
}

// Tests the straight pushes pairs[r] of every destination row r, then confirms the safe ones and
// forbids the blocked ones (unless `keep_blocked`) row by row, as test_edge would one by one; the
// answers, per row and in order. The graph ends as one by one: a row's tests and changes touch
// only its own pairs. Many tests run on two threads, by turns of 16 rows: each row's hint is
// written by one thread only, and the C-space's queries are const.
std::vector<std::vector<char>> test_rows(Context& ctx, TypeProblem& tp,
                                         const std::vector<std::vector<int>>& pairs,
                                         bool keep_blocked) {
  if (tp.hints.empty()) tp.hints.resize(tp.dests.size());
  std::vector<std::vector<char>> open(pairs.size());
  std::size_t total = 0;
  for (const auto& row : pairs) total += row.size();
  constexpr std::size_t kTestsForThreads = 2048, kRowsInTurn = 16;
  const std::size_t threads = total >= kTestsForThreads ? 2 : 1;
  auto test = [&](std::size_t thread) {
    for (std::size_t b = thread * kRowsInTurn; b < pairs.size(); b += threads * kRowsInTurn)
      for (std::size_t r = b; r < std::min(pairs.size(), b + kRowsInTurn); ++r)
        for (int c : pairs[r])
          open[r].push_back(straight_push_open(ctx, tp, c, static_cast<int>(r)));
  };
  if (threads == 1) {
    test(0);
  } else {
    auto second = std::async(std::launch::async, test, 1);
    test(0);
    second.get();
  }
  ctx.counters().safe_queries += static_cast<long>(total);
  for (std::size_t r = 0; r < pairs.size(); ++r)
    for (std::size_t k = 0; k < pairs[r].size(); ++k) {
      if (open[r][k])
        tp.graph.confirm(pairs[r][k], static_cast<int>(r));
      else if (!keep_blocked)
        tp.graph.forbid(pairs[r][k], static_cast<int>(r));
    }
  return open;
}

// Each destination's `k` cheapest untested pairs (by reduced cost under `duals` when given).
std::vector<std::vector<int>> cheapest_untested_rows(const TypeProblem& tp, std::size_t k,
                                                     const matching::Assignment* duals) {
  std::vector<std::vector<int>> pairs(tp.dests.size());
  for (std::size_t r = 0; r < pairs.size(); ++r)
    pairs[r] = tp.graph.cheapest_untested(static_cast<int>(r), k, duals);
  return pairs;
}

// Before the first (cold) solve, each destination's nearest few objects (8, or 16 in a sparse
// graph): most of the edges an optimal assignment uses are among them, and a blocked edge known
// now costs nothing, where found later it costs a warm re-solve. A sparse graph's destination
// with one of those blocked gets every candidate tested: among obstacles its solve would
// otherwise take the nearest untested ones, mostly blocked too (cups 10,000: 6,031 untested
// edges used, 4,954 blocked, whose rows a warm re-solve of 0.75 s searched again).
void pretest_nearest(Context& ctx, TypeProblem& tp, bool geodesic) {
  const bool sparse = !geodesic && tp.graph.sparse();
  const std::vector<std::vector<char>> open = test_rows(
      ctx, tp, cheapest_untested_rows(tp, sparse ? kPretestedSparse : kPretested, nullptr),
      geodesic);
  if (!sparse) return;
  std::vector<std::vector<int>> rest(open.size());
  for (std::size_t r = 0; r < open.size(); ++r)
    if (std::find(open[r].begin(), open[r].end(), 0) != open[r].end())
      rest[r] = tp.graph.cheapest_untested(static_cast<int>(r), kAllCandidates, nullptr);
  test_rows(ctx, tp, rest, false);
}

// The solver tries a blocked row's cheapest reduced costs next, so test a few of those now rather
// than one per round.
void look_ahead(Context& ctx, TypeProblem& tp, int r, const matching::Assignment& a) {
  tp.graph.extend_candidates(r, kLookahead);  // a sparse graph: look beyond its candidates
  for (int c : tp.graph.cheapest_untested(r, kLookahead, &a)) test_edge(ctx, tp, c, r, false);
}

// The edges `a` uses that are still untested, and for each row whose edge is blocked its
// look-ahead, as look_ahead() row by row; true when an edge was blocked.
bool test_used_edges(Context& ctx, TypeProblem& tp, const matching::Assignment& a) {
  std::vector<std::vector<int>> used(tp.dests.size());
  for (std::size_t r = 0; r < used.size(); ++r) {
    const int c = a.col_of_row[r];
    if (c >= 0 && tp.graph.state(c, static_cast<int>(r)) == matching::EdgeState::Untested)
      used[r].push_back(c);
  }
  const std::vector<std::vector<char>> open = test_rows(ctx, tp, used, false);
  std::vector<std::vector<int>> ahead(used.size());
  bool blocked = false;
  for (std::size_t r = 0; r < used.size(); ++r) {
    if (used[r].empty() || open[r][0]) continue;
    blocked = true;
    tp.graph.extend_candidates(static_cast<int>(r), kLookahead);
    ahead[r] = tp.graph.cheapest_untested(static_cast<int>(r), kLookahead, &a);
  }
  test_rows(ctx, tp, ahead, false);
  return blocked;
}

// The dense solver keeps a cost per pair and scans them all in every search; the sparse one
// keeps a few per destination and certifies. Around 200 x 200 pairs the two take as long; from
// 300 x 300 the sparse one is faster and its lazy loop needs far fewer solves (assignment stage,
// dense against sparse: uniform 300 11 -> 6 ms, 500 75 -> 19 ms; cups 400 91 -> 44 ms; lattice
// 1,000 into 333 traps 142 -> 34 ms, 54 solves -> 4; the same steps in those plans).
constexpr size_t kSparseFromPairs = 65536;

bool use_sparse(const PlannerOptions& o, size_t pairs) {
  return o.solver == SolverKind::Sparse ||
         (o.solver == SolverKind::Auto && pairs >= kSparseFromPairs);
}

constexpr int kCandidatesAmongObstacles = 48;

// Where the problem's members are, and how far apart a pair must be for its straight cost, the
// lower bound of every push between them, to reach a given cost.
matching::Layout layout_of(const Context& ctx, const std::vector<int>& objs,
                           const std::vector<int>& dests) {
  matching::Layout layout;
  const Scene& s = ctx.scene();
  for (int i : objs) layout.objects.push_back({s.objects[i].at.x, s.objects[i].at.y});
  for (int d : dests)
    layout.destinations.push_back({s.destinations[d].at.x, s.destinations[d].at.y});
  layout.growth = ctx.options().cost == CostKind::SquaredLength ? matching::BoundGrowth::Quadratic
                                                                : matching::BoundGrowth::Linear;
  // Among obstacles many near candidates are blocked, and each row short of open ones costs the
  // certificate a round of tests and a warm re-solve: more candidates to start with pay for
  // themselves (10,000 + 10,000 + 1,000 obstacles: assignment 5.4 s with 32, 4.1 s with 48,
  // 4.0 s with 64; without obstacles 32 stays the fastest).
  if (!s.obstacles.empty()) layout.candidates = kCandidatesAmongObstacles;
  // With as many objects as destinations each destination's nearest objects are enough to
  // start from: each object's nearest destinations doubled the graph and its building and saved
  // no rounds (assignment stage, reference scene 52 -> 42 ms, 5,000 + 5,000 without obstacles
  // 191 -> 159 ms, with 500 obstacles 300 -> 225 ms, cups 1,000 74 -> 59 ms, corridor 1,000
  // 2.3 -> 2.0 s). With many more objects, as in a lattice, the far ones need the other half
  // (5,000 objects into 1,666 traps: 3.7 s with it, 6.2 s without).
  const size_t fewer = std::min(objs.size(), dests.size());
  layout.both_ways = std::max(objs.size(), dests.size()) - fewer > fewer / 16;
  return layout;
}

// A sparse graph, after a round that forbade edges: every destination's cheapest untested
// candidates by reduced cost. The warm re-solve moves rows along chains onto such edges, and each
// blocked one found there would cost a round of its own (5,000 + 5,000 + 500 obstacles: 4,496
// solves and 76 s of assignment without this, 104 solves and 3.7 s with it). The dense graph
// keeps the paper's one-edge-at-a-time testing (and its plans), and geodesic mode, where a
// blocked edge is searched around rather than forbidden, does without.
void test_near_tight(Context& ctx, TypeProblem& tp, const matching::Assignment& a) {
  test_rows(ctx, tp, cheapest_untested_rows(tp, kNearTight, &a), false);
}

// The kept pushes of one type as a problem of their own: a graph whose only edges are theirs,
// open at their cost, so that each object keeps its destination and path (and the stages after
// the assignment treat them as any other push).
TypeProblem kept_problem(const Context& ctx, const std::string& type,
                         const std::vector<Push>& kept) {
  std::vector<int> objs, dests;
  DetourStore detours;
  std::vector<matching::Edge> edges;
  const Scene& s = ctx.scene();
  for (const Push& p : kept) {
    if (s.objects[p.object].type != type) continue;
    const int k = static_cast<int>(objs.size());
    const int handle = p.path.size() > 2 ? detours.add(p.path, s.objects[p.object].at,
                                                       s.destinations[p.destination].at)
                                         : -1;
    edges.push_back({k, k, ctx.cost_of(p.path), handle});
    objs.push_back(p.object), dests.push_back(p.destination);
  }
  const size_t n = objs.size();
  matching::BipartiteGraph graph(static_cast<int>(n), static_cast<int>(n));
  graph.extend(edges);
  return TypeProblem{type,
                     std::move(objs),
                     std::move(dests),
                     std::move(graph),
                     std::move(detours),
                     std::vector<char>(n, 1),
                     std::vector<char>(n, 0),
                     std::vector<int>(n, -1)};
}

// With fewer objects than destinations, the destinations of the highest priority levels, down to
// the first level that takes the last object: the levels below stay empty (too_few). The
// assignment chooses among the last level's destinations by cost.
void keep_highest_priorities(const Scene& s, size_t objects, std::vector<int>& dests) {
  if (objects >= dests.size()) return;
  std::vector<long> levels;
  for (int d : dests) levels.push_back(s.destinations[d].priority);
  std::sort(levels.begin(), levels.end(), std::greater<long>());
  const long last = levels[objects];  // the level that holds the (objects + 1)-th destination
  dests.erase(std::remove_if(dests.begin(), dests.end(),
                             [&](int d) { return s.destinations[d].priority < last; }),
              dests.end());
}

}  // namespace

std::vector<TypeProblem> type_problems(const Context& ctx, const Eligibility& eligibility) {
  const Scene& s = ctx.scene();
  std::vector<std::string> types;
  std::map<std::string, std::pair<std::vector<int>, std::vector<int>>> members;  // objs, dests
  std::vector<char> kept_object(s.objects.size(), 0), kept_destination(s.destinations.size(), 0);
  std::vector<std::string> kept_types;
  for (const Push& p : eligibility.kept) {
    kept_object[p.object] = kept_destination[p.destination] = 1;
    const std::string& t = s.objects[p.object].type;
    if (std::find(kept_types.begin(), kept_types.end(), t) == kept_types.end())
      kept_types.push_back(t);
  }
  for (size_t d = 0; d < s.destinations.size(); ++d) {
    if (eligibility.ruled_out[d] || eligibility.placed[d] >= 0 || kept_destination[d]) continue;
    const std::string& t = s.destinations[d].type;
    if (!members.count(t)) types.push_back(t);
    members[t].second.push_back(static_cast<int>(d));
  }
  std::vector<char> placed(s.objects.size(), 0);
  for (int o : eligibility.placed)
    if (o >= 0) placed[o] = 1;
  for (size_t i = 0; i < s.objects.size(); ++i)
    if (!eligibility.stuck[i] && !placed[i] && !kept_object[i] && members.count(s.objects[i].type))
      members[s.objects[i].type].first.push_back(static_cast<int>(i));
  std::vector<TypeProblem> out;
  for (const std::string& t : types) {
    auto& [objs, dests] = members[t];
    keep_highest_priorities(s, objs.size(), dests);
    // By value: the sparse graph keeps its bound for as long as it lives.
    auto bound = [&ctx, objs = objs, dests = dests](int c, int r) {
      return ctx.straight_cost(ctx.scene().objects[objs[c]].at,
                               ctx.scene().destinations[dests[r]].at);
    };
    const int no = static_cast<int>(objs.size()), nd_int = static_cast<int>(dests.size());
    matching::BipartiteGraph graph =
        use_sparse(ctx.options(), objs.size() * dests.size())
            ? matching::BipartiteGraph(no, nd_int, bound, matching::AssignmentMode::Maximum,
                                       layout_of(ctx, objs, dests))
            : matching::BipartiteGraph(no, nd_int, bound, matching::AssignmentMode::Maximum);
    const size_t nd = dests.size();
    out.push_back(TypeProblem{t,
                              objs,
                              dests,
                              std::move(graph),
                              {},
                              std::vector<char>(nd, 0),
                              std::vector<char>(nd, 0),
                              std::vector<int>(nd, -1)});
  }
  for (const std::string& t : kept_types) out.push_back(kept_problem(ctx, t, eligibility.kept));
  return out;
}

// A destination's shadows are asked about this many boxes before their use is judged, and keep
// being asked while they hide at least one box in kShadowPays.
constexpr std::uint32_t kShadowTrial = 64, kShadowPays = 16;

void assign_with_lazy_edges(Context& ctx, TypeProblem& tp, bool geodesic) {
  const int nd = static_cast<int>(tp.dests.size());
  if (nd == 0) return;
  Counters& n = ctx.counters();
  if (!tp.graph.solved()) {
    const auto t = Clock::now();
    pretest_nearest(ctx, tp, geodesic);
    n.direct_ms += ms_since(t);
  }
  // A sparse graph solves over its candidates until the edges used are all tested, then once
  // with the certificate; only a certified solve that changes nothing ends the loop.
  bool certify = !tp.graph.sparse();
  // The certificate's pairs are tested as it brings them in: a blocked one found only after the
  // certified solve would cost another round of solves and certificates, each reaching a little
  // further out (10,000 + 10,000 + 1,000 obstacles: 285 solves without this).
  // It runs on two threads at once, for different destinations: each has its own hint, and the
  // C-space's queries are const; the queries are counted apart and added after each solve, and
  // only the calling thread reports them (a certificate check can take seconds in cups).
  if (tp.hints.empty()) tp.hints.resize(tp.dests.size());
  std::atomic<std::size_t> certificate_queries{0};
  const std::thread::id caller = std::this_thread::get_id();
  const auto is_open = [&](int c, int r) {
    const std::size_t queries = ++certificate_queries;
    if (queries % 65536 == 0 && std::this_thread::get_id() == caller && ctx.progress().wanted())
      ctx.progress().tick("certificate, " +
                          std::to_string(static_cast<std::size_t>(n.safe_queries) + queries) +
                          " safe-segment queries");
    return straight_push_open(ctx, tp, c, r);
  };
  // The C-space edges near a destination hide whole cells of objects from it: the certificate
  // skips those without a query. A destination whose edges hide almost nothing (the lattice's
  // four small obstacles) stops asking: the answer only saves queries, it decides nothing.
  if (tp.shadows.size() != tp.dests.size()) tp.shadows.assign(tp.dests.size(), {});
  const auto hidden = [&](int r, const matching::SiteBox& b) {
    RowShadows& row = tp.shadows[static_cast<size_t>(r)];
    if (row.asked >= kShadowTrial && row.hidden * kShadowPays < row.asked) return false;
    if (row.shadows.count < 0)
      row.shadows = ctx.cspace().shadows_near(ctx.scene().destinations[tp.dests[r]].at);
    ++row.asked;
    if (!ctx.cspace().box_is_hidden(row.shadows, Box{{b.min.x, b.min.y}, {b.max.x, b.max.y}}))
      return false;
    ++row.hidden;
    return true;
  };
  while (true) {
    auto t = Clock::now();
    const matching::Assignment a = !certify   ? tp.graph.solve_over_candidates()
                                   : geodesic ? tp.graph.solve()
                                              : tp.graph.solve(is_open, hidden);
    ++n.assignment_solves;
    n.assign_ms += ms_since(t);
    n.safe_queries += certificate_queries.exchange(0);
    if (ctx.progress().wanted())
      ctx.progress().tick(std::to_string(n.assignment_solves) + " solves, " +
                          std::to_string(n.safe_queries) + " safe-segment queries");
    t = Clock::now();
    bool changed = false;
    for (int r = 0; geodesic && r < nd; ++r) {  // a blocked edge may be searched around
      const int c = a.col_of_row[r];
      if (c < 0 || tp.graph.state(c, r) != matching::EdgeState::Untested) continue;
      if (test_edge(ctx, tp, c, r, !tp.searched[r])) continue;
      changed = true;
      if (!tp.searched[r]) {
        n.direct_ms += ms_since(t);
        find_paths(ctx, tp, r);
        t = Clock::now();
      } else {
        look_ahead(ctx, tp, r, a);
      }
    }
    if (!geodesic) changed = test_used_edges(ctx, tp, a);
    if (changed && tp.graph.sparse() && !geodesic) test_near_tight(ctx, tp, a);
    n.direct_ms += ms_since(t);
    if (changed) {
      certify = !tp.graph.sparse();
    } else if (!certify) {
      certify = true;
    } else if (search_further(ctx, tp, a)) {
      certify = !tp.graph.sparse();
    } else {
      tp.match = a.col_of_row;
      return;
    }
  }
}

}  // namespace nanoplan::pipeline
