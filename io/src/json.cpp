#include <nanoplan/io/json.hpp>

#include <nanoplan/model/names.hpp>
#include <nanoplan/model/options.hpp>
#include <nanoplan/model/polygon.hpp>
#include "json_writer.hpp"
#include "strict_json.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <unordered_set>

namespace nanoplan::io {
namespace {

using json = nlohmann::json;
constexpr double kMaxMagnitude = 1e15;

// Walks a parsed document with the JSON path of every value at hand for error messages.
class Reader {
 public:
  // Scenes keep every number within 1e15 in magnitude; a plan's numbers need only be finite
  // (costs are sums, and detours run a clearance beyond the scene's coordinates).
  explicit Reader(std::string file, double max_magnitude = kMaxMagnitude)
      : file_(std::move(file)), max_magnitude_(max_magnitude) {}

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw InputError(file_, path, problem);
  }

  const char* type_name(const json& v) const {
    switch (v.type()) {
      case json::value_t::null:
        return "null";
      case json::value_t::boolean:
        return "a boolean";
      case json::value_t::string:
        return "a string";
      case json::value_t::array:
        return "an array";
      case json::value_t::object:
        return "an object";
      case json::value_t::binary:
        return "binary";
      case json::value_t::discarded:
        return "nothing";
      default:
        return "a number";
    }
  }

  void expect_object(const json& v, const std::string& path,
                     std::initializer_list<const char*> allowed) const {
    if (!v.is_object()) fail(path, std::string("expected an object, got ") + type_name(v));
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (it.key() == "extra") {
        if (!it.value().is_object()) fail(join(path, "extra"), "expected an object");
        continue;
      }
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) fail(join(path, it.key()), "unknown field \"" + it.key() + "\"");
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string index(const std::string& path, size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

  const json& require(const json& obj, const std::string& path, const char* key) const {
    auto it = obj.find(key);
    if (it == obj.end())
      fail(join(path, key), std::string("missing required field \"") + key + "\"");
    return *it;
  }

  double number(const json& v, const std::string& path) const {
    if (!v.is_number()) fail(path, std::string("expected a number, got ") + type_name(v));
    double d = v.get<double>();
    if (!std::isfinite(d)) fail(path, "number is not finite");
    if (std::fabs(d) > max_magnitude_) fail(path, "magnitude above 1e15");
    return d == 0 ? 0.0 : d;  // -0 and 0 are the same coordinate
  }

  // An integer in [-1e9, 1e9] (a destination's priority level).
  long priority(const json& v, const std::string& path) const {
    if (!v.is_number_integer()) fail(path, std::string("expected an integer, got ") + type_name(v));
    const bool huge = v.is_number_unsigned() && v.get<unsigned long long>() > 1000000000ULL;
    const long long q = huge ? 0 : v.get<long long>();
    if (huge || q < -1000000000LL || q > 1000000000LL) fail(path, "priority out of [-1e9, 1e9]");
    return static_cast<long>(q);
  }

  std::string string(const json& v, const std::string& path) const {
    if (!v.is_string()) fail(path, std::string("expected a string, got ") + type_name(v));
    return v.get<std::string>();
  }

  Point point(const json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != 2) fail(path, "expected a point [x, y]");
    return Point{coordinate(v[0], path, 0), coordinate(v[1], path, 1)};
  }

  // number(v[k]), the element's path built only to name a problem (a million points are read).
  double coordinate(const json& v, const std::string& path, size_t k) const {
    if (v.is_number()) {
      const double d = v.get<double>();
      if (std::isfinite(d) && std::fabs(d) <= max_magnitude_) return d == 0 ? 0.0 : d;
    }
    return number(v, index(path, k));
  }

  const json& array(const json& v, const std::string& path) const {
    if (!v.is_array()) fail(path, std::string("expected an array, got ") + type_name(v));
    return v;
  }

  std::string file_;
  double max_magnitude_;
};

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g",
                v);  // round-trips; short for the round bounds in messages
  return buf;
}

