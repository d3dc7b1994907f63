#pragma once
// Stages 2 and 3 of Planning(O, P, D), per object type: the bipartite graph of straight pushes
// and its assignment, then FindPaths for the destinations it leaves uncovered, the extended graph
// and the assignment again.

#include "context.hpp"
#include "detour_store.hpp"
#include "eligibility.hpp"

#include <nanoplan/matching/bipartite.hpp>

#include <string>
#include <vector>

namespace nanoplan::pipeline {

/// The edges near one destination that hide boxes of objects from it (shadows.count -1: not
/// yet found), with how many boxes were asked about and how many they hid.
struct RowShadows {
  geometry::Shadows shadows;
  std::uint32_t asked = 0, hidden = 0;
};

/// One object type's assignment problem: the graph's destinations and objects are indices into
/// `dests` and `objs` (which hold scene indices).
struct TypeProblem {
  std::string type;
  std::vector<int> objs, dests;    ///< scene indices of its usable objects and destinations
  matching::BipartiteGraph graph;  ///< lazily tested edges, costed by Context::cost_of
  DetourStore detours;             ///< the detours its open edges' path handles point to
  std::vector<char> searched;      ///< per destination: FindPaths ran for it
  std::vector<char> gave_up;       ///< per destination: the PRM hit its sample cap
  std::vector<int> match;          ///< per destination: the matched object (graph index) or -1
  /// per destination: the edges that blocked its straight pushes so far (empty: none yet)
  std::vector<geometry::BlockingHint> hints = {};
  /// per destination: the C-space edges that hide objects from it, and how often they did
  std::vector<RowShadows> shadows = {};
  /// per destination: FindPaths' answer once it ran, or an earlier plan's (keep_searches hands
  /// them to later plans); none where of_object is empty
  std::vector<RowAnswer> answers = {};
  /// per destination: `answers` holds an earlier plan's answer, read instead of a search
  std::vector<char> answer_kept = {};
  /// per destination: the objects its search stopped short of (ascending), forbidden until
  /// search_further reaches them
  std::vector<std::vector<int>> unsearched = {};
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
/// forbidden one.
void find_paths(Context& ctx, TypeProblem& tp, int r, const std::vector<char>* taken = nullptr);

/// After a solve with duals `a`: each destination whose search stopped short of some objects is
/// searched further, to those whose straight cost (which no path undercuts) lies below the duals'
/// u + v: only they could join an optimum over every object. True when any was searched.
bool search_further(Context& ctx, TypeProblem& tp, const matching::Assignment& a);

/// Stages 2 and 3 for one type: the direct assignment, FindPaths for uncovered destinations,
/// the extended assignment (and, with the PRM, new searches while they cover more). The pushes
/// of the direct assignment are appended to `direct` when given (the figure's panel b).
void assign_type(Context& ctx, TypeProblem& tp, std::vector<Step>* direct);

/// Hands every problem's FindPaths answers (and the detours behind them) to `ctx` for later
/// plans of the scene; the problems keep their matches but lose their detours.
void keep_searches(Context& ctx, std::vector<TypeProblem>& problems);

/// The path of the push matched to destination row `r`.
Polyline push_path(const Context& ctx, const TypeProblem& tp, int r);

/// Every matched push of every type problem.
std::vector<MatchedPush> matched_pushes(const Context& ctx,
                                        const std::vector<TypeProblem>& problems);

}  // namespace nanoplan::pipeline
