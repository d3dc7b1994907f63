#pragma once
// Private: the navigation mesh of the free space, a constrained triangulation whose constraints
// are the C-space region boundaries (and the workspace), flattened into plain arrays so the
// search needs no CGAL type. Built by mesh_build.cpp (CGAL), searched by mesh_search.cpp.

#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/geometry/paths.hpp>

#include <array>
#include <memory>
#include <optional>
#include <vector>

namespace nanoplan::geometry {

/// Where a point lies in the mesh.
struct MeshLocation {
  bool outside = false;    ///< beyond the mesh's bounding box: the mesh cannot answer
  std::vector<int> faces;  ///< the free faces whose closure contains the point
  int vertex = -1;         ///< the mesh vertex at the point, if there is one
};

struct MeshLocator;  // the CGAL triangulation kept for point location

struct Mesh {
  std::vector<Point> pts;              // vertices
  std::vector<char> corner;            // a free convex region vertex: a path may turn there
  std::vector<std::array<int, 3>> fv;  // face vertices, counter-clockwise
  std::vector<std::array<int, 3>> fn;  // free neighbour across the edge opposite fv[k], or -1
  std::vector<std::array<int, 3>> fm;  // that edge's index in the neighbour
  std::vector<char> free;              // the face's interior is free space
  std::vector<int> fan_start, fan;     // faces around each vertex, counter-clockwise (-1: none)
  // Free edges between two blocked faces (where regions share a boundary: a corridor of zero
  // width that segments may run along), as adjacency lists of their end vertices.
  std::vector<int> pinch_start, pinch;
  // The connected piece of the free space each face (then each vertex, after the faces) lies in,
  // joined as the search moves: across free edges, around corners, along corridors.
  std::vector<int> piece;
  bool usable = false;  // built (every face is classified exactly, at its centroid if need be)
  bool exact = false;   // no vertex was constructed where constraints cross: paths need no check
  bool connectivity_exact =
      false;  // exact, or its crossings are isolated: what it cannot reach is unreachable
  std::shared_ptr<MeshLocator> locator;
  const CSpace* cspace = nullptr;  // the C-space it was built from

  /// A free point no free face holds and no corner is at: a boundary point where regions pinch
  /// the free space to zero width, which segments may still reach; the mesh cannot answer.
  bool pinched(const MeshLocation& at, const Point& p) const {
    return at.faces.empty() && !(at.vertex >= 0 && corner[at.vertex]) && cspace->point_is_free(p);
  }

  /// Where p lies (remembered: FindPaths asks for the same objects from every destination).
  MeshLocation locate(const Point& p) const;
  /// Where each point lies, as locate() says; the unknown ones walked to in spatial order.
  std::vector<MeshLocation> locate_all(const std::vector<Point>& points) const;
  int piece_of_face(int f) const { return piece[f]; }
  int piece_of_vertex(int v) const { return piece[fv.size() + v]; }
};

/// Builds the mesh of `cs`; `usable` is false when the construction failed, and then only the
/// visibility graph answers.
Mesh build_mesh(const CSpace& cs);

/// One search's answer: a path per target the mesh reached, and whether the mesh could answer
/// for every target (false: a point beyond the mesh; the caller falls back to the graph).
struct MeshAnswer {
  std::vector<std::optional<FoundPath>> paths;
  bool complete = true;
  std::size_t cones = 0, roots = 0;  // search nodes expanded, corners turned at
};

/// Where a search's targets lie in the mesh, found once for any number of searches to them
/// (FindPaths searches from every destination to the same objects: locating them was a fifth of
/// each search in the corridor of 2,000).
struct MeshTargets {
  bool located = false;  ///< false: a target beyond the mesh or where only the graph reaches it
  std::vector<std::pair<int, int>> face_targets;  ///< (free face, target) for each face holding one
  std::vector<std::pair<int, int>> vertex_targets;  ///< (corner, target) for targets only at one
  /// With many targets, face f's are in_face[face_start[f]] up to in_face[face_start[f + 1]].
  std::vector<int> face_start, in_face;
};

/// Locates `targets` in the mesh for mesh_shortest_paths.
MeshTargets locate_targets(const Mesh& mesh, const std::vector<Point>& targets);

/// Shortest paths from `source` to `targets` over the mesh: an any-angle interval search in the
/// manner of Polyanya (Cui, Harabor & Grastien 2017) whose cones are bounded by lines through
/// exact points, so every visibility decision is an exact orientation. Stops after
/// `max_targets` targets. Paths are not yet certified by segment_is_safe.
MeshAnswer mesh_shortest_paths(const Mesh& mesh, const Point& source,
                               const std::vector<Point>& targets, std::size_t max_targets);
/// The same search, `targets` located before (by locate_targets on this mesh).
MeshAnswer mesh_shortest_paths(const Mesh& mesh, const Point& source,
                               const std::vector<Point>& targets, const MeshTargets& located,
                               std::size_t max_targets);

}  // namespace nanoplan::geometry
