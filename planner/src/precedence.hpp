#pragma once
// Stage 5, the precedence graph. An object rests at its start until its first push, between
// pushes at a buffer spot, and at its destination after its last push; a push that passes a
// resting place too closely (rule 3) must run while the object is elsewhere.

#include "resting_index.hpp"
#include "sequence.hpp"

#include <nanoplan/sequencing/precedence.hpp>

#include <memory>
#include <mutex>
#include <vector>

namespace nanoplan::pipeline {

/// Where an object rests, and between which of its pushes (-1: the start / forever).
struct Rest {
  Point at;
  int object;
  int after, before;
};

/// Each object's pushes in push order, and the object of each push.
struct ObjectPushes {
  std::vector<int> first;      ///< per object: its first push, -1 when none moves it
  std::vector<int> next;       ///< per push: the next push of its object, -1 after its last
  std::vector<int> object_of;  ///< per push: its object
};

/// The precedence graph with the pushes that disturb a never-moved object (no order helps), and
/// what an incremental rebuild of it reuses.
struct PushGraph {
  sequencing::PrecedenceGraph pg;
  std::vector<int> conflicts;
  /// The pushes' objects in order (a rebuild keeps the objects of the pushes: shared).
  std::shared_ptr<const ObjectPushes> by_object;
  /// Per push: its path's box widened by the scene's largest interference distance (near_box),
  /// the box that holds every resting place it can disturb.
  std::vector<Box> reach;
};

/// Builds precedence graphs of push lists, whole or after a few pushes changed.
class PrecedenceBuilder {
 public:
  explicit PrecedenceBuilder(const Context& ctx);

  /// Every resting place of every object, given the pushes.
  std::vector<Rest> rests(const std::vector<Push>& pushes) const;
  /// The resting places within (the widened) `margin` of box `b` (near_box), in the order of
  /// rests() (by object: its start, then each push's end in push order): the pushes' ends from
  /// a pass over the pushes, the objects' starts from an index of them built on the first call.
  /// A few pushes' neighbourhood then costs what it holds and a pass over the pushes, not a
  /// pass over every object's places (the cycle resolver asks for every trial: lattice 5,000's
  /// rebuilds took 232 us each listing them all, 62 us so). \pre `g` is the graph of objects
  /// pushed as in `pushes` (build() or rebuild() of them; checked: std::invalid_argument).
  std::vector<Rest> rests_near(const PushGraph& g, const std::vector<Push>& pushes, const Box& b,
                               double margin) const;
  /// The graph of `pushes`.
  PushGraph build(const std::vector<Push>& pushes) const;
  /// The graph after pushes `changed` got new paths or destinations (same objects, same number
  /// of pushes): only arcs touching them can differ, so only those are recomputed. Equal to
  /// build(pushes) up to the order of arcs. \pre `old` is the graph of pushes with the same
  /// objects in the same order (checked: std::invalid_argument).
  PushGraph rebuild(const PushGraph& old, const std::vector<Push>& pushes,
                    const std::vector<int>& changed) const;
  /// Interference distance between two objects (scene indices), pushed and resting.
  double interference(int pushed, int resting) const { return ctx_.interference(pushed, resting); }
  /// The scene's largest interference distance.
  double max_interference() const { return max_i_; }

 private:
  void relate(const std::vector<Push>& pushes, int i, const Rest& r, PushGraph& g,
              std::vector<char>& conflict) const;

  // `g` belongs to pushes with the objects of `pushes`, in order (else std::invalid_argument).
  static void check_objects(const PushGraph& g, const std::vector<Push>& pushes, const char* who);
  // rests_near once check_objects has passed (a rebuild checks once for its two or three).
  std::vector<Rest> checked_rests_near(const PushGraph& g, const std::vector<Push>& pushes,
                                       const Box& b, double margin) const;

  const Context& ctx_;
  double max_i_;
  mutable std::once_flag starts_built_;  // rests_near's index of every object's start
  mutable PointIndex starts_;
};

}  // namespace nanoplan::pipeline
