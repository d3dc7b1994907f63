#pragma once
/// \file The paper's bipartite graph of objects and destinations (BipartiteGraph, Extend,
/// Assignment), with lazily tested edges: an edge nobody has tested yet stands in the assignment
/// at a lower bound of its cost, so only the edges an optimal assignment wants are ever tested.

#include <nanoplan/matching/hungarian.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace nanoplan::matching {

/// A point of the plane: where an object or a destination is.
struct Site {
  double x = 0;  ///< x coordinate
  double y = 0;  ///< y coordinate
};

/// The least and the greatest coordinates of a few objects' sites: a closed box holding them all.
struct SiteBox {
  Site min;  ///< least x and least y
  Site max;  ///< greatest x and greatest y
};

/// True only when no object whose site lies in the box is open to `destination` (false
/// proves nothing): the certificate then leaves those pairs untested without asking.
using HiddenFrom = std::function<bool(int destination, const SiteBox& box)>;

/// How an untested pair's lower bound follows the distance d between its sites (the largest
/// bound of any pair is then known, which keeps a maximum assignment maximum).
enum class BoundGrowth {
  Linear,    ///< the bound is at least d (a length)
  Quadratic  ///< the bound is at least d * d (a squared length)
};

/// Where a graph's objects and destinations are. With it the graph keeps a few candidate edges
/// per destination instead of a cost per pair, and certifies its optimum over every pair.
struct Layout {
  std::vector<Site> objects;                 ///< one per object
  std::vector<Site> destinations;            ///< one per destination
  BoundGrowth growth = BoundGrowth::Linear;  ///< bound(o, d) = growth(|o - d|), up to 1e-9
  int candidates = 32;  ///< nearest destinations per object and objects per destination to start
  // (32 measured on 5,000 x 5,000 uniform points: 16 -> 0.54 s, 24 -> 0.41 s, 32 and 48 ->
  // 0.35 s; fewer candidates cost more rounds of certification and warm re-solves)
  int threads = 2;  ///< threads that check the certificate's rows (1: the calling one only)
  /// Each object's nearest destinations join the candidates too (false: only each destination's
  /// nearest objects; the certificate brings in whatever else the optimum needs).
  bool both_ways = true;
  /// Blocks of the objects' grid (4 x 4 cells, about 32 objects) a destination's check reaches
  /// before it asks a HiddenFrom (0: always ask).
  // 0 measured against 16 (assignment stage, medians of 3): cups 2,000 501 -> 440 ms, cups
  // 5,000 1,378 -> 1,281 ms, cups 10,000 3,852 -> 3,655 ms, the corridor of 1,000 934 -> 810 ms
  // (one run); uniform 2,000 and 10,000, lattice and the reference scene unchanged. The
  // planner's HiddenFrom stops asking by itself where the answers do not pay.
  int hidden_from_blocks = 0;
  /// Where each destination's candidates are sought: the objects nearest to the destination
  /// moved by `shift` (with both_ways, the destinations nearest to each object moved back). Where
  /// every pair's partner lies one way (the travel bound of pushes that all cross one gap), the
  /// nearest sites are the wrong ones; the certificate still covers every pair. Finite, or the
  /// graph falls back to the dense solver (as for a non-finite extent).
  Site shift = {0, 0};
  /// With many more objects than destinations (from 512 destinations and a sixteenth more
  /// objects), or as many where the coarse start's copy leaves a 64th of its rows uncovered by
  /// their nearest objects, each destination's candidates are those of least reduced cost under the
  /// duals of a coarser copy's certified optimum (every fourth site), not its nearest objects (nor,
  /// with both_ways, each object's nearest destinations); the optimum is the same (false:
  /// always the nearest). The duals carry where partners lie, so a guided graph has no use for
  /// `shift`.
  bool guided = true;
};

