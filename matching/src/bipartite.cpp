// The lazily tested bipartite graph over the warm Hungarian solver, dense (a cost per pair) or
// sparse (candidate edges and a certificate, sparse_graph.cpp). Rows of the solver are
// destinations, columns objects; every change of an edge's cost reaches the solver, which then
// re-searches only the row that lost its edge.
#include "sparse_graph.hpp"

#include <nanoplan/matching/bipartite.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace nanoplan::matching {

BipartiteGraph::BipartiteGraph(int objects, int destinations, const LowerBound& bound,
                               AssignmentMode mode)
    : objects_(objects), destinations_(destinations), mode_(mode), has_bound_(bool(bound)) {
  if (objects < 0 || destinations < 0)
    throw std::invalid_argument("BipartiteGraph: negative number of objects or destinations");
  tested_.resize(static_cast<std::size_t>(destinations));
  costs_.rows = static_cast<std::size_t>(destinations);
  costs_.cols = static_cast<std::size_t>(objects);
  costs_.cost.assign(costs_.rows * costs_.cols, kForbidden);
  if (!bound) return;
  for (int d = 0; d < destinations; ++d)
    for (int o = 0; o < objects; ++o) costs_.at(d, o) = bound(o, d);
}

BipartiteGraph::BipartiteGraph(int objects, int destinations, const LowerBound& bound,
                               AssignmentMode mode, Layout layout)
    : objects_(objects), destinations_(destinations), mode_(mode), has_bound_(bool(bound)) {
  if (!bound) throw std::invalid_argument("BipartiteGraph: a sparse graph needs a lower bound");
  if (mode != AssignmentMode::Maximum || !SparseGraph::usable(objects, destinations, layout)) {
    *this = BipartiteGraph(objects, destinations, bound, mode);  // the dense form
    return;
  }
  tested_.resize(static_cast<std::size_t>(destinations));
  sparse_ = std::make_unique<SparseGraph>(objects, destinations, bound, std::move(layout));
}

BipartiteGraph::~BipartiteGraph() = default;
BipartiteGraph::BipartiteGraph(BipartiteGraph&&) noexcept = default;
BipartiteGraph& BipartiteGraph::operator=(BipartiteGraph&&) noexcept = default;

BipartiteGraph BipartiteGraph::direct(int objects, int destinations,
                                      const std::function<bool(int, int)>& is_safe,
                                      const std::function<double(int, int)>& cost,
                                      AssignmentMode mode) {
  BipartiteGraph g(objects, destinations, {}, mode);
  for (int d = 0; d < destinations; ++d)
    for (int o = 0; o < objects; ++o)
      if (is_safe(o, d))
        g.open(Edge{o, d, cost(o, d), -1});
      else
        g.forbid(o, d);
  return g;
}

void BipartiteGraph::check(int object, int destination) const {
  if (object < 0 || object >= objects_ || destination < 0 || destination >= destinations_)
    throw std::out_of_range("BipartiteGraph: edge (" + std::to_string(object) + ", " +
                            std::to_string(destination) + ") out of range");
}

const BipartiteGraph::Slot* BipartiteGraph::slot(int object, int destination) const {
  check(object, destination);
  const auto& row = tested_[static_cast<std::size_t>(destination)];
  auto it = std::lower_bound(row.begin(), row.end(), object,
                             [](const Slot& s, int o) { return s.object < o; });
  return it != row.end() && it->object == object ? &*it : nullptr;
}

BipartiteGraph::Slot& BipartiteGraph::slot_for(int object, int destination) {
  check(object, destination);
  auto& row = tested_[static_cast<std::size_t>(destination)];
  auto it = std::lower_bound(row.begin(), row.end(), object,
                             [](const Slot& s, int o) { return s.object < o; });
  if (it == row.end() || it->object != object)
    it = row.insert(it, Slot{object, EdgeState::Untested, false, cost(object, destination), -1});
  return *it;
}

EdgeState BipartiteGraph::state(int object, int destination) const {
  const Slot* s = slot(object, destination);
  return s ? s->state : EdgeState::Untested;
}

