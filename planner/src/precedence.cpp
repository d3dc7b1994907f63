#include "precedence.hpp"

#include "resting_index.hpp"

#include <algorithm>

namespace nanoplan::pipeline {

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

PrecedenceBuilder::Listed PrecedenceBuilder::listed_rests(const std::vector<Push>& pushes) const {
  Listed out;
  const size_t objects = ctx_.scene().objects.size();
  if (objects <= kObjectsPerPushToSort * pushes.size()) {
    out.rests = rests(pushes);
    out.objects.resize(objects);
    for (size_t k = 0; k < objects; ++k) out.objects[k] = static_cast<int>(k);
    return out;
  }
  std::vector<std::pair<int, int>> by_object;  // (object, push), in push order per object
  by_object.reserve(pushes.size());
  for (size_t i = 0; i < pushes.size(); ++i) by_object.push_back({pushes[i].object, int(i)});
  std::sort(by_object.begin(), by_object.end());
  out.rests.reserve(2 * pushes.size());
  const Scene& s = ctx_.scene();
  for (size_t a = 0; a < by_object.size();) {
    const int obj = by_object[a].first;
    size_t b = a;
    while (b < by_object.size() && by_object[b].first == obj) ++b;
    out.objects.push_back(obj);
    out.rests.push_back(Rest{s.objects[static_cast<size_t>(obj)].at, obj, -1, by_object[a].second});
    for (size_t q = a; q < b; ++q) {
      const int i = by_object[q].second;
      out.rests.push_back(Rest{pushes[static_cast<size_t>(i)].path.back(), obj, i,
                               q + 1 < b ? by_object[q + 1].second : -1});
    }
    a = b;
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
  return g;
}

PushGraph PrecedenceBuilder::rebuild(const PushGraph& old, const std::vector<Push>& pushes,
                                     const std::vector<int>& changed) const {
  PushGraph g;
  g.pg.nodes = old.pg.nodes;
  std::vector<char> in_changed(pushes.size(), 0);
  for (int c : changed) in_changed[c] = 1;
  const auto object_changed = [&](int object) {
    return std::any_of(changed.begin(), changed.end(),
                       [&](int c) { return pushes[c].object == object; });
  };
  g.pg.arcs.reserve(old.pg.arcs.size() + 64);
  for (auto arc : old.pg.arcs)
    if (!in_changed[arc.first] && !in_changed[arc.second]) g.pg.arcs.push_back(arc);
  std::vector<char> conflict(pushes.size(), 0);
  for (int c : old.conflicts)
    if (!in_changed[c]) conflict[c] = 1;
  const Listed listed = listed_rests(pushes);
  for (int c : changed)
    for_each_rest_near(listed, bounding_box(pushes[c].path), max_i_,
                       [&](const Rest& r) { relate(pushes, c, r, g, conflict); });
  std::vector<Box> boxes(pushes.size());
  for (size_t i = 0; i < pushes.size(); ++i) boxes[i] = bounding_box(pushes[i].path);
  for (const Rest& r : listed.rests) {  // the changed pushes' objects are listed
    if (!object_changed(r.object)) continue;
    if (r.after >= 0 && r.before >= 0) g.pg.arcs.push_back({r.after, r.before});
    for (size_t i = 0; i < pushes.size(); ++i)
      if (!in_changed[i] && near_box(boxes[i], r.at, max_i_))
        relate(pushes, static_cast<int>(i), r, g, conflict);
  }
  for (size_t i = 0; i < pushes.size(); ++i)
    if (conflict[i]) g.conflicts.push_back(static_cast<int>(i));
  return g;
}

std::vector<int> PrecedenceBuilder::still_near(const std::vector<int>& listed, const Box& b,
                                               double margin) const {
  if (listed.size() == ctx_.scene().objects.size()) return {};
  std::call_once(starts_built_, [this] {
    const Scene& s = ctx_.scene();
    for (size_t k = 0; k < s.objects.size(); ++k) starts_.add(s.objects[k].at, static_cast<int>(k));
    starts_.finish();
  });
  std::vector<int> still;
  starts_.near(b, margin, [&](int k) {  // near() is near_box
    if (!std::binary_search(listed.begin(), listed.end(), k)) still.push_back(k);
  });
  std::sort(still.begin(), still.end());
  return still;
}

Rest PrecedenceBuilder::still_rest(int object) const {
  return Rest{ctx_.scene().objects[static_cast<size_t>(object)].at, object, -1, -1};
}

}  // namespace nanoplan::pipeline
