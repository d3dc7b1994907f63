#pragma once
// Private: the walk both nearest-next orders share, apart from how they keep the ready nodes.

#include <nanoplan/sequencing/precedence.hpp>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace nanoplan::sequencing {

/// Each node's successors, sorted and without repeats or self-arcs, in one array: node v's are
/// to[start[v]] up to to[start[v + 1]] (a vector per node cost 10,000 allocations a graph).
struct Successors {
  std::vector<int> start, to;
  const int* begin(int v) const { return to.data() + start[static_cast<std::size_t>(v)]; }
  const int* end(int v) const { return to.data() + start[static_cast<std::size_t>(v) + 1]; }
};

/// The successors of every node of `g`; std::out_of_range when an arc names no node. Unless
/// `sorted`, each node's run keeps the arcs' order and their repeats (enough for reachability;
/// the cycle resolver asks for components thousands of times).
inline Successors successors(const PrecedenceGraph& g, bool sorted = true) {
  const auto n = static_cast<std::size_t>(std::max(0, g.nodes));
  Successors s;
  s.start.assign(n + 1, 0);
  for (auto [a, b] : g.arcs) {
    if (a < 0 || b < 0 || a >= g.nodes || b >= g.nodes)
      throw std::out_of_range("precedence arc out of range");
    if (a != b) ++s.start[static_cast<std::size_t>(a) + 1];
  }
  for (std::size_t v = 0; v < n; ++v) s.start[v + 1] += s.start[v];
  s.to.resize(static_cast<std::size_t>(s.start[n]));
  std::vector<int> next(s.start.begin(), s.start.end() - 1);
  for (auto [a, b] : g.arcs)
    if (a != b) s.to[static_cast<std::size_t>(next[static_cast<std::size_t>(a)]++)] = b;
  if (!sorted) return s;
  // Sort and deduplicate each node's run, moving it down over what the runs before it lost.
  int kept = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const auto first = s.to.begin() + s.start[v], last = s.to.begin() + s.start[v + 1];
    std::sort(first, last);
    const auto unique_end = std::unique(first, last);
    s.start[v] = kept;
    kept = static_cast<int>(std::move(first, unique_end, s.to.begin() + kept) - s.to.begin());
  }
  s.start[n] = kept;
  s.to.resize(static_cast<std::size_t>(kept));
  return s;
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
  const Successors succ = successors(g);
  std::vector<int> indeg(g.nodes, 0);
  for (int b : succ.to) ++indeg[b];
  for (int i = 0; i < g.nodes; ++i)
    if (indeg[i] == 0) ready.add(i);
  OrderResult r;
  for (int last = -1; !ready.empty();) {
    last = ready.take_after(last);
    r.order.push_back(last);
    for (const int* b = succ.begin(last); b != succ.end(last); ++b)
      if (--indeg[*b] == 0) ready.add(*b);
  }
  if (static_cast<int>(r.order.size()) == g.nodes) {
    r.ok = true;
    return r;
  }
  std::vector<std::vector<int>> pred(g.nodes);
  for (int a = 0; a < g.nodes; ++a)
    for (const int* b = succ.begin(a); b != succ.end(a); ++b)
      if (indeg[a] > 0 && indeg[*b] > 0) pred[*b].push_back(a);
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