double BipartiteGraph::cost(int object, int destination) const {
  check(object, destination);
  if (sparse_) {
    const Slot* s = slot(object, destination);
    return s ? s->cost : sparse_->bound(object, destination);
  }
  return solver_
             ? solver_->cost(static_cast<std::size_t>(destination),
                             static_cast<std::size_t>(object))
             : costs_.at(static_cast<std::size_t>(destination), static_cast<std::size_t>(object));
}

std::optional<Edge> BipartiteGraph::find(int object, int destination) const {
  const Slot* s = slot(object, destination);
  if (!s || s->state != EdgeState::Open) return std::nullopt;
  return Edge{object, destination, s->cost, s->path};
}

bool BipartiteGraph::banned(int object, int destination) const {
  const Slot* s = slot(object, destination);
  return s && s->banned;
}

bool BipartiteGraph::has_candidates(int destination) const {
  if (destination < 0 || destination >= destinations_)
    throw std::out_of_range("BipartiteGraph: destination " + std::to_string(destination) +
                            " out of range");
  const auto& row = tested_[static_cast<std::size_t>(destination)];
  if (has_bound_ && row.size() < static_cast<std::size_t>(objects_)) return true;
  for (const Slot& s : row)
    if (s.state == EdgeState::Open || (has_bound_ && s.state == EdgeState::Untested)) return true;
  return false;
}

std::function<void(int, std::vector<int>&)> BipartiteGraph::tested_of() const {
  return [this](int destination, std::vector<int>& out) {
    for (const Slot& s : tested_[static_cast<std::size_t>(destination)])
      if (s.state != EdgeState::Untested) out.push_back(s.object);
  };
}

void BipartiteGraph::for_each_untested(int destination,
                                       const std::function<void(int, double)>& f) const {
  const auto& row = tested_[static_cast<std::size_t>(destination)];
  std::size_t k = 0;
  for (int o = 0; o < objects_; ++o) {
    while (k < row.size() && row[k].object < o) ++k;
    if (k < row.size() && row[k].object == o && row[k].state != EdgeState::Untested) continue;
    f(o, cost(o, destination));
  }
}

std::vector<int> BipartiteGraph::cheapest_untested(int destination, std::size_t k,
                                                   const Assignment* duals) const {
  std::vector<std::pair<double, int>> keyed;
  auto add = [&](int object, double cost) {
    keyed.push_back({duals ? cost - duals->row_potential[static_cast<std::size_t>(destination)] -
                                 duals->col_potential[static_cast<std::size_t>(object)]
                           : cost,
                     object});
  };
  if (sparse_) {
    sparse_->solver().for_each_edge(static_cast<std::size_t>(destination),
                                    [&](std::size_t c, double cost) {
                                      const int o = static_cast<int>(c);
                                      if (state(o, destination) == EdgeState::Untested)
                                        add(o, cost);
                                    });
  } else {
    for_each_untested(destination, add);
  }
  const std::size_t keep = std::min(keyed.size(), k);
  std::partial_sort(keyed.begin(), keyed.begin() + static_cast<std::ptrdiff_t>(keep), keyed.end());
  std::vector<int> out(keep);
  for (std::size_t q = 0; q < keep; ++q) out[q] = keyed[q].second;
  return out;
}

void BipartiteGraph::extend_candidates(int destination, std::size_t count) {
  if (!sparse_) return;
  check(0, destination);
  // Past the tested pairs too: those nearest objects may be tested already.
  const std::size_t tested = tested_[static_cast<std::size_t>(destination)].size();
  sparse_->extend_candidates(destination, count + tested,
                             [this](int o, int d) { return state(o, d) == EdgeState::Untested; });
}

Assignment BipartiteGraph::solve_over_candidates() {
  if (!sparse_) return solve();
  solved_ = true;
  return sparse_->solver().solve();
}

CertificateStats BipartiteGraph::certificate_stats() const {
  return sparse_ ? sparse_->stats() : CertificateStats{};
}

