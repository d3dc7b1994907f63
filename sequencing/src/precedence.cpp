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

// The strongly connected components of more than one node (each sorted) among the nodes
// `keep` accepts, searched from `roots` in their order (Tarjan, iterative), appended to `out`.
// `arcs_of(v)` gives v's successors as a (begin, end) pair of pointers.
template <class ArcsOf, class Keep>
void cyclic_sccs(std::size_t nodes, const std::vector<int>& roots, ArcsOf arcs_of, Keep keep,
                 std::vector<std::vector<int>>& out) {
  std::vector<int> index(nodes, -1), low(nodes, 0), stack;
  std::vector<char> on_stack(nodes, 0);
  std::vector<std::pair<int, const int*>> call;  // (node, its next successor)
  int counter = 0;
  for (const int root : roots) {
    if (index[root] >= 0) continue;
    call.assign(1, {root, arcs_of(root).first});
    index[root] = low[root] = counter++;
    stack.push_back(root), on_stack[root] = 1;
    while (!call.empty()) {
      auto& [v, it] = call.back();
      if (it != arcs_of(v).second) {
        const int w = *it++;
        if (!keep(w)) continue;
        if (index[w] < 0) {
          index[w] = low[w] = counter++;
          stack.push_back(w), on_stack[w] = 1;
          call.push_back({w, arcs_of(w).first});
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
}

// Greedy: remove the node with the most (in x out) arcs among those still on a cycle (the
// first in the order of cyclic_components: components by their least node, nodes increasing),
// repeat. Degrees count every arc among the component's nodes not yet removed, as given
// (repeated arcs and loops too). Removing a node splits only its own strongly connected
// component, so only that one is searched again: a search of the whole graph after each
// removal was most of the sequencing of a plan whose 5,000 pushes all lie on cycles.
std::vector<int> greedy_feedback_vertex_set(const PrecedenceGraph& g,
                                            const std::vector<int>& component) {
  std::vector<int> nodes = component;  // local index order = node order
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  const int n = static_cast<int>(nodes.size());
  std::vector<int> local(static_cast<std::size_t>(g.nodes), -1);
  for (int i = 0; i < n; ++i) local[static_cast<std::size_t>(nodes[i])] = i;
  std::vector<std::vector<int>> succ(n), pred(n);  // every arc as given
  std::vector<long> in(n, 0), out(n, 0);
  for (auto [a, b] : g.arcs) {
    const int la = local[static_cast<std::size_t>(a)], lb = local[static_cast<std::size_t>(b)];
    if (la < 0 || lb < 0) continue;
    succ[la].push_back(lb), pred[lb].push_back(la);
    ++out[la], ++in[lb];
  }
  std::vector<int> mark(n, -1), all(n);  // mark: the piece a node is searched in, -1 gone
  for (int i = 0; i < n; ++i) all[i] = i, mark[i] = 0;
  std::vector<std::vector<int>> comps;
  const auto arcs_of = [&](int v) {
    return std::pair{succ[v].data(), succ[v].data() + succ[v].size()};
  };
  int stamp = 0;  // the piece searched: the nodes marked with it
  cyclic_sccs(
      succ.size(), all, arcs_of, [&](int w) { return mark[w] == stamp; }, comps);
  std::vector<int> removed;
  while (!comps.empty()) {
    std::size_t best_comp = 0;
    int best = -1;
    long best_score = -1;
    for (std::size_t c = 0; c < comps.size(); ++c)
      for (int v : comps[c])
        if (in[v] * out[v] > best_score) best_score = in[v] * out[v], best = v, best_comp = c;
    removed.push_back(nodes[best]);
    mark[best] = -1;
    for (int w : succ[best]) --in[w];
    for (int w : pred[best]) --out[w];
    std::vector<int> rest;
    for (int v : comps[best_comp])
      if (v != best) rest.push_back(v);
    ++stamp;
    for (int v : rest) mark[v] = stamp;
    comps.erase(comps.begin() + static_cast<std::ptrdiff_t>(best_comp));
    cyclic_sccs(
        succ.size(), rest, arcs_of, [&](int w) { return mark[w] == stamp; }, comps);
    std::sort(comps.begin(), comps.end());  // disjoint: by their least node
  }
  std::sort(removed.begin(), removed.end());
  return removed;
}

}  // namespace

OrderResult order_nearest_next(const PrecedenceGraph& g, const TravelCost& travel,
                               const std::vector<int>& rank, bool has_start) {
  check_ranks(rank, g.nodes);
  ScannedReady ready{travel, rank, has_start, {}};
  return topological_walk(g, ready);
}

std::vector<std::vector<int>> cyclic_components(const PrecedenceGraph& g) {
  const Successors succ = successors(g, false);  // components do not depend on the order
  std::vector<int> roots(static_cast<std::size_t>(g.nodes));
  for (int v = 0; v < g.nodes; ++v) roots[static_cast<std::size_t>(v)] = v;
  std::vector<std::vector<int>> out;
  cyclic_sccs(
      static_cast<std::size_t>(g.nodes), roots,
      [&](int v) {
        return std::pair{succ.begin(v), succ.end(v)};
      },
      [](int) { return true; }, out);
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
  return greedy_feedback_vertex_set(g, component);
}

double order_travel(const std::vector<int>& order, const TravelCost& travel, bool has_start) {
  double s = 0;
  for (size_t k = 0; k < order.size(); ++k)
    if (k > 0 || has_start) s += travel(k == 0 ? -1 : order[k - 1], order[k]);
  return s;
}

}  // namespace nanoplan::sequencing
