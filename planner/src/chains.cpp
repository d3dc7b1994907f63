#include "chains.hpp"

#include "reroute.hpp"

#include <nanoplan/model/measure.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <tuple>
#include <unordered_map>

namespace nanoplan::pipeline {
namespace {

// Points with ids in square cells, kept up to date as objects move: "which lie near this box"
// and "the nearest few". A candidate filter in doubles; callers decide exactly.
class CellGrid {
 public:
  CellGrid(const Box& bounds, double cell) : min_(bounds.min) {
    const double extent = std::max(bounds.max.x - bounds.min.x, bounds.max.y - bounds.min.y);
    cell_ = std::max(cell, extent / (kMaxCells - 1));
    if (!(cell_ > 0) || !std::isfinite(cell_))
      cell_ = std::isfinite(extent) && extent > 0 ? extent : 1;
    nx_ = column(bounds.max.x) + 1, ny_ = row(bounds.max.y) + 1;
    cells_.resize(static_cast<size_t>(nx_) * ny_);
  }
  void insert(int id, const Point& p) {
    cells_[index(p)].push_back(id);
    slot_[id] = members_.size(), members_.push_back(id);
  }
  void erase(int id, const Point& p) {
    std::vector<int>& c = cells_[index(p)];
    c.erase(std::find(c.begin(), c.end(), id));
    const size_t at = slot_.at(id);
    slot_[members_.back()] = at, members_[at] = members_.back();
    members_.pop_back(), slot_.erase(id);
  }
  bool empty() const { return members_.empty(); }
  /// Calls f(id) for every point within the widened `margin` of box `b` (and some farther).
  template <class F>
  void near(const Box& b, double margin, F&& f) const {
    const double m = widened_margin(b, margin);
    const int x1 = column(b.max.x + m), y1 = row(b.max.y + m);
    for (int y = row(b.min.y - m); y <= y1; ++y)
      for (int x = column(b.min.x - m); x <= x1; ++x)
        for (int id : cells_[static_cast<size_t>(y) * nx_ + x]) f(id);
  }
  /// The `k` ids nearest `p` by `distance2(id)` (ties by id), fewer if the grid holds fewer.
  /// Rings of cells outwards; every point, when they would visit more cells than there are.
  template <class D>
  std::vector<int> nearest(const Point& p, size_t k, D&& distance2) const {
    std::vector<std::pair<double, int>> found;
    const int cx = column(p.x), cy = row(p.y);
    size_t visited = 0;
    for (int r = 0; r <= std::max(nx_, ny_); ++r) {
      if (members_.size() <= 4 * k || visited > 2 * members_.size()) {
        found.clear();
        for (int id : members_) found.push_back({distance2(id), id});
        break;
      }
      for (int y = std::max(0, cy - r); y <= std::min(ny_ - 1, cy + r); ++y)
        for (int x = std::max(0, cx - r); x <= std::min(nx_ - 1, cx + r); ++x) {
          if (std::abs(x - cx) != r && std::abs(y - cy) != r) continue;  // inside: done before
          ++visited;
          for (int id : cells_[static_cast<size_t>(y) * nx_ + x])
            found.push_back({distance2(id), id});
        }
      // Every point not yet seen lies at least r cells away.
      if (found.size() >= k) {
        std::nth_element(found.begin(), found.begin() + (k - 1), found.end());
        const double reach = r * cell_;
        if (found[k - 1].first <= reach * reach) break;
      }
    }
    std::sort(found.begin(), found.end());
    if (found.size() > k) found.resize(k);
    std::vector<int> out;
    for (const auto& f : found) out.push_back(f.second);
    return out;
  }

 private:
  static constexpr int kMaxCells = 2048;  // per side
  int cell_of(double offset, int n) const {
    const double v = std::floor(offset / cell_);
    if (!(v > 0)) return 0;
    return v >= n - 1 ? n - 1 : static_cast<int>(v);
  }
  int column(double x) const { return cell_of(x - min_.x, nx_ ? nx_ : kMaxCells); }
  int row(double y) const { return cell_of(y - min_.y, ny_ ? ny_ : kMaxCells); }
  size_t index(const Point& p) const { return static_cast<size_t>(row(p.y)) * nx_ + column(p.x); }