void BipartiteGraph::set_cost(int object, int destination, double value) {
  if (sparse_)
    sparse_->solver().set_cost(static_cast<std::size_t>(destination),
                               static_cast<std::size_t>(object), value);
  else if (solver_)
    solver_->set_cost(static_cast<std::size_t>(destination), static_cast<std::size_t>(object),
                      value);
  else
    costs_.at(static_cast<std::size_t>(destination), static_cast<std::size_t>(object)) = value;
}

void BipartiteGraph::confirm(int object, int destination) {
  Slot& s = slot_for(object, destination);
  s.state = EdgeState::Open;
  if (sparse_) set_cost(object, destination, s.cost);  // a tested edge must be a candidate
}

bool BipartiteGraph::open(const Edge& e) {
  Slot& s = slot_for(e.object, e.destination);
  if (s.banned) return false;
  s.state = EdgeState::Open, s.cost = e.cost, s.path = e.path;
  set_cost(e.object, e.destination, e.cost);
  return true;
}

void BipartiteGraph::forbid(int object, int destination) {
  Slot& s = slot_for(object, destination);
  s.state = EdgeState::Forbidden, s.cost = kForbidden;
  set_cost(object, destination, kForbidden);
}

void BipartiteGraph::merge_slots(int destination, std::vector<Slot> fresh) {
  auto& row = tested_[static_cast<std::size_t>(destination)];
  const auto by_object = [](const Slot& a, const Slot& b) { return a.object < b.object; };
  std::sort(fresh.begin(), fresh.end(), by_object);
  const std::size_t old_size = row.size();
  row.insert(row.end(), fresh.begin(), fresh.end());
  std::inplace_merge(row.begin(), row.begin() + static_cast<std::ptrdiff_t>(old_size), row.end(),
                     by_object);
}

void BipartiteGraph::set_row_costs(int destination,
                                   const std::vector<std::pair<int, double>>& costs) {
  if (sparse_) {
    sparse_->solver().set_costs(static_cast<std::size_t>(destination), costs);
    return;
  }
  for (const auto& [object, value] : costs) set_cost(object, destination, value);
}

void BipartiteGraph::record_tests(int destination,
                                  const std::vector<std::pair<int, bool>>& tested) {
  // As slot_for(o, d).state = Open (at its bound) or forbid(o, d) pair by pair, with the new
  // slots merged into the row at once and the solver's costs set in one pass: the certificate
  // forbids up to thousands a row in cups, and each insertion would shift half the row.
  std::vector<Slot> fresh;
  std::vector<std::pair<int, double>> forbidden;
  for (const auto& [object, open] : tested) {
    if (const Slot* existing = slot(object, destination)) {
      Slot& s = *const_cast<Slot*>(existing);
      if (open) {
        s.state = EdgeState::Open;
      } else {
        s.state = EdgeState::Forbidden, s.cost = kForbidden;
        forbidden.emplace_back(object, kForbidden);
      }
      continue;
    }
    fresh.push_back(Slot{object, open ? EdgeState::Open : EdgeState::Forbidden, false,
                         open ? cost(object, destination) : kForbidden, -1});
    if (!open) forbidden.emplace_back(object, kForbidden);  // the solver may hold it
  }
  set_row_costs(destination, forbidden);
  merge_slots(destination, std::move(fresh));
}

