#pragma once
// Stages 5 to 7, sequencing: the precedence graph of the pushes (where objects rest decides the
// arcs), the resolution of its cycles, the paper's nearest-next topological order, and its
// improvement.

#include "context.hpp"

#include <nanoplan/sequencing/precedence.hpp>

#include <vector>

namespace nanoplan::pipeline {

/// The ordered plan, or the best valid prefix when a cycle survives.
struct SequenceResult {
  std::vector<Push> pushes;        ///< in execution order (only the ordered ones when !ok)
  std::vector<Push> unplaced;      ///< pushes left out by a surviving cycle
  std::vector<int> cycle_objects;  ///< objects of the pushes on the surviving cycle
  bool ok = true;                  ///< every push is ordered
  int initial_fvs = 0;             ///< feedback vertex set size of the graph as first built
  int exchanges = 0;               ///< destination swaps kept
  int reroutes = 0;                ///< pushes sent around the resting places they disturbed
  int buffer_moves = 0;            ///< temporary moves added
  std::size_t arcs = 0;            ///< precedence arcs of the final graph
  double travel_bound = 0;         ///< no order of `pushes` travels less (travel_lower_bound)
  double order_ms = 0;             ///< improving the order (the bound not included)
};

/// What improving an order needs: a plan that a fallback replaces never asks for it.
struct OrderToImprove {
  std::vector<Push> pushes;        ///< every push sequenced
  std::vector<int> order;          ///< the nearest-next order of `pushes` (indices)
  sequencing::PrecedenceGraph pg;  ///< the arcs every order keeps
};

/// Orders `pushes` (each object at most once on entry) with the nearest-next rule, resolving
/// cycles first when the options allow; `res.pushes` in that order, its improvement in `later`.
SequenceResult sequence_pushes(Context& ctx, std::vector<Push> pushes, OrderToImprove& later);

/// `later`'s order improved when the options ask, and its travel bounded: `res.pushes` in the
/// new order, `res.order_ms` and `res.travel_bound` set.
void improve_order_of(Context& ctx, const OrderToImprove& later, SequenceResult& res);

}  // namespace nanoplan::pipeline