  Point min_;
  double cell_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;
  std::vector<int> members_;              // every id held, in no order
  std::unordered_map<int, size_t> slot_;  // id -> its place in members_
};

// A chain's cost, compared lexicographically: pushes of objects that started on a destination of
// their type (the rule above the cost: they stay unless needed), then pushes, then their cost.
struct Key {
  long robbed = 0;  // 1: the chain ends by emptying a destination of a lower priority level
  long in_place = 0, pushes = 0;
  double cost = 0;
  bool operator>(const Key& o) const {
    if (robbed != o.robbed) return robbed > o.robbed;
    if (in_place != o.in_place) return in_place > o.in_place;
    return pushes != o.pushes ? pushes > o.pushes : cost > o.cost;
  }
};

// A search entry: destination `node` reached at `key`; with `source` >= 0 (an index into the
// search's free objects and their paths) the free object that fills it, which ends the chain;
// with kRob the chain ends there, `node` left empty (it is of a lower priority level).
constexpr int kRob = -2;
struct Entry {
  Key key;
  int node = -1, source = -1;
  bool operator>(const Entry& o) const {
    if (key > o.key || o.key > key) return key > o.key;
    return node != o.node ? node > o.node : source > o.source;
  }
};

constexpr size_t kFreeCandidates = 12;    // nearest free objects tried per chain node
constexpr size_t kDestinationLinks = 8;   // nearest destinations a chain may step from
constexpr long kMaxNodes = 4096;          // chain nodes one search may settle
constexpr long kSettlesPerFill = 200000;  // and all the searches of one fill
constexpr size_t kMaxPasses = 8;          // passes over the holes
// Each detour builds a C-space of the resting objects as discs (milliseconds in a dense scene):
// a few per search, and a budget for the whole fill.
constexpr int kDetoursPerSearch = 4;
constexpr int kDetoursPerFill = 64;
constexpr size_t kMaxDetourDiscs = 400;

class Filler {
 public:
  Filler(Context& ctx, const Eligibility& e, bool move_placed)
      : ctx_(ctx),
        s_(ctx.scene()),
        e_(e),
        move_placed_(move_placed),
        max_i_(max_interference_distance(s_)) {
    Box all = empty_box();
    for (const Object& o : s_.objects) grow(all, o.at), at_.push_back(o.at);
    for (const Destination& d : s_.destinations) grow(all, d.at);
    const double area = (all.max.x - all.min.x) * (all.max.y - all.min.y);
    const double spacing = std::sqrt(area / double(s_.objects.size() + s_.destinations.size() + 1));
    const double cell = std::max(max_i_, std::isfinite(spacing) ? spacing : 0.0);
    resting_.emplace(all, cell);
    bounds_ = s_.workspace ? *s_.workspace : all;
    holder_.assign(s_.destinations.size(), -1), filling_.assign(s_.objects.size(), -1);
    started_in_place_.assign(s_.objects.size(), 0);
    for (size_t d = 0; d < e.placed.size(); ++d)
      if (e.placed[d] >= 0) holder_[d] = e.placed[d], filling_[e.placed[d]] = int(d);
    for (size_t i = 0; i < s_.objects.size(); ++i) {
      resting_->insert(int(i), at_[i]);
      started_in_place_[i] = filling_[i] >= 0;
      const int t = type_index(s_.objects[i].type);
      if (free_.size() <= size_t(t)) free_.resize(t + 1, CellGrid(all, cell));
      if (!e.stuck[i] && filling_[i] < 0) free_[t].insert(int(i), at_[i]);
    }
    link_destinations(all, cell);
    lowest_level_.assign(free_.size(), std::numeric_limits<long>::max());
    for (size_t d = 0; d < s_.destinations.size(); ++d) {
      const auto t = types_.find(s_.destinations[d].type);
      if (open(int(d)) && t != types_.end())
        lowest_level_[t->second] = std::min(lowest_level_[t->second], s_.destinations[d].priority);
    }
  }

  // Open destinations that no object holds.
  long empty_destinations() const { return static_cast<long>(holes_in_order().size()); }

  /// Runs pushes already planned (valid in their order) on the state.
  void replay(const std::vector<Push>& done) {
    for (const Push& p : done) move(p.object, p.path.back(), p.destination);
  }

