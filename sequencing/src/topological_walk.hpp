#pragma once
// Private: the walk both nearest-next orders share, apart from how they keep the ready nodes.

#include <nanoplan/sequencing/precedence.hpp>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace nanoplan::sequencing {

/// Each node's successors, sorted and without repeats or self-arcs; std::out_of_range when an
/// arc names no node.
inline std::vector<std::vector<int>> successors(const PrecedenceGraph& g) {
  std::vector<std::vector<int>> out(g.nodes);
  for (auto [a, b] : g.arcs) {
    if (a < 0 || b < 0 || a >= g.nodes || b >= g.nodes)
      throw std::out_of_range("precedence arc out of range");
    if (a != b) out[a].push_back(b);
  }
  for (auto& s : out) {
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
  }
  return out;
}

/// std::invalid_argument unless there is one rank per node and no two are equal: ties of
/// travel go to the lower rank, so equal ranks would leave the pick to the list's order.
inline void check_ranks(const std::vector<int>& rank, int nodes) {
  if (static_cast<int>(rank.size()) != nodes)
    throw std::invalid_argument("rank size must equal node count");
  std::vector<int> sorted = rank;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw std::invalid_argument("ranks must be distinct");
}

/// A topological order in which `ready.take_after(last)` picks each next node among the ready
/// ones (`Ready`: add(node), empty(), take_after(last node or -1)); when nodes are left that never
/// became ready, the walk goes back along arcs among them until a node repeats: a cycle.
template <class Ready>
OrderResult topological_walk(const PrecedenceGraph& g, Ready& ready) {
  const auto succ = successors(g);
  std::vector<int> indeg(g.nodes, 0);
  for (const auto& s : succ)
    for (int b : s) ++indeg[b];
  for (int i = 0; i < g.nodes; ++i)
    if (indeg[i] == 0) ready.add(i);
  OrderResult r;
  for (int last = -1; !ready.empty();) {
    last = ready.take_after(last);
    r.order.push_back(last);
    for (int b : succ[last])
      if (--indeg[b] == 0) ready.add(b);
  }
  if (static_cast<int>(r.order.size()) == g.nodes) {
    r.ok = true;
    return r;
  }
  std::vector<std::vector<int>> pred(g.nodes);
  for (int a = 0; a < g.nodes; ++a)
    for (int b : succ[a])
      if (indeg[a] > 0 && indeg[b] > 0) pred[b].push_back(a);
  int start = -1;
  for (int i = 0; i < g.nodes && start < 0; ++i)
    if (indeg[i] > 0) start = i;
  std::vector<int> seen_at(g.nodes, -1), walk;
  int x = start;
  while (seen_at[x] < 0) {
    seen_at[x] = static_cast<int>(walk.size());
    walk.push_back(x);
    x = *std::min_element(pred[x].begin(), pred[x].end());
  }
  r.cycle.assign(walk.begin() + seen_at[x], walk.end());
  std::reverse(r.cycle.begin(), r.cycle.end());
  return r;
}

}  // namespace nanoplan::sequencing