// The first item whose id an earlier item has, or items.size(). An open-addressing table of item
// indices with a tag of each id's hash: a million ids in one flat array, where a node-based set
// costs an allocation and a cache miss or two per id.
template <class Item>
size_t first_repeated_id(const std::vector<Item>& items) {
  struct Slot {
    std::uint32_t tag = 0;  // 0: empty; else the hash's upper bits with the lowest bit set
    std::uint32_t item = 0;
  };
  size_t capacity = 16;
  while (capacity < 2 * items.size()) capacity *= 2;
  std::vector<Slot> table(capacity);
  const std::hash<std::string_view> hash;
  for (size_t i = 0; i < items.size(); ++i) {
    const size_t h = hash(items[i].id);
    const auto tag = static_cast<std::uint32_t>(h >> 32) | 1u;
    for (size_t k = h & (capacity - 1);; k = (k + 1) & (capacity - 1)) {
      Slot& slot = table[k];
      if (slot.tag == 0) {
        slot = Slot{tag, static_cast<std::uint32_t>(i)};
        break;
      }
      if (slot.tag == tag && items[slot.item].id == items[i].id) return i;
    }
  }
  return items.size();
}

template <class Item>
void check_unique_ids(const Reader& r, const std::vector<Item>& items, const std::string& field) {
  if (items.size() > std::numeric_limits<std::uint32_t>::max())
    r.fail(field, "more than 4294967295 entries");
  const size_t i = first_repeated_id(items);
  if (i < items.size())
    r.fail(Reader::index(field, i) + ".id", "duplicate id \"" + items[i].id + "\"");
}

}  // namespace

