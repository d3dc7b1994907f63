#include "detour_store.hpp"

#include <cstring>
#include <stdexcept>

namespace nanoplan::pipeline {

bool DetourStore::same(const Part& part, bool whole, const Point* begin, std::size_t count) const {
  if (part.whole != whole || part.count != count) return false;
  // Bit for bit, as the key compares them (-0.0 and 0.0 are two parts).
  return count == 0 || std::memcmp(&points_[part.first], begin, count * sizeof(Point)) == 0;
}

int DetourStore::add(const Polyline& path, const Point& from, const Point& to) {
  if (path.size() < 2) throw std::invalid_argument("DetourStore::add: a path of one point");
  const bool whole = path.front() != from || path.back() != to;
  const Point* begin = whole ? path.data() : path.data() + 1;
  const std::size_t count = whole ? path.size() : path.size() - 2;
  if (last_ >= 0 && same(parts_[static_cast<std::size_t>(last_)], whole, begin, count))
    return last_;
  key_.assign(1 + count * sizeof(Point), '\0');  // its memory reused: no allocation per path
  key_[0] = whole ? 1 : 0;
  if (count > 0) std::memcpy(&key_[1], begin, count * sizeof(Point));
  if (const auto it = handle_of_.find(key_); it != handle_of_.end()) return last_ = it->second;
  const int h = static_cast<int>(parts_.size());
  handle_of_.emplace(key_, h);
  parts_.push_back(Part{points_.size(), count, whole});
  points_.insert(points_.end(), begin, begin + count);
  return last_ = h;
}

Polyline DetourStore::path(int h, const Point& from, const Point& to) const {
  Polyline out;
  path_into(h, from, to, out);
  return out;
}

void DetourStore::path_into(int h, const Point& from, const Point& to, Polyline& out) const {
  if (h < 0 || static_cast<std::size_t>(h) >= parts_.size())
    throw std::invalid_argument("DetourStore::path: no such handle");
  const Part& part = parts_[static_cast<std::size_t>(h)];
  const auto first = points_.begin() + static_cast<std::ptrdiff_t>(part.first);
  const auto last = first + static_cast<std::ptrdiff_t>(part.count);
  out.clear();
  if (part.whole) return out.assign(first, last);
  out.reserve(part.count + 2);
  out.push_back(from);
  out.insert(out.end(), first, last);
  out.push_back(to);
}

}  // namespace nanoplan::pipeline
