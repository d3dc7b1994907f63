// Stage 3: FindPaths for the destinations the direct assignment left uncovered (the visibility
// graph with Dijkstra, one search from the destination to every object, or the paper's PRM),
// ExtendBipartiteGraph with the paths found, and the Assignment again.
#include "assignment.hpp"

#include <algorithm>
#include <atomic>
#include <future>

namespace nanoplan::pipeline {
namespace {

// The edge for a found path: straight when it is one segment, else a stored detour.
matching::Edge found_edge(Context& ctx, TypeProblem& tp, int c, int r, const Polyline& path) {
  const Point& from = ctx.scene().objects[tp.objs[c]].at;
  const Point& to = ctx.scene().destinations[tp.dests[r]].at;
  if (push_kind(path) == StepKind::Direct) return {c, r, ctx.cost_of({from, to}), -1};
  return {c, r, ctx.cost_of(path), tp.detours.add(path, from, to)};
}

// An open edge for a found path, unless the repair loop ruled this pair out for good.
void add_found(Context& ctx, TypeProblem& tp, int c, int r, const Polyline& path) {
  if (!tp.graph.banned(c, r)) tp.graph.open(found_edge(ctx, tp, c, r, path));
}

void find_paths_prm(Context& ctx, TypeProblem& tp, int r, const std::vector<char>* taken) {
  const Scene& s = ctx.scene();
  const PlannerOptions& o = ctx.options();
  geometry::PrmOptions po;
  po.seed = o.seed * 1000003u + static_cast<std::uint64_t>(tp.dests[r]);
  po.max_samples = o.prm_max_samples, po.growth = o.prm_growth;
  // Only objects whose edge is still open are worth connecting to.
  std::vector<int> open;
  std::vector<Point> open_points;
  for (size_t c = 0; c < tp.objs.size(); ++c)
    if (!tp.graph.banned(static_cast<int>(c), r) && !(taken && (*taken)[c]))
      open.push_back(static_cast<int>(c)), open_points.push_back(s.objects[tp.objs[c]].at);
  auto found = geometry::prm_path(ctx.cspace(), s.destinations[tp.dests[r]].at, open_points, po);
  if (found)
    add_found(ctx, tp, open[found->target], r, found->path);
  else
    tp.gave_up[r] = 1;
}

using FoundPaths = std::vector<std::optional<geometry::FoundPath>>;

// FindPaths' search from destination row r to every object. With a margin, each detour comes
// from its C-space where that path keeps the clearance's route (Context::with_margin), else from
// the clearance's C-space. It only reads the scene and the graphs (built before: their queries
// are const), so several rows may be searched at once.
FoundPaths search_visibility(const Scene& s, const TypeProblem& tp, int r,
                             const geometry::VisibilityGraph& graph,
                             const geometry::VisibilityGraph* band, double margin) {
  const Point& from = s.destinations[tp.dests[r]].at;
  std::vector<Point> targets;
  for (int o : tp.objs) targets.push_back(s.objects[o].at);
  auto found = graph.shortest_paths(from, targets);
  if (band) {
    auto wide = band->shortest_paths(from, targets);
    for (size_t c = 0; c < found.size(); ++c)
      found[c] = Context::with_margin(std::move(wide[c]), std::move(found[c]), margin);
  }
  return found;
}

// Row r's answer in two bytes an object, or none (empty) when its paths have too many handles.
RowAnswer compact_answer(const std::vector<matching::Edge>& edges, std::size_t objects) {
  RowAnswer answer;
  for (const matching::Edge& e : edges) answer.handles.push_back(e.path);
  std::sort(answer.handles.begin(), answer.handles.end());
  answer.handles.erase(std::unique(answer.handles.begin(), answer.handles.end()),
                       answer.handles.end());
  if (answer.handles.size() > 65535) return {};
  answer.of_object.assign(objects, 0);
  for (const matching::Edge& e : edges)
    answer.of_object[static_cast<std::size_t>(e.object)] = static_cast<std::uint16_t>(
        1 + std::lower_bound(answer.handles.begin(), answer.handles.end(), e.path) -
        answer.handles.begin());
  return answer;
}

// Row r's edges, one per object reached in object order, enter the graph (those the repair
// loop banned stay closed), every object not reached forbidden; the answer is kept.
void open_answer(TypeProblem& tp, int r, const std::vector<matching::Edge>& edges) {
  std::vector<matching::Edge> open;
  std::vector<int> unreached;
  int next = 0;
  for (const matching::Edge& e : edges) {
    for (; next < e.object; ++next) unreached.push_back(next);
    next = e.object + 1;
    if (!tp.graph.banned(e.object, r)) open.push_back(e);
  }
  for (int c = next; c < static_cast<int>(tp.objs.size()); ++c) unreached.push_back(c);
  tp.graph.open_row(r, open, unreached);
  if (tp.answers.empty()) tp.answers.resize(tp.dests.size());
  tp.answers[r] = compact_answer(edges, tp.objs.size());
}

// Every path found from row r becomes an edge (a detour kept behind its handle).
void add_paths(Context& ctx, TypeProblem& tp, int r, const FoundPaths& found) {
  std::vector<matching::Edge> edges;
  for (size_t c = 0; c < found.size(); ++c)
    if (found[c]) edges.push_back(found_edge(ctx, tp, static_cast<int>(c), r, found[c]->path));
  open_answer(tp, r, edges);
}

// Row r's answer from an earlier plan of the scene, if adopt_kept_searches left one: its edges
// costed again (the cost may have changed, the paths not).
bool open_kept_answer(Context& ctx, TypeProblem& tp, int r) {
  if (tp.answer_kept.empty() || !tp.answer_kept[r]) return false;
  tp.answer_kept[r] = 0;
  tp.searched[r] = 1;
  ++ctx.counters().answers_read;
  const Point& to = ctx.scene().destinations[tp.dests[r]].at;
  const RowAnswer& answer = tp.answers[r];
  std::vector<matching::Edge> edges;
  Polyline path;
  for (size_t c = 0; c < answer.of_object.size(); ++c) {
    if (answer.of_object[c] == 0) continue;
    const int handle = answer.handles[answer.of_object[c] - 1u];
    const Point& from = ctx.scene().objects[tp.objs[c]].at;
    if (handle < 0)
      path.assign({from, to});
    else
      tp.detours.path_into(handle, from, to, path);
    edges.push_back({static_cast<int>(c), r, ctx.cost_of(path), handle});
  }
  open_answer(tp, r, edges);
  return true;
}

// An earlier plan's answers for this problem's objects become its own (with their detours),
// when it holds no detour yet: their handles then still name the same paths.
void adopt_kept_searches(Context& ctx, TypeProblem& tp) {
  if (ctx.options().path_finder != PathFinderKind::Visibility || tp.detours.size() > 0) return;
  auto& kept = ctx.kept_searches();
  const auto it = std::find_if(kept.begin(), kept.end(), [&](const KeptSearches& k) {
    return k.type == tp.type && k.objs == tp.objs;
  });
  if (it == kept.end()) return;
  std::vector<int> row_of(ctx.scene().destinations.size(), -1);
  for (size_t r = 0; r < tp.dests.size(); ++r) row_of[tp.dests[r]] = static_cast<int>(r);
  tp.answers.assign(tp.dests.size(), {});
  tp.answer_kept.assign(tp.dests.size(), 0);
  for (auto& [d, answer] : it->rows)
    if (row_of[d] >= 0) tp.answers[row_of[d]] = std::move(answer), tp.answer_kept[row_of[d]] = 1;
  tp.detours = std::move(it->detours);
  kept.erase(it);
}

void find_paths_visibility(Context& ctx, TypeProblem& tp, int r) {
  const geometry::VisibilityGraph& graph = ctx.graph();
  add_paths(ctx, tp, r,
            search_visibility(ctx.scene(), tp, r, graph, ctx.margin_graph(), ctx.options().margin));
}

void count_search(Context& ctx) {
  ++ctx.counters().path_searches;
  if (ctx.progress().wanted())
    ctx.progress().tick(std::to_string(ctx.counters().path_searches) + " path searches");
}

// FindPaths over the visibility graph for many rows: the searches of a batch of rows run on two
// threads, each taking the next row of the batch, and their paths enter the graph in row order,
// so the graph is the one that searching them one after another gives. Each search reaches
// every object (10,000 objects: 0.3 s a row; the corridor searches every destination).
// Batches keep the paths held at once few and let progress be reported between them.
void find_paths_of_rows(Context& ctx, TypeProblem& tp, const std::vector<int>& rows) {
  constexpr size_t kBatch = 32;
  const Scene& s = ctx.scene();
  const double margin = ctx.options().margin;
  for (size_t first = 0; first < rows.size(); first += kBatch) {
    const auto t = Clock::now();
    const geometry::VisibilityGraph& graph = ctx.graph();
    const geometry::VisibilityGraph* band = ctx.margin_graph();
    const size_t count = std::min(kBatch, rows.size() - first);
    std::vector<FoundPaths> found(count);
    std::atomic<size_t> next{0};
    auto search = [&] {
      for (size_t k; (k = next++) < count;)
        if (tp.answer_kept.empty() || !tp.answer_kept[rows[first + k]])
          found[k] = search_visibility(s, tp, rows[first + k], graph, band, margin);
    };
    if (count == 1) {
      search();
    } else {
      auto second = std::async(std::launch::async, search);
      search();
      second.get();
    }
    size_t searches = 0;
    for (size_t k = 0; k < count; ++k) {
      if (open_kept_answer(ctx, tp, rows[first + k])) continue;
      tp.searched[rows[first + k]] = 1;
      add_paths(ctx, tp, rows[first + k], found[k]);
      ++searches;
    }
    ctx.counters().paths_ms += ms_since(t);
    for (size_t k = 0; k < searches; ++k) count_search(ctx);
  }
}

size_t covered(const TypeProblem& tp) {
  size_t k = 0;
  for (int c : tp.match) k += c >= 0;
  return k;
}

// The PRM finds one path per destination, so several may have found the same object: search
// again for those still uncovered, among the objects nobody took, while that covers more.
void search_again_for_the_uncovered(Context& ctx, TypeProblem& tp) {
  for (size_t round = 0; round < tp.match.size(); ++round) {
    std::vector<char> taken(tp.objs.size(), 0);
    for (int c : tp.match)
      if (c >= 0) taken[c] = 1;
    bool again = false;
    for (size_t r = 0; r < tp.match.size(); ++r)
      if (tp.match[r] < 0 && !tp.gave_up[r])
        find_paths(ctx, tp, static_cast<int>(r), &taken), again = true;
    if (!again) return;
    const size_t before = covered(tp);
    assign_with_lazy_edges(ctx, tp, false);
    if (covered(tp) <= before) return;
  }
}

}  // namespace

void find_paths(Context& ctx, TypeProblem& tp, int r, const std::vector<char>* taken) {
  const auto t = Clock::now();
  if (open_kept_answer(ctx, tp, r)) {
    ctx.counters().paths_ms += ms_since(t);
    return;
  }
  tp.searched[r] = 1;
  if (ctx.options().path_finder == PathFinderKind::Prm)
    find_paths_prm(ctx, tp, r, taken);
  else
    find_paths_visibility(ctx, tp, r);
  ctx.counters().paths_ms += ms_since(t);
  count_search(ctx);
}

void assign_type(Context& ctx, TypeProblem& tp, std::vector<Step>* direct) {
  adopt_kept_searches(ctx, tp);
  const bool geodesic = ctx.options().assignment == AssignmentMode::Geodesic;
  assign_with_lazy_edges(ctx, tp, geodesic);
  if (direct)
    for (size_t r = 0; r < tp.match.size(); ++r)
      if (tp.match[r] >= 0) {
        Polyline path = push_path(ctx, tp, static_cast<int>(r));
        direct->push_back(Step{ctx.scene().objects[tp.objs[tp.match[r]]].id,
                               ctx.scene().destinations[tp.dests[r]].id, push_kind(path), path});
      }
  if (geodesic) return;
  std::vector<int> uncovered;
  for (size_t r = 0; r < tp.match.size(); ++r)
    if (tp.match[r] < 0 && !tp.searched[r]) uncovered.push_back(static_cast<int>(r));
  if (ctx.options().path_finder == PathFinderKind::Prm)
    for (int r : uncovered) find_paths(ctx, tp, r);
  else
    find_paths_of_rows(ctx, tp, uncovered);
  if (!uncovered.empty()) assign_with_lazy_edges(ctx, tp, false);
  if (ctx.options().path_finder == PathFinderKind::Prm) search_again_for_the_uncovered(ctx, tp);
}

void keep_searches(Context& ctx, std::vector<TypeProblem>& problems) {
  for (TypeProblem& tp : problems) {
    KeptSearches k{tp.type, tp.objs, {}, {}};
    for (size_t r = 0; r < tp.answers.size(); ++r)
      if (!tp.answers[r].of_object.empty())
        k.rows.push_back({tp.dests[r], std::move(tp.answers[r])});
    if (k.rows.empty()) continue;
    k.detours = std::move(tp.detours);
    auto& kept = ctx.kept_searches();
    kept.erase(std::remove_if(kept.begin(), kept.end(),
                              [&](const KeptSearches& old) {
                                return old.type == k.type && old.objs == k.objs;
                              }),
               kept.end());
    kept.push_back(std::move(k));
  }
}

Polyline push_path(const Context& ctx, const TypeProblem& tp, int r) {
  const int c = tp.match[r];
  const auto edge = tp.graph.find(c, r);
  const Point& from = ctx.scene().objects[tp.objs[c]].at;
  const Point& to = ctx.scene().destinations[tp.dests[r]].at;
  if (edge && edge->path >= 0) return tp.detours.path(edge->path, from, to);
  return {from, to};
}

std::vector<MatchedPush> matched_pushes(const Context& ctx,
                                        const std::vector<TypeProblem>& problems) {
  std::vector<MatchedPush> pushes;
  for (size_t p = 0; p < problems.size(); ++p) {
    const TypeProblem& tp = problems[p];
    for (size_t r = 0; r < tp.match.size(); ++r)
      if (tp.match[r] >= 0)
        pushes.push_back(MatchedPush{
            {tp.objs[tp.match[r]], tp.dests[r], push_path(ctx, tp, static_cast<int>(r))},
            static_cast<int>(p),
            static_cast<int>(r)});
  }
  return pushes;
}

}  // namespace nanoplan::pipeline