/// How the sparse graph's certificate was reached (zero for a dense graph).
struct CertificateStats {
  std::size_t rounds = 0;           ///< dual checks over every pair
  std::size_t added = 0;            ///< pairs the checks added to the candidates
  std::size_t candidate_edges = 0;  ///< edges the sparse solver holds now
};

class SparseGraph;

/// One edge: pushing `object` to `destination` costs `cost` along path number `path`.
struct Edge {
  int object = -1;       ///< index into the graph's objects
  int destination = -1;  ///< index into the graph's destinations
  double cost = 0;       ///< cost of the push
  int path = -1;         ///< caller's handle of the path (-1: the straight segment)
};

/// A matched edge of an assignment.
struct Match {
  int object = -1;       ///< object index
  int destination = -1;  ///< destination index
  double cost = 0;       ///< edge cost
  int path = -1;         ///< the edge's path handle
};

/// What is known of the edge between a destination and an object.
enum class EdgeState : std::uint8_t {
  Untested,  ///< not tested: in the assignment at its lower bound (absent without a bound)
  Open,      ///< tested: a push exists at its cost
  Forbidden  ///< tested: no push
};

/// Objects and destinations of one type with their edges, and a warm assignment over them.
/// Tested edges are stored per destination (memory grows with the edges tested, not with
/// objects x destinations); the dense solver underneath keeps one cost per pair.
class BipartiteGraph {
 public:
  /// A lower bound of the cost of every push from `object` to `destination` (e.g. the cost of
  /// the straight segment, which no path around obstacles undercuts).
  using LowerBound = std::function<double(int object, int destination)>;

  /// `objects` x `destinations` untested edges, costed at `bound` in the assignment; without a
  /// bound an untested edge does not exist (the paper's graph, built by direct() and extend()).
  BipartiteGraph(int objects, int destinations, const LowerBound& bound = {},
                 AssignmentMode mode = AssignmentMode::Maximum);
  /// The same graph, sparse: untested edges are candidates only near each destination, and
  /// solve() adds every pair whose bound violates the duals until none does, so the optimum is
  /// still the one over all pairs. The dense form is the fallback when the layout has no finite
  /// extent. \pre `bound` given, one site per object and destination.
  BipartiteGraph(int objects, int destinations, const LowerBound& bound, AssignmentMode mode,
                 Layout layout);
  ~BipartiteGraph();
  BipartiteGraph(BipartiteGraph&&) noexcept;
  BipartiteGraph& operator=(BipartiteGraph&&) noexcept;

  /// The paper's BipartiteGraph: an edge for every pair whose straight push `is_safe`, costed by
  /// `cost`. Quadratic in calls; the planner tests lazily instead.
  static BipartiteGraph direct(int objects, int destinations,
                               const std::function<bool(int, int)>& is_safe,
                               const std::function<double(int, int)>& cost,
                               AssignmentMode mode = AssignmentMode::Maximum);

  /// Number of objects.
  int objects() const { return objects_; }
  /// Number of destinations.
  int destinations() const { return destinations_; }

  /// What is known of the edge.
  EdgeState state(int object, int destination) const;
  /// The edge's current cost: tested cost, lower bound, or kForbidden.
  double cost(int object, int destination) const;
  /// The open edge between the two, or nullptr.
  std::optional<Edge> find(int object, int destination) const;
  /// True when the edge was removed for good (ban()).
  bool banned(int object, int destination) const;
  /// True when some edge of the destination is open or untested-with-a-bound.
  bool has_candidates(int destination) const;
  /// Calls `f(object, cost)` for every untested edge of `destination`, objects in index order.
  void for_each_untested(int destination, const std::function<void(int, double)>& f) const;
  /// Up to `k` untested edges of `destination` (objects), cheapest first by cost, or by reduced
  /// cost under `duals` when given; a sparse graph looks only among its candidates.
  std::vector<int> cheapest_untested(int destination, std::size_t k,
                                     const Assignment* duals = nullptr) const;
  /// A sparse graph: makes the `count` objects nearest to `destination` whose edge is untested
  /// candidates too (so that cheapest_untested sees them). Nothing for a dense graph.
  void extend_candidates(int destination, std::size_t count);
  /// True when the graph is sparse (certified); false for the dense form.
  bool sparse() const { return sparse_ != nullptr; }
  /// How the sparse graph's certificate was reached.
  CertificateStats certificate_stats() const;

