#include <nanoplan/model/measure.hpp>
#include <nanoplan/model/model.hpp>

#include <algorithm>
#include <cmath>

namespace nanoplan {

double type_radius(const Scene& scene, const std::string& type) {
  for (const auto& t : scene.types)
    if (t.name == type) return t.radius;
  return scene.object_radius;
}

double interference_distance(const Scene& scene, const std::string& a, const std::string& b) {
  if (scene.interference) return *scene.interference;
  return type_radius(scene, a) + type_radius(scene, b);
}

double max_interference_distance(const Scene& scene) {
  std::vector<std::string> names{"default"};
  for (const auto& t : scene.types) names.push_back(t.name);
  double m = 0;
  for (const auto& a : names)
    for (const auto& b : names) m = std::max(m, interference_distance(scene, a, b));
  return m;
}

Cost compute_cost(const Scene& scene, const std::vector<Step>& steps) {
  Cost c;
  std::optional<Point> tip = scene.robot_start;
  for (const auto& s : steps) {
    if (s.path.empty()) continue;
    if (tip) c.travel += distance(*tip, s.path.front());
    for (size_t i = 1; i < s.path.size(); ++i) c.push += distance(s.path[i - 1], s.path[i]);
    tip = s.path.back();
  }
  c.total = c.push + c.travel;
  return c;
}

}  // namespace nanoplan
