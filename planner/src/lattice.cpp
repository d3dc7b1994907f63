// The trap-grid stage (lattice.hpp). Every decision here is combinatorial, on grid indices; the
// pushes it makes are then checked one by one with the exact rule-3 predicate against where the
// objects rest at that moment, so a grid whose coordinates round (a spacing that is not a
// binary fraction) is refused rather than trusted.
#include "lattice.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <queue>
#include <set>
#include <tuple>

namespace nanoplan::pipeline {
namespace {

// A grid larger than this many sites per object and destination is not a trap array (and its
// occupancy would not fit).
constexpr double kSitesPerMember = 16;

// Index k with v == x0 + k * s exactly, if there is one.
std::optional<long> on_axis(double v, double x0, double s) {
  const double k = std::round((v - x0) / s);
  if (!(std::abs(k) < 1e9) || x0 + k * s != v) return std::nullopt;
  return static_cast<long>(k);
}

// The smallest positive difference between the values (0 when they are all equal).
double smallest_gap(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  double gap = 0;
  for (size_t k = 1; k < v.size(); ++k)
    if (v[k] > v[k - 1] && (gap == 0 || v[k] - v[k - 1] < gap)) gap = v[k] - v[k - 1];
  return gap;
}

// One object moving along a line of sites: from index `from` to index `to` (on one axis).
struct LineMove {
  int object;
  long from, to;
};

// Order-preserving moves of the objects at `from` (ascending) to `to` (ascending, as many) along
// a line, in an order that keeps every push clear of the others on the line: those moving up
// from the highest down, then those moving down from the lowest up. (An object moving up passes
// only sites that the ones above it have left or will reach later; symmetrically downwards.)
std::vector<LineMove> line_moves(const std::vector<int>& objects, const std::vector<long>& from,
                                 const std::vector<long>& to) {
  std::vector<LineMove> out;
  for (size_t k = objects.size(); k-- > 0;)
    if (to[k] > from[k]) out.push_back({objects[k], from[k], to[k]});
  for (size_t k = 0; k < objects.size(); ++k)
    if (to[k] < from[k]) out.push_back({objects[k], from[k], to[k]});
  return out;
}

// Sites of a grid (rows jmin .. jmin + rows - 1), each row's columns in a sorted set, for
// "the site nearest (i, j)": rows outward from j, a binary search in each, until the rows left
// are farther than the best found. Ties go to the lower row, then the lower column.
class SiteSet {
 public:
  SiteSet(long jmin, long rows) : jmin_(jmin), rows_(static_cast<size_t>(rows)) {}
  void insert(long i, long j) { rows_[static_cast<size_t>(j - jmin_)].insert(i), ++size_; }
  void erase(long i, long j) { size_ -= rows_[static_cast<size_t>(j - jmin_)].erase(i); }
  std::optional<std::pair<long, long>> nearest(long i, long j) const {
    if (size_ == 0) return std::nullopt;
    std::optional<std::tuple<long, long, long>> best;  // squared distance, row, column
    const long last = jmin_ + static_cast<long>(rows_.size()) - 1;
    for (long dj = 0;; ++dj) {
      if (best && dj * dj > std::get<0>(*best)) break;
      if (j - dj < jmin_ && j + dj > last) break;
      for (int side = 0; side < (dj == 0 ? 1 : 2); ++side) {
        const long row = side == 0 ? j - dj : j + dj;
        if (row < jmin_ || row > last) continue;
        const std::set<long>& cols = rows_[static_cast<size_t>(row - jmin_)];
        auto consider = [&](long col) {
          const std::tuple<long, long, long> c{(col - i) * (col - i) + dj * dj, row, col};
          if (!best || c < *best) best = c;
        };
        const auto it = cols.lower_bound(i);
        if (it != cols.end()) consider(*it);
        if (it != cols.begin()) consider(*std::prev(it));
      }
    }
    return std::make_pair(std::get<2>(*best), std::get<1>(*best));
  }