  /// Marks an untested edge tested and open at its lower bound (the straight push is safe).
  void confirm(int object, int destination);
  /// Opens or re-costs an edge; ignored (false) when the edge is banned.
  bool open(const Edge& edge);
  /// Marks the edge tested and forbidden.
  void forbid(int object, int destination);
  /// One destination's edges at once, as open() of each edge then forbid() of each object would
  /// set them (banned edges stay closed), in time linear in the row rather than quadratic.
  /// \pre every edge's destination is `destination`; no object twice (std::invalid_argument).
  void open_row(int destination, const std::vector<Edge>& open, const std::vector<int>& forbidden);
  /// Forbids the edge for good: open() will not reopen it.
  void ban(int object, int destination);

  /// The paper's ExtendBipartiteGraph: opens each edge, or lowers the cost of an open one.
  void extend(const std::vector<Edge>& edges);

  /// An optimal assignment for the current costs: warm after the first solve, so changing a few
  /// edges re-searches only the destinations that lost theirs. Maximum mode covers as many
  /// destinations as possible at least cost; Full covers all or reports Infeasible (always so
  /// with fewer objects than destinations).
  Assignment solve();
  /// solve(), where a sparse graph first passes every untested pair its certificate would add to
  /// `is_open` and admits it tested: open at its bound when true, forbidden when false (so that
  /// the certified optimum uses no pair still to test that the certificate brought in).
  /// `is_open` may run on Layout::threads threads at once, for different destinations, and must
  /// not change the graph. A dense graph ignores `is_open`. With `hidden` (which runs as
  /// `is_open` does), the objects of a box hidden from a destination are not passed to `is_open`:
  /// their pairs stay untested, and the certificate treats them as forbidden.
  Assignment solve(const std::function<bool(int object, int destination)>& is_open,
                   const HiddenFrom& hidden = {});
  /// A sparse graph's optimum over its candidate edges only, without the certificate: cheaper,
  /// for rounds whose edges are tested before the answer counts. solve() for a dense graph.
  Assignment solve_over_candidates();
  /// True once solve() has run (later solves are warm).
  bool solved() const { return solved_; }
  /// The paper's Assignment: the matched edges of solve() (empty when Infeasible).
  std::vector<Match> assign(AssignmentStatus* status = nullptr);

 private:
  struct Slot {
    int object;
    EdgeState state;
    bool banned;
    double cost;
    int path;
  };
  const Slot* slot(int object, int destination) const;
  Slot& slot_for(int object, int destination);
  // The certificate's tests of one destination's pairs: open ones at their bound, the rest
  // forbidden; each object at most once.
  void record_tests(int destination, const std::vector<std::pair<int, bool>>& tested);
  // For the sparse form's certificate: appends a destination's tested objects (open or not).
  std::function<void(int, std::vector<int>&)> tested_of() const;
  // Slots new to the row, merged into it in object order.
  void merge_slots(int destination, std::vector<Slot> fresh);
  // The solver's costs of one destination's edges (kForbidden: none), as set_cost of each.
  void set_row_costs(int destination, const std::vector<std::pair<int, double>>& costs);
  void set_cost(int object, int destination, double value);
  void check(int object, int destination) const;

  int objects_, destinations_;
  AssignmentMode mode_;
  bool has_bound_;
  std::vector<std::vector<Slot>> tested_;  // per destination, by object
  CostMatrix costs_;                       // until the first solve moves it into the solver
  std::optional<IncrementalAssignment> solver_;
  std::unique_ptr<SparseGraph> sparse_;  // the sparse form, when it has one
  bool solved_ = false;
};

}  // namespace nanoplan::matching
