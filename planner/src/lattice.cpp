// The trap-grid stage (lattice.hpp). Every decision here is combinatorial, on grid indices; the
// pushes it makes are then checked one by one with the exact rule-3 predicate against where the
// objects rest at that moment, so a grid whose coordinates round (a spacing that is not a
// binary fraction) is refused rather than trusted.
#include "lattice.hpp"

#include <nanoplan/sequencing/precedence.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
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

class Lattice {
 public:
  // The grid of the scene, or nothing (see plan_lattice).
  static std::optional<Lattice> of(Context& ctx, const Eligibility& e) {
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
    Lattice g(ctx);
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
    std::vector<char> available(occ_.size(), 0);
    for (size_t k = 0; k < occ_.size(); ++k) available[k] = occ_[k] >= 0 && dest_[k] < 0;
    std::vector<Push> pushes;
    for (const auto& [hi, hj] : holes) {
      const auto found = nearest_available(available, hi, hj);
      if (!found) break;
      const auto [ai, aj] = *found;
      available[idx(ai, aj)] = 0;
      pushes.push_back({occ_[idx(ai, aj)], dest_[idx(hi, hj)], corridor_path(ai, aj, hi, hj)});
    }
    for (const Push& p : nearest_next(pushes))
      if (!apply(p)) return false;
    return true;
  }

  // Compacts every column towards the block's rows so that each of them holds at least the
  // block's width of objects where it can, then every row of the block towards the block.
  bool by_compaction() {
    std::vector<long> count(b_, 0);  // objects per block row, over the whole grid row
    for (long j = bj0_; j < bj0_ + b_; ++j)
      for (long i = imin_; i < imin_ + nx_; ++i) count[j - bj0_] += occ_[idx(i, j)] >= 0;
    // Beside the block columns shift freely; the block's own keep their placed objects where
    // they can, and shift them only where rows still lack objects after that.
    for (long i : column_order())
      if (!compact_column(i, count, !in_block_columns(i))) return false;
    for (long i : column_order())
      if (in_block_columns(i) && short_rows(count) && !compact_column(i, count, true)) return false;
    for (long j = bj0_; j < bj0_ + b_; ++j)
      if (!compact_row(j)) return false;
    return sweep();
  }

  std::vector<Push> take_pushes() { return std::move(pushes_); }