 private:
  long jmin_;
  std::vector<std::set<long>> rows_;
  size_t size_ = 0;
};

class Lattice {
 public:
  // The grid of the scene, or nothing (see plan_lattice).
  static std::optional<Lattice> of(Context& ctx, const Eligibility& e, bool transposed) {
    const Scene& s = ctx.scene();
    if (s.destinations.empty() || s.objects.size() < s.destinations.size() ||
        !s.obstacles.empty() || !e.kept.empty())
      return std::nullopt;
    const std::string& type = s.destinations.front().type;
    for (const Object& o : s.objects)
      if (o.type != type) return std::nullopt;
    for (size_t d = 0; d < s.destinations.size(); ++d)
      if (s.destinations[d].type != type || e.ruled_out[d]) return std::nullopt;
    if (std::any_of(e.stuck.begin(), e.stuck.end(), [](char c) { return c != 0; }))
      return std::nullopt;
    Lattice g(ctx, transposed);
    if (!g.find_block() || !g.place_objects()) return std::nullopt;
    g.interference_ = ctx.interference(type, type);
    if (!(g.interference_ >= 0 && g.interference_ <= g.s_)) return std::nullopt;
    return g;
  }

  bool corridors() const { return 2 * interference_ <= s_; }

  // Fills the block's empty sites along the ways between the rows, the nearest free object
  // first for the sites nearest the rim; the pushes in nearest-next order (none depends on
  // another: every way keeps half a spacing from every site).
  bool by_corridors() {
    std::vector<std::pair<long, long>> holes;
    for (long j = bj0_; j < bj0_ + b_; ++j)
      for (long i = bi0_; i < bi0_ + w_; ++i)
        if (occ_[idx(i, j)] < 0) holes.push_back({i, j});
    auto rim = [&](const std::pair<long, long>& h) {
      return std::min(
          {h.first - bi0_, bi0_ + w_ - 1 - h.first, h.second - bj0_, bj0_ + b_ - 1 - h.second});
    };
    std::stable_sort(holes.begin(), holes.end(),
                     [&](const auto& a, const auto& c) { return rim(a) < rim(c); });
    SiteSet available(jmin_, ny_);  // the free objects (on no destination)
    for (long j = jmin_; j < jmin_ + ny_; ++j)
      for (long i = imin_; i < imin_ + nx_; ++i)
        if (occ_[idx(i, j)] >= 0 && dest_[idx(i, j)] < 0) available.insert(i, j);
    std::vector<Push> pushes;
    std::vector<std::pair<long, long>> starts, ends;
    for (const auto& [hi, hj] : holes) {
      const auto found = available.nearest(hi, hj);
      if (!found) break;
      const auto [ai, aj] = *found;
      available.erase(ai, aj);
      pushes.push_back({occ_[idx(ai, aj)], dest_[idx(hi, hj)], corridor_path(ai, aj, hi, hj)});
      starts.push_back({ai, aj}), ends.push_back({hi, hj});
    }
    for (size_t k : nearest_next(starts, ends))
      if (!apply(pushes[k], true)) return false;
    return true;
  }

  // Brings objects from above and below the block into its rows, along their columns, until
  // every block row holds at least the block's width of objects where it can (columns_into_rows),
  // then compacts every block row towards the block.
  bool by_compaction() {
    if (!columns_into_rows()) return false;
    for (long j = bj0_; j < bj0_ + b_; ++j)
      if (!compact_row(j)) return false;
    return sweep();
  }

  std::vector<Push> take_pushes() { return std::move(pushes_); }

  // How many of `pushes` push an object that started in place.
  long placed_pushes(const std::vector<Push>& pushes) const {
    return std::count_if(pushes.begin(), pushes.end(),
                         [&](const Push& p) { return in_place_[p.object] != 0; });
  }

 private:
  Lattice(Context& ctx, bool transposed)
      : ctx_(ctx), s_scene_(ctx.scene()), transposed_(transposed) {}