void BipartiteGraph::open_row(int destination, const std::vector<Edge>& open,
                              const std::vector<int>& forbidden) {
  for (const Edge& e : open) {
    check(e.object, destination);
    if (e.destination != destination)
      throw std::invalid_argument("BipartiteGraph::open_row: an edge of another destination");
  }
  for (int object : forbidden) check(object, destination);
  // Each object's slot in the row, found by one walk along the row in object order (a FindPaths
  // row opens every object: three searches of the row per edge were a twentieth of the
  // corridor's time): `at[k]` for open[k], then for forbidden[k - open.size()]; -1 when none.
  std::vector<std::pair<int, std::size_t>> order;  // (object, k)
  order.reserve(open.size() + forbidden.size());
  for (std::size_t k = 0; k < open.size(); ++k) order.emplace_back(open[k].object, k);
  for (std::size_t k = 0; k < forbidden.size(); ++k)
    order.emplace_back(forbidden[k], open.size() + k);
  std::sort(order.begin(), order.end());
  const auto& row = tested_[static_cast<std::size_t>(destination)];
  std::vector<std::ptrdiff_t> at(order.size(), -1);
  auto next = row.begin();
  for (std::size_t q = 0; q < order.size(); ++q) {
    if (q > 0 && order[q].first == order[q - 1].first)
      throw std::invalid_argument("BipartiteGraph::open_row: an object twice");
    next = std::lower_bound(next, row.end(), order[q].first,
                            [](const Slot& s, int o) { return s.object < o; });
    if (next != row.end() && next->object == order[q].first)
      at[order[q].second] = next - row.begin();
  }
  const auto slot_at = [&](std::size_t k) {
    return at[k] < 0 ? nullptr : &tested_[static_cast<std::size_t>(destination)][at[k]];
  };
  std::vector<std::pair<int, double>> costs;
  for (std::size_t k = 0; k < open.size(); ++k)
    if (!(slot_at(k) && slot_at(k)->banned)) costs.emplace_back(open[k].object, open[k].cost);
  for (int object : forbidden) costs.emplace_back(object, kForbidden);
  set_row_costs(destination, costs);
  std::vector<Slot> fresh;
  for (std::size_t k = 0; k < open.size(); ++k) {
    const Edge& e = open[k];
    if (Slot* s = slot_at(k)) {
      if (!s->banned) s->state = EdgeState::Open, s->cost = e.cost, s->path = e.path;
    } else {
      fresh.push_back(Slot{e.object, EdgeState::Open, false, e.cost, e.path});
    }
  }
  for (std::size_t k = 0; k < forbidden.size(); ++k) {
    if (Slot* s = slot_at(open.size() + k))
      s->state = EdgeState::Forbidden, s->cost = kForbidden;
    else
      fresh.push_back(Slot{forbidden[k], EdgeState::Forbidden, false, kForbidden, -1});
  }
  merge_slots(destination, std::move(fresh));
}

void BipartiteGraph::ban(int object, int destination) {
  forbid(object, destination);
  slot_for(object, destination).banned = true;
}

void BipartiteGraph::extend(const std::vector<Edge>& edges) {
  for (const Edge& e : edges) {
    const auto known = find(e.object, e.destination);
    if (!known || e.cost < known->cost) open(e);
  }
}

Assignment BipartiteGraph::solve() {
  if (mode_ == AssignmentMode::Full && destinations_ > objects_) {
    Assignment none;  // fewer objects than destinations: no full assignment exists
    none.status = AssignmentStatus::Infeasible;
    none.col_of_row.assign(static_cast<std::size_t>(destinations_), -1);
    none.row_of_col.assign(static_cast<std::size_t>(objects_), -1);
    none.row_potential.assign(none.col_of_row.size(), 0);
    none.col_potential.assign(none.row_of_col.size(), 0);
    return none;
  }
  solved_ = true;
  if (sparse_) return sparse_->solve(tested_of());
  if (!solver_) solver_.emplace(std::move(costs_), mode_);
  return solver_->solve();
}

Assignment BipartiteGraph::solve(const std::function<bool(int, int)>& is_open,
                                 const HiddenFrom& hidden) {
  if (!sparse_ || !is_open) return solve();
  solved_ = true;
  const auto record = [this](int d, const std::vector<std::pair<int, bool>>& tested) {
    record_tests(d, tested);
  };
  return sparse_->solve(tested_of(), is_open, record, hidden);
}

std::vector<Match> BipartiteGraph::assign(AssignmentStatus* status) {
  Assignment a = solve();
  if (status) *status = a.status;
  std::vector<Match> out;
  if (a.status != AssignmentStatus::Ok) return out;
  for (int d = 0; d < destinations_; ++d) {
    const int o = a.col_of_row[static_cast<std::size_t>(d)];
    if (o < 0) continue;
    const Slot* s = slot(o, d);
    out.push_back(Match{o, d, cost(o, d), s ? s->path : -1});
  }
  return out;
}

}  // namespace nanoplan::matching
