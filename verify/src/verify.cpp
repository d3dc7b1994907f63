// Exact verification with GMP rationals. Squared point-segment and segment-segment distances of
// double coordinates are rational, so every comparison below is exact. A double pre-filter only
// skips comparisons whose outcome its error bound already proves.
#include <nanoplan/verify/verify.hpp>

#include <gmpxx.h>
#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

namespace nanoplan::verify {
namespace {

struct Q {
  mpq_class x, y;
};
Q q(const Point& p) {
  return Q{mpq_class(p.x), mpq_class(p.y)};
}

int sign(const mpq_class& v) {
  return sgn(v);
}
mpq_class cross(const Q& a, const Q& b, const Q& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}
mpq_class sq(const mpq_class& v) {
  return v * v;
}
mpq_class sqdist(const Q& a, const Q& b) {
  return sq(a.x - b.x) + sq(a.y - b.y);
}

mpq_class sqdist_point_segment(const Q& o, const Q& a, const Q& b) {
  mpq_class dx = b.x - a.x, dy = b.y - a.y;
  mpq_class len2 = dx * dx + dy * dy;
  if (len2 == 0) return sqdist(o, a);
  mpq_class t = ((o.x - a.x) * dx + (o.y - a.y) * dy) / len2;
  if (t < 0) t = 0;
  if (t > 1) t = 1;
  Q c{a.x + t * dx, a.y + t * dy};
  return sqdist(o, c);
}

bool on_closed_segment(const Q& a, const Q& b, const Q& c) {
  return sign(cross(a, b, c)) == 0 && std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= c.y && c.y <= std::max(a.y, b.y);
}

bool segments_meet(const Q& a, const Q& b, const Q& c, const Q& d) {
  int o1 = sign(cross(a, b, c)), o2 = sign(cross(a, b, d)), o3 = sign(cross(c, d, a)),
      o4 = sign(cross(c, d, b));
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return on_closed_segment(a, b, c) || on_closed_segment(a, b, d) || on_closed_segment(c, d, a) ||
         on_closed_segment(c, d, b);
}

mpq_class sqdist_segments(const Q& a, const Q& b, const Q& c, const Q& d) {
  if (segments_meet(a, b, c, d)) return 0;
  return std::min({sqdist_point_segment(a, c, d), sqdist_point_segment(b, c, d),
                   sqdist_point_segment(c, a, b), sqdist_point_segment(d, a, b)});
}

// -1 strictly outside, 0 on the boundary, +1 strictly inside.
int locate(const Q& p, const std::vector<Q>& poly) {
  bool inside = false;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Q &a = poly[i], &b = poly[(i + 1) % n];
    if (on_closed_segment(a, b, p)) return 0;
    if ((a.y > p.y) != (b.y > p.y)) {
      mpq_class x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (x > p.x) inside = !inside;
    }
  }
  return inside ? 1 : -1;
}

// Does the closed segment pq meet the open interior of the polygon? Cut pq wherever it meets the
// boundary; each open piece is then wholly inside or wholly outside, judged by its midpoint.
bool enters_interior(const Q& p, const Q& r, const std::vector<Q>& poly,
                     mpq_class* depth2 = nullptr) {
  std::vector<mpq_class> ts{0, 1};
  mpq_class dx = r.x - p.x, dy = r.y - p.y, len2 = dx * dx + dy * dy;
  if (len2 == 0) return locate(p, poly) > 0;
  auto param = [&](const Q& c) -> mpq_class {
    return ((c.x - p.x) * dx + (c.y - p.y) * dy) / len2;
  };
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Q &a = poly[i], &b = poly[(i + 1) % n];
    mpq_class ca = cross(p, r, a), cb = cross(p, r, b);
    if (sign(ca) == 0) ts.push_back(param(a));
    if (sign(cb) == 0) ts.push_back(param(b));
    if (sign(ca) * sign(cb) < 0) {
      mpq_class t = ca / (ca - cb);  // where ab crosses the line pr, as a fraction along ab
      Q x{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
      ts.push_back(param(x));
    }
  }
  std::sort(ts.begin(), ts.end());
  for (size_t k = 0; k + 1 < ts.size(); ++k) {
    mpq_class lo = std::max(ts[k], mpq_class(0)), hi = std::min(ts[k + 1], mpq_class(1));
    if (!(lo < hi)) continue;
    mpq_class mid = (lo + hi) / 2;
    Q m{p.x + mid * dx, p.y + mid * dy};
    if (locate(m, poly) > 0) {
      if (!depth2) return true;
      mpq_class best = -1;
      for (size_t i = 0; i < n; ++i) {
        mpq_class d = sqdist_point_segment(m, poly[i], poly[(i + 1) % n]);
        if (best < 0 || d < best) best = d;
      }
      if (best > *depth2) return true;
    }
  }
  return false;
}

double approx(const mpq_class& v) {
  return v.get_d();
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

struct Box {
  double x0, y0, x1, y1;
};
Box box_of(const std::vector<Point>& pts) {
  Box b{INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (const Point& p : pts)
    b.x0 = std::min(b.x0, p.x), b.y0 = std::min(b.y0, p.y), b.x1 = std::max(b.x1, p.x),
    b.y1 = std::max(b.y1, p.y);
  return b;
}
bool far_apart(const Box& a, const Box& b, double gap) {
  // Conservative: a generous gap in doubles certainly exceeds `gap / 2` exactly.
  return a.x0 - b.x1 > 2 * gap + 1e-9 * (std::fabs(a.x0) + std::fabs(b.x1)) ||
         b.x0 - a.x1 > 2 * gap + 1e-9 * (std::fabs(b.x0) + std::fabs(a.x1)) ||
         a.y0 - b.y1 > 2 * gap + 1e-9 * (std::fabs(a.y0) + std::fabs(b.y1)) ||
         b.y0 - a.y1 > 2 * gap + 1e-9 * (std::fabs(b.y0) + std::fabs(a.y1));
}

double dist_point_segment_d(const Point& o, const Point& a, const Point& b) {
  double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((o.x - a.x) * dx + (o.y - a.y) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(o.x - (a.x + t * dx), o.y - (a.y + t * dy));
}

// The sign of the orientation determinant of (a, b, c) where doubles prove it (Shewchuk's error
// bound for the rounded determinant), 0 where they cannot (then GMP decides). The verifier keeps
// its own copy of this filter: it shares no geometry code with the planner.
int certain_orientation(const Point& a, const Point& b, const Point& c) {
  const double l = (b.x - a.x) * (c.y - a.y), r = (b.y - a.y) * (c.x - a.x), det = l - r;
  const double sum = std::fabs(l) + std::fabs(r);
  if (sum < 1e-280) return 0;  // near underflow the bound fails
  const double bound = 3.3306690738754716e-16 * sum;
  return det > bound ? 1 : -det > bound ? -1 : 0;
}

// Rule 2's double filter: true when the segment ab certainly keeps more than `gap` from every
// edge of the obstacle and certainly starts outside it (so, meeting no edge, it stays outside).
// Each fact is taken only where the error bound proves it: edges that certainly do not cross ab,
// distances in doubles that clear the gap by far more than their rounding (1e-7 of the
// magnitudes), the crossing parity from certain orientations. Anything less goes to GMP.
bool clearly_clear(const Point& a, const Point& b, const std::vector<Point>& poly, double gap) {
  const size_t n = poly.size();
  auto apart = [&](const Point& p, const Point& q) {
    const double mag =
        std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(b.x), std::fabs(b.y), std::fabs(p.x),
                  std::fabs(p.y), std::fabs(q.x), std::fabs(q.y), gap, 1e-300});
    const double d = std::min({dist_point_segment_d(a, p, q), dist_point_segment_d(b, p, q),
                               dist_point_segment_d(p, a, b), dist_point_segment_d(q, a, b)});
    return d - gap > 1e-7 * mag;
  };
  auto disjoint = [&](const Point& p, const Point& q) {
    const int o1 = certain_orientation(a, b, p), o2 = certain_orientation(a, b, q);
    const int o3 = certain_orientation(p, q, a), o4 = certain_orientation(p, q, b);
    return (o1 != 0 && o1 == o2) || (o3 != 0 && o3 == o4);
  };
  if (n == 1) return apart(poly[0], poly[0]);
  bool inside = false;
  for (size_t e = 0; e < (n == 2 ? 1 : n); ++e) {
    const Point &p = poly[e], &q = poly[(e + 1) % n];
    if (!disjoint(p, q) || !apart(p, q)) return false;
    if (n >= 3 && (p.y > a.y) != (q.y > a.y)) {  // the ray from a to +x: a left of the upward edge
      const int side = p.y < q.y ? certain_orientation(p, q, a) : certain_orientation(q, p, a);
      if (side == 0) return false;
      if (side > 0) inside = !inside;
    }
  }
  return !inside;
}

// Certified sums of Euclidean lengths. Each length is the square root of an exact rational
// (the squared differences of double coordinates); MPFR rounds every root and every addition down
// for the lower bound and up for the upper one, so the true sum lies in [lo, hi].
class LengthSum {
 public:
  explicit LengthSum(mpfr_prec_t bits) {
    mpfr_inits2(bits, lo_, hi_, root_, static_cast<mpfr_ptr>(nullptr));
    mpfr_set_zero(lo_, 1), mpfr_set_zero(hi_, 1);
  }
  ~LengthSum() { mpfr_clears(lo_, hi_, root_, static_cast<mpfr_ptr>(nullptr)); }
  LengthSum(const LengthSum&) = delete;
  LengthSum& operator=(const LengthSum&) = delete;

  void add(const Point& a, const Point& b) {
    const mpq_class d2 = sqdist(q(a), q(b));
    mpfr_set_q(root_, d2.get_mpq_t(), MPFR_RNDD);
    mpfr_sqrt(root_, root_, MPFR_RNDD);
    mpfr_add(lo_, lo_, root_, MPFR_RNDD);
    mpfr_set_q(root_, d2.get_mpq_t(), MPFR_RNDU);
    mpfr_sqrt(root_, root_, MPFR_RNDU);
    mpfr_add(hi_, hi_, root_, MPFR_RNDU);
  }
  mpq_class lower() const { return exact(lo_); }
  mpq_class upper() const { return exact(hi_); }
  double approx() const { return mpfr_get_d(lo_, MPFR_RNDN); }

 private:
  static mpq_class exact(const mpfr_t v) {
    mpq_class out;
    mpfr_get_q(out.get_mpq_t(), v);
    return out;
  }
  mpfr_t lo_, hi_, root_;
};

// The contract's rule 6 on exact values: |claimed - t| <= 1e-9 max(1e-300, |claimed|, |t|).
bool within_rule6(const mpq_class& claimed, const mpq_class& t) {
  static const mpq_class kRelative(1e-9), kFloor(1e-300);
  const mpq_class scale = std::max({kFloor, mpq_class(abs(claimed)), mpq_class(abs(t))});
  return abs(claimed - t) <= kRelative * scale;
}

enum class Verdict { Agrees, Differs, Undecided };

// The set of t for which the rule holds is an interval around `claimed`, so agreeing at both
// ends of an enclosure means agreeing everywhere in it.
Verdict judge(double claimed, const LengthSum& sum) {
  const mpq_class c(claimed);
  const bool lo_ok = within_rule6(c, sum.lower()), hi_ok = within_rule6(c, sum.upper());
  if (lo_ok && hi_ok) return Verdict::Agrees;
  if (!lo_ok && !hi_ok) return Verdict::Differs;
  return Verdict::Undecided;
}

// Rule 6, computed here from the steps: no cost code is shared with the planner. The precision
// grows until the enclosure decides (at 128 bits it is about 1e-38 wide relative to the sum).
template <class Report>
void check_costs(const Scene& scene, const Plan& plan, const Report& violation) {
  for (mpfr_prec_t bits = 128;; bits *= 4) {
    LengthSum push(bits), travel(bits);
    std::optional<Point> tip = scene.robot_start;
    for (const Step& st : plan.steps) {
      if (st.path.empty()) continue;
      if (tip) travel.add(*tip, st.path.front());
      for (size_t k = 1; k < st.path.size(); ++k) push.add(st.path[k - 1], st.path[k]);
      tip = st.path.back();
    }
    const Verdict vp = judge(plan.cost.push, push), vt = judge(plan.cost.travel, travel);
    const bool last = bits >= 8192;
    if (!last && (vp == Verdict::Undecided || vt == Verdict::Undecided)) continue;
    if (vp != Verdict::Agrees)
      violation("cost.push is " + fmt(plan.cost.push) + ", the paths add up to " +
                fmt(push.approx()) +
                (vp == Verdict::Undecided ? " (undecidable at 8192 bits)" : ""));
    if (vt != Verdict::Agrees)
      violation("cost.travel is " + fmt(plan.cost.travel) + ", the moves add up to " +
                fmt(travel.approx()) +
                (vt == Verdict::Undecided ? " (undecidable at 8192 bits)" : ""));
    break;
  }
  const mpq_class sum = mpq_class(plan.cost.push) + mpq_class(plan.cost.travel);
  if (!within_rule6(mpq_class(plan.cost.total), sum))
    violation("cost.total is " + fmt(plan.cost.total) + ", not push + travel");
}

// Replays a plan step by step against the scene, rule by rule; each violation is one line.
class Replay {
 public:
  Replay(const Scene& scene, const Plan& plan, const VerifyOptions& options)
      : scene_(scene),
        plan_(plan),
        tol_(options.tolerance),
        tol_q_(options.tolerance),
        max_interference_(max_interference_distance(scene)) {
    for (size_t i = 0; i < scene.objects.size(); ++i) object_index_[scene.objects[i].id] = i;
    for (size_t i = 0; i < scene.destinations.size(); ++i)
      dest_index_[scene.destinations[i].id] = i;
    for (const auto& o : scene.objects) where_.push_back(o.at);
    for (const auto& o : scene.obstacles) {
      Obs x{&o, {}, box_of(o.polygon)};
      for (const Point& p : o.polygon) x.poly.push_back(q(p));
      obstacles_.push_back(std::move(x));
    }
    stuck_.insert(plan.stuck.begin(), plan.stuck.end());
  }

  Report run() {
    for (const auto& s : plan_.stuck)
      if (!object_index_.count(s)) violation("stuck: unknown object \"" + s + "\"");
    for (size_t si = 0; si < plan_.steps.size(); ++si) step(si);
    step_ = -1;
    final_state();
    check_costs(scene_, plan_, [this](const std::string& v) { violation(v); });
    rep_.valid = rep_.violations.empty();
    return rep_;
  }

 private:
  struct Obs {
    const Obstacle* o;
    std::vector<Q> poly;
    Box box;
  };

  // A violation of the step being replayed (or of the plan, between steps), marked as `mark`.
  void violation(const std::string& s) {
    violation(s, {step_ >= 0 ? ViolationPlace::Step : ViolationPlace::Plan, step_, {}, {}, {}});
  }
  void violation(const std::string& s, ViolationMark mark) {
    mark.step = step_;
    rep_.violations.push_back(s);
    rep_.marks.push_back(std::move(mark));
  }

  void step(size_t si) {
    step_ = static_cast<int>(si);
    const Step& st = plan_.steps[si];
    const std::string head = "step " + std::to_string(si) + " (object " + st.object + ")";
    auto oi = object_index_.find(st.object);
    if (oi == object_index_.end()) {
      violation(head + ": unknown object id");
      return;
    }
    const size_t obj = oi->second;
    const Destination* dest = ids_and_kind(st, head);
    if (st.path.empty()) {
      violation(head + ": empty path");
      return;
    }
    ends(st, obj, dest, head);
    inside_workspace(st, head);
    for (size_t k = 0; k + 1 < st.path.size() || (k == 0 && st.path.size() == 1); ++k)
      segment_is_free(st.path[k], st.path[k + 1 < st.path.size() ? k + 1 : k], k, head);
    undisturbed(st, obj, head);
    where_[obj] = st.path.back();
  }

  // Rule 5's unknown ids, stuck objects, and the kinds of steps.
  const Destination* ids_and_kind(const Step& st, const std::string& head) {
    if (stuck_.count(st.object)) violation(head + ": moves an object listed as stuck");
    const Destination* dest = nullptr;
    if (st.destination) {
      auto di = dest_index_.find(*st.destination);
      if (di == dest_index_.end())
        violation(head + ": unknown destination id \"" + *st.destination + "\"");
      else
        dest = &scene_.destinations[di->second];
    } else if (st.kind != StepKind::Buffer) {
      violation(head + ": a step without destination must be of kind buffer");
    }
    if (st.kind == StepKind::Direct && st.path.size() > 2)
      violation(head + ": a direct step has more than one segment");
    return dest;
  }

  bool off(const Point& a, const Point& b) const {
    return tol_ > 0 ? sqdist(q(a), q(b)) > tol_q_ * tol_q_ : a != b;
  }

  // Rule 1: starts at the object's current centre, ends on its destination.
  void ends(const Step& st, size_t obj, const Destination* dest, const std::string& head) {
    if (off(st.path.front(), where_[obj]))
      violation(head + ": path starts at (" + fmt(st.path.front().x) + ", " +
                fmt(st.path.front().y) + "), not at the object's centre (" + fmt(where_[obj].x) +
                ", " + fmt(where_[obj].y) + ")");
    if (!dest) return;
    if (off(st.path.back(), dest->at))
      violation(head + ": path ends at (" + fmt(st.path.back().x) + ", " + fmt(st.path.back().y) +
                "), not on destination " + dest->id);
    if (dest->type != scene_.objects[obj].type)
      violation(head + ": object of type " + scene_.objects[obj].type + " sent to destination " +
                dest->id + " of type " + dest->type);
  }

  // Rule 2, the workspace: every path point inside it (the first one outside is named).
  void inside_workspace(const Step& st, const std::string& head) {
    if (!scene_.workspace) return;
    const Workspace& w = *scene_.workspace;
    for (const Point& p : st.path)
      if (p.x < w.min.x - tol_ || p.x > w.max.x + tol_ || p.y < w.min.y - tol_ ||
          p.y > w.max.y + tol_) {
        violation(head + ": path point (" + fmt(p.x) + ", " + fmt(p.y) +
                  ") lies outside the workspace");
        return;
      }
  }

  // Rule 2, the obstacles: no point of segment k (from a to b) within a clearance, nor inside a
  // clearance-0 obstacle.
  void segment_is_free(const Point& a, const Point& b, size_t k, const std::string& head) {
    const Box sb = box_of({a, b});
    const Q qa = q(a), qb = q(b);
    for (const Obs& ob : obstacles_) {
      const double c = ob.o->clearance;
      if (far_apart(sb, ob.box, c + tol_)) continue;
      if (c == 0) {
        mpq_class depth2 = tol_q_ * tol_q_;
        if (enters_interior(qa, qb, ob.poly, tol_ > 0 ? &depth2 : nullptr))
          violation(head + ": segment " + std::to_string(k) + " enters obstacle " + ob.o->id,
                    {ViolationPlace::Segment, 0, a, b, ob.o->id});
        continue;
      }
      // Within a tolerance as large as the clearance nothing is too close; far edges need no GMP.
      if (!(c > tol_) || clearly_clear(a, b, ob.o->polygon, c)) continue;
      const mpq_class d2 = sqdist_to_obstacle(qa, qb, ob.poly);
      const mpq_class limit = mpq_class(c) - tol_q_;
      if (d2 < limit * limit)
        violation(head + ": segment " + std::to_string(k) + " comes within " +
                      fmt(std::sqrt(approx(d2))) + " of obstacle " + ob.o->id + " (clearance " +
                      fmt(c) + ", short by " + fmt(c - std::sqrt(approx(d2))) + ")",
                  {ViolationPlace::Segment, 0, a, b, ob.o->id});
    }
  }

  static mpq_class sqdist_to_obstacle(const Q& qa, const Q& qb, const std::vector<Q>& poly) {
    const size_t n = poly.size();
    if (n >= 3 && locate(qa, poly) >= 0) return 0;
    if (n == 1) return sqdist_point_segment(poly[0], qa, qb);
    mpq_class d2 = -1;
    for (size_t e = 0; e < (n == 2 ? 1 : n); ++e) {
      mpq_class de = sqdist_segments(qa, qb, poly[e], poly[(e + 1) % n]);
      if (d2 < 0 || de < d2) d2 = de;
    }
    return d2;
  }

  // Rule 3: no resting object closer than min(interference, its distance from the start).
  void undisturbed(const Step& st, size_t obj, const std::string& head) {
    const Box pb = box_of(st.path);
    const std::string& pushed_type = scene_.objects[obj].type;
    const Point start = st.path.front();
    for (size_t other = 0; other < scene_.objects.size(); ++other) {
      if (other == obj) continue;
      const Point& o = where_[other];
      // Most objects are far from the path even at the largest interference distance of any
      // pair of types, which needs no lookup by type.
      if (far_apart(Box{o.x, o.y, o.x, o.y}, pb, max_interference_)) continue;
      const double interference =
          interference_distance(scene_, pushed_type, scene_.objects[other].type);
      if (far_apart(Box{o.x, o.y, o.x, o.y}, pb, interference)) continue;
      // Double filter: decide only where the error bound of double arithmetic is far smaller.
      double d = INFINITY;
      for (size_t k = 0; k + 1 < st.path.size(); ++k)
        d = std::min(d, dist_point_segment_d(o, st.path[k], st.path[k + 1]));
      if (st.path.size() == 1) d = std::hypot(o.x - start.x, o.y - start.y);
      double lim = std::min(interference, std::hypot(o.x - start.x, o.y - start.y)) - tol_;
      double mag = std::max({std::fabs(o.x), std::fabs(o.y), std::fabs(pb.x0), std::fabs(pb.x1),
                             std::fabs(pb.y0), std::fabs(pb.y1), interference, 1e-300});
      if (d - lim > 1e-7 * mag) continue;
      Q qo = q(o);
      mpq_class d2 = -1;
      if (st.path.size() == 1) d2 = sqdist(qo, q(start));
      for (size_t k = 0; k + 1 < st.path.size(); ++k) {
        mpq_class dk = sqdist_point_segment(qo, q(st.path[k]), q(st.path[k + 1]));
        if (d2 < 0 || dk < d2) d2 = dk;
      }
      mpq_class i2 = sq(mpq_class(interference)), s2 = sqdist(qo, q(start));
      mpq_class thr2 = std::min(i2, s2);
      bool bad;
      if (tol_ > 0) {
        double lim_d = std::sqrt(approx(thr2)) - tol_;
        bad = lim_d > 0 && d2 < sq(mpq_class(lim_d));
      } else {
        bad = d2 < thr2;
      }
      if (bad)
        violation(head + ": disturbs object " + scene_.objects[other].id + " (distance " +
                      fmt(std::sqrt(approx(d2))) + " < " + fmt(std::sqrt(approx(thr2))) + ")",
                  {ViolationPlace::Disturbed, 0, o, o, scene_.objects[other].id});
    }
  }

  // Rule 4: every destination not unreachable holds exactly one object of its type; and the
  // status agrees with the unreachable list.
  void final_state() {
    std::set<std::string> unreachable;
    for (const auto& u : plan_.unreachable) {
      if (!dest_index_.count(u)) violation("unreachable: unknown destination \"" + u + "\"");
      unreachable.insert(u);
    }
    for (const auto& reason : plan_.reasons)
      if (!unreachable.count(reason.first))
        violation("reasons: \"" + reason.first + "\" is not listed as unreachable");
    if (plan_.status == PlanStatus::Ok && !plan_.unreachable.empty())
      violation("status ok but destinations are unreachable");
    if (plan_.status == PlanStatus::Infeasible && plan_.unreachable.empty() &&
        plan_.message.empty())
      violation("status infeasible without unreachable destinations or a message");
    std::map<std::pair<double, double>, std::vector<size_t>> final_at;
    for (size_t i = 0; i < where_.size(); ++i) final_at[{where_[i].x, where_[i].y}].push_back(i);
    for (const auto& d : scene_.destinations) {
      if (unreachable.count(d.id)) continue;
      size_t count = 0, typed = 0;
      if (tol_ > 0) {
        for (size_t i = 0; i < where_.size(); ++i)
          if (std::hypot(where_[i].x - d.at.x, where_[i].y - d.at.y) <= tol_)
            ++count, typed += scene_.objects[i].type == d.type;
      } else if (auto it = final_at.find({d.at.x, d.at.y}); it != final_at.end()) {
        for (size_t i : it->second) ++count, typed += scene_.objects[i].type == d.type;
      }
      if (count == 0 && scene_.placement_tolerance > 0) {
        // The scene's placement tolerance: an object of its type closer than that fills it.
        size_t near = 0;
        for (size_t i : within_placement_tolerance(d.at)) near += scene_.objects[i].type == d.type;
        if (near > 0) continue;
      }
      const ViolationMark here{ViolationPlace::Destination, -1, d.at, d.at, d.id};
      if (count == 0)
        violation("destination " + d.id + " is left empty", here);
      else if (count > 1)
        violation("destination " + d.id + " holds " + std::to_string(count) + " objects", here);
      else if (typed == 0)
        violation("destination " + d.id + " holds an object of the wrong type", here);
    }
  }

  // The objects whose final position is exactly closer than the placement tolerance to `at`,
  // found in a window of the final positions sorted by x.
  std::vector<size_t> within_placement_tolerance(const Point& at) {
    if (by_x_.empty()) {
      for (size_t i = 0; i < where_.size(); ++i) by_x_.push_back(i);
      std::sort(by_x_.begin(), by_x_.end(), [&](size_t a, size_t b) {
        return where_[a].x < where_[b].x || (where_[a].x == where_[b].x && a < b);
      });
    }
    const double t = scene_.placement_tolerance;
    const mpq_class t2 = mpq_class(t) * t;
    auto it = std::lower_bound(by_x_.begin(), by_x_.end(), at.x - 2 * t,
                               [&](size_t i, double x) { return where_[i].x < x; });
    std::vector<size_t> out;
    for (; it != by_x_.end() && where_[*it].x <= at.x + 2 * t; ++it) {
      const mpq_class dx = mpq_class(where_[*it].x) - at.x, dy = mpq_class(where_[*it].y) - at.y;
      if (dx * dx + dy * dy < t2) out.push_back(*it);
    }
    return out;
  }

  const Scene& scene_;
  const Plan& plan_;
  const double tol_;
  const mpq_class tol_q_;
  const double max_interference_;
  Report rep_;
  int step_ = -1;  // the step being replayed, -1 before and after
  std::unordered_map<std::string, size_t> object_index_, dest_index_;
  std::vector<Point> where_;
  std::vector<Obs> obstacles_;
  std::set<std::string> stuck_;
  std::vector<size_t> by_x_;  // objects by final x, built on first use
};

}  // namespace

const char* to_string(ViolationPlace place) {
  switch (place) {
    case ViolationPlace::Step:
      return "step";
    case ViolationPlace::Segment:
      return "segment";
    case ViolationPlace::Disturbed:
      return "disturbed";
    case ViolationPlace::Destination:
      return "destination";
    case ViolationPlace::Plan:
      break;
  }
  return "plan";
}

Report verify_plan(const Scene& scene, const Plan& plan, const VerifyOptions& options) {
  return Replay(scene, plan, options).run();
}

}  // namespace nanoplan::verify