  // Passes over the holes while the last one filled some (at most kMaxPasses): a chain moves
  // objects, which may open the way to a hole an earlier search of the pass found closed.
  ChainFill run() {
    ChainFill out;
    out.reason.assign(s_.destinations.size(), std::nullopt);
    std::vector<int> holes = holes_in_order();
    for (size_t pass = 0, filled = 1; filled > 0 && !holes.empty() && pass < kMaxPasses; ++pass) {
      filled = 0;
      for (size_t n = 0; n < holes.size(); ++n) {
        const int h = holes[n];
        ++out.searches;
        out.reason[h].reset();
        std::optional<std::vector<Push>> pushes = attempt(h, out.reason[h]);
        if (pushes) {
          ++filled;
          for (Push& p : *pushes) {
            out.buffer_moves += p.destination < 0;
            out.pushes.push_back(std::move(p));
          }
        }
        ctx_.progress().tick("pass " + std::to_string(pass + 1) + ": " + std::to_string(n + 1) +
                             " of " + std::to_string(holes.size()) +
                             " empty destinations searched, " + std::to_string(out.pushes.size()) +
                             " pushes");
      }
      holes = holes_in_order();  // a chain that empties a lower level makes a hole there
    }
    out.chain_pushes = off_destination_;
    return out;
  }

 private:
  int type_index(const std::string& type) {
    return types_.emplace(type, int(types_.size())).first->second;
  }
  const Point& place(int d) const { return s_.destinations[d].at; }
  bool open(int d) const { return !e_.ruled_out[d]; }

  // Per open destination, its nearest open destinations of the same type: where a chain may
  // take an object from.
  void link_destinations(const Box& all, double cell) {
    destinations_.emplace(all, cell);
    CellGrid& grid = *destinations_;
    for (size_t d = 0; d < s_.destinations.size(); ++d)
      if (open(int(d))) grid.insert(int(d), place(int(d)));
    links_.resize(s_.destinations.size());
    for (size_t d = 0; d < s_.destinations.size(); ++d) {
      if (!open(int(d))) continue;
      const Point& p = place(int(d));
      const auto near = grid.nearest(p, kDestinationLinks + 1, [&](int x) {
        const double dx = place(x).x - p.x, dy = place(x).y - p.y;
        return dx * dx + dy * dy;
      });
      for (int x : near)
        if (x != int(d) && s_.destinations[x].type == s_.destinations[d].type)
          links_[d].push_back(x);
    }
  }

  // The open destinations no object rests on, the highest priority first, then those nearest
  // their type's pattern centre: filled from the inside out, a chain into the middle still finds
  // gaps at the rim.
  std::vector<int> holes_in_order() const {
    std::map<std::string, std::pair<Point, int>> centre;  // sum of places and count, per type
    for (size_t d = 0; d < s_.destinations.size(); ++d) {
      if (!open(int(d))) continue;
      auto& c = centre[s_.destinations[d].type];
      c.first.x += place(int(d)).x, c.first.y += place(int(d)).y, ++c.second;
    }
    std::vector<std::tuple<long, double, int>> order;  // highest priority first, then centre
    for (size_t d = 0; d < s_.destinations.size(); ++d) {
      if (!open(int(d)) || holder_[d] >= 0) continue;
      const auto& c = centre.at(s_.destinations[d].type);
      const double dx = place(int(d)).x - c.first.x / c.second,
                   dy = place(int(d)).y - c.first.y / c.second;
      order.push_back({-s_.destinations[d].priority, dx * dx + dy * dy, int(d)});
    }
    std::sort(order.begin(), order.end());
    std::vector<int> out;
    for (const auto& o : order) out.push_back(std::get<2>(o));
    return out;
  }

  // Exactly: may object `pushed` follow `path` (from where it rests) now, the object `vacated`
  // (-1: none) having left first, and with destination `hole` (-1: none) filled by an object of
  // the pushed one's type? Resting objects (the contract's rule 3), then obstacles.
  bool clear(int pushed, const Polyline& path, int vacated, int hole) {
    if (path.front() == path.back()) return false;
    bool hit = false;
    resting_->near(bounding_box(path), max_i_, [&](int u) {
      if (!hit && u != pushed && u != vacated)
        hit = geometry::disturbs(at_[u], path, ctx_.interference(pushed, u));
    });
    if (hit) return false;
    const std::string& type = s_.objects[pushed].type;
    if (hole >= 0 && geometry::disturbs(place(hole), path, ctx_.interference(type, type)))
      return false;
    if (path.size() == 2) return ctx_.safe(path[0], path[1]);
    return ctx_.cspace().path_is_safe(path);
  }