 private:
  explicit Lattice(Context& ctx) : ctx_(ctx), s_scene_(ctx.scene()) {}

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
    return d >= 0 ? s_scene_.destinations[d].at : Point{x0_ + double(i) * s_, y0_ + double(j) * s_};
  }
  // A corner of four sites, in half spacings from the origin.
  Point corner(long u, long v) const {
    return {x0_ + double(u) * (s_ / 2), y0_ + double(v) * (s_ / 2)};
  }

  // The spacing from the destinations, which must be a full rectangular block of the grid.
  bool find_block() {
    std::vector<double> xs, ys;
    for (const Destination& d : s_scene_.destinations) xs.push_back(d.at.x), ys.push_back(d.at.y);
    const double gx = smallest_gap(xs), gy = smallest_gap(ys);
    s_ = gx > 0 ? gx : gy;
    if (!(s_ > 0) || !std::isfinite(s_) || (gx > 0 && gy > 0 && gx != gy)) return false;
    x0_ = *std::min_element(xs.begin(), xs.end()), y0_ = *std::min_element(ys.begin(), ys.end());
    std::vector<std::pair<long, long>> at;
    for (const Destination& d : s_scene_.destinations) {
      const auto i = on_axis(d.at.x, x0_, s_), j = on_axis(d.at.y, y0_, s_);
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
      const auto i = on_axis(o.at.x, x0_, s_), j = on_axis(o.at.y, y0_, s_);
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

  // The available object nearest site (hi, hj), ties to the lower row, then column.
  std::optional<std::pair<long, long>> nearest_available(const std::vector<char>& available,
                                                         long hi, long hj) const {
    std::optional<std::tuple<long, long, long>> best;  // squared distance, j, i
    const long reach = std::max(nx_, ny_) + std::max(std::labs(hi - imin_), std::labs(hj - jmin_));
    for (long r = 0; r <= reach; ++r) {
      if (best && r * r > std::get<0>(*best)) break;  // every site of ring r is r or more away
      for (long j = hj - r; j <= hj + r; ++j)
        for (long i = hi - r; i <= hi + r; i += (j == hj - r || j == hj + r) ? 1 : 2 * r) {
          if (!inside(i, j) || !available[idx(i, j)]) continue;
          const std::tuple<long, long, long> c{(i - hi) * (i - hi) + (j - hj) * (j - hj), j, i};
          if (!best || c < *best) best = c;
          if (r == 0) break;
        }
    }
    if (!best) return std::nullopt;
    return std::make_pair(std::get<2>(*best), std::get<1>(*best));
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

  // The paper's nearest-next order of pushes that do not depend on each other.
  std::vector<Push> nearest_next(std::vector<Push> pushes) const {
    sequencing::PrecedenceGraph none;
    none.nodes = static_cast<int>(pushes.size());
    std::vector<int> rank(pushes.size());
    std::iota(rank.begin(), rank.end(), 0);
    const auto& start = s_scene_.robot_start;
    auto travel = [&](int from, int to) {
      return distance(from < 0 ? *start : pushes[from].path.back(), pushes[to].path.front());
    };
    std::vector<Push> out;
    for (int k : sequencing::order_nearest_next(none, travel, rank, start.has_value()).order)
      out.push_back(std::move(pushes[k]));
    return out;
  }

  // Carries out one push on the grid after checking it exactly: every segment safe, no resting
  // object disturbed (rule 3) where the objects rest now.
  bool apply(const Push& p) {
    const auto [fi, fj] = where_[p.object];
    occ_[idx(fi, fj)] = -1;
    Box box = empty_box();
    for (const Point& q : p.path) grow(box, q);
    const long i0 = static_cast<long>(std::floor((box.min.x - interference_ - x0_) / s_)) - 1;
    const long i1 = static_cast<long>(std::ceil((box.max.x + interference_ - x0_) / s_)) + 1;
    const long j0 = static_cast<long>(std::floor((box.min.y - interference_ - y0_) / s_)) - 1;
    const long j1 = static_cast<long>(std::ceil((box.max.y + interference_ - y0_) / s_)) + 1;
    for (long j = std::max(j0, jmin_); j <= std::min(j1, jmin_ + ny_ - 1); ++j)
      for (long i = std::max(i0, imin_); i <= std::min(i1, imin_ + nx_ - 1); ++i) {
        const int o = occ_[idx(i, j)];
        if (o >= 0 && geometry::disturbs(site(i, j), p.path, interference_)) return false;
      }
    for (size_t k = 1; k < p.path.size(); ++k)
      if (!ctx_.safe(p.path[k - 1], p.path[k])) return false;
    const auto i = on_axis(p.path.back().x, x0_, s_), j = on_axis(p.path.back().y, y0_, s_);
    if (!i || !j || !inside(*i, *j) || occ_[idx(*i, *j)] >= 0) return false;
    occ_[idx(*i, *j)] = p.object, where_[p.object] = {*i, *j};
    pushes_.push_back(p);
    return true;
  }

  // Moves along column i (vertical) or row j (horizontal) as pushes, applied in order.
  bool apply_line(const std::vector<LineMove>& moves, bool vertical, long line) {
    for (const LineMove& m : moves) {
      const long ti = vertical ? line : m.to, tj = vertical ? m.to : line;
      const long fi = vertical ? line : m.from, fj = vertical ? m.from : line;
      if (!apply({m.object, dest_[idx(ti, tj)], Polyline{site(fi, fj), site(ti, tj)}}))
        return false;
      line_.push_back({vertical ? 0 : 1, line});
    }
    return true;
  }

  // The compaction's pushes in the order the tip sweeps them: the columns from left to right,
  // then the rows from bottom to top, each line's pushes in the order they were made. The
  // columns' pushes do not reach one another (a spacing apart, at most the interference
  // distance), nor do the rows', so this order is as valid as the one they were made in; it is
  // checked again all the same, from the start.
  bool sweep() {
    std::vector<size_t> order(pushes_.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t c) { return line_[a] < line_[c]; });
    std::vector<Push> made;
    made.swap(pushes_);
    occ_ = start_occ_, where_ = start_;
    for (size_t k : order)
      if (!apply(made[k])) return false;
    return true;
  }

  // Columns beside the block first (nearest first: their objects shift freely), then the
  // block's own columns from its centre out.
  std::vector<long> column_order() const {
    std::vector<long> cols(static_cast<size_t>(nx_));
    std::iota(cols.begin(), cols.end(), imin_);
    const double centre = double(bi0_) + double(w_ - 1) / 2;
    auto key = [&](long i) {
      return std::make_tuple(in_block_columns(i), std::abs(double(i) - centre), i);
    };
    std::sort(cols.begin(), cols.end(), [&](long a, long c) { return key(a) < key(c); });
    return cols;
  }

  // The block rows that still need objects most, `k` of them, among rows [lo, hi] of the band
  // (largest need first, then rows the column already fills, then nearest `near`).
  std::vector<long> neediest_rows(const std::vector<long>& count, long lo, long hi, size_t k,
                                  const std::vector<char>& mine, long near) const {
    std::vector<long> rows;
    for (long j = lo; j <= hi; ++j) rows.push_back(j);
    auto key = [&](long j) {
      return std::make_tuple(count[j - bj0_] - w_, !mine[j - bj0_], std::labs(j - near), j);
    };
    std::sort(rows.begin(), rows.end(), [&](long a, long c) { return key(a) < key(c); });
    rows.resize(std::min(rows.size(), k));
    std::sort(rows.begin(), rows.end());
    return rows;
  }

  // Whether a block row still lacks objects.
  bool short_rows(const std::vector<long>& count) const {
    return std::any_of(count.begin(), count.end(), [&](long c) { return c < w_; });
  }

  // One column's objects into the block's rows that need them. With `shift` every object of
  // the column in the block's rows may shift; without, they stay, and those above and below
  // only fill the gaps at its ends (so no placed object moves).
  bool compact_column(long i, std::vector<long>& count, bool shift) {
    std::vector<long> above, band, below;  // rows of the column's objects, outward from the band
    for (long j = jmin_; j < jmin_ + ny_; ++j) {
      if (occ_[idx(i, j)] < 0) continue;
      (j < bj0_ ? above : j < bj0_ + b_ ? band : below).push_back(j);
    }
    std::reverse(above.begin(), above.end());  // nearest the band first
    std::vector<char> mine(static_cast<size_t>(b_), 0);
    for (long j : band) mine[j - bj0_] = 1, --count[j - bj0_];
    long needy = 0;
    for (long j = bj0_; j < bj0_ + b_; ++j) needy += count[j - bj0_] < w_;
    std::vector<long> chosen_above, chosen_below, targets;
    if (shift) {
      const size_t want =
          static_cast<size_t>(std::min<long>(b_, std::max<long>(long(band.size()), needy)));
      size_t extra = want > band.size() ? want - band.size() : 0, a = 0, c = 0;
      while (extra > 0 && (a < above.size() || c < below.size())) {
        const bool up = c >= below.size() ||
                        (a < above.size() && bj0_ - above[a] <= below[c] - (bj0_ + b_ - 1));
        (up ? chosen_above : chosen_below).push_back(up ? above[a++] : below[c++]);
        --extra;
      }
      const size_t k = band.size() + chosen_above.size() + chosen_below.size();
      targets = neediest_rows(count, bj0_, bj0_ + b_ - 1, k, mine, bj0_ + b_ / 2);
    } else {
      const long first = band.empty() ? bj0_ + b_ : band.front();
      const long last = band.empty() ? bj0_ - 1 : band.back();
      const long top_gap = first - bj0_;
      const size_t up = std::min<size_t>(above.size(), static_cast<size_t>(std::max(0L, top_gap)));
      std::vector<long> top = neediest_rows(count, bj0_, first - 1, up, mine, bj0_);
      top.erase(
          std::remove_if(top.begin(), top.end(), [&](long j) { return count[j - bj0_] >= w_; }),
          top.end());
      const long bottom_lo = band.empty() ? (top.empty() ? bj0_ : top.back() + 1) : last + 1;
      const size_t room = static_cast<size_t>(std::max(0L, bj0_ + b_ - bottom_lo));
      std::vector<long> bottom = neediest_rows(count, bottom_lo, bj0_ + b_ - 1,
                                               std::min(below.size(), room), mine, bj0_ + b_ - 1);
      bottom.erase(std::remove_if(bottom.begin(), bottom.end(),
                                  [&](long j) { return count[j - bj0_] >= w_; }),
                   bottom.end());
      chosen_above.assign(above.begin(), above.begin() + long(top.size()));
      chosen_below.assign(below.begin(), below.begin() + long(bottom.size()));
      targets = top;
      targets.insert(targets.end(), band.begin(), band.end());
      targets.insert(targets.end(), bottom.begin(), bottom.end());
    }
    std::vector<long> from(chosen_above.rbegin(), chosen_above.rend());
    from.insert(from.end(), band.begin(), band.end());
    from.insert(from.end(), chosen_below.begin(), chosen_below.end());
    for (long j : targets) ++count[j - bj0_];
    std::vector<int> objects;
    for (long j : from) objects.push_back(occ_[idx(i, j)]);
    return apply_line(line_moves(objects, from, targets), true, i);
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
  double x0_ = 0, y0_ = 0, s_ = 0, interference_ = 0;
  long imin_ = 0, jmin_ = 0, nx_ = 0, ny_ = 0;  // the grid's sites
  long bi0_ = 0, bj0_ = 0, w_ = 0, b_ = 0;      // the block: columns and rows
  std::vector<int> block_dest_;                 // per block site (row-major): its destination
  std::vector<int> occ_, dest_;                 // per grid site: object on it, destination
  std::vector<int> start_occ_;                  // per grid site: object on it in the scene
  std::vector<std::pair<int, long>> line_;      // per push made: phase (0 columns), line
  std::vector<std::pair<long, long>> where_;    // per object: its site now
  std::vector<std::pair<long, long>> start_;    // per object: its site in the scene
  std::vector<char> in_place_;                  // per object: started on a destination
  std::vector<Push> pushes_;                    // applied, in order
};

}  // namespace

std::optional<LatticePlan> plan_lattice(Context& ctx, const Eligibility& eligibility) {
  std::optional<Lattice> grid = Lattice::of(ctx, eligibility);
  if (!grid) return std::nullopt;
  LatticePlan plan;
  plan.moves = grid->corridors() ? LatticeMoves::Corridors : LatticeMoves::Compaction;
  // Compaction moves placed objects, which a placement tolerance declares done.
  if (plan.moves == LatticeMoves::Compaction && ctx.scene().placement_tolerance > 0)
    return std::nullopt;
  const bool valid =
      plan.moves == LatticeMoves::Corridors ? grid->by_corridors() : grid->by_compaction();
  if (!valid) return std::nullopt;
  plan.pushes = grid->take_pushes();
  return plan;
}

}  // namespace nanoplan::pipeline
