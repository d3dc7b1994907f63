// Heuristics on purpose, not rules: each warning names the numbers that triggered it so that the
// user can judge. Overlaps are found with a sort along x (near-linear for scattered particles).
#include <nanoplan/model/warnings.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace nanoplan {
namespace {

struct Extent {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  void add(const Point& p) {
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  bool empty() const { return x0 > x1; }
  double size() const { return empty() ? 0 : std::max(x1 - x0, y1 - y0); }
};

// Objects closer than the sum of their radii: two detections of one particle, or particles that
// cannot both be where the image says. The sweep runs over a compact copy sorted along x (a
// million objects: the objects themselves are too large to sort or to scan in cache).
void overlaps(const Scene& s, std::vector<std::string>& out) {
  struct Disc {
    double x, y, r;
    size_t object;
  };
  std::vector<Disc> discs(s.objects.size());
  double widest = 0;
  for (size_t i = 0; i < discs.size(); ++i) {
    const Object& o = s.objects[i];
    discs[i] = Disc{o.at.x, o.at.y, type_radius(s, o.type), i};
    widest = std::max(widest, discs[i].r);
  }
  std::sort(discs.begin(), discs.end(), [](const Disc& a, const Disc& b) {
    return a.x < b.x || (a.x == b.x && a.object < b.object);  // ties as the stable index order
  });
  size_t count = 0;
  std::string first;
  for (size_t k = 0; k < discs.size(); ++k) {
    const Disc& a = discs[k];
    for (size_t l = k + 1; l < discs.size(); ++l) {
      const Disc& b = discs[l];
      if (b.x - a.x >= a.r + widest) break;
      const double limit = a.r + b.r;
      const double dx = b.x - a.x, dy = b.y - a.y;
      if (!(dx * dx + dy * dy < 4 * limit * limit)) continue;  // far beyond: no square root
      const double gap = std::hypot(dx, dy);
      if (!(gap < limit)) continue;
      if (count++ == 0) {
        std::ostringstream m;
        m << "objects " << s.objects[a.object].id << " and " << s.objects[b.object].id
          << " overlap (" << gap << " apart, radii adding to " << limit << ")";
        first = m.str();
      }
    }
  }
  if (count == 0) return;
  std::ostringstream m;
  m << first;
  if (count > 1) m << ", and " << count - 1 << " more pairs";
  m << ": a particle detected twice?";
  out.push_back(m.str());
}

}  // namespace

std::vector<std::string> scene_warnings(const Scene& s) {
  std::vector<std::string> out;
  overlaps(s, out);
  Extent objects, destinations, all;
  for (const Object& o : s.objects) objects.add(o.at), all.add(o.at);
  for (const Destination& d : s.destinations) destinations.add(d.at), all.add(d.at);
  const double field = all.size();
  double radius = s.object_radius;
  for (const ObjectType& t : s.types) radius = std::max(radius, t.radius);
  if (field > 0 && radius > field / 4) {
    std::ostringstream m;
    m << "an object radius of " << radius << " is more than a quarter of the field the objects and "
      << "destinations span (" << field << "): are they in the same unit?";
    out.push_back(m.str());
  }
  const double so = objects.size(), sd = destinations.size();
  const bool both_spread = s.objects.size() >= 3 && s.destinations.size() >= 3 && so > 0 && sd > 0;
  if (both_spread && std::max(so, sd) > 100 * std::min(so, sd)) {
    std::ostringstream m;
    m << "the objects span " << so << " and the destinations " << sd
      << ": a factor over 100, mixed units?";
    out.push_back(m.str());
  }
  return out;
}

}  // namespace nanoplan
