#pragma once
// A start for the sparse solver from a coarser copy of its problem. On many sites the solver's
// cost lies in its last searches: the free rows left after the greedy start lie where the
// destinations outnumber the objects, and each search crosses the region to reach a free column.
// Column potentials near the optimal duals, even rough ones, let the greedy start place nearly
// every row (10,000 x 10,000 uniform points: 1,553 free rows and 1.1 million columns visited
// from zero potentials; 397 and 16,000 from the optimal duals, 2,236 and 90,000 from the optimal
// duals plus noise of the mean pair's cost). A copy with every fourth site along a Hilbert curve
// keeps each region's share of objects and destinations, hence the duals' large-scale shape.

#include "site_grid.hpp"

#include <nanoplan/matching/bipartite.hpp>
#include <nanoplan/matching/sparse.hpp>

#include <vector>

namespace nanoplan::matching {

/// Gives each destination row of `solver` its candidates at their bound: the `k` objects nearest
/// to it moved by Layout::shift and (Layout::both_ways) the objects that have it among the `k`
/// destinations nearest to them moved back. \pre the solver's rows and columns are the layout's
/// destinations and objects, none of its rows has edges yet.
void add_candidate_rows(SparseAssignment& solver, const Layout& layout,
                        const SiteGrid& objects_grid, const BipartiteGraph::LowerBound& bound,
                        std::size_t k);

/// Every fourth of `sites` along a Hilbert curve (the middle one of each four): the indices of
/// a coarser copy that keeps each region's share of them. \pre sites within [0, 1].
std::vector<int> coarse_sample(const std::vector<Site>& sites);

/// `layout` with only the objects and destinations of the given indices (its options kept).
Layout sampled_layout(const Layout& layout, const std::vector<int>& objects,
                      const std::vector<int>& destinations);

/// True when a coarser copy's duals can guide the full problem: solved, and every column
/// potential finite, <= 0 and above four times the largest bound.
bool duals_guide(const Assignment& a, double largest_bound);

/// A potential per object of `objects`: the mean of those of the `sampled` objects nearest to it
/// (at most 0).
std::vector<double> spread_potentials(const std::vector<Site>& objects,
                                      const std::vector<Site>& sampled,
                                      const std::vector<double>& sampled_potentials);

/// What a coarser copy of a sparse graph's problem tells before it is solved.
struct CoarseStart {
  /// Column potentials (one per object, each <= 0) to start the solver from; empty when there
  /// are none (see coarse_start).
  std::vector<double> potentials;
  /// The nearest candidates miss the partners: the copy's optimum over its own candidates
  /// leaves a 64th of its rows or more uncovered.
  bool nearest_miss = false;
};

/// Column potentials for a SparseAssignment of the layout's pairs over such candidates, from the
/// same problem on every fourth object and destination in Hilbert-curve order (itself started
/// so when large), each object given the mean potential of the sampled objects nearest to it;
/// and whether that copy's nearest candidates missed its partners. Nothing when there are fewer
/// than 512 destinations or objects or when their numbers differ by more than a sixteenth (then
/// many columns stay free, and a start that leaves them below the slack level costs more than it
/// saves); no potentials when the coarse duals carry the 'uncovered' cost. \pre the layout's
/// sites normalised to the unit box.
CoarseStart coarse_start(const Layout& layout, const BipartiteGraph::LowerBound& bound,
                         double largest_bound);

}  // namespace nanoplan::matching