  size_t idx(long i, long j) const {
    return static_cast<size_t>(j - jmin_) * static_cast<size_t>(nx_) +
           static_cast<size_t>(i - imin_);
  }
  bool inside(long i, long j) const {
    return i >= imin_ && i < imin_ + nx_ && j >= jmin_ && j < jmin_ + ny_;
  }
  bool in_block_columns(long i) const { return i >= bi0_ && i < bi0_ + w_; }
  // The exact point of a site: the destination's own coordinates, else the grid's.
  Point site(long i, long j) const {
    const int d = inside(i, j) ? dest_[idx(i, j)] : -1;
    return d >= 0 ? s_scene_.destinations[d].at
                  : view({x0_ + double(i) * s_, y0_ + double(j) * s_});
  }
  // A corner of four sites, in half spacings from the origin.
  Point corner(long u, long v) const {
    return view({x0_ + double(u) * (s_ / 2), y0_ + double(v) * (s_ / 2)});
  }
  // A scene point in the grid's frame and back (x and y swapped when transposed).
  Point view(const Point& p) const { return transposed_ ? Point{p.y, p.x} : p; }

  // The spacing from the destinations, which must be a full rectangular block of the grid.
  bool find_block() {
    std::vector<double> xs, ys;
    for (const Destination& d : s_scene_.destinations)
      xs.push_back(view(d.at).x), ys.push_back(view(d.at).y);
    const double gx = smallest_gap(xs), gy = smallest_gap(ys);
    s_ = gx > 0 ? gx : gy;
    if (!(s_ > 0) || !std::isfinite(s_) || (gx > 0 && gy > 0 && gx != gy)) return false;
    x0_ = *std::min_element(xs.begin(), xs.end()), y0_ = *std::min_element(ys.begin(), ys.end());
    std::vector<std::pair<long, long>> at;
    for (const Destination& d : s_scene_.destinations) {
      const auto i = on_axis(view(d.at).x, x0_, s_), j = on_axis(view(d.at).y, y0_, s_);
      if (!i || !j) return false;
      at.push_back({*i, *j});
    }
    bi0_ = bj0_ = 0;
    for (const auto& [i, j] : at) w_ = std::max(w_, i + 1), b_ = std::max(b_, j + 1);
    if (static_cast<size_t>(w_ * b_) != at.size()) return false;
    std::vector<int> seen(static_cast<size_t>(w_ * b_), -1);
    for (size_t d = 0; d < at.size(); ++d) {
      int& slot = seen[static_cast<size_t>(at[d].second * w_ + at[d].first)];
      if (slot >= 0) return false;
      slot = static_cast<int>(d);
    }
    block_dest_ = std::move(seen);
    return true;
  }

  // Every object on a distinct site of the grid, the grid not much larger than its members.
  bool place_objects() {
    long i0 = bi0_, i1 = bi0_ + w_ - 1, j0 = bj0_, j1 = bj0_ + b_ - 1;
    std::vector<std::pair<long, long>> at;
    for (const Object& o : s_scene_.objects) {
      const auto i = on_axis(view(o.at).x, x0_, s_), j = on_axis(view(o.at).y, y0_, s_);
      if (!i || !j) return false;
      at.push_back({*i, *j});
      i0 = std::min(i0, *i), i1 = std::max(i1, *i), j0 = std::min(j0, *j), j1 = std::max(j1, *j);
    }
    const double sites = double(i1 - i0 + 1) * double(j1 - j0 + 1);
    if (sites > kSitesPerMember * double(at.size() + block_dest_.size()) + 4096) return false;
    imin_ = i0, jmin_ = j0, nx_ = i1 - i0 + 1, ny_ = j1 - j0 + 1;
    occ_.assign(static_cast<size_t>(nx_ * ny_), -1), dest_ = occ_;
    for (long j = 0; j < b_; ++j)
      for (long i = 0; i < w_; ++i) dest_[idx(i, j)] = block_dest_[static_cast<size_t>(j * w_ + i)];
    where_.resize(at.size()), start_ = at, in_place_.assign(at.size(), 0);
    for (size_t o = 0; o < at.size(); ++o) {
      int& slot = occ_[idx(at[o].first, at[o].second)];
      if (slot >= 0) return false;
      slot = static_cast<int>(o);
      where_[o] = at[o];
      in_place_[o] = dest_[idx(at[o].first, at[o].second)] >= 0;
    }
    start_occ_ = occ_;
    return true;
  }

