#include "topological_walk.hpp"

#include <nanoplan/sequencing/precedence.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace nanoplan::sequencing {
namespace {

// Is the subgraph induced by `keep` (bit mask) acyclic? Peel nodes with no predecessor left.
bool acyclic(const std::vector<std::uint32_t>& pred_mask, std::uint32_t keep, int n) {
  std::uint32_t left = keep;
  while (left) {
    bool progress = false;
    for (int i = 0; i < n; ++i)
      if ((left >> i & 1u) && (pred_mask[i] & left) == 0) left &= ~(1u << i), progress = true;
    if (!progress) return false;
  }
  return true;
}

// The ready nodes as a list, scanned whole at every pick.
struct ScannedReady {
  const TravelCost& travel;
  const std::vector<int>& rank;
  bool has_start;
  std::vector<int> nodes;

  void add(int i) { nodes.push_back(i); }
  bool empty() const { return nodes.empty(); }
  int take_after(int last) {
    size_t best = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < nodes.size(); ++k) {
      const int j = nodes[k];
      const double c = (last >= 0 || has_start) ? travel(last, j) : 0.0;
      if (c < best_cost || (c == best_cost && rank[j] < rank[nodes[best]])) best = k, best_cost = c;
    }
    const int j = nodes[best];
    nodes[best] = nodes.back();
    nodes.pop_back();
    return j;
  }
};

}  // namespace

OrderResult order_nearest_next(const PrecedenceGraph& g, const TravelCost& travel,
                               const std::vector<int>& rank, bool has_start) {
  check_ranks(rank, g.nodes);
  ScannedReady ready{travel, rank, has_start, {}};
  return topological_walk(g, ready);
}

std::vector<std::vector<int>> cyclic_components(const PrecedenceGraph& g) {
  const Successors succ = successors(g, false);  // components do not depend on the order
  // Iterative Tarjan; a call frame is (node, position of its next successor in succ.to).
  std::vector<int> index(g.nodes, -1), low(g.nodes, 0), stack;
  std::vector<char> on_stack(g.nodes, 0);
  std::vector<std::pair<int, int>> call;
  std::vector<std::vector<int>> out;
  int counter = 0;
  for (int root = 0; root < g.nodes; ++root) {
    if (index[root] >= 0) continue;
    call.assign(1, {root, succ.start[root]});
    index[root] = low[root] = counter++;
    stack.push_back(root), on_stack[root] = 1;
    while (!call.empty()) {
      auto& [v, it] = call.back();
      if (it < succ.start[v + 1]) {
        const int w = succ.to[it++];
        if (index[w] < 0) {
          index[w] = low[w] = counter++;
          stack.push_back(w), on_stack[w] = 1;
          call.push_back({w, succ.start[w]});
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      if (low[v] == index[v]) {
        // The component is the stack down to v; one node alone is no cycle.
        const auto from = std::find(stack.rbegin(), stack.rend(), v).base() - 1;
        for (auto w = from; w != stack.end(); ++w) on_stack[*w] = 0;
        if (stack.end() - from > 1) {
          out.emplace_back(from, stack.end());
          std::sort(out.back().begin(), out.back().end());
        }
        stack.erase(from, stack.end());
      }
      const int done = v;
      call.pop_back();
      if (!call.empty()) low[call.back().first] = std::min(low[call.back().first], low[done]);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::pair<int, int>> two_cycles(const PrecedenceGraph& g) {
  const Successors succ = successors(g);
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < g.nodes; ++i)
    for (const int* j = std::upper_bound(succ.begin(i), succ.end(i), i); j != succ.end(i); ++j)
      if (std::binary_search(succ.begin(*j), succ.end(*j), i)) out.push_back({i, *j});
  return out;
}

std::vector<int> feedback_vertex_set(const PrecedenceGraph& g, const std::vector<int>& component,
                                     int exact_limit) {
  const int n = static_cast<int>(component.size());
  std::vector<int> local(g.nodes, -1);
  for (int i = 0; i < n; ++i) local[component[i]] = i;
  std::vector<std::vector<int>> succ(n);
  for (auto [a, b] : g.arcs)
    if (a != b && local[a] >= 0 && local[b] >= 0) succ[local[a]].push_back(local[b]);
  if (n <= std::min(exact_limit, 20)) {
    std::vector<std::uint32_t> pred_mask(n, 0);
    for (int i = 0; i < n; ++i)
      for (int j : succ[i]) pred_mask[j] |= 1u << i;
    const std::uint32_t all = n == 32 ? ~0u : (1u << n) - 1;
    // Smallest removed set first; sets of one size in increasing mask order (Gosper's hack).
    for (int size = 0; size <= n; ++size) {
      std::uint32_t removed = size == 0 ? 0 : (1u << size) - 1;
      while (true) {
        if (acyclic(pred_mask, all & ~removed, n)) {
          std::vector<int> out;
          for (int i = 0; i < n; ++i)
            if (removed >> i & 1u) out.push_back(component[i]);
          return out;
        }
        if (size == 0) break;
        std::uint32_t c = removed & (~removed + 1), r = removed + c;
        removed = (((r ^ removed) >> 2) / c) | r;
        if (removed > all || removed == 0) break;
      }
    }
  }
  // Greedy: remove the node with the most (in x out) arcs among what remains cyclic, repeat.
  std::vector<int> removed;
  std::vector<char> gone(g.nodes, 0);
  while (true) {
    PrecedenceGraph sub{g.nodes, {}};
    for (auto [a, b] : g.arcs)
      if (local[a] >= 0 && local[b] >= 0 && !gone[a] && !gone[b]) sub.arcs.push_back({a, b});
    auto comps = cyclic_components(sub);
    if (comps.empty()) break;
    std::vector<long> in(g.nodes, 0), out(g.nodes, 0);
    for (auto [a, b] : sub.arcs) ++out[a], ++in[b];
    int best = -1;
    long best_score = -1;
    for (const auto& c : comps)
      for (int v : c)
        if (in[v] * out[v] > best_score) best_score = in[v] * out[v], best = v;
    gone[best] = 1;
    removed.push_back(best);
  }
  std::sort(removed.begin(), removed.end());
  return removed;
}

double order_travel(const std::vector<int>& order, const TravelCost& travel, bool has_start) {
  double s = 0;
  for (size_t k = 0; k < order.size(); ++k)
    if (k > 0 || has_start) s += travel(k == 0 ? -1 : order[k - 1], order[k]);
  return s;
}

}  // namespace nanoplan::sequencing
