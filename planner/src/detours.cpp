// Stage 3: FindPaths for the destinations the direct assignment left uncovered (the visibility
// graph with Dijkstra, one search from the destination to every object, or the paper's PRM),
// ExtendBipartiteGraph with the paths found, and the Assignment again.
#include "assignment.hpp"

#include <algorithm>
#include <atomic>
#include <future>
#include <optional>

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

// One FindPaths search from destination row `row`: to every object when `objects` is empty, else
// to those (graph indices, ascending); it stops once `nearest` of them are settled.
struct SearchJob {
  int row = -1;
  std::vector<int> objects;
  std::size_t nearest = SIZE_MAX;
};

// A destination's first search: to its nearest objects only, as many as the options ask, while
// the problem's searched rows (`rows`, counting those about to be) are at most one in
// kNearestWhile: a few uncovered destinations need few of the objects, and the further searches
// reach them (cups 10,000: 5 rows). Where most destinations are uncovered they compete for the same
// objects across one gap, and nearly every row would be searched again (the corridor of 2,000:
// 5,200 searches instead of 1,850, 13.4 -> 19.1 s). Unless detours keep a margin: each then comes
// from a full search of both graphs (Context::with_margin).
constexpr std::size_t kNearestWhile = 16;

// How many of the problem's destinations FindPaths has searched (once per batch of rows: counted
// per row, 200,000 uncovered destinations would take 4 * 10^10 steps).
std::size_t searched_rows(const TypeProblem& tp) {
  return static_cast<std::size_t>(std::count(tp.searched.begin(), tp.searched.end(), 1));
}

SearchJob first_search(const Context& ctx, const TypeProblem& tp, int r, std::size_t rows) {
  const PlannerOptions& o = ctx.options();
  const bool nearest =
      o.find_paths_nearest > 0 && !(o.margin > 0) && rows * kNearestWhile <= tp.dests.size();
  return {r, {}, nearest ? static_cast<std::size_t>(o.find_paths_nearest) : SIZE_MAX};
}

// A graph and the problem's objects located in it once (every first search goes to them all).
struct SearchGraph {
  const geometry::VisibilityGraph* graph = nullptr;
  geometry::TargetSet objects;
};

// `graph` with the objects located when `to_every_object` (a first search is among the jobs).
SearchGraph search_graph(const Scene& s, const TypeProblem& tp,
                         const geometry::VisibilityGraph* graph, bool to_every_object) {
  if (!graph || !to_every_object) return {graph, {}};
  std::vector<Point> objects;
  for (int o : tp.objs) objects.push_back(s.objects[o].at);
  return {graph, graph->prepare(std::move(objects))};
}

// One graph's answer to `job`: to every object (located once) or to a further search's `some`.
FoundPaths search_one(const SearchGraph& g, const Point& from, const std::vector<Point>& some,
                      const SearchJob& job) {
  return job.objects.empty() ? g.graph->shortest_paths(from, g.objects, job.nearest)
                             : g.graph->shortest_paths(from, some, job.nearest);
}