namespace {

// `types`: names unique; a type without a radius of its own takes object_radius.
void read_types(const Reader& r, const json& doc, Scene& s) {
  if (auto it = doc.find("types"); it != doc.end()) {
    const json& a = r.array(*it, "types");
    std::unordered_set<std::string> names;
    for (size_t i = 0; i < a.size(); ++i) {
      std::string p = Reader::index("types", i);
      r.expect_object(a[i], p, {"name", "radius"});
      ObjectType t;
      t.name = r.string(r.require(a[i], p, "name"), p + ".name");
      if (t.name.empty()) r.fail(p + ".name", "must not be empty");
      if (!names.insert(t.name).second) r.fail(p + ".name", "duplicate type \"" + t.name + "\"");
      t.radius = s.object_radius;
      if (auto rit = a[i].find("radius"); rit != a[i].end()) {
        t.radius = r.number(*rit, p + ".radius");
        if (!(t.radius > 0)) r.fail(p + ".radius", "must be > 0");
      }
      s.types.push_back(t);
    }
  }
  // A type without a radius of its own takes object_radius, whichever order the fields came in.
  if (auto it = doc.find("types"); it != doc.end())
    for (size_t i = 0; i < s.types.size(); ++i)
      if (!(*it)[i].contains("radius")) s.types[i].radius = s.object_radius;
}

// `objects` and `destinations`, with declared types; those the strict parse read straight
// (`placed`) have their fields checked already.
void read_objects_and_destinations(const Reader& r, StrictDocument& placed, Scene& s) {
  const json& doc = placed.doc;
  auto type_known = [&](const std::string& t) {
    if (t == "default") return true;
    for (const auto& d : s.types)
      if (d.name == t) return true;
    return false;
  };
  auto read_placed = [&](const char* field, auto& out, auto& captured) {
    const json& a = r.array(r.require(doc, "", field), field);
    if (captured) {
      out = std::move(*captured);
      for (size_t i = 0; i < out.size(); ++i)
        if (!type_known(out[i].type))
          r.fail(Reader::index(field, i) + ".type", "type \"" + out[i].type + "\" is not declared");
      return;
    }
    out.reserve(a.size());
    // Field paths are built in reused buffers: a million objects must not cost four million
    // string allocations for messages that are almost never printed.
    std::string p, leaf;
    auto at_leaf = [&](const char* name) -> const std::string& {
      return leaf.assign(p).append(name);
    };
    for (size_t i = 0; i < a.size(); ++i) {
      p.assign(field).append("[").append(std::to_string(i)).append("]");
      using Item = typename std::decay_t<decltype(out)>::value_type;
      constexpr bool destination = std::is_same_v<Item, Destination>;
      if constexpr (destination)
        r.expect_object(a[i], p, {"id", "at", "type", "priority"});
      else
        r.expect_object(a[i], p, {"id", "at", "type"});
      Item item;
      item.id = r.string(r.require(a[i], p, "id"), at_leaf(".id"));
      item.at = r.point(r.require(a[i], p, "at"), at_leaf(".at"));
      if (auto t = a[i].find("type"); t != a[i].end()) item.type = r.string(*t, at_leaf(".type"));
      if constexpr (destination)
        if (auto q = a[i].find("priority"); q != a[i].end())
          item.priority = r.priority(*q, at_leaf(".priority"));
      if (!type_known(item.type))
        r.fail(at_leaf(".type"), "type \"" + item.type + "\" is not declared");
      out.push_back(std::move(item));
    }
  };
  read_placed("objects", s.objects, placed.objects);
  read_placed("destinations", s.destinations, placed.destinations);
  check_unique_ids(r, s.objects, "objects");
  check_unique_ids(r, s.destinations, "destinations");
}

// `obstacles`: polygons normalised (repeats dropped, counter-clockwise) and checked simple.
void read_obstacles(const Reader& r, const json& doc, Scene& s) {
  if (auto it = doc.find("obstacles"); it != doc.end()) {
    const json& a = r.array(*it, "obstacles");
    for (size_t i = 0; i < a.size(); ++i) {
      std::string p = Reader::index("obstacles", i);
      r.expect_object(a[i], p, {"id", "clearance", "polygon"});
      Obstacle o;
      o.id = r.string(r.require(a[i], p, "id"), p + ".id");
      o.clearance = r.number(r.require(a[i], p, "clearance"), p + ".clearance");
      if (o.clearance < 0) r.fail(p + ".clearance", "must be >= 0");
      const json& poly = r.array(r.require(a[i], p, "polygon"), p + ".polygon");
      std::vector<Point> raw;
      for (size_t k = 0; k < poly.size(); ++k)
        raw.push_back(r.point(poly[k], Reader::index(p + ".polygon", k)));
      if (raw.empty()) r.fail(p + ".polygon", "needs at least 1 vertex");
      o.polygon = drop_repeated_vertices(raw);
      if (o.polygon.size() <= 2 && o.clearance <= 0)
        r.fail(p + ".clearance", "must be > 0 for a point or segment obstacle");
      if (o.polygon.size() >= 3) {
        std::string why = polygon_simplicity_problem(o.polygon);
        if (!why.empty()) r.fail(p + ".polygon", "polygon is not simple: " + why);
        if (!is_counter_clockwise(o.polygon)) std::reverse(o.polygon.begin(), o.polygon.end());
      }
      s.obstacles.push_back(std::move(o));
    }
    check_unique_ids(r, s.obstacles, "obstacles");
  }
}

// The tip model beside `robot.start`: both speeds or neither, every field in its range.
void read_tip_model(const Reader& r, const json& robot, TipModel& m) {
  // Reads robot.<name> when present: >= 0 (> 0 when `positive`), at most `hi`.
  auto field = [&](const char* name, bool positive, double hi, double& out) {
    auto it = robot.find(name);
    if (it == robot.end()) return false;
    const std::string p = std::string("robot.") + name;
    out = r.number(*it, p);
    if (positive ? !(out > 0) : out < 0) r.fail(p, positive ? "must be > 0" : "must be >= 0");
    if (out > hi) r.fail(p, "must be at most 180 degrees");
    return true;
  };
  const double any = 1e15;  // the reader's own magnitude limit
  field("tip_radius", false, any, m.tip_radius);
  const bool push = field("push_speed", true, any, m.push_speed);
  const bool travel = field("travel_speed", true, any, m.travel_speed);
  if (push != travel)
    r.fail(push ? "robot.push_speed" : "robot.travel_speed",
           "push_speed and travel_speed go together (the time model needs both)");
  field("land_s", false, any, m.land_s);
  field("lift_s", false, any, m.lift_s);
  field("reapproach_deg", false, 180, m.reapproach_deg);
}

// `robot` and `workspace`.
void read_robot_and_workspace(const Reader& r, const json& doc, Scene& s) {
  if (auto it = doc.find("robot"); it != doc.end()) {
    r.expect_object(*it, "robot",
                    {"start", "tip_radius", "push_speed", "travel_speed", "land_s", "lift_s",
                     "reapproach_deg"});
    if (auto st = it->find("start"); st != it->end()) s.robot_start = r.point(*st, "robot.start");
    read_tip_model(r, *it, s.tip);
  }
  if (auto it = doc.find("workspace"); it != doc.end()) {
    r.expect_object(*it, "workspace", {"min", "max"});
    Workspace w{r.point(r.require(*it, "workspace", "min"), "workspace.min"),
                r.point(r.require(*it, "workspace", "max"), "workspace.max")};
    if (w.min.x > w.max.x || w.min.y > w.max.y) r.fail("workspace", "min must not exceed max");
    s.workspace = w;
  }
}

// `options`, through the model's option table.
void read_options(const Reader& r, const json& doc, Scene& s, const std::string& file) {
  if (auto it = doc.find("options"); it != doc.end()) {
    if (!it->is_object()) r.fail("options", "expected an object");
    for (auto o = it->begin(); o != it->end(); ++o) {
      if (o.key() == "extra") continue;
      std::string path = "options." + o.key();
      std::string value;
      if (o->is_string())
        value = o->get<std::string>();
      else if (o->is_boolean())
        value = o->get<bool>() ? "true" : "false";
      else if (o->is_number_integer() || o->is_number_unsigned())
        value = o->dump();
      else if (o->is_number())
        value = format_number(r.number(*o, path));
      else
        r.fail(path, std::string("unexpected ") + r.type_name(*o));
      set_planner_option(s.options, o.key(), value, file, path);
    }
  }
}

// Destinations closer than 1e-9 x scene size cannot both be filled: bad input.
void check_destination_spacing(const Reader& r, const Scene& s) {
  double lo_x = INFINITY, lo_y = INFINITY, hi_x = -INFINITY, hi_y = -INFINITY;
  auto grow = [&](const Point& q) {
    lo_x = std::min(lo_x, q.x), hi_x = std::max(hi_x, q.x);
    lo_y = std::min(lo_y, q.y), hi_y = std::max(hi_y, q.y);
  };
  for (const auto& o : s.objects) grow(o.at);
  for (const auto& d : s.destinations) grow(d.at);
  for (const auto& o : s.obstacles)
    for (const auto& q : o.polygon) grow(q);
  double size = lo_x <= hi_x ? std::max(hi_x - lo_x, hi_y - lo_y) : 0.0;
  double limit = 1e-9 * size;
  std::vector<size_t> order(s.destinations.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return s.destinations[a].at.x < s.destinations[b].at.x; });
  for (size_t i = 0; i < order.size(); ++i) {
    const Point& a = s.destinations[order[i]].at;
    for (size_t j = i + 1; j < order.size(); ++j) {
      const Point& b = s.destinations[order[j]].at;
      if (b.x - a.x > limit) break;
      if (std::hypot(b.x - a.x, b.y - a.y) < limit) {
        size_t later = std::max(order[i], order[j]);
        r.fail(Reader::index("destinations", later) + ".at",
               "destination \"" + s.destinations[later].id +
                   "\" lies within 1e-9 x scene size of \"" +
                   s.destinations[std::min(order[i], order[j])].id + "\"");
      }
    }
  }
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& file) {
  Reader r(file);
  StrictDocument parsed = parse_strict(text, file, /*capture_placed=*/true, kMaxMagnitude);
  const json& doc = parsed.doc;
  r.expect_object(
      doc, "",
      {"format", "units", "object_radius", "interference", "placement_tolerance", "types",
       "objects", "destinations", "obstacles", "robot", "workspace", "options"});
  Scene s;
  if (auto it = doc.find("format"); it != doc.end()) {
    if (r.string(*it, "format") != "nanoplan-scene/1")
      r.fail("format", "expected \"nanoplan-scene/1\"");
  }
  if (auto it = doc.find("units"); it != doc.end()) s.units = r.string(*it, "units");
  if (auto it = doc.find("object_radius"); it != doc.end()) {
    s.object_radius = r.number(*it, "object_radius");
    if (!(s.object_radius > 0)) r.fail("object_radius", "must be > 0");
  }
  if (auto it = doc.find("interference"); it != doc.end()) {
    double v = r.number(*it, "interference");
    if (v < 0) r.fail("interference", "must be >= 0");
    s.interference = v;
  }
  if (auto it = doc.find("placement_tolerance"); it != doc.end()) {
    s.placement_tolerance = r.number(*it, "placement_tolerance");
    if (s.placement_tolerance < 0) r.fail("placement_tolerance", "must be >= 0");
  }
  read_types(r, doc, s);
  read_objects_and_destinations(r, parsed, s);
  read_obstacles(r, doc, s);
  read_robot_and_workspace(r, doc, s);
  read_options(r, doc, s, file);
  if (auto it = doc.find("extra"); it != doc.end()) s.extra_json = it->dump();
  check_destination_spacing(r, s);
  return s;
}

