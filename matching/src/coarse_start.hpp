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

/// Column potentials (one per object, each <= 0) for a SparseAssignment of the layout's pairs
/// over such candidates, from the same problem on every fourth object and destination in
/// Hilbert-curve order (itself started so when large), each object given the mean potential of
/// the sampled objects nearest to it. Empty when there are fewer than 512 destinations or
/// objects, when their numbers differ by more than a sixteenth (then many columns stay free, and a
/// start that leaves them below the slack level costs more than it saves), or when the coarse duals
/// carry the 'uncovered' cost. \pre the layout's sites normalised to the unit box.
std::vector<double> coarse_column_potentials(const Layout& layout,
                                             const BipartiteGraph::LowerBound& bound,
                                             double largest_bound);

}  // namespace nanoplan::matching