  // From site a to site h: half a spacing diagonally onto the ways between the rows, along one
  // of them and then one crossing it, and half a spacing diagonally onto h.
  Polyline corridor_path(long ai, long aj, long hi, long hj) const {
    const long dx = hi >= ai ? 1 : -1, dy = hj >= aj ? 1 : -1;
    Polyline p{site(ai, aj), corner(2 * ai + dx, 2 * aj + dy), corner(2 * hi - dx, 2 * aj + dy),
               corner(2 * hi - dx, 2 * hj - dy), site(hi, hj)};
    p.erase(std::unique(p.begin(), p.end(),
                        [](const Point& a, const Point& c) { return a.x == c.x && a.y == c.y; }),
            p.end());
    return p;
  }

  // The paper's nearest-next order of pushes that do not depend on each other, from sites
  // `starts` to sites `ends` (each start a different site): from where the tip lifts, the push
  // whose start is nearest, found in the rows' sorted sets (ties to the lower row, then column);
  // the first nearest the robot start, or the first push without one.
  std::vector<size_t> nearest_next(const std::vector<std::pair<long, long>>& starts,
                                   const std::vector<std::pair<long, long>>& ends) const {
    std::vector<size_t> order;
    if (starts.empty()) return order;
    SiteSet pending(jmin_, ny_);
    std::vector<size_t> push_at(occ_.size(), 0);
    for (size_t k = 0; k < starts.size(); ++k)
      pending.insert(starts[k].first, starts[k].second),
          push_at[idx(starts[k].first, starts[k].second)] = k;
    size_t next = 0;
    if (const auto& tip = s_scene_.robot_start) {
      double gap = INFINITY;
      for (size_t k = 0; k < starts.size(); ++k) {
        const double g = distance(*tip, site(starts[k].first, starts[k].second));
        if (g < gap) gap = g, next = k;
      }
    }
    while (true) {
      order.push_back(next);
      pending.erase(starts[next].first, starts[next].second);
      const auto found = pending.nearest(ends[next].first, ends[next].second);
      if (!found) break;
      next = push_at[idx(found->first, found->second)];
    }
    return order;
  }

  // Exactly: does push p, its object lifted, keep every segment safe and disturb no resting
  // object (rule 3)? Only the sites near each segment are looked at (an object the path
  // disturbs lies within the interference distance of one of its segments).
  bool clear(const Push& p) {
    for (size_t k = 1; k < p.path.size(); ++k) {
      Box box = empty_box();
      grow(box, view(p.path[k - 1])), grow(box, view(p.path[k]));
      const long i0 = static_cast<long>(std::floor((box.min.x - interference_ - x0_) / s_)) - 1;
      const long i1 = static_cast<long>(std::ceil((box.max.x + interference_ - x0_) / s_)) + 1;
      const long j0 = static_cast<long>(std::floor((box.min.y - interference_ - y0_) / s_)) - 1;
      const long j1 = static_cast<long>(std::ceil((box.max.y + interference_ - y0_) / s_)) + 1;
      for (long j = std::max(j0, jmin_); j <= std::min(j1, jmin_ + ny_ - 1); ++j)
        for (long i = std::max(i0, imin_); i <= std::min(i1, imin_ + nx_ - 1); ++i)
          if (occ_[idx(i, j)] >= 0 && geometry::disturbs(site(i, j), p.path, interference_))
            return false;
      if (!ctx_.safe(p.path[k - 1], p.path[k])) return false;
    }
    return true;
  }

