#include "precedence.hpp"

#include "resting_index.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace nanoplan::pipeline {
namespace {

std::shared_ptr<const ObjectPushes> object_pushes(size_t objects, const std::vector<Push>& pushes) {
  auto out = std::make_shared<ObjectPushes>();
  out->first.assign(objects, -1), out->next.assign(pushes.size(), -1);
  out->object_of.resize(pushes.size());
  std::vector<int> last(objects, -1);
  for (size_t i = 0; i < pushes.size(); ++i) {
    const int obj = pushes[i].object, at = static_cast<int>(i);
    out->object_of[i] = obj;
    int& tail = last[static_cast<size_t>(obj)];
    (tail < 0 ? out->first[static_cast<size_t>(obj)] : out->next[static_cast<size_t>(tail)]) = at;
    tail = at;
  }
  return out;
}

// Box `b` widened as near_box widens it: q is near `b` exactly when `inside(widened(b), q)`.
Box widened(const Box& b, double margin) {
  const double m = widened_margin(b, margin);
  return Box{{b.min.x - m, b.min.y - m}, {b.max.x + m, b.max.y + m}};
}

bool inside(const Box& w, const Point& q) {
  return q.x >= w.min.x && q.x <= w.max.x && q.y >= w.min.y && q.y <= w.max.y;
}

}  // namespace

PrecedenceBuilder::PrecedenceBuilder(const Context& ctx)
    : ctx_(ctx), max_i_(max_interference_distance(ctx.scene())) {}

std::vector<Rest> PrecedenceBuilder::rests(const std::vector<Push>& pushes) const {
  const Scene& s = ctx_.scene();
  // Each object's pushes in push order, bucketed by object in one array (the cycle resolver
  // asks for every trial; a vector per object was 10,000 allocations each time).
  std::vector<int> first(s.objects.size() + 1, 0), seq(pushes.size());
  for (const Push& p : pushes) ++first[static_cast<size_t>(p.object) + 1];
  for (size_t k = 0; k < s.objects.size(); ++k) first[k + 1] += first[k];
  std::vector<int> next(first.begin(), first.end() - 1);
  for (size_t i = 0; i < pushes.size(); ++i)
    seq[static_cast<size_t>(next[static_cast<size_t>(pushes[i].object)]++)] = static_cast<int>(i);
  std::vector<Rest> out;
  out.reserve(s.objects.size() + pushes.size());
  for (size_t k = 0; k < s.objects.size(); ++k) {
    const int obj = static_cast<int>(k), a = first[k], b = first[k + 1];
    out.push_back(Rest{s.objects[k].at, obj, -1, a == b ? -1 : seq[static_cast<size_t>(a)]});
    for (int q = a; q < b; ++q) {
      const int i = seq[static_cast<size_t>(q)];
      out.push_back(Rest{pushes[static_cast<size_t>(i)].path.back(), obj, i,
                         q + 1 < b ? seq[static_cast<size_t>(q) + 1] : -1});
    }
  }
  return out;
}

// The arc (or conflict) that push i passing rest r too closely implies, if any.
void PrecedenceBuilder::relate(const std::vector<Push>& pushes, int i, const Rest& r, PushGraph& g,
                               std::vector<char>& conflict) const {
  const Push& p = pushes[i];
  if (r.object == p.object || !geometry::disturbs(r.at, p.path, interference(p.object, r.object)))
    return;
  if (r.after < 0 && r.before < 0)
    conflict[i] = 1;  // never moves
  else if (r.after < 0)
    g.pg.arcs.push_back({r.before, i});  // wait until it leaves
  else if (r.before < 0)
    g.pg.arcs.push_back({i, r.after});  // before it arrives
  else
    g.pg.arcs.push_back({r.before, i});  // after it leaves its buffer spot
}

PushGraph PrecedenceBuilder::build(const std::vector<Push>& pushes) const {
  PushGraph g;
  g.pg.nodes = static_cast<int>(pushes.size());
  const std::vector<Rest> rs = rests(pushes);
  PointIndex index;
  for (size_t r = 0; r < rs.size(); ++r) index.add(rs[r].at, static_cast<int>(r));
  index.finish();
  std::vector<char> conflict(pushes.size(), 0);
  Progress& progress = ctx_.progress();
  for (size_t i = 0; i < pushes.size(); ++i) {
    index.near_path(pushes[i].path, max_i_,
                    [&](int r) { relate(pushes, static_cast<int>(i), rs[r], g, conflict); });
    if (progress.wanted() && i % 256 == 255)
      progress.tick("precedence of " + std::to_string(i + 1) + " of " +
                    std::to_string(pushes.size()) + " pushes");
  }
  for (const Rest& r : rs)
    if (r.after >= 0 && r.before >= 0) g.pg.arcs.push_back({r.after, r.before});  // own order
  for (size_t i = 0; i < pushes.size(); ++i)
    if (conflict[i]) g.conflicts.push_back(static_cast<int>(i));
  g.by_object = object_pushes(ctx_.scene().objects.size(), pushes);
  g.reach.resize(pushes.size());
  for (size_t i = 0; i < pushes.size(); ++i)
    g.reach[i] = widened(bounding_box(pushes[i].path), max_i_);
  return g;
}