  // A path for `pushed` to `to` as clear() judges it: straight, or (while `detours` last) the
  // shortest around the resting objects as discs of their interference distance, those touching
  // either end left out (no path avoids them; clear() decides).
  std::optional<Polyline> route(int pushed, const Point& to, int vacated, int hole, int& detours) {
    Polyline straight{at_[pushed], to};
    if (clear(pushed, straight, vacated, hole)) return straight;
    if (detours <= 0) return std::nullopt;
    --detours, --detours_left_;
    const Point& from = at_[pushed];
    const std::string& type = s_.objects[pushed].type;
    std::vector<std::pair<Point, double>> avoid;
    auto add = [&](const Point& at, double limit) {
      if (!geometry::closer_than(at, {from}, 1.25 * limit) &&
          !geometry::closer_than(at, {to}, 1.25 * limit))
        avoid.push_back({at, limit});
    };
    // The resting objects a path not much longer than the straight one could pass; a path past
    // others fails clear(). Too many: no detour (the C-space of the discs would cost too much).
    const double reach = distance(from, to) / 2 + 2 * max_i_;
    const Point mid{(from.x + to.x) / 2, (from.y + to.y) / 2};
    resting_->near(Box{mid, mid}, reach, [&](int u) {
      if (u != pushed && u != vacated) add(at_[u], ctx_.interference(pushed, u));
    });
    if (avoid.size() > kMaxDetourDiscs) return std::nullopt;
    if (hole >= 0) add(place(hole), ctx_.interference(type, type));
    std::optional<Polyline> around = find_path_avoiding(ctx_, from, to, avoid);
    if (around && clear(pushed, *around, vacated, hole)) return around;
    return std::nullopt;
  }

  // The free objects of the hole's type nearest `p`.
  std::vector<int> free_near(int type, const Point& p) const {
    return free_[type].nearest(p, kFreeCandidates, [&](int i) {
      const double dx = at_[i].x - p.x, dy = at_[i].y - p.y;
      return dx * dx + dy * dy;
    });
  }

  // Dijkstra from hole h over destinations holding an object of its type: stepping from x to y
  // means y's object is pushed to x. The first free object popped ends the chain. Edges are
  // tested against the objects as they rest now, h counted as filled beyond the first step (the
  // chain fills it first) and x's own object gone (it left for the step before). Detours are
  // searched for free objects only, a few per search.
  std::optional<std::vector<Push>> search(int h, std::optional<Reason>& reason) {
    const auto type_it = types_.find(s_.destinations[h].type);
    if (type_it == types_.end()) return std::nullopt;
    const int type = type_it->second;
    const long level = s_.destinations[h].priority;
    if (free_[type].empty() && level <= lowest_level_.at(type))
      return std::nullopt;  // no object could end a chain
    std::unordered_map<int, Key> best{{h, Key{}}};
    std::unordered_map<int, std::pair<int, Polyline>> next;  // y -> (x, path): y's object to x
    std::unordered_map<int, char> settled;
    std::vector<std::pair<int, Polyline>> ends;  // free object and its path, by Entry::source
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    queue.push({Key{}, h, -1});
    long nodes = 0;
    int detours = std::min(kDetoursPerSearch, detours_left_);
    while (!queue.empty()) {
      const Entry e = queue.top();
      queue.pop();
      if (e.source >= 0) return chain(h, e.node, &ends[e.source], next);
      if (e.source == kRob) return chain(h, e.node, nullptr, next);
      if (settled[e.node]) continue;
      settled[e.node] = 1;
      if (++nodes > kMaxNodes || --settles_left_ < 0) {
        reason = Reason::GaveUp;
        return std::nullopt;
      }
      const int x = e.node, vacated = x == h ? -1 : holder_[x], filled = x == h ? -1 : h;
      for (int f : free_near(type, place(x)))
        if (auto path = route(f, place(x), vacated, filled, detours)) {
          const Key k{e.key.robbed, e.key.in_place, e.key.pushes + 1,
                      e.key.cost + ctx_.cost_of(*path)};
          queue.push({k, x, int(ends.size())});
          ends.push_back({f, std::move(*path)});
        }
      int no_detours = 0;
      for (int y : links_[x]) {
        const int o = holder_[y];
        if (y == h || o < 0 || settled.count(y) || (started_in_place_[o] && !move_placed_))
          continue;
        auto path = route(o, place(x), vacated, filled, no_detours);
        if (!path) continue;
        const Key k{e.key.robbed, e.key.in_place + started_in_place_[o], e.key.pushes + 1,
                    e.key.cost + ctx_.cost_of(*path)};
        const auto it = best.find(y);
        if (it != best.end() && !(it->second > k)) continue;
        best[y] = k, next[y] = {x, std::move(*path)};
        queue.push({k, y, -1});
        // Too few objects: a destination of a lower level may give its object up.
        if (s_.destinations[y].priority < level)
          queue.push({Key{1, k.in_place, k.pushes, k.cost}, y, kRob});
      }
    }
    return std::nullopt;
  }

