// Clearing moves (clearing.hpp). The ways are the obstacles-only paths of the plan's detours;
// an object blocks one when the push along it would disturb the object (rule 3, exactly). Each
// blocking object gets the nearest spot on rings around it that a straight push reaches safely
// without disturbing anyone, at least the interference distance from every object, every
// destination and every way; the scene is then planned again by the caller, which keeps the
// result only when it is better (planner.cpp).
#include "clearing.hpp"

#include "resting_index.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace nanoplan::pipeline {
namespace {

constexpr size_t kMaxWays = 64;                        // detours of a plan looked at
constexpr size_t kMaxBlockers = 32;                    // objects cleared at most
constexpr int kSpotsPerRing = 24;                      // candidate spots on each ring
constexpr double kRings[] = {1.5, 2, 3, 4, 6, 8, 12};  // ring radii, in interference distances

class Clearer {
 public:
  Clearer(Context& ctx, const Eligibility& e, const std::vector<Push>& done,
          const std::vector<int>& empty)
      : ctx_(ctx), s_(ctx.scene()), limit_(max_interference_distance(s_)) {
    moved_.assign(s_.objects.size(), 0);
    for (const Push& p : done) moved_[p.object] = 1;
    for (int o : e.placed)
      if (o >= 0) moved_[o] = 1;  // placed: clearing it would empty its destination
    for (size_t i = 0; i < s_.objects.size(); ++i)
      if (e.stuck[i]) moved_[i] = 1;
    at_.reserve(s_.objects.size());
    for (size_t i = 0; i < s_.objects.size(); ++i) {
      at_.push_back(s_.objects[i].at);
      objects_.add(s_.objects[i].at, static_cast<int>(i));
    }
    objects_.finish();
    for (size_t d = 0; d < s_.destinations.size(); ++d)
      destinations_.add(s_.destinations[d].at, static_cast<int>(d));
    destinations_.finish();
    for (const Push& p : done) {
      if (p.path.size() <= 2 || ways_.size() >= kMaxWays) continue;
      const auto way = ctx_.find_path(p.path.front(), p.path.back());
      if (way && path_length(*way) < path_length(p.path)) ways_.push_back({p.object, *way});
    }
    // An empty destination: the way to it from the nearest object of its type the plan leaves.
    for (int d : empty) {
      if (ways_.size() >= kMaxWays) break;
      const int o = nearest_unused(d);
      if (o < 0) continue;
      if (const auto way = ctx_.find_path(s_.objects[o].at, s_.destinations[d].at))
        ways_.push_back({o, *way});
    }
  }

  std::optional<Clearing> run() {
    std::vector<int> blocking = blockers();
    if (blocking.empty() || !(limit_ > 0)) return std::nullopt;
    Clearing out;
    out.cleared = s_;
    for (int x : blocking) {
      const std::optional<Point> spot = spot_for(x);
      if (!spot) continue;
      out.pushes.push_back({x, -1, Polyline{at_[x], *spot}});
      at_[x] = *spot, cleared_.push_back(x);
      out.cleared.objects[x].at = *spot;
    }
    if (out.pushes.empty()) return std::nullopt;
    return out;
  }

 private:
  // Objects never moved and on no destination that some way passes too closely, those that
  // block the most ways first (then by index).
  std::vector<int> blockers() const {
    std::vector<int> count(s_.objects.size(), 0);
    for (const auto& w : ways_)
      objects_.near(bounding_box(w.second), limit_, [&](int u) {
        if (!moved_[u] && u != w.first &&
            geometry::disturbs(s_.objects[u].at, w.second, ctx_.interference(w.first, u)))
          ++count[u];
      });
    std::vector<int> out;
    for (size_t i = 0; i < count.size(); ++i)
      if (count[i] > 0) out.push_back(static_cast<int>(i));
    std::stable_sort(out.begin(), out.end(), [&](int a, int b) { return count[a] > count[b]; });
    if (out.size() > kMaxBlockers) out.resize(kMaxBlockers);
    return out;
  }

  // Is `p` at least the interference distance from every object but `x` (where it rests now),
  // every destination and every way?
  bool roomy(const Point& p, int x) const {
    const Polyline here{p};
    const Box box{p, p};
    bool crowded = false;
    objects_.near(box, limit_, [&](int u) {
      crowded =
          crowded || (u != x && !is_cleared(u) && geometry::closer_than(at_[u], here, limit_));
    });
    for (int u : cleared_) crowded = crowded || geometry::closer_than(at_[u], here, limit_);
    destinations_.near(box, limit_, [&](int d) {
      crowded = crowded || geometry::closer_than(s_.destinations[d].at, here, limit_);
    });
    for (const auto& way : ways_) crowded = crowded || geometry::closer_than(p, way.second, limit_);
    return !crowded;
  }

  // May `x` be pushed straight from where it rests to `p`: safe, disturbing nobody?
  bool clear_push(int x, const Point& p) {
    const Polyline path{at_[x], p};
    if (!ctx_.safe(at_[x], p)) return false;
    bool hit = false;
    objects_.near(bounding_box(path), limit_, [&](int u) {
      hit = hit ||
            (u != x && !is_cleared(u) && geometry::disturbs(at_[u], path, ctx_.interference(x, u)));
    });
    for (int u : cleared_) hit = hit || geometry::disturbs(at_[u], path, ctx_.interference(x, u));
    return !hit;
  }

  // The nearest roomy spot a clear push reaches, ring by ring (each ring's spots turned by
  // half a step from the last one's).
  std::optional<Point> spot_for(int x) {
    constexpr double kPi = 3.14159265358979323846;
    const Point a = at_[x];
    for (size_t r = 0; r < std::size(kRings); ++r)
      for (int k = 0; k < kSpotsPerRing; ++k) {
        const double angle = 2 * kPi * (k + 0.5 * double(r % 2)) / kSpotsPerRing;
        const double reach = kRings[r] * limit_;
        const Point p{a.x + reach * std::cos(angle), a.y + reach * std::sin(angle)};
        if (std::isfinite(p.x) && std::isfinite(p.y) && roomy(p, x) && clear_push(x, p)) return p;
      }
    return std::nullopt;
  }

  // The object of destination d's type that the plan never moves, nearest d, or -1.
  int nearest_unused(int d) const {
    const Destination& dest = s_.destinations[d];
    int best = -1;
    double gap = INFINITY;
    for (size_t i = 0; i < s_.objects.size(); ++i) {
      if (moved_[i] || s_.objects[i].type != dest.type) continue;
      const double g = distance(s_.objects[i].at, dest.at);
      if (g < gap) gap = g, best = static_cast<int>(i);
    }
    return best;
  }

  bool is_cleared(int u) const {
    return std::find(cleared_.begin(), cleared_.end(), u) != cleared_.end();
  }

  Context& ctx_;
  const Scene& s_;
  double limit_;
  std::vector<char> moved_;                     // per object: pushed, placed or stuck
  std::vector<Point> at_;                       // per object: where it rests now
  PointIndex objects_, destinations_;           // where they were in the scene
  std::vector<std::pair<int, Polyline>> ways_;  // pushed object, obstacles-only path
  std::vector<int> cleared_;                    // objects moved to a spot so far
};

}  // namespace

std::optional<Clearing> clearing_moves(Context& ctx, const Eligibility& eligibility,
                                       const std::vector<Push>& done,
                                       const std::vector<int>& empty) {
  return Clearer(ctx, eligibility, done, empty).run();
}

}  // namespace nanoplan::pipeline