PushGraph PrecedenceBuilder::rebuild(const PushGraph& old, const std::vector<Push>& pushes,
                                     const std::vector<int>& changed) const {
  check_objects(old, pushes, "PrecedenceBuilder::rebuild");
  PushGraph g;
  g.pg.nodes = old.pg.nodes;
  g.by_object = old.by_object;
  g.reach = old.reach;
  std::vector<char> in_changed(pushes.size(), 0);
  for (int c : changed) {
    in_changed[static_cast<size_t>(c)] = 1;
    g.reach[static_cast<size_t>(c)] =
        widened(bounding_box(pushes[static_cast<size_t>(c)].path), max_i_);
  }
  g.pg.arcs.reserve(old.pg.arcs.size() + 64);
  for (auto arc : old.pg.arcs)
    if (!in_changed[arc.first] && !in_changed[arc.second]) g.pg.arcs.push_back(arc);
  std::vector<char> conflict(pushes.size(), 0);
  for (int c : old.conflicts)
    if (!in_changed[c]) conflict[c] = 1;
  for (int c : changed)
    for (const Rest& r : checked_rests_near(g, pushes, bounding_box(pushes[c].path), max_i_))
      relate(pushes, c, r, g, conflict);
  // Every resting place of the changed pushes' objects, in the order of rests(), against the
  // other pushes.
  std::vector<int> objects;
  for (int c : changed) objects.push_back(pushes[static_cast<size_t>(c)].object);
  std::sort(objects.begin(), objects.end());
  objects.erase(std::unique(objects.begin(), objects.end()), objects.end());
  const ObjectPushes& by = *g.by_object;
  const auto against_others = [&](const Rest& r) {
    if (r.after >= 0 && r.before >= 0) g.pg.arcs.push_back({r.after, r.before});
    for (size_t i = 0; i < pushes.size(); ++i)
      if (!in_changed[i] && inside(g.reach[i], r.at))
        relate(pushes, static_cast<int>(i), r, g, conflict);
  };
  const Scene& s = ctx_.scene();
  for (int obj : objects) {
    const int first = by.first[static_cast<size_t>(obj)];
    against_others(Rest{s.objects[static_cast<size_t>(obj)].at, obj, -1, first});
    for (int i = first; i >= 0; i = by.next[static_cast<size_t>(i)])
      against_others(Rest{pushes[static_cast<size_t>(i)].path.back(), obj, i,
                          by.next[static_cast<size_t>(i)]});
  }
  for (size_t i = 0; i < pushes.size(); ++i)
    if (conflict[i]) g.conflicts.push_back(static_cast<int>(i));
  return g;
}

std::vector<Rest> PrecedenceBuilder::rests_near(const PushGraph& g, const std::vector<Push>& pushes,
                                                const Box& b, double margin) const {
  check_objects(g, pushes, "PrecedenceBuilder::rests_near");
  return checked_rests_near(g, pushes, b, margin);
}

std::vector<Rest> PrecedenceBuilder::checked_rests_near(const PushGraph& g,
                                                        const std::vector<Push>& pushes,
                                                        const Box& b, double margin) const {
  const Scene& s = ctx_.scene();
  std::call_once(starts_built_, [this, &s] {
    for (size_t k = 0; k < s.objects.size(); ++k) starts_.add(s.objects[k].at, static_cast<int>(k));
    starts_.finish();
  });
  std::vector<std::pair<int, int>> near;  // (object, -1 for its start, else the push it ends)
  const Box w = widened(b, margin);
  for (size_t i = 0; i < pushes.size(); ++i)
    if (inside(w, pushes[i].path.back())) near.push_back({pushes[i].object, static_cast<int>(i)});
  starts_.near(b, margin, [&](int k) { near.push_back({k, -1}); });  // near() is near_box
  std::sort(near.begin(), near.end());
  const ObjectPushes& by = *g.by_object;
  std::vector<Rest> out;
  out.reserve(near.size());
  for (const auto& [obj, i] : near)
    out.push_back(i < 0 ? Rest{s.objects[static_cast<size_t>(obj)].at, obj, -1,
                               by.first[static_cast<size_t>(obj)]}
                        : Rest{pushes[static_cast<size_t>(i)].path.back(), obj, i,
                               by.next[static_cast<size_t>(i)]});
  return out;
}

void PrecedenceBuilder::check_objects(const PushGraph& g, const std::vector<Push>& pushes,
                                      const char* who) {
  const bool same = g.by_object && g.by_object->object_of.size() == pushes.size() &&
                    g.reach.size() == pushes.size() &&
                    std::equal(pushes.begin(), pushes.end(), g.by_object->object_of.begin(),
                               [](const Push& p, int obj) { return p.object == obj; });
  if (!same)
    throw std::invalid_argument(std::string(who) + ": the graph is not of these pushes' objects");
}

}  // namespace nanoplan::pipeline
