#pragma once
// Stages 2 and 3 of Planning(O, P, D), per object type: the bipartite graph of straight pushes
// and its assignment, then FindPaths for the destinations it leaves uncovered, the extended graph
// and the assignment again.

#include "context.hpp"
#include "eligibility.hpp"

#include <nanoplan/matching/bipartite.hpp>

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace nanoplan::pipeline {

/// How far FindPaths looked from one destination: the nearest `limit` objects by path, every
/// other object's path at least `radius` long (infinite: every object it can reach was found).
struct DetourReach {
  std::size_t limit = 0;                                    ///< 0: never searched with a limit
  double radius = std::numeric_limits<double>::infinity();  ///< shortest path not found
};

/// One object type's assignment problem: the graph's destinations and objects are indices into
/// `dests` and `objs` (which hold scene indices).
struct TypeProblem {
  std::string type;
  std::vector<int> objs, dests;    ///< scene indices of its usable objects and destinations
  matching::BipartiteGraph graph;  ///< lazily tested edges, costed by Context::cost_of
  std::vector<Polyline> paths;     ///< the detours its open edges' path handles point to
  std::vector<char> searched;      ///< per destination: FindPaths ran for it
  std::vector<char> gave_up;       ///< per destination: the PRM hit its sample cap
  std::vector<int> match;          ///< per destination: the matched object (graph index) or -1
  /// per destination: the edges that blocked its straight pushes so far (empty: none yet)
  std::vector<geometry::BlockingHint> hints = {};
  /// per destination: how far its last FindPaths looked (empty: no search was cut short)
  std::vector<DetourReach> reach = {};
};

/// A push the assignment chose, with the type problem and destination row that chose it.
struct MatchedPush : Push {
  int problem = -1, row = -1;
};

/// The per-type problems over the eligible objects and destinations, nothing tested yet, then
/// one per type for the kept pushes (their edges only, open).
std::vector<TypeProblem> type_problems(const Context& ctx, const Eligibility& eligibility);

/// The Assignment over lazily tested straight pushes (stage 2): solves on lower bounds, tests the
/// edges the solution uses, and repeats until every used edge is tested. In geodesic mode a
/// blocked edge runs FindPaths for its destination instead of being forbidden.
void assign_with_lazy_edges(Context& ctx, TypeProblem& tp, bool geodesic);

/// FindPaths (stage 3) from destination row `r` to the problem's objects (those in `taken` are
/// skipped by the PRM): every found path becomes an open edge, an unreachable object a
/// forbidden one. In a sparse graph with the length as cost, only the nearest objects by path
/// (64, then 8 times as many at each call for the same row) are searched; `tp.reach` records
/// how far, for extend_cut_searches.
void find_paths(Context& ctx, TypeProblem& tp, int r, const std::vector<char>* taken = nullptr);

/// Searches farther from every destination whose cut-short FindPaths may have missed an object
/// that would lower the assignment `a`: its row potential plus the largest column potential
/// reaches the length every unfound path has. True when it searched; with none left, every edge
/// not found costs at least u + v, so `a` is optimal over all FindPaths edges too.
bool extend_cut_searches(Context& ctx, TypeProblem& tp, const matching::Assignment& a);

/// Stages 2 and 3 for one type: the direct assignment, FindPaths for uncovered destinations,
/// the extended assignment (and, with the PRM, new searches while they cover more). The pushes
/// of the direct assignment are appended to `direct` when given (the figure's panel b).
void assign_type(Context& ctx, TypeProblem& tp, std::vector<Step>* direct);

/// The path of the push matched to destination row `r`.
Polyline push_path(const Context& ctx, const TypeProblem& tp, int r);

/// Every matched push of every type problem.
std::vector<MatchedPush> matched_pushes(const Context& ctx,
                                        const std::vector<TypeProblem>& problems);

}  // namespace nanoplan::pipeline
