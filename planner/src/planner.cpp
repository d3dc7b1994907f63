// The pipeline of the paper's Planning(O, P, D), with two departures that keep its results but
// not its cost: straight pushes are tested lazily (the assignment is solved on Euclidean
// lengths, a lower bound of every safe path, and only the edges it uses are tested), and an
// explicit bounded repair loop keeps never-moved objects undisturbed.
#include <nanoplan/geometry/paths.hpp>
#include <nanoplan/matching/hungarian.hpp>
#include <nanoplan/model/names.hpp>
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/sequencing/precedence.hpp>

#include "sequence_plan.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace nanoplan {
namespace {

using geometry::CSpace;
using geometry::Polyline;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Points sorted by x, for "which of these lie near this box" queries.
class PointIndex {
 public:
  void add(const Point& p, int id) { items_.push_back({p, id}); }
  void finish() {
    std::sort(items_.begin(), items_.end(), [](const Item& a, const Item& b) {
      return a.p.x < b.p.x || (a.p.x == b.p.x && a.id < b.id);
    });
  }
  template <class F>
  void near(const geometry::Box& b, double margin, F&& f) const {
    // Widened by a relative hair so that double rounding here never drops a candidate; the
    // callers decide exactly.
    double m = margin * (1 + 1e-9) + 1e-12 * (std::fabs(b.min.x) + std::fabs(b.max.x) +
                                              std::fabs(b.min.y) + std::fabs(b.max.y));
    double x0 = b.min.x - m, x1 = b.max.x + m, y0 = b.min.y - m, y1 = b.max.y + m;
    auto it = std::lower_bound(items_.begin(), items_.end(), x0,
                               [](const Item& a, double x) { return a.p.x < x; });
    for (; it != items_.end() && it->p.x <= x1; ++it)
      if (it->p.y >= y0 && it->p.y <= y1) f(it->id);
  }

 private:
  struct Item {
    Point p;
    int id;
  };
  std::vector<Item> items_;
};

// Reasons in the alphabetical order of their names, the order the message lists them in.
struct ByName {
  bool operator()(Reason a, Reason b) const {
    return std::string(to_string(a)) < std::string(to_string(b));
  }
};

enum class Entry : std::uint8_t { Unknown, Direct, Detour, Forbidden };
constexpr size_t kPretested = 8;    // nearest objects tested per destination before solving
constexpr size_t kLookahead = 128;  // cheapest alternatives tested when a used edge is blocked
// (measured on the 1000 x 1000 reference scene: 16 -> 1.6 s, 64 -> 0.86 s, 128 -> 0.78 s,
// 256 -> 0.79 s; the tests trade re-solves for cheap safe-segment queries)

// One object type's assignment problem: rows are destinations, columns usable objects.
struct TypeProblem {
  std::string type;
  std::vector<int> objs, dests;  // scene indices
  std::vector<Entry> entry;
  std::vector<double> cost;
  std::vector<int> path;       // detour path handle
  std::vector<char> banned;    // forbidden by the repair loop: never reopened
  std::vector<char> searched;  // FindPaths ran for this row
  std::vector<char> gave_up;   // PRM hit its sample cap for this row
  std::vector<int> match;      // column per row or -1
  std::optional<matching::IncrementalAssignment> solver;  // warm between lazy rounds
  size_t idx(int r, int c) const { return static_cast<size_t>(r) * objs.size() + c; }
  void set_cost(size_t k, double value) {
    cost[k] = value;
    if (solver) solver->set_cost(k / objs.size(), k % objs.size(), value);
  }
};

struct Push {
  int object, destination;
  Polyline path;
  int type_problem, row;
};

class Pipeline {
 public:
  Pipeline(const Scene& scene, const PlannerOptions& options, const ProgressFn& progress)
      : s_(scene), o_(options), progress_(progress) {}

  PlanStages run();