std::string input_name(const std::string& path) {
  return path == "-" ? "<stdin>" : path;
}

std::string read_text_file(const std::string& path) {
  if (path == "-") {  // standard input
    std::ostringstream ss;
    ss << std::cin.rdbuf();
    if (std::cin.bad()) throw InputError(input_name(path), "", "cannot read standard input");
    return ss.str();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  // One read into a buffer of the file's size (a stream copy doubles a large file several
  // times); a pipe, which has no size, is read as a stream.
  in.seekg(0, std::ios::end);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : -1;
  if (size < 0) {
    in.clear();
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  in.seekg(0);
  std::string text(static_cast<size_t>(size), '\0');
  if (!in.read(text.data(), size)) throw InputError(path, "", "cannot read file");
  return text;
}

Scene read_scene_file(const std::string& path) {
  return parse_scene(read_text_file(path), input_name(path));
}
Plan read_plan_file(const std::string& path) {
  return parse_plan(read_text_file(path), input_name(path));
}

void write_text_file_atomically(const std::string& path, const std::string& content) {
  std::string tmp = path + ".tmp-nanoplan";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, "", "cannot write file");
    out << content;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw InputError(path, "", "cannot write file");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(path, "", "cannot write file");
  }
}

namespace {

// `objects` or `destinations`: fields left out where they hold their defaults.
template <class Item>
void write_placed(JsonWriter& w, const std::vector<Item>& items) {
  w.begin_array();
  for (const Item& it : items) {
    w.begin_object();
    w.key("at");
    w.point(it.at.x, it.at.y);
    w.field("id", it.id);
    if constexpr (std::is_same_v<Item, Destination>) {
      if (it.priority != 0) {
        w.field("priority", static_cast<long long>(it.priority));
      }
    }
    if (it.type != "default") {
      w.field("type", it.type);
    }
    w.end_object();
  }
  w.end_array();
}

// A polygon or a path: an array of [x, y].
void write_points(JsonWriter& w, const std::vector<Point>& points) {
  w.begin_array();
  for (const Point& q : points) w.point(q.x, q.y);
  w.end_array();
}

void write_obstacles(JsonWriter& w, const std::vector<Obstacle>& obstacles) {
  w.begin_array();
  for (const Obstacle& o : obstacles) {
    w.begin_object();
    w.field("clearance", o.clearance);
    w.field("id", o.id);
    w.key("polygon");
    write_points(w, o.polygon);
    w.end_object();
  }
  w.end_array();
}

// `robot`: only what differs from the defaults (an empty object is left out).
json robot_json(const Scene& s) {
  auto point_json = [](const Point& p) { return json::array({p.x, p.y}); };
  json robot = json::object();
  if (s.robot_start) robot["start"] = point_json(*s.robot_start);
  const TipModel none;
  if (s.tip.tip_radius != none.tip_radius) robot["tip_radius"] = s.tip.tip_radius;
  if (s.tip.timed())
    robot["push_speed"] = s.tip.push_speed, robot["travel_speed"] = s.tip.travel_speed;
  if (s.tip.land_s != none.land_s) robot["land_s"] = s.tip.land_s;
  if (s.tip.lift_s != none.lift_s) robot["lift_s"] = s.tip.lift_s;
  if (s.tip.reapproach_deg != none.reapproach_deg) robot["reapproach_deg"] = s.tip.reapproach_deg;
  return robot;
}

// `options`: the changed ones, each as the JSON type its text reads as.
json options_json(const Scene& s) {
  json options = json::object();
  for (const auto& [name, text] : changed_planner_options(s.options)) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text == "true" || text == "false")
      options[name] = text == "true";
    else if (!text.empty() && *end == '\0' && text.find_first_of(".eE") == std::string::npos)
      options[name] = std::stoll(text);
    else if (!text.empty() && *end == '\0')
      options[name] = v;
    else
      options[name] = text;
  }
  return options;
}