  // The chain ending at node `last` (filled by `source`, a free object and its path, or left
  // empty when there is none), in execution order: the object next to h first.
  std::vector<Push> chain(int h, int last, const std::pair<int, Polyline>* source,
                          const std::unordered_map<int, std::pair<int, Polyline>>& next) {
    std::vector<int> nodes{last};
    while (nodes.back() != h) nodes.push_back(next.at(nodes.back()).first);
    std::reverse(nodes.begin(), nodes.end());  // h, x1, ..., last
    std::vector<Push> out;
    for (size_t i = 1; i < nodes.size(); ++i)
      out.push_back({holder_[nodes[i]], nodes[i - 1], next.at(nodes[i]).second});
    if (source) out.push_back({source->first, last, source->second});
    return out;
  }

  struct Undo {
    int object, filling;
    Point at;
  };
  // Moves object o to `to`, filling `destination` (-1: a buffer spot, where it is free again).
  Undo move(int o, const Point& to, int destination) {
    const Undo u{o, filling_[o], at_[o]};
    CellGrid& free = free_[type_index(s_.objects[o].type)];
    resting_->erase(o, at_[o]);
    if (filling_[o] >= 0)
      holder_[filling_[o]] = -1;
    else
      free.erase(o, at_[o]);
    at_[o] = to, filling_[o] = destination;
    if (destination >= 0)
      holder_[destination] = o;
    else
      free.insert(o, to);
    resting_->insert(o, to);
    return u;
  }
  // Puts an object back where a move took it from.
  void undo(const Undo& u) { move(u.object, u.at, u.filling); }

  // The free objects (of any type) closer to destination h than the interference distance:
  // every push into h would disturb all but the one pushed. Farthest first.
  std::vector<int> crowding(int h) {
    const std::string& type = s_.destinations[h].type;
    std::vector<std::pair<double, int>> near;
    resting_->near(Box{place(h), place(h)}, max_i_, [&](int g) {
      if (filling_[g] >= 0 || e_.stuck[g]) return;
      if (!geometry::closer_than(at_[g], {place(h)}, ctx_.interference(type, s_.objects[g].type)))
        return;
      near.push_back({-distance(at_[g], place(h)), g});
    });
    std::sort(near.begin(), near.end());
    std::vector<int> out;
    for (const auto& n : near) out.push_back(n.second);
    return out;
  }

