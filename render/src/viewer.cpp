// The viewer page: the scene and plan as one JSON object in a <script type="application/json">
// of the page template (render/src/viewer.html, compiled in), which draws it on a canvas.
#include "viewer_page.hpp"

#include <nanoplan/model/measure.hpp>
#include <nanoplan/model/names.hpp>
#include <nanoplan/render/viewer.hpp>

#include <nlohmann/json.hpp>

#include <map>

namespace nanoplan::render {
namespace {

using nlohmann::json;

json flat(const std::vector<Point>& points) {
  json a = json::array();
  for (const Point& p : points) a.push_back(p.x), a.push_back(p.y);
  return a;
}

json xy(const Point& p) {
  return json::array({p.x, p.y});
}

json scene_json(const Scene& s, const std::vector<geometry::Region>& cspace) {
  json objects{{"x", json::array()},
               {"y", json::array()},
               {"r", json::array()},
               {"id", json::array()},
               {"type", json::array()}};
  for (const auto& o : s.objects) {
    objects["x"].push_back(o.at.x), objects["y"].push_back(o.at.y);
    objects["r"].push_back(type_radius(s, o.type));
    objects["id"].push_back(o.id), objects["type"].push_back(o.type);
  }
  json dests = objects;
  for (auto& [key, column] : dests.items()) column = json::array();
  for (const auto& d : s.destinations) {
    dests["x"].push_back(d.at.x), dests["y"].push_back(d.at.y);
    dests["r"].push_back(type_radius(s, d.type));
    dests["id"].push_back(d.id), dests["type"].push_back(d.type);
  }
  json obstacles = json::array(), regions = json::array();
  for (const auto& o : s.obstacles) obstacles.push_back(flat(o.polygon));
  for (const auto& r : cspace) {
    regions.push_back(flat(r.outer));
    for (const auto& h : r.holes) regions.push_back(flat(h));
  }
  json out{{"units", s.units},       {"objects", objects}, {"destinations", dests},
           {"obstacles", obstacles}, {"regions", regions}, {"workspace", nullptr},
           {"robot_start", nullptr}};
  if (s.workspace)
    out["workspace"] = {s.workspace->min.x, s.workspace->min.y, s.workspace->max.x,
                        s.workspace->max.y};
  if (s.robot_start) out["robot_start"] = xy(*s.robot_start);
  return out;
}

// Steps as columns, with the push and travel lengths so far (travel from the robot's start,
// when the scene gives one, as the contract's cost counts it).
json steps_json(const Scene& s, const Plan& plan) {
  std::map<std::string, int> object_index, dest_index;
  for (size_t i = 0; i < s.objects.size(); ++i) object_index[s.objects[i].id] = static_cast<int>(i);
  for (size_t i = 0; i < s.destinations.size(); ++i)
    dest_index[s.destinations[i].id] = static_cast<int>(i);
  json steps{{"object", json::array()}, {"destination", json::array()}, {"kind", json::array()},
             {"path", json::array()},   {"push", json::array()},        {"travel", json::array()}};
  double push = 0, travel = 0;
  std::optional<Point> tip = s.robot_start;
  for (const Step& st : plan.steps) {
    steps["object"].push_back(object_index.at(st.object));
    steps["destination"].push_back(st.destination ? dest_index.at(*st.destination) : -1);
    steps["kind"].push_back(static_cast<int>(st.kind));
    steps["path"].push_back(flat(st.path));
    if (tip) travel += distance(*tip, st.path.front());
    push += path_length(st.path);
    tip = st.path.back();
    steps["push"].push_back(push), steps["travel"].push_back(travel);
  }
  return steps;
}

void replace(std::string& page, const std::string& marker, const std::string& with) {
  const size_t at = page.find(marker);
  if (at != std::string::npos) page.replace(at, marker.size(), with);
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s)
    o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

}  // namespace

std::string render_viewer_html(const Scene& scene, const std::vector<geometry::Region>& cspace,
                               const Plan& plan, const ViewerOptions& options) {
  json data = scene_json(scene, cspace);
  data["steps"] = steps_json(scene, plan);
  data["status"] = to_string(plan.status);
  data["cost"] = {
      {"push", plan.cost.push}, {"travel", plan.cost.travel}, {"total", plan.cost.total}};
  std::map<std::string, int> object_index, dest_index;
  for (size_t i = 0; i < scene.objects.size(); ++i)
    object_index[scene.objects[i].id] = static_cast<int>(i);
  for (size_t i = 0; i < scene.destinations.size(); ++i)
    dest_index[scene.destinations[i].id] = static_cast<int>(i);
  data["stuck"] = json::array(), data["unreachable"] = json::array();
  for (const auto& id : plan.stuck)
    if (object_index.count(id)) data["stuck"].push_back(object_index[id]);
  for (const auto& id : plan.unreachable)
    if (dest_index.count(id)) data["unreachable"].push_back(dest_index[id]);
  data["violations"] = json::array();
  if (options.violations)
    for (size_t i = 0; i < options.violations->marks.size(); ++i) {
      const auto& m = options.violations->marks[i];
      data["violations"].push_back({{"place", verify::to_string(m.place)},
                                    {"step", m.step},
                                    {"a", xy(m.a)},
                                    {"b", xy(m.b)},
                                    {"text", options.violations->violations[i]}});
    }
  // Inside a <script>, "</" could end it early: JSON allows "<\/" for it.
  std::string text = data.dump(-1, ' ', false, json::error_handler_t::replace), safe;
  safe.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/')
      safe += "<\\", ++i, safe += '/';
    else
      safe += text[i];
  }
  std::string page = kViewerPage;
  replace(page, "<!--NANOPLAN-TITLE-->", html_escape(options.title));
  replace(page, "<!--NANOPLAN-DATA-->",
          "<script type=\"application/json\" id=\"data\">" + safe + "</script>");
  return page;
}

}  // namespace nanoplan::render
