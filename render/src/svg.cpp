// SVG pictures: one panel per picture (four for the paper's figure 1), each a drawing area in
// scene coordinates (y up) clipped to its frame, axis ticks left of and below it, and a strip to
// its right with the title, the legend and the scale bar, so that nothing hides the scene.
#include "labels.hpp"

#include <nanoplan/model/measure.hpp>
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

constexpr double kPanelWidth = 900;   // pixels, at most, of the drawing area
constexpr double kPanelHeight = 900;  // pixels, at most
constexpr double kLeft = 70;          // margin holding the y ticks
constexpr double kBottom = 40;        // margin holding the x ticks
constexpr double kTop = 10;
constexpr double kSide = 200;    // the strip holding title and legend
constexpr double kReadable = 8;  // smallest step-number size drawn, pixels
constexpr const char* kViolation = "#d00000";

struct Frame {
  double x0, y0, x1, y1, k;  // scene box and pixels per unit
  double px(double x) const { return (x - x0) * k; }
  double py(double y) const { return (y1 - y) * k; }
  double width() const { return (x1 - x0) * k; }
  double height() const { return (y1 - y0) * k; }
  bool shows(const Point& p) const { return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1; }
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

double largest_radius(const Scene& s) {
  double r = s.object_radius;
  for (const auto& t : s.types) r = std::max(r, t.radius);
  return r;
}

// Widens `b` by `pad` on every side.
void pad_box(Box& b, double pad) {
  b.min.x -= pad, b.min.y -= pad, b.max.x += pad, b.max.y += pad;
}

// The scene box a picture shows: the viewport, the pattern plus a margin, or everything.
Box view_box(const Scene& s, const std::vector<geometry::Region>& regions,
             const ViewOptions& view) {
  if (view.viewport) return *view.viewport;
  Box b = empty_box();
  if (view.zoom == Zoom::Destinations && !s.destinations.empty()) {
    for (const auto& d : s.destinations) grow(b, d.at);
    const double size = std::max(b.max.x - b.min.x, b.max.y - b.min.y);
    pad_box(b, std::max(0.1 * size, 3 * largest_radius(s)));
    return b;
  }
  for (const auto& o : s.objects) grow(b, o.at);
  for (const auto& d : s.destinations) grow(b, d.at);
  for (const auto& r : regions)
    for (const auto& p : r.outer) grow(b, p);
  for (const auto& o : s.obstacles)
    for (const auto& p : o.polygon) grow(b, p);
  if (s.workspace) grow(b, s.workspace->min), grow(b, s.workspace->max);
  if (s.robot_start) grow(b, *s.robot_start);
  if (!(b.min.x <= b.max.x)) b = Box{{0, 0}, {1, 1}};
  pad_box(b, 0.04 * std::max({b.max.x - b.min.x, b.max.y - b.min.y, 1e-12}));
  return b;
}

Frame frame_for(const Scene& s, const std::vector<geometry::Region>& regions,
                const ViewOptions& view) {
  Box b = view_box(s, regions, view);
  // A degenerate box (one point, a line) gets a width so that the picture has an area.
  const double w = b.max.x - b.min.x, h = b.max.y - b.min.y;
  const double size = std::max({w, h, 1e-12 * std::fabs(b.min.x), 1e-12});
  if (w < size * 1e-3) b.min.x -= size / 2, b.max.x += size / 2;
  if (h < size * 1e-3) b.min.y -= size / 2, b.max.y += size / 2;
  const double k = std::min(kPanelWidth / (b.max.x - b.min.x), kPanelHeight / (b.max.y - b.min.y));
  return Frame{b.min.x, b.min.y, b.max.x, b.max.y, k};
}

// Typical spacing between neighbouring markers in view: markers are sized from it so that a
// picture stays readable from ten objects to thousands.
double typical_spacing(const Scene& s, const Frame& f) {
  std::vector<Point> pts;
  for (const auto& o : s.objects)
    if (f.shows(o.at)) pts.push_back(o.at);
  for (const auto& d : s.destinations)
    if (f.shows(d.at)) pts.push_back(d.at);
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

void polyline_path(std::ostringstream& o, const Frame& f, const std::vector<Point>& path) {
  for (size_t i = 0; i < path.size(); ++i)
    o << (i ? "L" : "M") << num(f.px(path[i].x)) << " " << num(f.py(path[i].y));
}

// How each kind of push is drawn: its colour, its dashes where colour tells the order instead,
// and its name in the legend.
struct KindStyle {
  StepKind kind;
  const char *colour, *dashes, *label;
};
const KindStyle kKindStyles[] = {{StepKind::Direct, "#1f6fd1", "", "direct push"},
                                 {StepKind::Detour, "#e07b00", "6 3", "detour"},
                                 {StepKind::Buffer, "#8e44ad", "1.5 3", "buffer move"}};

const KindStyle& style_of(StepKind k) {
  for (const KindStyle& s : kKindStyles)
    if (s.kind == k) return s;
  return kKindStyles[0];
}
const char* kind_colour(StepKind k) {
  return style_of(k).colour;
}
const char* kind_dashes(StepKind k) {
  return style_of(k).dashes;
}

// Where step numbers are left out, the order is a colour: dark blue first, amber last.
const double kOrderStops[4][3] = {{31, 58, 147}, {123, 44, 191}, {228, 87, 46}, {242, 169, 0}};

std::string order_colour(size_t i, size_t n) {
  const double t = n > 1 ? 3.0 * static_cast<double>(i) / static_cast<double>(n - 1) : 0;
  const int seg = std::min(2, static_cast<int>(t));
  const double u = t - seg;
  char buf[8];
  int rgb[3];
  for (int c = 0; c < 3; ++c)
    rgb[c] =
        static_cast<int>(std::lround(kOrderStops[seg][c] * (1 - u) + kOrderStops[seg + 1][c] * u));
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return buf;
}

// A tick spacing of 1, 2 or 5 times a power of ten giving about `count` ticks over the range.
double tick_step(double range, int count) {
  const double raw = range / count, unit = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (unit * m >= raw) return unit * m;
  return unit * 10;
}

// The multiples of `step` in [lo, hi], counted by integers so that a step below the ulp of the
// coordinates cannot stall the loop; none when there would be more than a hundred.
std::vector<double> ticks(double lo, double hi, double step) {
  const double first = std::ceil(lo / step), last = std::floor(hi / step);
  std::vector<double> out;
  if (!(std::isfinite(first) && std::isfinite(last) && last - first <= 100)) return out;
  for (double i = first; i <= last; ++i) out.push_back(i * step);
  return out;
}

std::string tick_label(double v, double step) {
  if (std::fabs(v) < step * 1e-9) v = 0;
  char buf[40];
  const double mag = std::max(std::fabs(v), step);
  if (mag >= 1e6 || step < 1e-4) {
    std::snprintf(buf, sizeof buf, "%.6g", v);
  } else {
    const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  }
  return buf;
}

// Everything one panel draws, and how.
struct PanelInput {
  const Scene& s;
  const std::vector<geometry::Region>& regions;
  const std::vector<Step>& steps;
  bool ordered;  // the steps are a sequence (travel and numbers drawn)
  const Plan* plan;
  const verify::Report* violations;
  const Frame& f;
  std::string title;
};

struct Style {
  double marker, stroke, font;
  bool by_order = false;  // pushes coloured by their position in the sequence
};

void draw_obstacles(std::ostringstream& o, const PanelInput& in) {
  const Frame& f = in.f;
  if (in.s.workspace)
    o << "<rect x=\"" << num(f.px(in.s.workspace->min.x)) << "\" y=\""
      << num(f.py(in.s.workspace->max.y)) << "\" width=\""
      << num((in.s.workspace->max.x - in.s.workspace->min.x) * f.k) << "\" height=\""
      << num((in.s.workspace->max.y - in.s.workspace->min.y) * f.k)
      << "\" fill=\"none\" stroke=\"#2c3e50\" stroke-dasharray=\"6 3\"/>\n";
  // C-space regions outlined, obstacles filled.
  o << "<g fill=\"#f4d9d9\" fill-opacity=\"0.5\" stroke=\"#c0392b\" stroke-width=\"0.6\" "
       "fill-rule=\"evenodd\">\n";
  for (const auto& r : in.regions) {
    o << "<path d=\"";
    ring_path(o, f, r.outer);
    for (const auto& h : r.holes) ring_path(o, f, h);
    o << "\"/>\n";
  }
  o << "</g>\n<g fill=\"#555555\" stroke=\"#333333\" stroke-width=\"1\">\n";
  for (const auto& ob : in.s.obstacles) {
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
}

// Travel (dashed, from the robot's start and between pushes), then the pushes with arrowheads.
void draw_steps(std::ostringstream& o, const PanelInput& in, const Style& st) {
  const Frame& f = in.f;
  if (in.ordered && !in.steps.empty()) {
    o << "<g stroke=\"#7f8c8d\" stroke-width=\"" << num(st.stroke * 0.6)
      << "\" stroke-dasharray=\"3 3\" fill=\"none\">\n";
    std::optional<Point> tip = in.s.robot_start;
    for (const auto& step : in.steps) {
      if (tip && !step.path.empty())
        o << "<line x1=\"" << num(f.px(tip->x)) << "\" y1=\"" << num(f.py(tip->y)) << "\" x2=\""
          << num(f.px(step.path.front().x)) << "\" y2=\"" << num(f.py(step.path.front().y))
          << "\"/>\n";
      if (!step.path.empty()) tip = step.path.back();
    }
    o << "</g>\n";
  }
  o << "<g fill=\"none\" stroke-width=\"" << num(st.stroke)
    << "\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  for (size_t i = 0; i < in.steps.size(); ++i) {
    const Step& step = in.steps[i];
    // An arrowhead at the end says which way the push goes (a buffer move and its return).
    if (st.by_order) {
      const char* dashes = kind_dashes(step.kind);
      o << "<path stroke=\"" << order_colour(i, in.steps.size())
        << "\" marker-end=\"url(#arrow-order)\""
        << (*dashes ? std::string(" stroke-dasharray=\"") + dashes + "\"" : std::string())
        << " d=\"";
    } else {
      o << "<path stroke=\"" << kind_colour(step.kind) << "\" marker-end=\"url(#arrow-"
        << static_cast<int>(step.kind) << ")\" d=\"";
    }
    polyline_path(o, f, step.path);
    o << "\"/>\n";
  }
  o << "</g>\n";
}

// Destinations (rings), objects (discs), stuck and unreachable marked.
void draw_markers(std::ostringstream& o, const PanelInput& in, const Style& st) {
  const Frame& f = in.f;
  std::set<std::string> unreachable, stuck;
  if (in.plan)
    unreachable.insert(in.plan->unreachable.begin(), in.plan->unreachable.end()),
        stuck.insert(in.plan->stuck.begin(), in.plan->stuck.end());
  o << "<g fill=\"none\" stroke=\"#27ae60\" stroke-width=\"" << num(st.stroke) << "\">\n";
  for (const auto& d : in.s.destinations)
    o << "<circle cx=\"" << num(f.px(d.at.x)) << "\" cy=\"" << num(f.py(d.at.y)) << "\" r=\""
      << num(st.marker * 0.8) << "\""
      << (unreachable.count(d.id)
              ? " stroke=\"#e74c3c\" stroke-width=\"" + num(st.stroke * 2) + "\""
              : "")
      << "/>\n";
  o << "</g>\n<g fill=\"#34495e\" fill-opacity=\"0.75\">\n";
  for (const auto& ob : in.s.objects)
    o << "<circle cx=\"" << num(f.px(ob.at.x)) << "\" cy=\"" << num(f.py(ob.at.y)) << "\" r=\""
      << num(st.marker * 0.5) << "\"" << (stuck.count(ob.id) ? " fill=\"#e74c3c\"" : "") << "/>\n";
  o << "</g>\n";
}

// The step numbers that fit without overlap; returns how many in view were left out.
size_t draw_labels(std::ostringstream& o, const PanelInput& in, const Style& st) {
  const Frame& f = in.f;
  std::vector<Point> anchors;
  std::vector<double> widths;
  std::vector<size_t> which;
  for (size_t i = 0; i < in.steps.size(); ++i) {
    const auto& p = in.steps[i].path;
    if (p.empty()) continue;
    const Point& a = p[p.size() / 2 - (p.size() % 2 == 0 ? 1 : 0)];
    const Point& b = p[p.size() / 2];
    // The middle of the push, or where it ends or starts when only that end is in view.
    const Point mid{(a.x + b.x) / 2, (a.y + b.y) / 2};
    const Point* at = f.shows(mid)         ? &mid
                      : f.shows(p.back())  ? &p.back()
                      : f.shows(p.front()) ? &p.front()
                                           : nullptr;
    if (!at) continue;
    anchors.push_back({f.px(at->x), f.py(at->y)});
    widths.push_back(0.62 * st.font * static_cast<double>(std::to_string(i + 1).size()) + 2);
    which.push_back(i);
  }
  const auto placed = place_labels(anchors, widths, st.font, f.width(), f.height());
  o << "<g font-family=\"sans-serif\" font-size=\"" << num(st.font)
    << "\" fill=\"#111111\" text-anchor=\"middle\" stroke=\"#ffffff\" stroke-width=\""
    << num(st.font / 4) << "\" paint-order=\"stroke\">\n";
  size_t left_out = 0;
  for (size_t j = 0; j < placed.size(); ++j) {
    if (!placed[j]) {
      ++left_out;
      continue;
    }
    const LabelBox& b = *placed[j];
    // data-box: the label's box (centre x, centre y, width, height), for tests and tools.
    o << "<text class=\"step-label\" data-box=\"" << num(b.cx) << " " << num(b.cy) << " "
      << num(b.w) << " " << num(b.h) << "\" x=\"" << num(b.cx) << "\" y=\""
      << num(b.cy + 0.35 * b.h) << "\">" << which[j] + 1 << "</text>\n";
  }
  o << "</g>\n";
  return left_out;
}

// Each violation the verifier found, in red on top of everything.
void draw_violations(std::ostringstream& o, const PanelInput& in, const Style& st) {
  if (!in.violations) return;
  const Frame& f = in.f;
  o << "<g fill=\"none\" stroke=\"" << kViolation << "\" stroke-linecap=\"round\">\n";
  for (const auto& m : in.violations->marks) {
    switch (m.place) {
      case verify::ViolationPlace::Segment:
        o << "<line class=\"violation\" x1=\"" << num(f.px(m.a.x)) << "\" y1=\"" << num(f.py(m.a.y))
          << "\" x2=\"" << num(f.px(m.b.x)) << "\" y2=\"" << num(f.py(m.b.y))
          << "\" stroke-width=\"" << num(std::max(3.0, st.stroke * 3)) << "\" opacity=\"0.8\"/>\n";
        break;
      case verify::ViolationPlace::Step:
        if (m.step >= 0 && static_cast<size_t>(m.step) < in.steps.size()) {
          o << "<path class=\"violation\" stroke-dasharray=\"4 3\" stroke-width=\""
            << num(std::max(3.0, st.stroke * 3)) << "\" d=\"";
          polyline_path(o, f, in.steps[m.step].path);
          o << "\"/>\n";
        }
        break;
      case verify::ViolationPlace::Disturbed:
        o << "<circle class=\"violation\" cx=\"" << num(f.px(m.a.x)) << "\" cy=\""
          << num(f.py(m.a.y)) << "\" r=\"" << num(std::max(4.0, st.marker * 1.2))
          << "\" stroke-width=\"2\"/>\n";
        break;
      case verify::ViolationPlace::Destination: {
        const double h = std::max(5.0, st.marker * 1.3);
        o << "<rect class=\"violation\" x=\"" << num(f.px(m.a.x) - h) << "\" y=\""
          << num(f.py(m.a.y) - h) << "\" width=\"" << num(2 * h) << "\" height=\"" << num(2 * h)
          << "\" stroke-width=\"2\"/>\n";
        break;
      }
      case verify::ViolationPlace::Plan:
        break;  // no place in the scene: counted in the title
    }
  }
  o << "</g>\n";
}

// Ticks and their values below and left of the drawing area, with the scene's units.
void draw_axes(std::ostringstream& o, const Frame& f, const std::string& units) {
  o << "<g font-family=\"sans-serif\" font-size=\"11\" fill=\"#333333\" stroke=\"none\">\n";
  const double sx = tick_step(f.x1 - f.x0, 6), sy = tick_step(f.y1 - f.y0, 6);
  for (double t : ticks(f.x0, f.x1, sx)) {
    const double x = f.px(t);
    o << "<line x1=\"" << num(x) << "\" y1=\"" << num(f.height()) << "\" x2=\"" << num(x)
      << "\" y2=\"" << num(f.height() + 5) << "\" stroke=\"#333333\"/>"
      << "<text class=\"tick-x\" x=\"" << num(x) << "\" y=\"" << num(f.height() + 17)
      << "\" text-anchor=\"middle\">" << tick_label(t, sx) << "</text>\n";
  }
  for (double t : ticks(f.y0, f.y1, sy)) {
    const double y = f.py(t);
    o << "<line x1=\"-5\" y1=\"" << num(y) << "\" x2=\"0\" y2=\"" << num(y)
      << "\" stroke=\"#333333\"/><text class=\"tick-y\" x=\"-7\" y=\"" << num(y + 4)
      << "\" text-anchor=\"end\">" << tick_label(t, sy) << "</text>\n";
  }
  o << "<text x=\"" << num(f.width()) << "\" y=\"" << num(f.height() + 32)
    << "\" text-anchor=\"end\">x (" << escape(units) << ")</text>\n<text x=\"" << num(-kLeft + 12)
    << "\" y=\"" << num(f.height() / 2) << "\" text-anchor=\"middle\" transform=\"rotate(-90 "
    << num(-kLeft + 12) << " " << num(f.height() / 2) << ")\">y (" << escape(units)
    << "), pointing up</text>\n</g>\n";
}

struct Key {
  std::string label, swatch;
};

std::vector<Key> legend_keys(const PanelInput& in, const Style& st) {
  auto line = [](const std::string& colour, const std::string& dashes) {
    return "<line x1=\"0\" y1=\"-4\" x2=\"14\" y2=\"-4\" stroke=\"" + colour +
           "\" stroke-width=\"2\"" +
           (dashes.empty() ? "" : " stroke-dasharray=\"" + dashes + "\"") + "/>";
  };
  std::vector<Key> keys{
      {"obstacle", "<rect x=\"0\" y=\"-8\" width=\"14\" height=\"9\" fill=\"#555555\"/>"},
      {"C-space region",
       "<rect x=\"0\" y=\"-8\" width=\"14\" height=\"9\" fill=\"#f4d9d9\" stroke=\"#c0392b\"/>"},
      {"object", "<circle cx=\"7\" cy=\"-4\" r=\"4\" fill=\"#34495e\"/>"},
      {"destination",
       "<circle cx=\"7\" cy=\"-4\" r=\"4\" fill=\"none\" stroke=\"#27ae60\" "
       "stroke-width=\"1.5\"/>"}};
  if (st.by_order)
    keys.push_back({"step 1 to " + std::to_string(in.steps.size()),
                    "<rect x=\"0\" y=\"-8\" width=\"14\" height=\"9\" fill=\"url(#order)\"/>"});
  for (const KindStyle& k : kKindStyles)
    keys.push_back({k.label, st.by_order ? line("#555555", k.dashes) : line(k.colour, "")});
  keys.push_back({"travel", line("#7f8c8d", "3 3")});
  keys.push_back({"stuck / unreachable", "<circle cx=\"7\" cy=\"-4\" r=\"4\" fill=\"#e74c3c\"/>"});
  if (in.violations && !in.violations->valid) keys.push_back({"violation", line(kViolation, "")});
  return keys;
}

// Title, legend and notes in the strip right of the drawing, where they hide nothing.
// Returns the height below which the strip is free.
double draw_side(std::ostringstream& o, const PanelInput& in, const Style& st, size_t left_out) {
  const double side = in.f.width() + 10;
  o << "<g font-family=\"sans-serif\" font-size=\"12\" fill=\"#111111\">\n";
  o << "<text x=\"" << num(side) << "\" y=\"16\" font-size=\"13\" font-weight=\"bold\">"
    << escape(in.title) << "</text>\n";
  const std::vector<Key> keys = legend_keys(in, st);
  std::vector<std::string> notes{"y points up"};
  if (left_out > 0) notes.push_back(std::to_string(left_out) + " step numbers left out");
  if (in.violations && !in.violations->valid)
    notes.push_back(std::to_string(in.violations->violations.size()) + " violations marked");
  o << "<rect x=\"" << num(side - 4) << "\" y=\"24\" width=\"176\" height=\""
    << 16 * (keys.size() + notes.size()) + 8 << "\" fill=\"#ffffff\" stroke=\"#cccccc\"/>\n";
  for (size_t i = 0; i < keys.size(); ++i)
    o << "<g transform=\"translate(" << num(side + 2) << "," << 40 + 16 * i << ")\">"
      << keys[i].swatch << "<text x=\"20\" y=\"0\">" << escape(keys[i].label) << "</text></g>\n";
  double y = 40 + 16 * keys.size();
  for (const auto& n : notes) {
    o << "<text x=\"" << num(side + 2) << "\" y=\"" << num(y) << "\" fill=\"#555555\">" << escape(n)
      << "</text>\n";
    y += 16;
  }
  o << "</g>\n";
  return 24 + 16.0 * static_cast<double>(keys.size() + notes.size()) + 8;
}

// The scale bar in the strip beside the drawing, below the legend (at height `top`).
void draw_scale_bar(std::ostringstream& o, const Frame& f, const std::string& units, double top) {
  double target = (f.x1 - f.x0) / 5, unit = std::pow(10.0, std::floor(std::log10(target)));
  double bar = unit;
  for (double m : {2.0, 5.0, 10.0})
    if (unit * m <= target) bar = unit * m;
  double bx = f.width() + 12, by = top + 22;
  o << "<g font-family=\"sans-serif\" font-size=\"12\" fill=\"#111111\">\n<line x1=\"" << num(bx)
    << "\" y1=\"" << num(by) << "\" x2=\"" << num(bx + bar * f.k) << "\" y2=\"" << num(by)
    << "\" stroke=\"#111111\" stroke-width=\"3\"/>\n";
  std::ostringstream label;
  label << bar << " " << units;
  o << "<text x=\"" << num(bx + bar * f.k / 2) << "\" y=\"" << num(by - 6)
    << "\" text-anchor=\"middle\">" << escape(label.str()) << "</text>\n</g>\n";
}

std::string panel(const PanelInput& in) {
  std::ostringstream o, labels;
  const Frame& f = in.f;
  Style st;
  st.marker = std::clamp(0.3 * typical_spacing(in.s, f) * f.k, 1.0, 14.0);  // pixels
  st.stroke = std::clamp(st.marker / 4, 0.4, 2.5);
  // Step numbers never shrink below a readable size: where they do not fit, they are left out.
  st.font = std::clamp(st.marker * 1.1, kReadable, 12.0);
  // Numbers first, to know whether some are left out: then colour tells the order instead.
  const size_t left_out = in.ordered ? draw_labels(labels, in, st) : 0;
  st.by_order = left_out > 0;
  o << "<rect x=\"0\" y=\"0\" width=\"" << num(f.width()) << "\" height=\"" << num(f.height())
    << "\" fill=\"#ffffff\" stroke=\"#bbbbbb\"/>\n<g clip-path=\"url(#view)\">\n";
  draw_obstacles(o, in);
  draw_steps(o, in, st);
  draw_markers(o, in, st);
  o << labels.str();
  draw_violations(o, in, st);
  o << "</g>\n";
  draw_axes(o, f, in.s.units);
  draw_scale_bar(o, f, in.s.units, draw_side(o, in, st, left_out));
  return o.str();
}

std::string document(const std::vector<std::string>& panels, const Frame& f) {
  std::ostringstream o;
  const double gap = 20, pitch = kLeft + f.width() + kSide + gap;
  const double w = panels.size() * pitch - gap, h = kTop + f.height() + kBottom;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
       "width=\""
    << num(w) << "\" height=\"" << num(h) << "\" viewBox=\"0 0 " << num(w) << " " << num(h)
    << "\">\n<defs>\n<clipPath id=\"view\"><rect x=\"0\" y=\"0\" width=\"" << num(f.width())
    << "\" height=\"" << num(f.height()) << "\"/></clipPath>\n";
  // One arrowhead per step kind, in its colour, one for pushes coloured by order; the gradient
  // of the order colours for the legend.
  auto marker = [&](const std::string& id, const std::string& colour) {
    o << "<marker id=\"arrow-" << id
      << "\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"5\" markerHeight=\"5\" "
         "orient=\"auto-start-reverse\"><path d=\"M0 0L10 5L0 10z\" fill=\""
      << colour << "\"/></marker>\n";
  };
  for (StepKind k : {StepKind::Direct, StepKind::Detour, StepKind::Buffer})
    marker(std::to_string(static_cast<int>(k)), kind_colour(k));
  marker("order", "#333333");
  o << "<linearGradient id=\"order\">";
  for (int i = 0; i < 4; ++i)
    o << "<stop offset=\"" << num(i / 3.0) << "\" stop-color=\"" << order_colour(i, 4) << "\"/>";
  o << "</linearGradient>\n</defs>\n<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  for (size_t i = 0; i < panels.size(); ++i)
    o << "<g transform=\"translate(" << num(i * pitch + kLeft) << "," << num(kTop) << ")\">\n"
      << panels[i] << "</g>\n";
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

Zoom parse_zoom(const std::string& name) {
  if (name == "all") return Zoom::All;
  if (name == "destinations") return Zoom::Destinations;
  throw InputError("", "--zoom", "expected all or destinations, got \"" + name + "\"");
}

Box parse_viewport(const std::string& text, const std::string& flag) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    char* end = nullptr;
    const double x = std::strtod(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size() || !std::isfinite(x))
      throw InputError("", flag, "\"" + part + "\" is not a finite number");
    v.push_back(x);
  }
  if (v.size() != 4)
    throw InputError("", flag, "expected x0,y0,x1,y1 (four numbers), got \"" + text + "\"");
  return checked_viewport(Box{{v[0], v[1]}, {v[2], v[3]}}, flag);
}

Box checked_viewport(const Box& b, const std::string& flag) {
  for (double v : {b.min.x, b.min.y, b.max.x, b.max.y})
    if (!std::isfinite(v)) throw InputError("", flag, "corners must be finite numbers");
  if (!(b.min.x < b.max.x && b.min.y < b.max.y))
    throw InputError("", flag, "expected x0 < x1 and y0 < y1");
  return b;
}

std::string render_svg(const Scene& scene, const std::vector<geometry::Region>& cspace,
                       const Plan* plan, const SvgOptions& options) {
  const Frame f = frame_for(scene, cspace, options.view);
  const std::string title = plan ? std::string("plan: ") + to_string(plan->status) + ", " +
                                       std::to_string(plan->steps.size()) + " steps"
                                 : std::string("scene");
  const std::vector<Step> none;
  const PanelInput in{scene, cspace, plan ? plan->steps : none, true, plan, options.violations,
                      f,     title};
  return document({panel(in)}, f);
}

std::string render_stages_svg(const Scene& scene, Stage stage, const ViewOptions& view) {
  PlanStages st = plan_stages(scene, scene.options);
  const Frame f = frame_for(scene, st.cspace, view);
  const std::vector<Step> none;
  auto one = [&](Stage s) {
    switch (s) {
      case Stage::Initial:
        return panel({scene, st.cspace, none, false, nullptr, nullptr, f, "(a) initial problem"});
      case Stage::Direct:
        return panel(
            {scene, st.cspace, st.direct, false, nullptr, nullptr, f, "(b) direct assignment"});
      case Stage::Extended:
        return panel(
            {scene, st.cspace, st.extended, false, nullptr, nullptr, f, "(c) extended assignment"});
      default:
        return panel(
            {scene, st.cspace, st.plan.steps, true, &st.plan, nullptr, f, "(d) final sequence"});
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
