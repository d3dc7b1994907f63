// Scenes from CSV tables. Headers are matched by name, not position, because Gwyddion and ImageJ
// put a row-number column first and name units in the header ("X (µm)"). The scene is checked
// by the JSON reader itself before it is returned, so a table can never make a scene that
// `nanoplan plan` would refuse.
#include <nanoplan/io/json.hpp>
#include <nanoplan/io/tables.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <vector>

namespace nanoplan::io {
namespace {

using json = nlohmann::json;

struct Table {
  std::vector<std::string> header;             // normalised names
  std::vector<std::vector<std::string>> rows;  // cells, trimmed
  std::vector<int> line;                       // source line of each row
};

std::string trim(std::string s) {
  auto blank = [](unsigned char c) { return std::isspace(c) || c == '"' || c == '\''; };
  while (!s.empty() && blank(s.back())) s.pop_back();
  size_t k = 0;
  while (k < s.size() && blank(s[k])) ++k;
  return s.substr(k);
}

// "X (µm)" and " x [nm] " are both "x": lower case, the unit dropped, spaces trimmed.
std::string normalise(std::string s) {
  if (const size_t cut = s.find_first_of("(["); cut != std::string::npos) s.resize(cut);
  s = trim(s);
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == sep) cells.emplace_back();
  return cells;
}

Table read_table(const std::string& text, const std::string& name) {
  Table t;
  std::istringstream in(text);
  std::string line;
  char sep = ',';
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty() || line[0] == '#') continue;
    if (t.header.empty()) {
      sep = line.find('\t') != std::string::npos  ? '\t'
            : line.find(';') != std::string::npos ? ';'
                                                  : ',';
      for (const std::string& h : split(line, sep)) t.header.push_back(normalise(h));
      continue;
    }
    t.rows.push_back(split(line, sep));
    t.line.push_back(number);
  }
  if (t.header.empty()) throw InputError(name, "", "no header row");
  return t;
}

int column(const Table& t, const std::string& wanted, const std::string& name, bool required) {
  const std::string key = normalise(wanted);
  for (size_t k = 0; k < t.header.size(); ++k)
    if (t.header[k] == key) return static_cast<int>(k);
  if (required) throw InputError(name, "header", "no column named \"" + wanted + "\"");
  return -1;
}

std::string where(const Table& t, size_t row, const std::string& col) {
  return "line " + std::to_string(t.line[row]) + ", column " + col;
}

const std::string& cell(const Table& t, size_t row, int col, const std::string& name) {
  if (static_cast<size_t>(col) >= t.rows[row].size())
    throw InputError(name, where(t, row, t.header[col]), "missing value");
  return t.rows[row][col];
}

double number(const Table& t, size_t row, int col, const std::string& name) {
  const std::string& text = cell(t, row, col, name);
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    throw InputError(name, where(t, row, t.header[col]), "not a number: \"" + text + "\"");
  return v;
}

struct Mapping {  // a table coordinate to a scene coordinate
  const TableOptions& o;
  double x(double v) const { return v * o.scale; }
  double y(double v) const { return (o.image_height ? *o.image_height - v : v) * o.scale; }
};

json placed_items(const std::string& text, const std::string& name, const TableOptions& o,
                  const char* prefix) {
  const Table t = read_table(text, name);
  const int cx = column(t, o.x_column, name, true), cy = column(t, o.y_column, name, true);
  const int cid = column(t, o.id_column, name, false),
            ctype = column(t, o.type_column, name, false);
  const Mapping map{o};
  json items = json::array();
  for (size_t r = 0; r < t.rows.size(); ++r) {
    json item = {{"id", cid >= 0 ? cell(t, r, cid, name) : prefix + std::to_string(r + 1)},
                 {"at", {map.x(number(t, r, cx, name)), map.y(number(t, r, cy, name))}}};
    if (ctype >= 0 && !cell(t, r, ctype, name).empty()) item["type"] = cell(t, r, ctype, name);
    items.push_back(item);
  }
  return items;
}

// Obstacle rows `obstacle,x,y[,clearance]`: consecutive rows with one id make one polygon.
json obstacle_rows(const std::string& text, const std::string& name, const TableOptions& o) {
  const Table t = read_table(text, name);
  const int cid = column(t, "obstacle", name, true), cx = column(t, o.x_column, name, true),
            cy = column(t, o.y_column, name, true), cc = column(t, "clearance", name, false);
  const Mapping map{o};
  json list = json::array();
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const std::string& id = cell(t, r, cid, name);
    if (list.empty() || list.back()["id"] != id)
      list.push_back({{"id", id}, {"clearance", o.clearance}, {"polygon", json::array()}});
    if (cc >= 0 && static_cast<size_t>(cc) < t.rows[r].size() && !t.rows[r][cc].empty())
      list.back()["clearance"] = number(t, r, cc, name) * o.scale;
    list.back()["polygon"].push_back(
        {map.x(number(t, r, cx, name)), map.y(number(t, r, cy, name))});
  }
  return list;
}