  // Carries out one push on the grid (its end a free site); with `check` only when it is
  // clear where the objects rest now.
  bool apply(const Push& p, bool check) {
    const auto [fi, fj] = where_[p.object];
    occ_[idx(fi, fj)] = -1;
    if (check && !clear(p)) return false;
    const Point end = view(p.path.back());
    const auto i = on_axis(end.x, x0_, s_), j = on_axis(end.y, y0_, s_);
    if (!i || !j || !inside(*i, *j) || occ_[idx(*i, *j)] >= 0) return false;
    occ_[idx(*i, *j)] = p.object, where_[p.object] = {*i, *j};
    pushes_.push_back(p);
    return true;
  }

  // Moves along column i (vertical) or row j (horizontal) as pushes, carried out in order
  // (checked by the sweep).
  bool apply_line(const std::vector<LineMove>& moves, bool vertical, long line) {
    for (const LineMove& m : moves) {
      const long ti = vertical ? line : m.to, tj = vertical ? m.to : line;
      const long fi = vertical ? line : m.from, fj = vertical ? m.from : line;
      if (!apply({m.object, dest_[idx(ti, tj)], Polyline{site(fi, fj), site(ti, tj)}}, false))
        return false;
      line_.push_back({vertical ? 0 : 1, line, m.to > m.from ? 1 : 0});
    }
    return true;
  }

  // The compaction's pushes in the order the tip takes them: the column phase, then the row
  // phase; within each, runs of one line's pushes in one direction, each run in the order it
  // was made, the run whose first push starts nearest the tip next. Pushes along different
  // lines do not reach one another's objects (a spacing apart, at most the interference
  // distance), and on one line those moving up and those moving down keep to disjoint
  // stretches, so any such order is as valid as the one the pushes were made in; each push is
  // checked exactly here all the same, replayed from the start.
  bool sweep() {
    std::vector<std::pair<size_t, size_t>> runs;  // [first, last) of pushes_
    for (size_t k = 0; k < pushes_.size(); ++k)
      if (k == 0 || line_[k] != line_[k - 1])
        runs.push_back({k, k + 1});
      else
        runs.back().second = k + 1;
    std::vector<Push> made;
    made.swap(pushes_);
    occ_ = start_occ_, where_ = start_;
    std::optional<Point> tip = s_scene_.robot_start;
    std::vector<char> done(runs.size(), 0);
    for (int phase = 0; phase < 2; ++phase)
      while (true) {
        std::optional<std::pair<double, size_t>> best;  // distance from the tip, run
        for (size_t r = 0; r < runs.size(); ++r) {
          if (done[r] || std::get<0>(line_[runs[r].first]) != phase) continue;
          const double d = tip ? distance(*tip, made[runs[r].first].path.front()) : 0;
          if (!best || d < best->first) best = std::make_pair(d, r);
        }
        if (!best) break;
        done[best->second] = 1;
        for (size_t k = runs[best->second].first; k < runs[best->second].second; ++k)
          if (!apply(made[k], true)) return false;
        tip = made[runs[best->second].second - 1].path.back();
      }
    return true;
  }

  // One column as the column phase sees it: which block rows hold an object (and whether it
  // started in place and has not moved), and the objects above and below the block's rows,
  // nearest first, with how many of them are taken.
  struct Column {
    std::vector<char> held, placed;  // per block row
    std::vector<long> above, below;  // rows of the objects outside, nearest the block first
    size_t from_above = 0, from_below = 0;
    std::vector<long> added;  // block rows it fills, in the order chosen
  };

  Column column(long i) const {
    Column c;
    c.held.assign(static_cast<size_t>(b_), 0), c.placed = c.held;
    for (long j = jmin_ + ny_ - 1; j >= jmin_; --j) {
      const int o = occ_[idx(i, j)];
      if (o < 0) continue;
      if (j < bj0_)
        c.above.push_back(j);
      else if (j >= bj0_ + b_)
        c.below.insert(c.below.begin(), j);
      else
        c.held[j - bj0_] = 1, c.placed[j - bj0_] = in_place_[o];
    }
    return c;
  }

