#include <nanoplan/model/names.hpp>
#include <nanoplan/render/svg.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace nanoplan::render {
namespace {

constexpr double kPanelWidth = 900;  // pixels

struct Frame {
  double x0, y0, x1, y1, k;  // scene box and pixels per unit
  double px(double x) const { return (x - x0) * k; }
  double py(double y) const { return (y1 - y) * k; }
  double width() const { return (x1 - x0) * k; }
  double height() const { return (y1 - y0) * k; }
};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

Frame frame_for(const Scene& s, const std::vector<geometry::Region>& regions) {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  auto grow = [&](const Point& p) {
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  };
  for (const auto& o : s.objects) grow(o.at);
  for (const auto& d : s.destinations) grow(d.at);
  for (const auto& r : regions)
    for (const auto& p : r.outer) grow(p);
  for (const auto& o : s.obstacles)
    for (const auto& p : o.polygon) grow(p);
  if (s.workspace) grow(s.workspace->min), grow(s.workspace->max);
  if (s.robot_start) grow(*s.robot_start);
  if (!(x0 <= x1)) x0 = y0 = 0, x1 = y1 = 1;
  double size = std::max({x1 - x0, y1 - y0, 1e-12});
  double pad = 0.04 * size;
  x0 -= pad, y0 -= pad, x1 += pad, y1 += pad;
  return Frame{x0, y0, x1, y1, kPanelWidth / (x1 - x0)};
}

// Typical spacing between neighbouring markers: markers are sized from it so that a picture
// stays readable from ten objects to thousands.
double typical_spacing(const Scene& s, const Frame& f) {
  std::vector<Point> pts;
  for (const auto& o : s.objects) pts.push_back(o.at);
  for (const auto& d : s.destinations) pts.push_back(d.at);
  if (pts.size() < 2) return (f.x1 - f.x0) / 20;
  std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
  std::vector<double> nn(pts.size(), INFINITY);
  for (size_t i = 0; i < pts.size(); ++i)
    for (size_t j = i + 1; j < pts.size() && pts[j].x - pts[i].x < nn[i]; ++j) {
      double d = std::hypot(pts[j].x - pts[i].x, pts[j].y - pts[i].y);
      if (d > 0) nn[i] = std::min(nn[i], d), nn[j] = std::min(nn[j], d);
    }
  std::vector<double> finite;
  for (double d : nn)
    if (std::isfinite(d)) finite.push_back(d);
  if (finite.empty()) return (f.x1 - f.x0) / 20;
  std::nth_element(finite.begin(), finite.begin() + finite.size() / 2, finite.end());
  return finite[finite.size() / 2];
}

void ring_path(std::ostringstream& o, const Frame& f, const std::vector<Point>& ring) {
  for (size_t i = 0; i < ring.size(); ++i)
    o << (i ? "L" : "M") << num(f.px(ring[i].x)) << " " << num(f.py(ring[i].y));
  o << "Z";
}

const char* kind_colour(StepKind k) {
  switch (k) {
    case StepKind::Direct:
      return "#1f6fd1";
    case StepKind::Detour:
      return "#e07b00";
    case StepKind::Buffer:
      return "#8e44ad";
  }
  return "#1f6fd1";
}

std::string panel(const Scene& s, const std::vector<geometry::Region>& regions,
                  const std::vector<Step>& steps, bool ordered, const Plan* plan, const Frame& f,
                  const std::string& title) {
  std::ostringstream o;
  const double spacing = typical_spacing(s, f);
  const double marker = std::clamp(0.3 * spacing * f.k, 1.0, 14.0);  // pixels
  const double stroke = std::clamp(marker / 4, 0.4, 2.5);
  o << "<rect x=\"0\" y=\"0\" width=\"" << num(f.width()) << "\" height=\"" << num(f.height())
    << "\" fill=\"#ffffff\" stroke=\"#bbbbbb\"/>\n";
  if (s.workspace)
    o << "<rect x=\"" << num(f.px(s.workspace->min.x)) << "\" y=\"" << num(f.py(s.workspace->max.y))
      << "\" width=\"" << num((s.workspace->max.x - s.workspace->min.x) * f.k) << "\" height=\""
      << num((s.workspace->max.y - s.workspace->min.y) * f.k)
      << "\" fill=\"none\" stroke=\"#2c3e50\" stroke-dasharray=\"6 3\"/>\n";
  // C-space regions outlined, obstacles filled.
  o << "<g fill=\"#f4d9d9\" fill-opacity=\"0.5\" stroke=\"#c0392b\" stroke-width=\"0.6\" "
       "fill-rule=\"evenodd\">\n";
  for (const auto& r : regions) {
    o << "<path d=\"";
    ring_path(o, f, r.outer);
    for (const auto& h : r.holes) ring_path(o, f, h);
    o << "\"/>\n";
  }
  o << "</g>\n<g fill=\"#555555\" stroke=\"#333333\" stroke-width=\"1\">\n";
  for (const auto& ob : s.obstacles) {
    if (ob.polygon.size() == 1)
      o << "<circle cx=\"" << num(f.px(ob.polygon[0].x)) << "\" cy=\"" << num(f.py(ob.polygon[0].y))
        << "\" r=\"2\"/>\n";
    else if (ob.polygon.size() == 2)
      o << "<line x1=\"" << num(f.px(ob.polygon[0].x)) << "\" y1=\"" << num(f.py(ob.polygon[0].y))
        << "\" x2=\"" << num(f.px(ob.polygon[1].x)) << "\" y2=\"" << num(f.py(ob.polygon[1].y))
        << "\" stroke-width=\"2.5\"/>\n";
    else {
      o << "<path d=\"";
      ring_path(o, f, ob.polygon);
      o << "\"/>\n";
    }
  }
  o << "</g>\n";
  // Travel (dashed), then pushes by kind, then step numbers.
  if (ordered && !steps.empty()) {
    o << "<g stroke=\"#7f8c8d\" stroke-width=\"" << num(stroke * 0.6)
      << "\" stroke-dasharray=\"3 3\" fill=\"none\">\n";
    std::optional<Point> tip = s.robot_start;
    for (const auto& st : steps) {
      if (tip && !st.path.empty())
        o << "<line x1=\"" << num(f.px(tip->x)) << "\" y1=\"" << num(f.py(tip->y)) << "\" x2=\""
          << num(f.px(st.path.front().x)) << "\" y2=\"" << num(f.py(st.path.front().y)) << "\"/>\n";
      if (!st.path.empty()) tip = st.path.back();
    }
    o << "</g>\n";
  }
  o << "<g fill=\"none\" stroke-width=\"" << num(stroke)
    << "\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  for (const auto& st : steps) {
    // An arrowhead at the end says which way the push goes (a buffer move and its return).
    o << "<path stroke=\"" << kind_colour(st.kind) << "\" marker-end=\"url(#arrow-"
      << static_cast<int>(st.kind) << ")\" d=\"";
    for (size_t i = 0; i < st.path.size(); ++i)
      o << (i ? "L" : "M") << num(f.px(st.path[i].x)) << " " << num(f.py(st.path[i].y));
    o << "\"/>\n";
  }
  o << "</g>\n";
  // Destinations (rings), objects (discs), stuck and unreachable marked.
  std::set<std::string> unreachable, stuck;
  if (plan)
    unreachable.insert(plan->unreachable.begin(), plan->unreachable.end()),
        stuck.insert(plan->stuck.begin(), plan->stuck.end());
  o << "<g fill=\"none\" stroke=\"#27ae60\" stroke-width=\"" << num(stroke) << "\">\n";
  for (const auto& d : s.destinations)
    o << "<circle cx=\"" << num(f.px(d.at.x)) << "\" cy=\"" << num(f.py(d.at.y)) << "\" r=\""
      << num(marker * 0.8) << "\""
      << (unreachable.count(d.id) ? " stroke=\"#e74c3c\" stroke-width=\"" + num(stroke * 2) + "\""
                                  : "")
      << "/>\n";
  o << "</g>\n<g fill=\"#34495e\" fill-opacity=\"0.75\">\n";
  for (const auto& ob : s.objects)
    o << "<circle cx=\"" << num(f.px(ob.at.x)) << "\" cy=\"" << num(f.py(ob.at.y)) << "\" r=\""
      << num(marker * 0.5) << "\"" << (stuck.count(ob.id) ? " fill=\"#e74c3c\"" : "") << "/>\n";
  o << "</g>\n";
  if (ordered && steps.size() <= 2000) {
    o << "<g font-family=\"sans-serif\" font-size=\"" << num(std::clamp(marker * 1.1, 5.0, 12.0))
      << "\" fill=\"#111111\" text-anchor=\"middle\">\n";
    for (size_t i = 0; i < steps.size(); ++i) {
      const auto& p = steps[i].path;
      if (p.empty()) continue;
      const Point& a = p[p.size() / 2 - (p.size() % 2 == 0 ? 1 : 0)];
      const Point& b = p[p.size() / 2];
      o << "<text x=\"" << num(f.px((a.x + b.x) / 2)) << "\" y=\"" << num(f.py((a.y + b.y) / 2) - 2)
        << "\">" << i + 1 << "</text>\n";
    }
    o << "</g>\n";
  }
  // Title and legend in the strip right of the drawing, where they hide nothing; scale bar.
  const double side = f.width() + 10;
  o << "<g font-family=\"sans-serif\" font-size=\"12\" fill=\"#111111\">\n";
  o << "<text x=\"" << num(side) << "\" y=\"16\" font-size=\"13\" font-weight=\"bold\">"
    << escape(title) << "</text>\n";
  struct Key {
    const char* label;
    std::string swatch;
  };
  std::vector<Key> keys{
      {"obstacle", "<rect x=\"0\" y=\"-8\" width=\"14\" height=\"9\" fill=\"#555555\"/>"},
      {"C-space region",
       "<rect x=\"0\" y=\"-8\" width=\"14\" height=\"9\" fill=\"#f4d9d9\" stroke=\"#c0392b\"/>"},
      {"object", "<circle cx=\"7\" cy=\"-4\" r=\"4\" fill=\"#34495e\"/>"},
      {"destination",
       "<circle cx=\"7\" cy=\"-4\" r=\"4\" fill=\"none\" stroke=\"#27ae60\" "
       "stroke-width=\"1.5\"/>"},
      {"direct push",
       "<line x1=\"0\" y1=\"-4\" x2=\"14\" y2=\"-4\" stroke=\"#1f6fd1\" stroke-width=\"2\"/>"},
      {"detour",
       "<line x1=\"0\" y1=\"-4\" x2=\"14\" y2=\"-4\" stroke=\"#e07b00\" stroke-width=\"2\"/>"},
      {"buffer move",
       "<line x1=\"0\" y1=\"-4\" x2=\"14\" y2=\"-4\" stroke=\"#8e44ad\" stroke-width=\"2\"/>"},
      {"travel",
       "<line x1=\"0\" y1=\"-4\" x2=\"14\" y2=\"-4\" stroke=\"#7f8c8d\" stroke-dasharray=\"3 "
       "3\"/>"},
      {"stuck / unreachable", "<circle cx=\"7\" cy=\"-4\" r=\"4\" fill=\"#e74c3c\"/>"}};
  o << "<rect x=\"" << num(side - 4) << "\" y=\"24\" width=\"150\" height=\""
    << 16 * keys.size() + 24 << "\" fill=\"#ffffff\" stroke=\"#cccccc\"/>\n";
  for (size_t i = 0; i < keys.size(); ++i)
    o << "<g transform=\"translate(" << num(side + 2) << "," << 40 + 16 * i << ")\">"
      << keys[i].swatch << "<text x=\"20\" y=\"0\">" << keys[i].label << "</text></g>\n";
  o << "<text x=\"" << num(side + 2) << "\" y=\"" << 40 + 16 * keys.size()
    << "\" fill=\"#555555\">y points up</text>\n";
  double target = (f.x1 - f.x0) / 5, unit = std::pow(10.0, std::floor(std::log10(target)));
  double bar = unit;
  for (double m : {2.0, 5.0, 10.0})
    if (unit * m <= target) bar = unit * m;
  double bx = f.width() - bar * f.k - 20, by = f.height() - 16;
  o << "<line x1=\"" << num(bx) << "\" y1=\"" << num(by) << "\" x2=\"" << num(bx + bar * f.k)
    << "\" y2=\"" << num(by) << "\" stroke=\"#111111\" stroke-width=\"3\"/>\n";
  std::ostringstream label;
  label << bar << " " << s.units;
  o << "<text x=\"" << num(bx + bar * f.k / 2) << "\" y=\"" << num(by - 6)
    << "\" text-anchor=\"middle\">" << escape(label.str()) << "</text>\n</g>\n";
  return o.str();
}

