#include <nanoplan/matching/bipartite.hpp>

#include <stdexcept>

namespace nanoplan::matching {

namespace {
constexpr int kNoEdge = -2;
}

BipartiteGraph::BipartiteGraph(int objects, int destinations)
    : objects_(objects),
      destinations_(destinations),
      dense_(static_cast<std::size_t>(objects) * destinations, Edge{-1, -1, kForbidden, kNoEdge}) {}

BipartiteGraph BipartiteGraph::direct(int objects, int destinations,
                                      const std::function<bool(int, int)>& is_safe,
                                      const std::function<double(int, int)>& cost) {
  BipartiteGraph g(objects, destinations);
  for (int d = 0; d < destinations; ++d)
    for (int o = 0; o < objects; ++o)
      if (is_safe(o, d)) g.add(Edge{o, d, cost(o, d), -1});
  return g;
}

void BipartiteGraph::add(const Edge& e) {
  if (e.object < 0 || e.object >= objects_ || e.destination < 0 || e.destination >= destinations_)
    throw std::out_of_range("BipartiteGraph::add: node index out of range");
  Edge& slot = dense_[static_cast<std::size_t>(e.destination) * objects_ + e.object];
  if (slot.path == kNoEdge || e.cost < slot.cost) slot = e;
}

void BipartiteGraph::extend(const std::vector<Edge>& edges) {
  for (const Edge& e : edges) add(e);
}

void BipartiteGraph::remove(int object, int destination) {
  dense_[static_cast<std::size_t>(destination) * objects_ + object] =
      Edge{-1, -1, kForbidden, kNoEdge};
}

const Edge* BipartiteGraph::find(int object, int destination) const {
  const Edge& e = dense_[static_cast<std::size_t>(destination) * objects_ + object];
  return e.path == kNoEdge ? nullptr : &e;
}

std::vector<Match> BipartiteGraph::assign(AssignmentMode mode, AssignmentStatus* status) const {
  CostMatrix m{static_cast<std::size_t>(destinations_), static_cast<std::size_t>(objects_), {}};
  m.cost.resize(dense_.size());
  for (std::size_t i = 0; i < dense_.size(); ++i) m.cost[i] = dense_[i].cost;
  Assignment a = solve_assignment(m, mode);
  if (status) *status = a.status;
  std::vector<Match> out;
  if (a.status != AssignmentStatus::Ok) return out;
  for (int d = 0; d < destinations_; ++d) {
    int o = a.col_of_row[d];
    if (o < 0) continue;
    const Edge& e = dense_[static_cast<std::size_t>(d) * objects_ + o];
    out.push_back(Match{o, d, e.cost, e.path});
  }
  return out;
}

}  // namespace nanoplan::matching
