#pragma once
// Stage 5, the precedence graph. An object rests at its start until its first push, between
// pushes at a buffer spot, and at its destination after its last push; a push that passes a
// resting place too closely (rule 3) must run while the object is elsewhere.

#include "sequence.hpp"

#include <nanoplan/sequencing/precedence.hpp>

#include <vector>

namespace nanoplan::pipeline {

/// Where an object rests, and between which of its pushes (-1: the start / forever).
struct Rest {
  Point at;
  int object;
  int after, before;
};

/// The precedence graph with the pushes that disturb a never-moved object (no order helps).
struct PushGraph {
  sequencing::PrecedenceGraph pg;
  std::vector<int> conflicts;
};

/// Builds precedence graphs of push lists, whole or after a few pushes changed.
class PrecedenceBuilder {
 public:
  explicit PrecedenceBuilder(const Context& ctx);

  /// Every resting place of every object, given the pushes.
  std::vector<Rest> rests(const std::vector<Push>& pushes) const;
  /// The graph of `pushes`.
  PushGraph build(const std::vector<Push>& pushes) const;
  /// The graph after pushes `changed` got new paths or destinations (same objects, same number
  /// of pushes): only arcs touching them can differ, so only those are recomputed. Equal to
  /// build(pushes) up to the order of arcs.
  PushGraph rebuild(const PushGraph& old, const std::vector<Push>& pushes,
                    const std::vector<int>& changed) const;
  /// Interference distance between two objects (scene indices), pushed and resting.
  double interference(int pushed, int resting) const { return ctx_.interference(pushed, resting); }
  /// The scene's largest interference distance.
  double max_interference() const { return max_i_; }

 private:
  void relate(const std::vector<Push>& pushes, int i, const Rest& r, PushGraph& g,
              std::vector<char>& conflict) const;

  const Context& ctx_;
  double max_i_;
};

}  // namespace nanoplan::pipeline