void write_strings(JsonWriter& w, const std::vector<std::string>& items) {
  w.begin_array();
  for (const std::string& item : items) w.value(item);
  w.end_array();
}

}  // namespace

// Keys in byte order, as the writer requires (and as a document would print them).
std::string write_scene(const Scene& s) {
  JsonWriter w;
  w.begin_object();
  w.key("destinations");
  write_placed(w, s.destinations);
  if (!s.extra_json.empty()) {
    w.field("extra", json::parse(s.extra_json));
  }
  w.field("format", "nanoplan-scene/1");
  if (s.interference) {
    w.field("interference", *s.interference);
  }
  w.field("object_radius", s.object_radius);
  w.key("objects");
  write_placed(w, s.objects);
  w.key("obstacles");
  write_obstacles(w, s.obstacles);
  if (const json options = options_json(s); !options.empty()) {
    w.field("options", options);
  }
  if (s.placement_tolerance > 0) {
    w.field("placement_tolerance", s.placement_tolerance);
  }
  if (const json robot = robot_json(s); !robot.empty()) {
    w.field("robot", robot);
  }
  if (!s.types.empty()) {
    w.key("types");
    w.begin_array();
    for (const auto& ty : s.types) {
      w.begin_object();
      w.field("name", ty.name);
      w.field("radius", ty.radius);
      w.end_object();
    }
    w.end_array();
  }
  w.field("units", s.units);
  if (s.workspace) {
    w.key("workspace");
    w.begin_object();
    w.key("max");
    w.point(s.workspace->max.x, s.workspace->max.y);
    w.key("min");
    w.point(s.workspace->min.x, s.workspace->min.y);
    w.end_object();
  }
  w.end_object();
  return w.finish();
}

