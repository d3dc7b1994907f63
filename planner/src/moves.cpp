#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/matching/hungarian.hpp>
#include <nanoplan/planner/moves.hpp>
#include <nanoplan/planner/planner.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace nanoplan {
namespace {

// Objects bucketed by a square grid of side `cell`, moved as the steps move them.
class ObjectGrid {
 public:
  ObjectGrid(const std::vector<Point>& at, double cell) : at_(at), cell_(cell) {
    for (size_t i = 0; i < at_.size(); ++i) cells_[key(at_[i])].push_back(static_cast<int>(i));
  }
  void move(int i, const Point& to) {
    auto& from = cells_[key(at_[i])];
    from.erase(std::find(from.begin(), from.end(), i));
    at_[i] = to;
    cells_[key(to)].push_back(i);
  }
  const Point& at(int i) const { return at_[i]; }
  // Calls f(i) for every object in the cells within one cell of p.
  template <class F>
  void near(const Point& p, F&& f) const {
    const auto [cx, cy] = key(p);
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find({cx + dx, cy + dy});
        if (it != cells_.end())
          for (int i : it->second) f(i);
      }
  }

 private:
  using Cell = std::pair<long long, long long>;
  // Cell indices clamped far beyond any scene (coordinates reach 1e15, cells may be 1e-6 wide):
  // a clamped cell only holds more objects, each still tested exactly.
  static long long index_of(double v) {
    return static_cast<long long>(std::clamp(std::floor(v), -1e18, 1e18));
  }
  Cell key(const Point& p) const { return {index_of(p.x / cell_), index_of(p.y / cell_)}; }
  std::vector<Point> at_;
  double cell_;
  std::map<Cell, std::vector<int>> cells_;
};

}  // namespace

std::vector<std::string> landing_problems(const Scene& scene, const std::vector<Step>& steps,
                                          const std::vector<TipMove>& moves) {
  std::map<std::string, int> index;
  std::vector<Point> at;
  double largest = 0;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    index[scene.objects[i].id] = static_cast<int>(i);
    at.push_back(scene.objects[i].at);
    largest = std::max(largest, type_radius(scene, scene.objects[i].type));
  }
  const double tip = scene.tip.tip_radius;
  // Coordinates are at most 1e15 (the reader's limit): a cell below that keeps the grid finite.
  ObjectGrid grid(at, std::max(largest + tip, 1e-6));
  const geometry::CSpace cs(obstacle_shapes(scene), cspace_options(scene, scene.options));
  std::vector<std::string> out;
  size_t applied = 0;
  for (const TipMove& mv : moves) {
    for (; applied < static_cast<size_t>(mv.step); ++applied)  // steps before this one are done
      grid.move(index.at(steps[applied].object), steps[applied].path.back());
    if (mv.kind != TipMoveKind::Land) continue;
    const Step& s = steps[static_cast<size_t>(mv.step)];
    const std::string head = "step " + std::to_string(mv.step) + " (object " + s.object + ")";
    if (!cs.point_is_free(mv.to)) out.push_back(head + ": the tip lands in forbidden space");
    const int pushed = index.at(s.object);
    std::set<int> hit;
    grid.near(mv.to, [&](int i) {
      const double limit = type_radius(scene, scene.objects[i].type) + tip;
      if (i != pushed && geometry::closer_than(grid.at(i), {mv.to}, limit)) hit.insert(i);
    });
    for (int i : hit) out.push_back(head + ": the tip lands on object " + scene.objects[i].id);
  }
  return out;
}

Scene reimaged(const Scene& expected, const std::vector<Object>& observed, bool named) {
  Scene s = expected;
  s.objects.clear();
  const size_t n = expected.objects.size(), m = observed.size();
  std::vector<int> match(m, -1);  // observed -> expected
  if (named) {
    std::map<std::string, int> by_id;
    for (size_t i = 0; i < n; ++i) by_id[expected.objects[i].id] = static_cast<int>(i);
    for (size_t k = 0; k < m; ++k)
      if (auto it = by_id.find(observed[k].id); it != by_id.end()) match[k] = it->second;
  } else if (n > 0 && m > 0) {
    if (static_cast<double>(n) * static_cast<double>(m) > 25e6)
      throw std::invalid_argument("reimaged: more than 25 million pairs to match without ids");
    matching::CostMatrix c{m, n, std::vector<double>(m * n)};
    for (size_t k = 0; k < m; ++k)
      for (size_t i = 0; i < n; ++i) {
        const double d = distance(observed[k].at, expected.objects[i].at);
        c.at(k, i) = d * d;
      }
    const matching::Assignment a = matching::solve_assignment(c, matching::AssignmentMode::Maximum);
    for (size_t k = 0; k < m; ++k) match[k] = a.col_of_row[k];
  }
  int fresh = 0;
  std::set<std::string> ids, taken;  // ids given, and every id a new particle must not take
  for (const Object& e : expected.objects) taken.insert(e.id);
  for (const Object& o : observed) taken.insert(o.id);
  for (size_t k = 0; k < m; ++k) {
    Object o = observed[k];
    if (match[k] >= 0) {
      const Object& e = expected.objects[static_cast<size_t>(match[k])];
      o.id = e.id, o.type = e.type;
    } else if (!named || o.id.empty() || ids.count(o.id)) {
      do o.id = "new" + std::to_string(++fresh);
      while (taken.count(o.id));
    }
    ids.insert(o.id);
    s.objects.push_back(std::move(o));
  }
  return s;
}

}  // namespace nanoplan
