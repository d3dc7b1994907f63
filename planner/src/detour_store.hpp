#pragma once
// The detours of a problem's open edges, behind the handles the edges carry. A path's inner
// points (all but its two ends, the object it starts at and the destination it ends at, which
// the edge names) are kept once however many paths share them: FindPaths gives a destination
// a path to every object, and those through one gap or past one corner share a few (the
// corridor of 5,000 objects: 25 million paths, each kept whole before).

#include <nanoplan/model/point.hpp>

#include <cstddef>
#include <string>
#include <unordered_map>
#include <vector>

namespace nanoplan::pipeline {

class DetourStore {
 public:
  /// The handle of `path`, a path from `from` to `to` (kept whole when its ends are others).
  /// \pre at least two points (std::invalid_argument otherwise).
  int add(const Polyline& path, const Point& from, const Point& to);
  /// The path of handle `h` as add() was given it. \pre h came from add() with the same ends
  /// (the handle of a shared inner part does not know them; h itself is checked).
  Polyline path(int h, const Point& from, const Point& to) const;
  /// path(h, from, to) into `out`, whose memory is reused (a kept FindPaths answer is read
  /// back one path per object).
  void path_into(int h, const Point& from, const Point& to, Polyline& out) const;
  /// Number of distinct handles (inner parts kept).
  std::size_t size() const { return parts_.size(); }

 private:
  struct Part {
    std::size_t first = 0, count = 0;  // its points in points_
    bool whole = false;                // the ends are among them
  };
  bool same(const Part& part, bool whole, const Point* begin, std::size_t count) const;
  std::vector<Point> points_;
  std::vector<Part> parts_;
  std::unordered_map<std::string, int> handle_of_;  // (whole, points) as bytes -> handle
  std::string key_;                                 // add()'s key, built in place
  int last_ = -1;  // the handle added last: a destination's paths come in runs that share it
};

}  // namespace nanoplan::pipeline