namespace {

void write_steps(JsonWriter& w, const std::vector<Step>& steps) {
  w.begin_array();
  for (const Step& st : steps) {
    w.begin_object();
    w.key("destination");
    if (st.destination)
      w.value(*st.destination);
    else
      w.null();
    w.field("kind", to_string(st.kind));
    w.field("object", st.object);
    w.key("path");
    write_points(w, st.path);
    w.end_object();
  }
  w.end_array();
}

// Counts as integers, times and lengths as doubles, by name.
void write_stats(JsonWriter& w, const PlanStats& stats) {
  struct Entry {
    std::string_view name;
    double value;
    bool is_count;
  };
  std::vector<Entry> entries;
  for_each_stat(stats, [&entries](const char* name, double value, bool is_count) {
    entries.push_back(Entry{name, value, is_count});
  });
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.name < b.name; });
  w.begin_object();
  for (const Entry& e : entries) {
    w.key(e.name);
    if (e.is_count)
      w.value(static_cast<long long>(static_cast<long>(e.value)));
    else
      w.value(e.value);
  }
  w.end_object();
}

}  // namespace

// Keys in byte order, as the writer requires (and as a document would print them).
std::string write_plan(const Plan& p) {
  JsonWriter w;
  w.begin_object();
  w.key("cost");
  w.begin_object();
  w.field("push", p.cost.push);
  w.field("total", p.cost.total);
  w.field("travel", p.cost.travel);
  w.end_object();
  w.field("format", "nanoplan-plan/1");
  w.field("message", p.message);
  w.key("reasons");
  std::map<std::string_view, Reason> reasons;  // by id; a repeated one keeps its last reason
  for (const auto& [d, why] : p.reasons) reasons[d] = why;
  w.begin_object();
  for (const auto& [d, why] : reasons) {
    w.field(d, to_string(why));
  }
  w.end_object();
  w.key("stats");
  write_stats(w, p.stats);
  w.field("status", to_string(p.status));
  w.key("steps");
  write_steps(w, p.steps);
  w.key("stuck");
  write_strings(w, p.stuck);
  w.key("unreachable");
  write_strings(w, p.unreachable);
  w.end_object();
  return w.finish();
}