  // A spot for a clearing move of free object g: the nearest, on a grid of half the
  // interference distance within twelve of it, in free space and at least the interference
  // distance from every object and every empty destination (so that it blocks no fill later),
  // reached straight and clear; the few nearest such spots are tried.
  std::optional<Polyline> buffer_spot(int g) {
    const Point from = at_[g];
    const double step = max_i_ / 2;
    if (!(step > 0)) return std::nullopt;
    std::vector<std::pair<double, Point>> spots;
    for (int i = -24; i <= 24; ++i)
      for (int j = -24; j <= 24; ++j) {
        const Point p{from.x + i * step, from.y + j * step};
        if (p.x >= bounds_.min.x && p.x <= bounds_.max.x && p.y >= bounds_.min.y &&
            p.y <= bounds_.max.y && (i || j))
          spots.push_back({double(i * i + j * j), p});
      }
    std::stable_sort(spots.begin(), spots.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    int tries = 0;
    for (const auto& spot : spots) {
      const Point& p = spot.second;
      if (tries >= 24) break;
      if (!roomy(g, p) || !ctx_.cspace().point_is_free(p)) continue;
      ++tries;
      Polyline path{from, p};
      if (clear(g, path, -1, -1)) return path;
    }
    return std::nullopt;
  }

  // Is `p` at least the interference distance from every object but g and every empty
  // destination?
  bool roomy(int g, const Point& p) const {
    const std::string& type = s_.objects[g].type;
    bool crowded = false;
    resting_->near(Box{p, p}, max_i_, [&](int u) {
      crowded = crowded || (u != g && geometry::closer_than(at_[u], {p}, ctx_.interference(g, u)));
    });
    destinations_->near(Box{p, p}, max_i_, [&](int d) {
      crowded = crowded || (holder_[d] < 0 &&
                            geometry::closer_than(
                                place(d), {p}, ctx_.interference(type, s_.destinations[d].type)));
    });
    return !crowded;
  }

  // Fills hole h, the pushes run on the state: by a chain, or else after clearing moves (the
  // free objects crowding h pushed to buffer spots one at a time, farthest first, until a chain
  // is found; all undone when none is).
  std::optional<std::vector<Push>> attempt(int h, std::optional<Reason>& reason) {
    std::optional<std::vector<Push>> chain = search(h, reason);
    if (chain && run_chain(*chain)) return chain;
    std::vector<Push> moves;
    std::vector<Undo> undos;
    for (int g : crowding(h)) {
      const std::optional<Polyline> spot = buffer_spot(g);
      if (!spot) continue;
      undos.push_back(move(g, spot->back(), -1));
      moves.push_back({g, -1, *spot});
      reason.reset();
      chain = search(h, reason);
      if (chain && run_chain(*chain)) {
        moves.insert(moves.end(), chain->begin(), chain->end());
        return moves;
      }
    }
    for (auto u = undos.rbegin(); u != undos.rend(); ++u) undo(*u);
    return std::nullopt;
  }

  // Runs the chain on the state, each push tested again exactly where the objects then rest;
  // where one fails (the search's accounting should make that impossible) the chain is undone.
  bool run_chain(const std::vector<Push>& pushes) {
    std::vector<Undo> done;
    for (const Push& p : pushes) {
      if (!clear(p.object, p.path, -1, -1)) {
        for (auto u = done.rbegin(); u != done.rend(); ++u) undo(*u);
        return false;
      }
      done.push_back(move(p.object, p.path.back(), p.destination));
    }
    for (const Undo& u : done) off_destination_ += u.filling >= 0;
    return true;
  }

  Context& ctx_;
  const Scene& s_;
  const Eligibility& e_;
  bool move_placed_;
  double max_i_;
  int detours_left_ = kDetoursPerFill;
  long settles_left_ = kSettlesPerFill;
  long off_destination_ = 0;            // pushes of objects off a destination, in the chains kept
  std::vector<Point> at_;               // per object: where it rests now
  std::vector<int> holder_, filling_;   // per destination: its object; per object: its destination
  std::vector<char> started_in_place_;  // per object
  std::map<std::string, int> types_;
  std::optional<CellGrid> resting_;       // every object, where it rests
  std::vector<CellGrid> free_;            // per type: movable objects on no destination
  std::vector<std::vector<int>> links_;   // per destination
  std::optional<CellGrid> destinations_;  // the open destinations
  std::vector<long> lowest_level_;        // per type: the lowest priority of its destinations
  Box bounds_;                            // where buffer spots may go
};

}  // namespace

ChainFill fill_by_chains(Context& ctx, const Eligibility& eligibility, bool move_placed,
                         const std::vector<Push>& done) {
  Filler filler(ctx, eligibility, move_placed);
  filler.replay(done);
  ChainFill out = filler.run();
  out.empty = filler.empty_destinations();
  out.pushes.insert(out.pushes.begin(), done.begin(), done.end());
  return out;
}

}  // namespace nanoplan::pipeline
