#pragma once
// The sparse form of BipartiteGraph: candidate edges near each destination in a SparseAssignment,
// and the certificate that makes its optimum the one over all pairs. Untested pairs stand at
// their lower bound, which grows with the distance as the Layout says, so with duals u, v only
// pairs closer than reach(u_r + v_c) can have a negative reduced cost; the
// grid finds them, they join the candidates, and the warm solve repeats until none is left.

#include "site_grid.hpp"

#include <nanoplan/matching/bipartite.hpp>
#include <nanoplan/matching/sparse.hpp>

#include <functional>

namespace nanoplan::matching {

class SparseGraph {
 public:
  /// True when a layout lets the sparse form work (finite extents, one site per member).
  static bool usable(int objects, int destinations, const Layout& layout);

  /// The candidates: each destination's nearest objects and each object's nearest destinations
  /// (Layout::both_ways), or, guided (Layout::guided), each destination's objects of least
  /// reduced cost under a coarser copy's duals.
  SparseGraph(int objects, int destinations, BipartiteGraph::LowerBound bound, Layout layout);

  /// The lower bound of an untested pair.
  double bound(int object, int destination) const { return bound_(object, destination); }
  /// The solver (rows are destinations, columns objects).
  SparseAssignment& solver() { return solver_; }
  const SparseAssignment& solver() const { return solver_; }

  /// Appends to `objects` every object whose pair with `destination` is tested (open or not).
  using TestedOf = std::function<void(int destination, std::vector<int>& objects)>;
  /// The optimum over every pair: solves, adds the untested pairs (those `tested` does not
  /// list) whose bound violates the duals, and repeats until the duals hold everywhere.
  Assignment solve(const TestedOf& tested);
  /// Receives one destination's tested pairs: (object, open), in the order tested.
  using RecordTests = std::function<void(int, const std::vector<std::pair<int, bool>>&)>;
  /// solve(), where a pair to add is first tested by `probe` and the answers handed to `record`;
  /// a pair that is not open is left out, and so, untested, is every pair whose object lies in
  /// a cell or block of the objects' grid `hidden` from the destination. `tested`, `probe` and
  /// `hidden` may run on Layout::threads threads at once, for different destinations, while
  /// nothing changes; `record` runs on the calling thread, destination by destination.
  Assignment solve(const TestedOf& tested, const std::function<bool(int, int)>& probe,
                   const RecordTests& record, const HiddenFrom& hidden = {});

  /// Adds the `count` objects nearest to `destination` whose pair is `untested` to its
  /// candidates.
  void extend_candidates(int destination, std::size_t count,
                         const std::function<bool(int, int)>& untested);

  /// How the certificate was reached so far.
  CertificateStats stats() const;
  /// The column potentials that chose the candidates and started the solver (one per object),
  /// from a coarser copy's certified optimum; empty when the nearest objects were chosen.
  const std::vector<double>& guide() const { return guide_; }

 private:
  // What the certificate finds in one row: the pairs to add and the tests that chose them.
  struct RowCheck {
    std::vector<std::pair<double, int>> violated;  // (reduced cost, object), to add
    std::vector<std::pair<int, bool>> probed;      // (object, open), in the order tested
    bool more = false;                             // violations left for a later round
    std::size_t share = 0;                         // how many it may add this round (set by solve)
    std::vector<SparseAssignment::RowEdge> solver_edges;  // scratch: the row's, by column
    std::vector<int> tested;                              // scratch: the row's tested objects
  };
  // Untested pairs of row `r` whose bound undercuts the duals, most violated first (at most
  // kAddPerRow of them, each found open by `probe` when given); `more` when there were more.
  // The largest column potential per cell of the objects' grid, per block of kBlock x kBlock
  // cells, and over all.
  struct MaxPotentials {
    std::vector<double> cell, block;
    double all = 0;
  };
  static constexpr long kBlock = 4;
  void max_potentials(const std::vector<double>& col_potential, MaxPotentials& out) const;
  // With many more objects than destinations (a block of traps among scattered atoms) a
  // destination's partner in the optimum lies far beyond its nearest objects; so it does,
  // `balanced`, where the coarse start's copy found it so (the travel bound of pushes into such
  // a block: lattice 5,000's, 28 of the copy's 416 rows uncovered). From this many destinations,
  // column
  // potentials from the certified optimum of a coarser copy (coarse_start), itself guided so
  // when large; empty when the copy's duals cannot guide. `original`: the layout as given,
  // whose units are the bound's.
  static constexpr std::size_t kGuideFrom = 512;
  std::vector<double> coarse_guide(const Layout& original, bool balanced) const;
  // Each destination's candidates: the kGuidedCandidates (or Layout::candidates, when more)
  // objects of least reduced cost under the column potentials `v`, ties by index. Fewer leave
  // the first solve's duals far from the optimum's, and each certificate round then visits
  // every object within reach of nearly every row (lattice 5,000 objects into 1,666 traps,
  // the length plan's assignment: 96 -> 1.19 s, 128 -> 0.61 s; 10,000 into 3,333, the squared
  // plan's: 96 -> 3.3 s, 128 -> 1.3 s).
  static constexpr std::size_t kGuidedCandidates = 128;
  void add_guided_rows(const std::vector<double>& v);
  // The probe and `hidden` of solve().
  struct Tests {
    const std::function<bool(int, int)>& probe;
    const HiddenFrom& hidden;
  };
  // `marks` holds an entry per object, none equal to r: row r's tested objects are marked r.
  void violations_of_row(int r, const Assignment& a, const MaxPotentials& max_v,
                         const TestedOf& tested, const Tests& tests, std::vector<int>& marks,
                         RowCheck& out) const;
  // violations_of_row for each of `rows`, on Layout::threads threads when there are many.
  void check_rows(const std::vector<std::size_t>& rows, const Assignment& a,
                  const MaxPotentials& max_v, const TestedOf& tested, const Tests& tests,
                  std::vector<RowCheck>& out) const;

  // A distance (in normalised units) beyond which every pair's bound is at least `cost`.
  double reach(double cost) const;

  // The box of the objects' own coordinates in every cell and every block of the grid: what
  // `hidden` is asked about (the normalised sites are rounded; these boxes hold the real ones).
  void box_sites(const std::vector<Site>& objects);

  BipartiteGraph::LowerBound bound_;
  double largest_bound_;  // over every pair, from the layout's extent
  std::vector<SiteBox> cell_box_, block_box_;
  Layout layout_;  // sites normalised: moved to the union box's corner and scaled
  std::pair<double, double> scale_and_slack_;  // the scale, and the sites' rounding
  SiteGrid objects_grid_;
  SparseAssignment solver_;
  std::size_t rounds_ = 0, added_ = 0;
  std::vector<double> guide_;
  std::vector<unsigned char> truncations_;  // per row: rounds in a row it had more than it took
};

}  // namespace nanoplan::matching