Plan parse_plan(const std::string& text, const std::string& file) {
  Reader r(file, std::numeric_limits<double>::max());
  const json doc = parse_strict(text, file).doc;
  if (!doc.is_object()) r.fail("", "not a plan: expected a JSON object");
  if (auto it = doc.find("format"); it != doc.end())
    if (!it->is_string() || it->get<std::string>() != "nanoplan-plan/1")
      r.fail("format", "expected \"nanoplan-plan/1\"");
  Plan p;
  auto status = parse_plan_status(r.string(r.require(doc, "", "status"), "status"));
  if (!status) r.fail("status", "expected \"ok\" or \"infeasible\"");
  p.status = *status;
  if (auto it = doc.find("message"); it != doc.end()) p.message = r.string(*it, "message");
  auto strings = [&](const char* field, std::vector<std::string>& out) {
    if (auto it = doc.find(field); it != doc.end()) {
      const json& a = r.array(*it, field);
      for (size_t i = 0; i < a.size(); ++i) out.push_back(r.string(a[i], Reader::index(field, i)));
    }
  };
  strings("unreachable", p.unreachable);
  strings("stuck", p.stuck);
  if (auto it = doc.find("reasons"); it != doc.end()) {
    if (!it->is_object()) r.fail("reasons", "expected an object");
    for (auto e = it->begin(); e != it->end(); ++e) {
      const std::string path = "reasons." + e.key();
      auto why = parse_reason(r.string(*e, path));
      if (!why)
        r.fail(path,
               "unknown reason \"" + e->get<std::string>() +
                   "\"; expected forbidden, disconnected, too_few, crowded, cycle or gave_up");
      p.reasons.emplace_back(e.key(), *why);
    }
  }
  const json& steps = r.array(r.require(doc, "", "steps"), "steps");
  for (size_t i = 0; i < steps.size(); ++i) {
    std::string sp = Reader::index("steps", i);
    r.expect_object(steps[i], sp, {"object", "destination", "kind", "path"});
    Step st;
    st.object = r.string(r.require(steps[i], sp, "object"), sp + ".object");
    const json& d = r.require(steps[i], sp, "destination");
    if (!d.is_null()) st.destination = r.string(d, sp + ".destination");
    auto kind = parse_step_kind(r.string(r.require(steps[i], sp, "kind"), sp + ".kind"));
    if (!kind) r.fail(sp + ".kind", "expected \"direct\", \"detour\" or \"buffer\"");
    st.kind = *kind;
    const json& path = r.array(r.require(steps[i], sp, "path"), sp + ".path");
    if (path.empty()) r.fail(sp + ".path", "needs at least 1 point");
    for (size_t k = 0; k < path.size(); ++k)
      st.path.push_back(r.point(path[k], Reader::index(sp + ".path", k)));
    p.steps.push_back(std::move(st));
  }
  if (auto it = doc.find("cost"); it != doc.end()) {
    if (!it->is_object()) r.fail("cost", "expected an object");
    auto field = [&](const char* k, double& out) {
      out = r.number(r.require(*it, "cost", k), std::string("cost.") + k);
    };
    field("push", p.cost.push);
    field("travel", p.cost.travel);
    field("total", p.cost.total);
  } else {
    r.fail("cost", "missing required field \"cost\"");
  }
  if (auto it = doc.find("stats"); it != doc.end() && it->is_object())
    for (auto e = it->begin(); e != it->end(); ++e)
      if (e->is_number()) set_stat(p.stats, e.key(), e->get<double>());  // unknown: a newer plan
  return p;
}

}  // namespace nanoplan::io