  // What filling block row j of column c from one side costs: the pushes (the object brought
  // in, and every object between the block's edge on that side and row j, which shifts by one
  // row), then how many of those are placed objects. Nothing when the row is held or no object
  // is left on that side.
  std::optional<std::pair<long, long>> fill_cost(const Column& c, long j, bool from_above) const {
    const long r = j - bj0_;
    if (c.held[r]) return std::nullopt;
    if (from_above ? c.from_above >= c.above.size() : c.from_below >= c.below.size())
      return std::nullopt;
    long placed = 0, shifted = 0;
    for (long k = from_above ? 0 : r + 1; k < (from_above ? r : b_); ++k)
      shifted += c.held[k], placed += c.placed[k];
    return std::make_pair(shifted + 1, placed);
  }

  // The column phase: while a block row lacks objects, the cheapest way to give it one (fewest
  // pushes, then fewest placed objects shifted; a lazy queue, costs re-checked when popped),
  // then each column's objects moved once, order kept, onto the rows it fills.
  bool columns_into_rows() {
    std::vector<long> need(static_cast<size_t>(b_), w_);
    for (long j = bj0_; j < bj0_ + b_; ++j)
      for (long i = imin_; i < imin_ + nx_; ++i) need[j - bj0_] -= occ_[idx(i, j)] >= 0;
    std::vector<Column> cols;
    for (long i = imin_; i < imin_ + nx_; ++i) cols.push_back(column(i));
    using Option = std::tuple<long, long, long, long, int>;  // pushes, placed, column, row, side
    std::priority_queue<Option, std::vector<Option>, std::greater<Option>> queue;
    auto offer = [&](long i, long j, int side) {
      if (const auto cost = fill_cost(cols[i - imin_], j, side == 0))
        queue.push({cost->first, cost->second, i, j, side});
    };
    for (long j = bj0_; j < bj0_ + b_; ++j)
      if (need[j - bj0_] > 0)
        for (long i = imin_; i < imin_ + nx_; ++i) offer(i, j, 0), offer(i, j, 1);
    while (!queue.empty()) {
      const auto [pushes, placed, i, j, side] = queue.top();
      queue.pop();
      Column& c = cols[i - imin_];
      if (need[j - bj0_] <= 0) continue;
      const auto now = fill_cost(c, j, side == 0);
      if (!now) continue;
      if (*now != std::make_pair(pushes, placed)) {
        queue.push({now->first, now->second, i, j, side});
        continue;
      }
      --need[j - bj0_];
      c.held[j - bj0_] = 1, c.added.push_back(j);
      ++(side == 0 ? c.from_above : c.from_below);
      // A shifted object leaves its row held but no longer placed where it started.
      for (long k = side == 0 ? 0 : j - bj0_ + 1; k < (side == 0 ? j - bj0_ : b_); ++k)
        c.placed[k] = 0;
    }
    for (long i = imin_; i < imin_ + nx_; ++i)
      if (!move_column(i, cols[i - imin_])) return false;
    return true;
  }

  // One column's chosen objects (the nearest taken from above and below, and those in the
  // block's rows) onto its held rows, order kept.
  bool move_column(long i, const Column& c) {
    if (c.added.empty()) return true;
    std::vector<long> from(c.above.rend() - long(c.from_above), c.above.rend()), to;
    for (long j = bj0_; j < bj0_ + b_; ++j) {
      if (c.held[j - bj0_]) to.push_back(j);
      if (occ_[idx(i, j)] >= 0) from.push_back(j);
    }
    from.insert(from.end(), c.below.begin(), c.below.begin() + long(c.from_below));
    std::vector<int> objects;
    for (long j : from) objects.push_back(occ_[idx(i, j)]);
    return apply_line(line_moves(objects, from, to), true, i);
  }