// A JSON polygon list in table coordinates: scaled and flipped like the particles.
json obstacle_json(const std::string& text, const std::string& name, const TableOptions& o) {
  json list;
  try {
    list = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(name, "", std::string("malformed JSON: ") + e.what());
  }
  if (!list.is_array()) throw InputError(name, "", "expected an array of obstacles");
  const Mapping map{o};
  for (size_t i = 0; i < list.size(); ++i) {
    json& ob = list[i];
    const std::string at = "[" + std::to_string(i) + "]";
    if (!ob.is_object() || !ob.contains("polygon") || !ob["polygon"].is_array())
      throw InputError(name, at, "expected an object with a polygon");
    if (!ob.contains("id")) ob["id"] = "w" + std::to_string(i + 1);
    ob["clearance"] = ob.contains("clearance") && ob["clearance"].is_number()
                          ? ob["clearance"].get<double>() * o.scale
                          : o.clearance;
    for (auto& p : ob["polygon"]) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
        throw InputError(name, at + ".polygon", "expected [x, y] points");
      p = json::array({map.x(p[0].get<double>()), map.y(p[1].get<double>())});
    }
  }
  return list;
}

}  // namespace

Scene scene_from_tables(const std::string& objects, const std::string& objects_name,
                        const std::string& destinations, const std::string& destinations_name,
                        const std::string& obstacles, const std::string& obstacles_name,
                        const TableOptions& o) {
  if (!(o.scale > 0) || !std::isfinite(o.scale)) throw InputError("", "--scale", "must be > 0");
  if (!(o.radius > 0)) throw InputError("", "--radius", "must be > 0");
  if (!(o.clearance >= 0)) throw InputError("", "--clearance", "must be >= 0");
  json doc = {{"format", "nanoplan-scene/1"},
              {"units", o.units},
              {"object_radius", o.radius},
              {"objects", placed_items(objects, objects_name, o, "o")},
              {"destinations", placed_items(destinations, destinations_name, o, "d")}};
  if (o.interference) doc["interference"] = *o.interference;
  json types = json::array();
  for (const char* field : {"objects", "destinations"})
    for (const auto& item : doc[field])
      if (item.contains("type") && item["type"] != "default" &&
          std::find(types.begin(), types.end(), json{{"name", item["type"]}}) == types.end())
        types.push_back({{"name", item["type"]}});
  if (!types.empty()) doc["types"] = types;
  if (!obstacles.empty()) {
    const bool is_json = obstacles.find_first_not_of(" \t\r\n") != std::string::npos &&
                         obstacles[obstacles.find_first_not_of(" \t\r\n")] == '[';
    doc["obstacles"] = is_json ? obstacle_json(obstacles, obstacles_name, o)
                               : obstacle_rows(obstacles, obstacles_name, o);
  }
  const TipModel none;
  const TipModel& t = o.tip;
  if (t.push_speed != none.push_speed || t.travel_speed != none.travel_speed ||
      t.tip_radius != none.tip_radius || t.land_s != none.land_s || t.lift_s != none.lift_s ||
      t.reapproach_deg != none.reapproach_deg) {
    json robot = {{"tip_radius", t.tip_radius},
                  {"land_s", t.land_s},
                  {"lift_s", t.lift_s},
                  {"reapproach_deg", t.reapproach_deg}};
    if (t.push_speed != 0) robot["push_speed"] = t.push_speed;  // one speed alone is refused
    if (t.travel_speed != 0) robot["travel_speed"] = t.travel_speed;
    doc["robot"] = robot;
  }
  // The contract's own reader checks the result (simple polygons, unique ids, magnitudes).
  return parse_scene(doc.dump(), "<scene from " + objects_name + ">");
}

}  // namespace nanoplan::io

namespace nanoplan::io {
namespace {

Observed observed_json(const std::string& text, const std::string& name) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(name, "", std::string("malformed JSON: ") + e.what());
  }
  if (!doc.is_object() || !doc.contains("objects") || !doc["objects"].is_array())
    throw InputError(name, "", "expected {\"objects\": [...]}");
  Observed out;
  out.named = true;
  const json& list = doc["objects"];
  for (size_t i = 0; i < list.size(); ++i) {
    const json& o = list[i];
    const std::string at = "objects[" + std::to_string(i) + "]";
    if (!o.is_object() || !o.contains("at") || !o["at"].is_array() || o["at"].size() != 2 ||
        !o["at"][0].is_number() || !o["at"][1].is_number())
      throw InputError(name, at + ".at", "expected [x, y]");
    Object ob;
    ob.at = Point{o["at"][0].get<double>(), o["at"][1].get<double>()};
    if (!std::isfinite(ob.at.x) || !std::isfinite(ob.at.y))
      throw InputError(name, at + ".at", "coordinates must be finite");
    if (o.contains("id") && o["id"].is_string())
      ob.id = o["id"].get<std::string>();
    else
      out.named = false;
    if (o.contains("type") && o["type"].is_string()) ob.type = o["type"].get<std::string>();
    out.objects.push_back(std::move(ob));
  }
  if (!out.named)
    for (auto& ob : out.objects) ob.id.clear();
  return out;
}

}  // namespace

Observed read_observed(const std::string& text, const std::string& name,
                       const TableOptions& options) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') return observed_json(text, name);
  const Table t = read_table(text, name);
  const int cx = column(t, options.x_column, name, true),
            cy = column(t, options.y_column, name, true);
  const int cid = column(t, options.id_column, name, false),
            ctype = column(t, options.type_column, name, false);
  const Mapping map{options};
  Observed out;
  out.named = cid >= 0;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    Object ob;
    ob.at = Point{map.x(number(t, r, cx, name)), map.y(number(t, r, cy, name))};
    if (cid >= 0) ob.id = cell(t, r, cid, name);
    if (ctype >= 0 && !cell(t, r, ctype, name).empty()) ob.type = cell(t, r, ctype, name);
    out.objects.push_back(std::move(ob));
  }
  return out;
}

}  // namespace nanoplan::io