 private:
  void say(const std::string& m) const {
    if (progress_) progress_(m);
  }
  double interference(int pushed, int resting) const {
    return interference_distance(s_, s_.objects[pushed].type, s_.objects[resting].type);
  }
  double interference_types(const std::string& a, const std::string& b) const {
    return interference_distance(s_, a, b);
  }
  const geometry::VisibilityGraph& graph() {
    if (!vg_) {
      auto t = Clock::now();
      vg_.emplace(*cs_);
      graph_ms_ += ms_since(t);
    }
    return *vg_;
  }
  // The pluggable push cost. Its value on the straight segment is a lower bound of its value on
  // every safe path between the same points, which keeps the lazy edge tests exact.
  double cost_of(const Polyline& path) const {
    double len = path_length(path);
    switch (o_.cost) {
      case CostKind::SquaredLength:
        return len * len;
      case CostKind::LengthPlusTurns:
        return len + o_.turn_penalty * static_cast<double>(path.size() > 2 ? path.size() - 2 : 0);
      default:
        return len;
    }
  }
  bool safe(const Point& a, const Point& b) {
    ++safe_queries_;
    return cs_->segment_is_safe(a, b);
  }
  void solve_lazily(TypeProblem& tp, bool geodesic);
  void search_row(TypeProblem& tp, int r, const std::vector<char>* taken = nullptr);
  Polyline push_path(const TypeProblem& tp, int r) const;
  std::vector<Push> collect_pushes() const;
  bool repair_round(int round);
  void assign_type(TypeProblem& tp, bool record_direct);