  // One block row: the run of the row's objects that covers the block's columns with the fewest
  // placed objects moved (then the fewest moves, then the shortest), order kept; with too few
  // objects, they fill the block where that moves the fewest, and the chains do the rest.
  bool compact_row(long j) {
    std::vector<long> at;
    for (long i = imin_; i < imin_ + nx_; ++i)
      if (occ_[idx(i, j)] >= 0) at.push_back(i);
    const long n = static_cast<long>(at.size());
    long first_in = n, last_in = -1;
    for (long k = 0; k < n; ++k)
      if (in_block_columns(at[k])) first_in = std::min(first_in, k), last_in = k;
    std::optional<std::tuple<long, long, long, long>> best;  // placed moved, moved, length, start
    const long used = std::min(n, w_);
    const long lo = n >= w_ ? std::max(0L, last_in - w_ + 1) : 0;
    const long hi = n >= w_ ? std::min(first_in, n - w_) : w_ - n;
    for (long a = lo; a <= hi; ++a) {
      long placed = 0, moved = 0, length = 0;
      for (long k = 0; k < used; ++k) {
        const long from = at[n >= w_ ? a + k : k], to = bi0_ + (n >= w_ ? k : a + k);
        if (from == to) continue;
        ++moved, length += std::labs(to - from);
        const int o = occ_[idx(from, j)];
        placed += in_place_[o] && start_[o] == where_[o];  // not moved yet
      }
      const std::tuple<long, long, long, long> c{placed, moved, length, a};
      if (!best || c < *best) best = c;
    }
    if (!best) return true;
    const long a = std::get<3>(*best);
    std::vector<int> objects;
    std::vector<long> from, to;
    for (long k = 0; k < used; ++k) {
      from.push_back(at[n >= w_ ? a + k : k]);
      to.push_back(bi0_ + (n >= w_ ? k : a + k));
      objects.push_back(occ_[idx(from.back(), j)]);
    }
    return apply_line(line_moves(objects, from, to), false, j);
  }

  Context& ctx_;
  const Scene& s_scene_;
  bool transposed_ = false;  // columns are the scene's rows (the column phase runs along x)
  double x0_ = 0, y0_ = 0, s_ = 0, interference_ = 0;
  long imin_ = 0, jmin_ = 0, nx_ = 0, ny_ = 0;    // the grid's sites
  long bi0_ = 0, bj0_ = 0, w_ = 0, b_ = 0;        // the block: columns and rows
  std::vector<int> block_dest_;                   // per block site (row-major): its destination
  std::vector<int> occ_, dest_;                   // per grid site: object on it, destination
  std::vector<int> start_occ_;                    // per grid site: object on it in the scene
  std::vector<std::tuple<int, long, int>> line_;  // per push made: phase (0 columns), line, up
  std::vector<std::pair<long, long>> where_;      // per object: its site now
  std::vector<std::pair<long, long>> start_;      // per object: its site in the scene
  std::vector<char> in_place_;                    // per object: started on a destination
  std::vector<Push> pushes_;                      // applied, in order
};

}  // namespace

std::optional<LatticePlan> plan_lattice(Context& ctx, const Eligibility& eligibility) {
  std::optional<Lattice> grid = Lattice::of(ctx, eligibility, false);
  if (!grid) return std::nullopt;
  LatticePlan plan;
  if (grid->corridors()) {
    plan.moves = LatticeMoves::Corridors;
    if (!grid->by_corridors()) return std::nullopt;
    plan.pushes = grid->take_pushes();
    return plan;
  }
  // Compaction moves placed objects, which a placement tolerance declares done.
  if (ctx.scene().placement_tolerance > 0) return std::nullopt;
  // Columns then rows, and rows then columns (the grid transposed): the fewer pushes, then
  // the fewer pushes of placed objects (either is valid).
  plan.moves = LatticeMoves::Compaction;
  std::optional<std::pair<size_t, long>> best;
  for (bool transposed : {false, true}) {
    // The grid as found is the first orientation; only the transposed one is built again.
    std::optional<Lattice> g = transposed ? Lattice::of(ctx, eligibility, true) : std::move(grid);
    if (!g || !g->by_compaction()) continue;
    std::vector<Push> pushes = g->take_pushes();
    const std::pair<size_t, long> cost{pushes.size(), g->placed_pushes(pushes)};
    if (!best || cost < *best) best = cost, plan.pushes = std::move(pushes);
  }
  if (!best) return std::nullopt;
  return plan;
}

}  // namespace nanoplan::pipeline
