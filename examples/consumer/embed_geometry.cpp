// The geometry kernel alone: a C-space from plain polygons, exact safe-segment queries and the
// shortest path around the obstacles.
#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/geometry/paths.hpp>

#include <cstdio>

int main() {
  using namespace nanoplan::geometry;
  std::vector<ObstacleShape> obstacles{
      {{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, 1.5},  // a square with clearance 1.5
      {{{20, 5}}, 2.0},                             // a point obstacle (a disk)
  };
  CSpace cspace(obstacles, default_cspace_options());
  Point from{-5, 5}, to{25, 5};
  std::printf("straight push safe: %s\n", cspace.segment_is_safe(from, to) ? "yes" : "no");
  VisibilityGraph graph(cspace);
  auto paths = graph.shortest_paths(to, {from});
  if (!paths[0]) return 1;
  std::printf("detour of %.4f through %zu points, safe: %s\n", paths[0]->length,
              paths[0]->path.size(), cspace.path_is_safe(paths[0]->path) ? "yes" : "no");
  return 0;
}
