// The pictures, read back: step numbers never overlap and each is drawn or counted as left out;
// a viewport frames what it says; each violation is marked; the viewer page carries the plan
// intact (parsed back from the page, costs summed again).
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/render/svg.hpp>
#include <nanoplan/render/viewer.hpp>
#include <nanoplan/scenes/generate.hpp>
#include <nanoplan/verify/verify.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <regex>
#include <sstream>

using namespace nanoplan;

namespace {

struct Drawn {
  Scene scene;
  Plan plan;
  std::vector<geometry::Region> regions;
};

Drawn planned(const std::string& layout, int objects, int obstacles, std::uint64_t seed) {
  GenerateOptions o = default_generate_options();
  o.layout = layout, o.objects = objects, o.obstacles = obstacles, o.seed = seed;
  Drawn d;
  d.scene = generate_scene(o);
  d.plan = plan_scene(d.scene);
  d.regions = geometry::CSpace(obstacle_shapes(d.scene), cspace_options(d.scene, d.scene.options))
                  .regions();
  return d;
}

std::vector<std::string> all(const std::string& text, const std::string& pattern) {
  std::vector<std::string> out;
  const std::regex re(pattern);
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
       ++it)
    out.push_back((*it)[1]);
  return out;
}

size_t count(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

struct Box4 {
  double cx, cy, w, h;
};

std::vector<Box4> label_boxes(const std::string& svg) {
  std::vector<Box4> boxes;
  for (const std::string& b : all(svg, "class=\"step-label\" data-box=\"([^\"]*)\"")) {
    std::istringstream in(b);
    Box4 x{};
    in >> x.cx >> x.cy >> x.w >> x.h;
    boxes.push_back(x);
  }
  return boxes;
}

size_t left_out(const std::string& svg) {
  const auto n = all(svg, ">([0-9]+) step numbers left out<");
  return n.empty() ? 0 : std::stoul(n[0]);
}

}  // namespace

TEST(Render, StepNumbersNeverOverlapAndEachIsDrawnOrCountedAsLeftOut) {
  struct Case {
    const char* layout;
    int objects, obstacles;
  };
  size_t with_left_out = 0;
  for (const Case& c : {Case{"lattice", 60, 0}, Case{"cups", 40, 9}, Case{"uniform", 1200, 0}}) {
    const Drawn d = planned(c.layout, c.objects, c.obstacles, 3);
    const std::string svg = render::render_svg(d.scene, d.regions, &d.plan);
    const std::vector<Box4> boxes = label_boxes(svg);
    // Boxes are written to 0.01 px: touching ones may seem to overlap by that much.
    for (size_t i = 0; i < boxes.size(); ++i)
      for (size_t j = i + 1; j < boxes.size(); ++j)
        ASSERT_FALSE(std::fabs(boxes[i].cx - boxes[j].cx) * 2 < boxes[i].w + boxes[j].w - 0.05 &&
                     std::fabs(boxes[i].cy - boxes[j].cy) * 2 < boxes[i].h + boxes[j].h - 0.05)
            << c.layout << ": labels " << i << " and " << j << " overlap";
    for (const Box4& b : boxes) ASSERT_GE(b.h, 8) << c.layout << ": below a readable size";
    EXPECT_EQ(boxes.size() + left_out(svg), d.plan.steps.size()) << c.layout;
    // Where numbers are left out the pushes are coloured by order, and the legend says so.
    const bool by_order = left_out(svg) > 0;
    with_left_out += by_order;
    EXPECT_EQ(count(svg, "marker-end=\"url(#arrow-order)\"") > 0, by_order) << c.layout;
    EXPECT_EQ(count(svg, "marker-end=\"url(#arrow-0)\"") > 0, !by_order) << c.layout;
    EXPECT_EQ(count(svg, ">step 1 to ") > 0, by_order) << c.layout;
  }
  EXPECT_EQ(with_left_out, 1u);  // the 1,200 pushes: not all numbers fit
}

