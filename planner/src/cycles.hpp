#pragma once
// Stage 6, cycle resolution. Each pass keeps one change that leaves fewer pushes on cycles and
// disturbs no never-moved object, trying in turn: exchanging two destinations (objects of a type
// are interchangeable), rerouting a push around the resting places it passes, and a buffer move
// for a push of a minimum feedback vertex set.

#include "precedence.hpp"

namespace nanoplan::pipeline {

/// Resolves cycles of `g` by changing `pushes` (and `g` with them) within a deterministic work
/// budget; the counts of kept changes are added to `result`. Cycles that survive stay in `g`.
void resolve_cycles(Context& ctx, const PrecedenceBuilder& builder, std::vector<Push>& pushes,
                    PushGraph& g, SequenceResult& result);

}  // namespace nanoplan::pipeline