  const Scene& s_;
  PlannerOptions o_;
  ProgressFn progress_;
  std::optional<CSpace> cs_;
  std::optional<geometry::VisibilityGraph> vg_;
  std::vector<Polyline> detours_;
  std::vector<TypeProblem> problems_;
  std::vector<char> stuck_;
  std::vector<std::optional<Reason>> dest_reason_;  // none = eligible
  PlanStages out_;
  double graph_ms_ = 0, assign_ms_ = 0, direct_ms_ = 0, paths_ms_ = 0;
  long safe_queries_ = 0, assignment_solves_ = 0, reroutes_ = 0;
};

void Pipeline::search_row(TypeProblem& tp, int r, const std::vector<char>* taken) {
  auto t = Clock::now();
  tp.searched[r] = 1;
  const Point& d = s_.destinations[tp.dests[r]].at;
  std::vector<Point> targets;
  for (int o : tp.objs) targets.push_back(s_.objects[o].at);
  auto set_found = [&](int c, const geometry::FoundPath& fp) {
    size_t k = tp.idx(r, c);
    if (tp.banned[k]) return;
    if (fp.path.size() <= 2) {
      tp.entry[k] = Entry::Direct, tp.set_cost(k, cost_of(Polyline{targets[c], d}));
    } else {
      tp.entry[k] = Entry::Detour, tp.set_cost(k, cost_of(fp.path));
      tp.path[k] = static_cast<int>(detours_.size());
      detours_.push_back(fp.path);
    }
  };
  if (o_.path_finder == PathFinderKind::Prm) {
    geometry::PrmOptions po = geometry::default_prm_options();
    po.seed = o_.seed * 1000003u + static_cast<std::uint64_t>(tp.dests[r]);
    po.max_samples = o_.prm_max_samples, po.growth = o_.prm_growth;
    // Only objects whose edge is still open are worth connecting to.
    std::vector<int> open;
    std::vector<Point> open_pts;
    for (size_t c = 0; c < targets.size(); ++c)
      if (!tp.banned[tp.idx(r, static_cast<int>(c))] && !(taken && (*taken)[c]))
        open.push_back(static_cast<int>(c)), open_pts.push_back(targets[c]);
    auto fp = geometry::prm_path(*cs_, d, open_pts, po);
    if (fp)
      set_found(open[fp->target], *fp);
    else
      tp.gave_up[r] = 1;
  } else {
    auto found = graph().shortest_paths(d, targets);
    for (size_t c = 0; c < found.size(); ++c) {
      size_t k = tp.idx(r, static_cast<int>(c));
      if (found[c])
        set_found(static_cast<int>(c), *found[c]);
      else
        tp.entry[k] = Entry::Forbidden, tp.set_cost(k, matching::kForbidden);
    }
  }
  paths_ms_ += ms_since(t);
}

void Pipeline::solve_lazily(TypeProblem& tp, bool geodesic) {
  const int nd = static_cast<int>(tp.dests.size()), no = static_cast<int>(tp.objs.size());
  if (nd == 0) return;
  std::vector<std::pair<double, int>> lookahead;
  if (!tp.solver) {
    // Before the first (cold) solve, test each destination's nearest few objects: most of the
    // edges an optimal assignment uses are among them, and a blocked edge known now costs
    // nothing, where found later it costs a warm re-solve.
    auto t = Clock::now();
    std::vector<std::pair<double, int>> nearest;
    for (int r = 0; r < nd; ++r) {
      nearest.clear();
      for (int c = 0; c < no; ++c)
        if (tp.entry[tp.idx(r, c)] == Entry::Unknown) nearest.push_back({tp.cost[tp.idx(r, c)], c});
      const size_t keep = std::min<size_t>(nearest.size(), kPretested);
      std::partial_sort(nearest.begin(), nearest.begin() + keep, nearest.end());
      for (size_t q = 0; q < keep; ++q) {
        size_t k = tp.idx(r, nearest[q].second);
        if (safe(s_.objects[tp.objs[nearest[q].second]].at, s_.destinations[tp.dests[r]].at))
          tp.entry[k] = Entry::Direct;
        else if (!geodesic)
          tp.entry[k] = Entry::Forbidden, tp.cost[k] = matching::kForbidden;
      }
    }
    direct_ms_ += ms_since(t);
  }
  while (true) {
    auto t = Clock::now();
    if (!tp.solver)
      tp.solver.emplace(
          matching::CostMatrix{static_cast<size_t>(nd), static_cast<size_t>(no), tp.cost},
          matching::AssignmentMode::Maximum);
    auto a = tp.solver->solve();
    ++assignment_solves_;
    assign_ms_ += ms_since(t);
    t = Clock::now();
    bool changed = false;
    for (int r = 0; r < nd; ++r) {
      int c = a.col_of_row[r];
      if (c < 0) continue;
      size_t k = tp.idx(r, c);
      if (tp.entry[k] != Entry::Unknown) continue;
      const Point& from = s_.objects[tp.objs[c]].at;
      const Point& to = s_.destinations[tp.dests[r]].at;
      if (safe(from, to)) {
        tp.entry[k] = Entry::Direct;
      } else if (geodesic && !tp.searched[r]) {
        direct_ms_ += ms_since(t);
        search_row(tp, r);
        t = Clock::now();
        changed = true;
      } else {
        tp.entry[k] = Entry::Forbidden, tp.set_cost(k, matching::kForbidden);
        changed = true;
        // Look ahead: the solver will try this row's cheapest reduced costs next, so test a
        // few of those now rather than one per round.
        lookahead.clear();
        for (int j = 0; j < no; ++j) {
          size_t kj = tp.idx(r, j);
          if (tp.entry[kj] == Entry::Unknown)
            lookahead.push_back({tp.cost[kj] - a.row_potential[r] - a.col_potential[j], j});
        }
        const size_t keep = std::min<size_t>(lookahead.size(), kLookahead);
        std::partial_sort(lookahead.begin(), lookahead.begin() + keep, lookahead.end());
        for (size_t q = 0; q < keep; ++q) {
          size_t kj = tp.idx(r, lookahead[q].second);
          if (safe(s_.objects[tp.objs[lookahead[q].second]].at, to))
            tp.entry[kj] = Entry::Direct;
          else
            tp.entry[kj] = Entry::Forbidden, tp.set_cost(kj, matching::kForbidden);
        }
      }
    }
    direct_ms_ += ms_since(t);
    if (!changed) {
      tp.match = a.col_of_row;
      return;
    }
  }
}

Polyline Pipeline::push_path(const TypeProblem& tp, int r) const {
  int c = tp.match[r];
  size_t k = tp.idx(r, c);
  if (tp.entry[k] == Entry::Detour) return detours_[tp.path[k]];
  return Polyline{s_.objects[tp.objs[c]].at, s_.destinations[tp.dests[r]].at};
}

std::vector<Push> Pipeline::collect_pushes() const {
  std::vector<Push> pushes;
  for (size_t p = 0; p < problems_.size(); ++p) {
    const TypeProblem& tp = problems_[p];
    for (size_t r = 0; r < tp.match.size(); ++r)
      if (tp.match[r] >= 0)
        pushes.push_back(Push{tp.objs[tp.match[r]], tp.dests[r], push_path(tp, static_cast<int>(r)),
                              static_cast<int>(p), static_cast<int>(r)});
  }
  return pushes;
}

void Pipeline::assign_type(TypeProblem& tp, bool record_direct) {
  const bool geodesic = o_.assignment == AssignmentMode::Geodesic;
  solve_lazily(tp, geodesic);
  if (record_direct) {
    for (size_t r = 0; r < tp.match.size(); ++r)
      if (tp.match[r] >= 0) {
        Step st{s_.objects[tp.objs[tp.match[r]]].id, s_.destinations[tp.dests[r]].id,
                StepKind::Direct, push_path(tp, static_cast<int>(r))};
        st.kind = st.path.size() > 2 ? StepKind::Detour : StepKind::Direct;
        out_.direct.push_back(std::move(st));
      }
  }
  if (geodesic) return;
  // FindPaths for the destinations left uncovered, then Assignment on the extended graph.
  bool searched_any = false;
  for (size_t r = 0; r < tp.match.size(); ++r)
    if (tp.match[r] < 0 && !tp.searched[r])
      search_row(tp, static_cast<int>(r)), searched_any = true;
  if (searched_any) solve_lazily(tp, false);
  // The PRM finds one path per destination, so several may have found the same object: search
  // again for those still uncovered, among the objects nobody took, while that helps.
  if (o_.path_finder != PathFinderKind::Prm) return;
  for (size_t round = 0; round < tp.match.size(); ++round) {
    std::vector<char> taken(tp.objs.size(), 0);
    for (int c : tp.match)
      if (c >= 0) taken[c] = 1;
    bool again = false;
    for (size_t r = 0; r < tp.match.size(); ++r)
      if (tp.match[r] < 0 && !tp.gave_up[r])
        search_row(tp, static_cast<int>(r), &taken), again = true;
    if (!again) return;
    size_t covered = 0;
    for (int c : tp.match) covered += c >= 0;
    solve_lazily(tp, false);
    size_t now = 0;
    for (int c : tp.match) now += c >= 0;
    if (now <= covered) return;
  }
}

// One round of the repair loop: pushes that disturb a never-moved object are rerouted around it
// (the resting objects become discs of radius `interference` for this path) or forbidden.
bool Pipeline::repair_round(int round) {
  auto pushes = collect_pushes();
  std::vector<char> moved(s_.objects.size(), 0);
  for (const auto& p : pushes) moved[p.object] = 1;
  PointIndex unmoved;
  const double max_interference = max_interference_distance(s_);
  for (size_t i = 0; i < s_.objects.size(); ++i)
    if (!moved[i]) unmoved.add(s_.objects[i].at, static_cast<int>(i));
  unmoved.finish();
  bool changed = false;
  std::map<std::string, std::optional<CSpace>> avoid_space;  // per pushed type
  for (const auto& p : pushes) {
    bool bad = false;
    unmoved.near(bounding_box(p.path), max_interference, [&](int u) {
      if (!bad && geometry::disturbs(s_.objects[u].at, p.path, interference(p.object, u)))
        bad = true;
    });
    if (!bad) continue;
    changed = true;
    TypeProblem& tp = problems_[p.type_problem];
    size_t k = tp.idx(p.row, tp.match[p.row]);
    bool rerouted = false;
    if (round < o_.repair_rounds && o_.path_finder == PathFinderKind::Visibility) {
      const std::string& type = s_.objects[p.object].type;
      auto& space = avoid_space[type];
      if (!space) {
        std::vector<geometry::ObstacleShape> discs;
        for (size_t i = 0; i < s_.objects.size(); ++i)
          if (!moved[i])
            discs.push_back({{s_.objects[i].at}, interference_types(type, s_.objects[i].type)});
        space.emplace(cs_->with_extra_obstacles(discs));
      }
      geometry::VisibilityGraph g(*space);
      auto found =
          g.shortest_paths(s_.destinations[p.destination].at, {s_.objects[p.object].at}, 1);
      if (found[0]) {
        bool still_bad = false;
        unmoved.near(bounding_box(found[0]->path), max_interference, [&](int u) {
          if (!still_bad &&
              geometry::disturbs(s_.objects[u].at, found[0]->path, interference(p.object, u)))
            still_bad = true;
        });
        if (!still_bad) {
          tp.entry[k] = found[0]->path.size() > 2 ? Entry::Detour : Entry::Direct;
          tp.set_cost(k, cost_of(found[0]->path));
          tp.path[k] = static_cast<int>(detours_.size());
          detours_.push_back(found[0]->path);
          ++reroutes_;
          rerouted = true;
        }
      }
    }
    if (!rerouted)
      tp.entry[k] = Entry::Forbidden, tp.set_cost(k, matching::kForbidden), tp.banned[k] = 1;
  }
  return changed;
}

PlanStages Pipeline::run() {
  const auto t_start = Clock::now();
  auto t = Clock::now();
  geometry::CSpaceOptions co = geometry::default_cspace_options();
  co.max_arc_angle_deg = o_.max_arc_angle_deg;
  if (s_.workspace) co.workspace = geometry::Box{s_.workspace->min, s_.workspace->max};
  cs_.emplace(obstacle_shapes(s_), co);
  const double cspace_ms = ms_since(t);
  say("c-space: " + std::to_string(cs_->regions().size()) + " regions, " +
      std::to_string(cs_->edge_count()) + " edges");

  const size_t n_obj = s_.objects.size(), n_dest = s_.destinations.size();
  stuck_.assign(n_obj, 0);
  for (size_t i = 0; i < n_obj; ++i) stuck_[i] = !cs_->point_is_free(s_.objects[i].at);
  dest_reason_.assign(n_dest, std::nullopt);
  for (size_t d = 0; d < n_dest; ++d)
    if (!cs_->point_is_free(s_.destinations[d].at)) dest_reason_[d] = Reason::Forbidden;
  // Crowded: filling the later of two close destinations would disturb the earlier.
  {
    PointIndex kept;
    const double max_i = max_interference_distance(s_);
    for (size_t d = 0; d < n_dest; ++d) kept.add(s_.destinations[d].at, static_cast<int>(d));
    kept.finish();
    for (size_t d = 0; d < n_dest; ++d) {
      if (dest_reason_[d]) continue;
      const Point& p = s_.destinations[d].at;
      kept.near(geometry::Box{p, p}, max_i, [&](int e) {
        if (static_cast<size_t>(e) >= d || dest_reason_[e] || dest_reason_[d]) return;
        double lim = std::max(interference_types(s_.destinations[d].type, s_.destinations[e].type),
                              interference_types(s_.destinations[e].type, s_.destinations[d].type));
        if (geometry::closer_than(s_.destinations[e].at, {p}, lim))
          dest_reason_[d] = Reason::Crowded;
      });
    }
  }

  // One assignment problem per object type.
  std::map<std::string, int> type_index;
  auto type_of = [&](const std::string& t) {
    auto it = type_index.find(t);
    if (it != type_index.end()) return it->second;
    type_index[t] = static_cast<int>(problems_.size());
    problems_.push_back(TypeProblem{});
    problems_.back().type = t;
    return static_cast<int>(problems_.size()) - 1;
  };
  for (size_t d = 0; d < n_dest; ++d)
    if (!dest_reason_[d])
      problems_[type_of(s_.destinations[d].type)].dests.push_back(static_cast<int>(d));
  for (size_t i = 0; i < n_obj; ++i)
    if (!stuck_[i] && type_index.count(s_.objects[i].type))
      problems_[type_index[s_.objects[i].type]].objs.push_back(static_cast<int>(i));
  for (auto& tp : problems_) {
    const size_t nd = tp.dests.size(), no = tp.objs.size();
    tp.entry.assign(nd * no, Entry::Unknown);
    tp.cost.resize(nd * no);
    tp.path.assign(nd * no, -1);
    tp.banned.assign(nd * no, 0);
    tp.searched.assign(nd, 0), tp.gave_up.assign(nd, 0), tp.match.assign(nd, -1);
    for (size_t r = 0; r < nd; ++r)
      for (size_t c = 0; c < no; ++c)
        tp.cost[tp.idx(static_cast<int>(r), static_cast<int>(c))] =
            cost_of(Polyline{s_.objects[tp.objs[c]].at, s_.destinations[tp.dests[r]].at});
    assign_type(tp, true);
  }
  say("assignment: " + std::to_string(assignment_solves_) + " solves, " +
      std::to_string(safe_queries_) + " safe-segment queries");

  // Repair: never-moved objects must not be disturbed (rule 3), a bounded fixed point.
  int rounds = 0;
  for (; rounds <= o_.repair_rounds; ++rounds) {
    if (!repair_round(rounds)) break;
    for (auto& tp : problems_) assign_type(tp, false);
  }
  // Whatever still disturbs a resting object is dropped; dropping leaves its object resting,
  // so repeat until nothing left disturbs anything.
  std::vector<Push> pushes = collect_pushes();
  std::vector<char> dropped(pushes.size(), 0);
  std::vector<std::optional<Reason>> drop_reason(n_dest);
  for (bool again = true; again;) {
    again = false;
    std::vector<char> moved(n_obj, 0);
    for (size_t i = 0; i < pushes.size(); ++i)
      if (!dropped[i]) moved[pushes[i].object] = 1;
    PointIndex resting;
    for (size_t u = 0; u < n_obj; ++u)
      if (!moved[u]) resting.add(s_.objects[u].at, static_cast<int>(u));
    resting.finish();
    const double max_i = max_interference_distance(s_);
    for (size_t i = 0; i < pushes.size(); ++i) {
      if (dropped[i]) continue;
      resting.near(bounding_box(pushes[i].path), max_i, [&](int u) {
        if (!dropped[i] &&
            geometry::disturbs(s_.objects[u].at, pushes[i].path, interference(pushes[i].object, u)))
          dropped[i] = 1, drop_reason[pushes[i].destination] = Reason::GaveUp, again = true;
      });
    }
  }
  for (size_t i = 0; i < pushes.size(); ++i) {
    if (dropped[i]) continue;
    Step st{s_.objects[pushes[i].object].id, s_.destinations[pushes[i].destination].id,
            pushes[i].path.size() > 2 ? StepKind::Detour : StepKind::Direct, pushes[i].path};
    out_.extended.push_back(st);
  }

  // Sequencing: precedence arcs, cycles resolved, then the nearest-next topological order.
  t = Clock::now();
  std::vector<detail::PlannedPush> planned;
  double assigned_push = 0;
  for (size_t i = 0; i < pushes.size(); ++i)
    if (!dropped[i]) {
      planned.push_back(
          detail::PlannedPush{pushes[i].object, pushes[i].destination, pushes[i].path});
      assigned_push += path_length(pushes[i].path);
    }
  detail::SequenceContext sc;
  sc.scene = &s_;
  sc.cspace = &*cs_;
  sc.resolve_cycles = o_.resolve_cycles;
  sc.find_path = [this](const Point& from, const Point& to) -> std::optional<Polyline> {
    if (safe(from, to)) return Polyline{from, to};
    auto found = graph().shortest_paths(to, {from}, 1);
    if (!found[0]) return std::nullopt;
    return found[0]->path;
  };
  sc.find_path_avoiding =
      [this](const Point& from, const Point& to,
             const std::vector<std::pair<Point, double>>& avoid) -> std::optional<Polyline> {
    std::vector<geometry::ObstacleShape> discs;
    for (const auto& [at, radius] : avoid) discs.push_back({{at}, radius});
    CSpace around = cs_->with_extra_obstacles(discs);
    if (around.segment_is_safe(from, to)) return Polyline{from, to};
    auto found = geometry::VisibilityGraph(around).shortest_paths(to, {from}, 1);
    if (!found[0]) return std::nullopt;
    return found[0]->path;
  };
  detail::SequenceResult seq = detail::sequence_pushes(sc, std::move(planned));
  const double sequencing_ms = ms_since(t);

  // The plan.
  Plan& plan = out_.plan;
  for (const auto& p : seq.pushes) {
    Step st{s_.objects[p.object].id, std::nullopt, StepKind::Buffer, p.path};
    if (p.destination >= 0) {
      st.destination = s_.destinations[p.destination].id;
      st.kind = p.path.size() > 2 ? StepKind::Detour : StepKind::Direct;
    }
    plan.steps.push_back(std::move(st));
  }
  std::vector<std::optional<Reason>> reason(n_dest);
  std::vector<char> filled(n_dest, 0);
  for (const auto& p : seq.pushes)
    if (p.destination >= 0) filled[p.destination] = 1;
  for (const auto& p : seq.unplaced)
    if (p.destination >= 0) reason[p.destination] = Reason::Cycle;
  for (size_t d = 0; d < n_dest; ++d) {
    if (filled[d] || reason[d]) continue;
    if (dest_reason_[d]) {
      reason[d] = dest_reason_[d];
      continue;
    }
    if (drop_reason[d]) {
      reason[d] = drop_reason[d];
      continue;
    }
    // Left uncovered by the assignment.
    const TypeProblem& tp = problems_[type_index[s_.destinations[d].type]];
    int r = static_cast<int>(std::find(tp.dests.begin(), tp.dests.end(), static_cast<int>(d)) -
                             tp.dests.begin());
    bool reachable = false;
    for (size_t c = 0; c < tp.objs.size() && !reachable; ++c)
      reachable = tp.entry[tp.idx(r, static_cast<int>(c))] != Entry::Forbidden;
    if (tp.gave_up[r])
      reason[d] = Reason::GaveUp;
    else if (tp.objs.size() < tp.dests.size())
      reason[d] = Reason::TooFew;
    else if (!reachable)
      reason[d] = Reason::Disconnected;
    else
      reason[d] = Reason::TooFew;
  }
  std::map<Reason, std::vector<std::string>, ByName> by_reason;
  for (size_t d = 0; d < n_dest; ++d)
    if (reason[d]) {
      plan.unreachable.push_back(s_.destinations[d].id);
      plan.reasons.push_back({s_.destinations[d].id, *reason[d]});
      by_reason[*reason[d]].push_back(s_.destinations[d].id);
    }
  for (size_t i = 0; i < n_obj; ++i)
    if (stuck_[i]) plan.stuck.push_back(s_.objects[i].id);
  plan.status = plan.unreachable.empty() ? PlanStatus::Ok : PlanStatus::Infeasible;
  plan.cost = compute_cost(s_, plan.steps);
  if (!plan.unreachable.empty()) {
    static const std::map<Reason, std::string> kWhy{
        {Reason::Forbidden, "lie in forbidden space"},
        {Reason::Disconnected, "cannot be reached by any usable object of their type"},
        {Reason::TooFew, "lack an object: too few usable objects of their type can reach them"},
        {Reason::Crowded, "lie closer than the interference distance to another destination"},
        {Reason::Cycle, "wait on a precedence cycle the planner could not break"},
        {Reason::GaveUp, "hit a planner limit (path search or repair rounds)"}};
    std::ostringstream m;
    bool first = true;
    for (const auto& [why, ids] : by_reason) {
      m << (first ? "" : "; ") << ids.size() << " destination" << (ids.size() > 1 ? "s " : " ");
      for (size_t k = 0; k < ids.size() && k < 8; ++k) m << (k ? ", " : "") << ids[k];
      if (ids.size() > 8) m << ", ...";
      m << " " << kWhy.at(why);
      first = false;
    }
    if (!seq.ok) {
      m << "; pushes of objects";
      for (int o : seq.cycle_objects) m << " " << s_.objects[o].id;
      m << " form a precedence cycle that exchanges and buffer moves did not break";
    }
    plan.message = m.str();
  }
  long detours = 0;
  for (const auto& st : plan.steps) detours += st.kind == StepKind::Detour;
  PlanStats& st = plan.stats;
  st.objects = static_cast<long>(n_obj), st.destinations = static_cast<long>(n_dest);
  st.obstacles = static_cast<long>(s_.obstacles.size());
  st.pushes = static_cast<long>(plan.steps.size()), st.detours = detours;
  st.stuck = static_cast<long>(plan.stuck.size());
  st.precedence_arcs = static_cast<long>(seq.arcs), st.buffer_moves = seq.buffer_moves;
  st.exchanges = seq.exchanges, st.initial_fvs = seq.initial_fvs;
  st.cspace_edges = static_cast<long>(cs_->edge_count());
  st.visibility_nodes = vg_ ? static_cast<long>(vg_->node_count()) : 0;
  st.safe_queries = safe_queries_, st.assignment_solves = assignment_solves_;
  st.repair_rounds = rounds, st.reroutes = reroutes_ + seq.reroutes;
  st.cspace_ms = cspace_ms, st.direct_graph_ms = direct_ms_, st.assignment_ms = assign_ms_;
  st.path_finding_ms = paths_ms_ + graph_ms_, st.sequencing_ms = sequencing_ms;
  st.planning_ms = ms_since(t_start);
  // What resolving cycles cost in push length; only meaningful when every push is in the plan.
  if (plan.status == PlanStatus::Ok) st.extra_push_length = plan.cost.push - assigned_push;
  out_.cspace = cs_->regions();
  return std::move(out_);
}

}  // namespace

std::vector<geometry::ObstacleShape> obstacle_shapes(const Scene& scene) {
  std::vector<geometry::ObstacleShape> shapes;
  for (const auto& o : scene.obstacles) shapes.push_back({o.polygon, o.clearance});
  return shapes;
}

Plan plan_scene(const Scene& scene, const PlannerOptions& options, const ProgressFn& progress) {
  return Pipeline(scene, options, progress).run().plan;
}

Plan plan_scene(const Scene& scene) {
  return plan_scene(scene, scene.options);
}

PlanStages plan_stages(const Scene& scene, const PlannerOptions& options) {
  return Pipeline(scene, options, {}).run();
}

}  // namespace nanoplan