TEST(Render, AViewportFramesItsBoxWithTicksInsideIt) {
  const Drawn d = planned("uniform", 50, 5, 4);
  render::SvgOptions o;
  o.view.viewport = render::parse_viewport("100,100,300,200");
  const std::string svg = render::render_svg(d.scene, d.regions, &d.plan, o);
  // 200 x 100 units at 4.5 px a unit, clipped there; the margins around it.
  EXPECT_NE(svg.find("<clipPath id=\"view\"><rect x=\"0\" y=\"0\" width=\"900\" height=\"450\"/>"),
            std::string::npos);
  const auto xs = all(svg, "class=\"tick-x\"[^>]*>([^<]*)<"),
             ys = all(svg, "class=\"tick-y\"[^>]*>([^<]*)<");
  ASSERT_GE(xs.size(), 3u);
  ASSERT_GE(ys.size(), 3u);
  for (const auto& x : xs) EXPECT_TRUE(std::stod(x) >= 100 && std::stod(x) <= 300) << x;
  for (const auto& y : ys) EXPECT_TRUE(std::stod(y) >= 100 && std::stod(y) <= 200) << y;
  EXPECT_NE(svg.find("x (nm)"), std::string::npos);
  // Zoomed to the pattern: ticks within the destinations' box and its margin.
  render::SvgOptions z;
  z.view.zoom = render::Zoom::Destinations;
  const std::string zoomed = render::render_svg(d.scene, d.regions, &d.plan, z);
  const Box b = bounding_box([&] {
    std::vector<Point> p;
    for (const auto& dest : d.scene.destinations) p.push_back(dest.at);
    return p;
  }());
  const double pad =
      std::max(0.1 * std::max(b.max.x - b.min.x, b.max.y - b.min.y), 3 * d.scene.object_radius);
  for (const auto& x : all(zoomed, "class=\"tick-x\"[^>]*>([^<]*)<"))
    EXPECT_TRUE(std::stod(x) >= b.min.x - pad && std::stod(x) <= b.max.x + pad) << x;
  EXPECT_THROW(render::parse_viewport("1,2,3"), InputError);
  EXPECT_THROW(render::parse_viewport("3,0,1,1"), InputError);
  EXPECT_THROW(render::parse_viewport("0,0,nan,1"), InputError);
  EXPECT_THROW(render::parse_zoom("pattern"), InputError);
}

TEST(Render, EachViolationWithAPlaceIsMarked) {
  Drawn d = planned("uniform", 30, 4, 5);
  ASSERT_GE(d.plan.steps.size(), 4u);
  // The last push sent to the first one's destination: one held twice, one left empty, and a
  // new last segment that may cross obstacles and objects.
  Step& last = d.plan.steps.back();
  last.destination = d.plan.steps.front().destination;
  last.path.back() = d.plan.steps.front().path.back();
  const verify::Report r = verify::verify_plan(d.scene, d.plan);
  ASSERT_FALSE(r.valid);
  size_t placed = 0;
  for (const auto& m : r.marks) placed += m.place != verify::ViolationPlace::Plan;
  ASSERT_GE(placed, 2u);
  render::SvgOptions o;
  o.violations = &r;
  const std::string svg = render::render_svg(d.scene, d.regions, &d.plan, o);
  EXPECT_EQ(count(svg, "class=\"violation\""), placed);
  EXPECT_NE(svg.find(std::to_string(r.violations.size()) + " violations marked"),
            std::string::npos);
  EXPECT_EQ(count(render::render_svg(d.scene, d.regions, &d.plan), "class=\"violation\""), 0u);
}

TEST(Render, TheViewerPageCarriesThePlanIntact) {
  Drawn d = planned("cups", 30, 9, 6);
  d.scene.objects[0].id = "</script><b>o0";  // ids are free text: the page must survive them
  for (auto& st : d.plan.steps)
    if (st.object == "o0") st.object = d.scene.objects[0].id;
  const std::string page = render::render_viewer_html(d.scene, d.regions, d.plan);
  EXPECT_EQ(count(page, "</script>"), 2u);  // the data's and the program's, nothing else
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  const std::string open = "<script type=\"application/json\" id=\"data\">";
  const size_t from = page.find(open) + open.size(), to = page.find("</script>", from);
  const auto data = nlohmann::json::parse(page.substr(from, to - from));
  ASSERT_EQ(data["objects"]["id"][0], d.scene.objects[0].id);
  ASSERT_EQ(data["steps"]["object"].size(), d.plan.steps.size());
  for (size_t i = 0; i < d.scene.objects.size(); ++i) {
    EXPECT_EQ(data["objects"]["x"][i].get<double>(), d.scene.objects[i].at.x);
    EXPECT_EQ(data["objects"]["y"][i].get<double>(), d.scene.objects[i].at.y);
  }
  for (size_t k = 0; k < d.plan.steps.size(); ++k) {
    const auto& path = data["steps"]["path"][k];
    ASSERT_EQ(path.size(), 2 * d.plan.steps[k].path.size());
    EXPECT_EQ(path[0].get<double>(), d.plan.steps[k].path[0].x);
    EXPECT_EQ(d.scene.objects[data["steps"]["object"][k].get<int>()].id, d.plan.steps[k].object);
  }
  const double push = data["steps"]["push"].back(), travel = data["steps"]["travel"].back();
  EXPECT_NEAR(push, d.plan.cost.push, 1e-9 * d.plan.cost.push);
  EXPECT_NEAR(travel, d.plan.cost.travel, 1e-9 * std::max(1.0, d.plan.cost.travel));
}
