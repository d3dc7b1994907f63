#pragma once
// Stage 5, the precedence graph. An object rests at its start until its first push, between
// pushes at a buffer spot, and at its destination after its last push; a push that passes a
// resting place too closely (rule 3) must run while the object is elsewhere.

#include "resting_index.hpp"
#include "sequence.hpp"

#include <nanoplan/sequencing/precedence.hpp>

#include <mutex>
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
  /// Resting places ready for for_each_rest_near: those of the objects `objects` (ascending),
  /// as rests() lists them (by object: its start, then each push's end in push order). Every
  /// object a push moves is among them; every other object rests at its start for ever.
  struct Listed {
    std::vector<Rest> rests;
    std::vector<int> objects;
  };
  /// The places of the objects `pushes` move (with not many more objects than pushes, of every
  /// object: rests() in one pass, where sorting the pushes by object made cups 5,000's
  /// sequencing 0.49 -> 0.58 s).
  Listed listed_rests(const std::vector<Push>& pushes) const;
  /// Calls f(rest) for every resting place within (the widened) `margin` of box `b` (near_box),
  /// in the order of rests(): the `listed` places, and the starts of the other objects from an
  /// index of every object's start, built on the first call (a few pushes' neighbourhood then
  /// costs what it holds, not a pass over every object: 200,000 objects and 700 pushes, the
  /// cycle resolver's rebuilds took seconds).
  template <class F>
  void for_each_rest_near(const Listed& listed, const Box& b, double margin, F&& f) const {
    const std::vector<int> still = still_near(listed.objects, b, margin);
    size_t k = 0;
    for (const Rest& r : listed.rests) {  // both lists by object: merged
      for (; k < still.size() && still[k] < r.object; ++k) f(still_rest(still[k]));
      if (near_box(b, r.at, margin)) f(r);
    }
    for (; k < still.size(); ++k) f(still_rest(still[k]));
  }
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

  // The objects not `listed` whose start is near box `b`, ascending.
  std::vector<int> still_near(const std::vector<int>& listed, const Box& b, double margin) const;
  // The resting place of an object no push moves: its start, for ever.
  Rest still_rest(int object) const;

  // listed_rests sorts the pushes by object from this many objects per push, else takes rests().
  static constexpr std::size_t kObjectsPerPushToSort = 8;

  const Context& ctx_;
  double max_i_;
  mutable std::once_flag starts_built_;  // for_each_rest_near's index of every object's start
  mutable PointIndex starts_;
};

}  // namespace nanoplan::pipeline
