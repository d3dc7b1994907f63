// The geometry kernel alone: a C-space from plain polygons, exact safe-segment queries, a box
// of points proved blocked at once, and the shortest path around the obstacles.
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
  // Every point of the box behind the square, seen from `from`, is blocked: one proof for all.
  const Shadows shadows = cspace.shadows_near(from);
  const Box behind{{12, 4}, {13, 6}};
  std::printf("box behind the square hidden: %s\n",
              cspace.box_is_hidden(shadows, behind) ? "yes" : "no");
  VisibilityGraph graph(cspace);
  auto paths = graph.shortest_paths(to, {from});
  if (!paths[0]) return 1;
  std::printf("detour of %.4f through %zu points, safe: %s\n", paths[0]->length,
              paths[0]->path.size(), cspace.path_is_safe(paths[0]->path) ? "yes" : "no");
  return 0;
}