// The search of `job`. With a margin, each detour comes from its C-space where that path keeps
// the clearance's route (Context::with_margin), else from the clearance's C-space. It only reads
// the scene and the graphs (built before: their queries are const), so several rows may be
// searched at once.
FoundPaths search_visibility(const Scene& s, const TypeProblem& tp, const SearchJob& job,
                             const SearchGraph& graph, const SearchGraph& band, double margin) {
  const Point& from = s.destinations[tp.dests[job.row]].at;
  std::vector<Point> some;  // a further search's objects
  for (int c : job.objects) some.push_back(s.objects[tp.objs[c]].at);
  auto found = search_one(graph, from, some, job);
  if (band.graph) {
    auto wide = search_one(band, from, some, job);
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
// loop banned stay closed), every object not reached forbidden; the answer is kept, with the
// objects the search stopped short of (`unsearched`, forbidden until search_further reaches them).
void open_answer(TypeProblem& tp, int r, const std::vector<matching::Edge>& edges,
                 std::vector<int> unsearched) {
  std::vector<int> unreached;
  int next = 0;
  for (const matching::Edge& e : edges) {
    for (; next < e.object; ++next) unreached.push_back(next);
    next = e.object + 1;
  }
  for (int c = next; c < static_cast<int>(tp.objs.size()); ++c) unreached.push_back(c);
  tp.graph.open_row(r, edges, unreached);  // the repair loop's banned pairs stay closed
  if (tp.answers.empty()) tp.answers.resize(tp.dests.size());
  tp.answers[r] = compact_answer(edges, tp.objs.size());
  if (tp.unsearched.empty()) tp.unsearched.resize(tp.dests.size());
  tp.unsearched[r] = std::move(unsearched);
}

// Every path the first search of row r found becomes an edge (a detour kept behind its handle).
// A search that settled all the nearest it was asked for stopped short of the other objects.
void add_paths(Context& ctx, TypeProblem& tp, const SearchJob& job, const FoundPaths& found) {
  const int r = job.row;
  std::vector<matching::Edge> edges;
  for (size_t c = 0; c < found.size(); ++c)
    if (found[c]) edges.push_back(found_edge(ctx, tp, static_cast<int>(c), r, found[c]->path));
  std::vector<int> unsearched;
  if (edges.size() >= job.nearest && edges.size() < found.size())
    for (size_t c = 0; c < found.size(); ++c)
      if (!found[c]) unsearched.push_back(static_cast<int>(c));
  open_answer(tp, r, edges, std::move(unsearched));
}

// A further search of row r, to objects its first search stopped short of: each path found an
// open edge, each object it could not reach forbidden for good, the row's answer grown by them.
void widen_answer(Context& ctx, TypeProblem& tp, const SearchJob& job, const FoundPaths& found) {
  const int r = job.row;
  std::vector<matching::Edge> edges;
  std::vector<int> unreached;
  for (size_t k = 0; k < job.objects.size(); ++k) {
    const int c = job.objects[k];
    if (!found[k]) {
      unreached.push_back(c);
      continue;
    }
    edges.push_back(found_edge(ctx, tp, c, r, found[k]->path));
  }
  tp.graph.open_row(r, edges, unreached);  // the repair loop's banned pairs stay closed
  std::vector<int>& left = tp.unsearched[r];
  std::vector<int> still;
  std::set_difference(left.begin(), left.end(), job.objects.begin(), job.objects.end(),
                      std::back_inserter(still));
  left = std::move(still);
  RowAnswer& answer = tp.answers[r];
  if (answer.of_object.empty()) return;  // too many handles to keep
  for (size_t c = 0; c < answer.of_object.size(); ++c)
    if (answer.of_object[c] != 0)
      edges.push_back({static_cast<int>(c), r, 0, answer.handles[answer.of_object[c] - 1u]});
  answer = compact_answer(edges, tp.objs.size());
}

// The edges of row r's answer from an earlier plan: each object's path behind its handle,
// costed again (the cost may have changed, the paths not). Reads only the answer, the detours
// and the scene.
std::vector<matching::Edge> kept_answer_edges(const Context& ctx, const TypeProblem& tp, int r) {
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
  return edges;
}

// Row r's answer from an earlier plan of the scene, if adopt_kept_searches left one, enters the
// graph: its edges as `ready` holds them, or as kept_answer_edges makes them.
bool open_kept_answer(Context& ctx, TypeProblem& tp, int r,
                      std::optional<std::vector<matching::Edge>>* ready = nullptr) {
  if (tp.answer_kept.empty() || !tp.answer_kept[r]) return false;
  tp.answer_kept[r] = 0;
  tp.searched[r] = 1;
  ++ctx.counters().answers_read;
  const std::vector<matching::Edge> edges =
      ready && *ready ? std::move(**ready) : kept_answer_edges(ctx, tp, r);
  open_answer(tp, r, edges, tp.answers[r].unsearched);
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

void count_search(Context& ctx) {
  ++ctx.counters().path_searches;
  if (ctx.progress().wanted())
    ctx.progress().tick(std::to_string(ctx.counters().path_searches) + " path searches");
}

// Which of `jobs` read an earlier plan's answer instead of searching: first searches of rows
// that hold one, each row's first such job only (the others search, as after it was read).
std::vector<char> kept_answers(const TypeProblem& tp, const std::vector<SearchJob>& jobs) {
  std::vector<char> kept(jobs.size(), 0);
  if (tp.answer_kept.empty()) return kept;
  std::vector<std::pair<int, size_t>> readers;  // (row, job); geodesic mode asks one row a call
  for (size_t k = 0; k < jobs.size(); ++k)
    if (jobs[k].objects.empty() && tp.answer_kept[static_cast<size_t>(jobs[k].row)])
      readers.emplace_back(jobs[k].row, k);
  std::sort(readers.begin(), readers.end());
  for (size_t q = 0; q < readers.size(); ++q)
    if (q == 0 || readers[q].first != readers[q - 1].first) kept[readers[q].second] = 1;
  return kept;
}

// A batch of jobs, searched by whichever thread takes the next one, and what each found.
// With `read_kept`, the jobs that read a kept answer have its edges made there too (nothing
// that changes the answers or the detours runs meanwhile).
struct SearchBatch {
  size_t first = 0, count = 0;
  std::vector<FoundPaths> found;
  std::vector<std::optional<std::vector<matching::Edge>>> kept_edges;
  bool read_kept = false;
  std::atomic<size_t> next{0};
};

// Entering `b` adds detours: one of its jobs searches (a kept answer's paths are stored).
bool adds_detours(const SearchBatch& b, const std::vector<char>& kept) {
  for (size_t k = 0; k < b.count; ++k)
    if (!kept[b.first + k]) return true;
  return false;
}

// The batch's paths (or kept answers) entering the graph in job order; the searches counted.
size_t enter_paths(Context& ctx, TypeProblem& tp, const std::vector<SearchJob>& jobs,
                   SearchBatch& batch) {
  size_t searches = 0;
  for (size_t k = 0; k < batch.count; ++k) {
    const SearchJob& job = jobs[batch.first + k];
    if (!job.objects.empty()) {
      widen_answer(ctx, tp, job, batch.found[k]);
    } else if (!open_kept_answer(ctx, tp, job.row, &batch.kept_edges[k])) {
      tp.searched[job.row] = 1;
      add_paths(ctx, tp, job, batch.found[k]);
    } else {
      continue;
    }
    ++searches;
  }
  return searches;
}

// FindPaths over the visibility graph, in batches of jobs. A batch's paths enter the graph in
// job order on this thread, so the graph is the one that searching them one after another
// gives; meanwhile the next batch is searched on the other core, and on this one too once the
// paths are in (entering them took longer than the searches on two threads: the corridor of
// 2,000, 2.1 s against 1.3 s). A search reads only the scene, the problem's objects and
// destinations and the graphs (built before), never what entering paths changes. A search to
// every object costs 0.2 s at 10,000 objects (cups); batches keep the paths held at once few and
// let progress be reported between.
void run_searches(Context& ctx, TypeProblem& tp, const std::vector<SearchJob>& jobs) {
  constexpr size_t kBatch = 32;
  if (jobs.empty()) return;
  const auto t = Clock::now();
  const Scene& s = ctx.scene();
  const double margin = ctx.options().margin;
  const std::vector<char> kept = kept_answers(tp, jobs);
  bool to_every_object = false;  // a first search runs (a kept answer is read, not searched)
  for (size_t k = 0; k < jobs.size(); ++k) to_every_object |= jobs[k].objects.empty() && !kept[k];
  const SearchGraph graph = search_graph(s, tp, &ctx.graph(), to_every_object);
  const SearchGraph band = search_graph(s, tp, ctx.margin_graph(), to_every_object);
  const auto search = [&](SearchBatch& b) {
    for (size_t k; (k = b.next++) < b.count;)
      if (!kept[b.first + k])
        b.found[k] = search_visibility(s, tp, jobs[b.first + k], graph, band, margin);
      else if (b.read_kept)
        b.kept_edges[k] = kept_answer_edges(ctx, tp, jobs[b.first + k].row);
  };
  const auto batch_at = [&](size_t first, bool read_kept) {
    auto b = std::make_unique<SearchBatch>();
    b->first = first, b->count = std::min(kBatch, jobs.size() - first);
    b->found.resize(b->count), b->kept_edges.resize(b->count);
    b->read_kept = read_kept;
    return b;
  };
  std::unique_ptr<SearchBatch> batch = batch_at(0, true);
  if (batch->count > 1) {
    auto second = std::async(std::launch::async, search, std::ref(*batch));
    search(*batch);
    second.get();
  } else {
    search(*batch);
  }
  while (batch) {
    const size_t after = batch->first + batch->count;
    // The next batch's kept answers are read ahead only while this one's entering stores no path.
    std::unique_ptr<SearchBatch> ahead =
        after < jobs.size() ? batch_at(after, !adds_detours(*batch, kept)) : nullptr;
    std::future<void> helper;
    if (ahead) helper = std::async(std::launch::async, search, std::ref(*ahead));
    const size_t searches = enter_paths(ctx, tp, jobs, *batch);
    for (size_t k = 0; k < searches; ++k) count_search(ctx);
    if (ahead) search(*ahead), helper.get();
    batch = std::move(ahead);
  }
  ctx.counters().paths_ms += ms_since(t);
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
  if (ctx.options().path_finder != PathFinderKind::Prm)
    return run_searches(ctx, tp, {first_search(ctx, tp, r, 1 + searched_rows(tp))});
  const auto t = Clock::now();
  if (open_kept_answer(ctx, tp, r)) {
    ctx.counters().paths_ms += ms_since(t);
    return;
  }
  tp.searched[r] = 1;
  find_paths_prm(ctx, tp, r, taken);
  ctx.counters().paths_ms += ms_since(t);
  count_search(ctx);
}

bool search_further(Context& ctx, TypeProblem& tp, const matching::Assignment& a) {
  std::vector<SearchJob> jobs;
  const Scene& s = ctx.scene();
  for (size_t r = 0; r < tp.unsearched.size(); ++r) {
    if (tp.unsearched[r].empty()) continue;
    const Point& to = s.destinations[tp.dests[r]].at;
    const double u = a.row_potential[r];
    SearchJob job{static_cast<int>(r), {}, SIZE_MAX};
    for (int c : tp.unsearched[r])
      if (!tp.graph.banned(c, static_cast<int>(r)) &&
          ctx.straight_cost(s.objects[tp.objs[c]].at, to) < u + a.col_potential[c])
        job.objects.push_back(c);
    if (!job.objects.empty()) jobs.push_back(std::move(job));
  }
  run_searches(ctx, tp, jobs);
  return !jobs.empty();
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
  if (ctx.options().path_finder == PathFinderKind::Prm) {
    for (int r : uncovered) find_paths(ctx, tp, r);
  } else {
    std::vector<SearchJob> jobs;
    const std::size_t rows = uncovered.size() + searched_rows(tp);
    for (int r : uncovered) jobs.push_back(first_search(ctx, tp, r, rows));
    run_searches(ctx, tp, jobs);
  }
  if (!uncovered.empty()) assign_with_lazy_edges(ctx, tp, false);
  if (ctx.options().path_finder == PathFinderKind::Prm) search_again_for_the_uncovered(ctx, tp);
}

void keep_searches(Context& ctx, std::vector<TypeProblem>& problems) {
  for (TypeProblem& tp : problems) {
    KeptSearches k{tp.type, tp.objs, {}, {}};
    for (size_t r = 0; r < tp.answers.size(); ++r)
      if (!tp.answers[r].of_object.empty()) {
        if (r < tp.unsearched.size()) tp.answers[r].unsearched = std::move(tp.unsearched[r]);
        k.rows.push_back({tp.dests[r], std::move(tp.answers[r])});
      }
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