// Width of the strip right of each panel that holds its title and legend.
constexpr double kSide = 200;

std::string document(const std::vector<std::string>& panels, const Frame& f) {
  std::ostringstream o;
  const double gap = 20, pitch = f.width() + kSide + gap;
  double w = panels.size() * pitch - gap;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
       "width=\""
    << num(w) << "\" height=\"" << num(f.height()) << "\" viewBox=\"0 0 " << num(w) << " "
    << num(f.height()) << "\">\n";
  // One arrowhead per step kind, in its colour, scaled with the stroke.
  o << "<defs>\n";
  for (StepKind k : {StepKind::Direct, StepKind::Detour, StepKind::Buffer})
    o << "<marker id=\"arrow-" << static_cast<int>(k)
      << "\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"5\" markerHeight=\"5\" "
         "orient=\"auto-start-reverse\"><path d=\"M0 0L10 5L0 10z\" fill=\""
      << kind_colour(k) << "\"/></marker>\n";
  o << "</defs>\n";
  for (size_t i = 0; i < panels.size(); ++i)
    o << "<g transform=\"translate(" << num(i * pitch) << ",0)\">\n" << panels[i] << "</g>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace

Stage parse_stage(const std::string& name) {
  if (name == "initial") return Stage::Initial;
  if (name == "direct") return Stage::Direct;
  if (name == "extended") return Stage::Extended;
  if (name == "final") return Stage::Final;
  if (name == "all") return Stage::All;
  throw InputError("", "--stage",
                   "expected initial, direct, extended, final or all, got \"" + name + "\"");
}

std::string render_svg(const Scene& scene, const std::vector<geometry::Region>& cspace,
                       const Plan* plan) {
  Frame f = frame_for(scene, cspace);
  std::string title = plan ? std::string("plan: ") + to_string(plan->status) + ", " +
                                 std::to_string(plan->steps.size()) + " steps"
                           : std::string("scene");
  return document(
      {panel(scene, cspace, plan ? plan->steps : std::vector<Step>{}, true, plan, f, title)}, f);
}

std::string render_stages_svg(const Scene& scene, Stage stage) {
  PlanStages st = plan_stages(scene, scene.options);
  Frame f = frame_for(scene, st.cspace);
  auto one = [&](Stage s) {
    switch (s) {
      case Stage::Initial:
        return panel(scene, st.cspace, {}, false, nullptr, f, "(a) initial problem");
      case Stage::Direct:
        return panel(scene, st.cspace, st.direct, false, nullptr, f, "(b) direct assignment");
      case Stage::Extended:
        return panel(scene, st.cspace, st.extended, false, nullptr, f, "(c) extended assignment");
      default:
        return panel(scene, st.cspace, st.plan.steps, true, &st.plan, f, "(d) final sequence");
    }
  };
  if (stage == Stage::All)
    return document(
        {one(Stage::Initial), one(Stage::Direct), one(Stage::Extended), one(Stage::Final)}, f);
  return document({one(stage)}, f);
}

void check_plan_of_scene(const Scene& scene, const Plan& plan, const std::string& plan_name) {
  std::map<std::string, Point> at;
  std::set<std::string> destinations;
  for (const auto& o : scene.objects) at[o.id] = o.at;
  for (const auto& d : scene.destinations) destinations.insert(d.id);
  for (size_t k = 0; k < plan.steps.size(); ++k) {
    const Step& st = plan.steps[k];
    const std::string where = "steps[" + std::to_string(k) + "]";
    const auto it = at.find(st.object);
    if (it == at.end())
      throw InputError(plan_name, where + ".object",
                       "no object \"" + st.object + "\" in the scene: a plan of another scene?");
    if (st.destination && !destinations.count(*st.destination))
      throw InputError(
          plan_name, where + ".destination",
          "no destination \"" + *st.destination + "\" in the scene: a plan of another scene?");
    if (st.path.empty() || !(st.path.front() == it->second))
      throw InputError(
          plan_name, where + ".path",
          "does not start where object \"" + st.object + "\" is: a plan of another scene?");
    it->second = st.path.back();
  }
}

}  // namespace nanoplan::render
