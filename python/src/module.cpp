// The Python extension `nanoplan._nanoplan`: scenes from numpy arrays or the JSON contract,
// planning with the GIL released, the verifier, pictures, the generator, a scipy-compatible
// assignment and the exact geometry kernel. Arrays cross as buffers, copied in C++ loops; a
// scene built from arrays goes through the contract's reader, so it is checked exactly as a
// scene file is and its errors carry the same field paths.
#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/geometry/paths.hpp>
#include <nanoplan/io/json.hpp>
#include <nanoplan/io/moves.hpp>
#include <nanoplan/io/tables.hpp>
#include <nanoplan/matching/hungarian.hpp>
#include <nanoplan/model/names.hpp>
#include <nanoplan/model/options.hpp>
#include <nanoplan/planner/moves.hpp>
#include <nanoplan/planner/planner.hpp>
#include <nanoplan/render/svg.hpp>
#include <nanoplan/render/viewer.hpp>
#include <nanoplan/scenes/generate.hpp>
#include <nanoplan/verify/verify.hpp>

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace nanoplan;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

namespace {

constexpr const char* kArrays = "<arrays>";  // how messages name a scene built from arrays

// The rows of an (n, 2) array (an empty array of any shape has none); `what` names it in the
// error.
size_t rows_of(const Array& a, const char* what) {
  if (a.size() == 0) return 0;
  if (a.ndim() != 2 || a.shape(1) != 2)
    throw std::invalid_argument(std::string(what) + " must be an (n, 2) array");
  return static_cast<size_t>(a.shape(0));
}

// The points of an (n, 2) array.
std::vector<Point> points_of(const Array& a, const char* what) {
  std::vector<Point> out(rows_of(a, what));
  const double* d = a.data();
  for (size_t k = 0; k < out.size(); ++k) out[k] = Point{d[2 * k], d[2 * k + 1]};
  return out;
}

Point point_of(const Array& a, const char* what) {
  if (a.size() != 2) throw std::invalid_argument(std::string(what) + " must be a point (x, y)");
  return Point{a.data()[0], a.data()[1]};
}

Array array_of(const std::vector<Point>& pts) {
  Array out({static_cast<py::ssize_t>(pts.size()), py::ssize_t{2}});
  double* d = out.mutable_data();
  for (size_t k = 0; k < pts.size(); ++k) d[2 * k] = pts[k].x, d[2 * k + 1] = pts[k].y;
  return out;
}

// Non-finite coordinates would reach the reader as null; they are named here instead.
void require_finite(const std::vector<Point>& pts, const std::string& what) {
  for (size_t k = 0; k < pts.size(); ++k)
    if (!std::isfinite(pts[k].x) || !std::isfinite(pts[k].y))
      throw InputError(kArrays, what + "[" + std::to_string(k) + "]",
                       "coordinates must be finite numbers");
}

nlohmann::json json_point(const Point& p) {
  return nlohmann::json::array({p.x, p.y});
}

// Objects or destinations as the contract's list: ids and types optional, one per point.
nlohmann::json placed_items(const std::vector<Point>& at,
                            const std::optional<std::vector<std::string>>& ids,
                            const std::optional<std::vector<std::string>>& types, char prefix,
                            const char* what) {
  if (ids && ids->size() != at.size())
    throw std::invalid_argument(std::string(what) + ": ids and points differ in number");
  if (types && types->size() != at.size())
    throw std::invalid_argument(std::string(what) + ": types and points differ in number");
  require_finite(at, what);
  nlohmann::json list = nlohmann::json::array();
  for (size_t k = 0; k < at.size(); ++k) {
    nlohmann::json item{{"id", ids ? (*ids)[k] : prefix + std::to_string(k)},
                        {"at", json_point(at[k])}};
    if (types) item["type"] = (*types)[k];
    list.push_back(std::move(item));
  }
  return list;
}

// The text form of a Python option value, as a scene file or the command line would give it.
std::string option_text(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v);
  if (py::isinstance<py::float_>(v)) return py::repr(v);
  return py::str(v);
}

PlannerOptions options_of(const Scene& scene, const py::dict& given) {
  PlannerOptions o = scene.options;
  for (const auto& [k, v] : given) {
    const std::string name = py::str(k);
    set_planner_option(o, name, option_text(v), "<options>", name);
  }
  return o;
}

// What the scene builder takes beyond the two point arrays.
struct SceneArgs {
  std::optional<std::vector<std::string>> object_ids, destination_ids, object_types,
      destination_types;
  double radius = 1;
  std::optional<double> interference;
  std::vector<Array> obstacles;
  std::vector<double> clearances;
  std::optional<std::vector<std::string>> obstacle_ids;
  std::optional<std::vector<long>> priorities;  // per destination
  std::optional<std::map<std::string, double>> types;
  std::optional<Array> workspace, robot_start;
  double placement_tolerance = 0;
  std::string units = "nm";
  py::dict options, robot;
};

Scene scene_of_arrays(const Array& objects, const Array& destinations, const SceneArgs& a) {
  nlohmann::json j{{"format", "nanoplan-scene/1"},
                   {"units", a.units},
                   {"object_radius", a.radius},
                   {"placement_tolerance", a.placement_tolerance}};
  j["objects"] =
      placed_items(points_of(objects, "objects"), a.object_ids, a.object_types, 'o', "objects");
  j["destinations"] = placed_items(points_of(destinations, "destinations"), a.destination_ids,
                                   a.destination_types, 'd', "destinations");
  if (a.priorities) {
    if (a.priorities->size() != j["destinations"].size())
      throw std::invalid_argument("destinations and priorities differ in number");
    for (size_t d = 0; d < a.priorities->size(); ++d)
      j["destinations"][d]["priority"] = (*a.priorities)[d];
  }
  if (a.clearances.size() != a.obstacles.size())
    throw std::invalid_argument("obstacles and clearances differ in number");
  if (a.obstacle_ids && a.obstacle_ids->size() != a.obstacles.size())
    throw std::invalid_argument("obstacles and obstacle_ids differ in number");
  j["obstacles"] = nlohmann::json::array();
  for (size_t k = 0; k < a.obstacles.size(); ++k) {
    nlohmann::json poly = nlohmann::json::array();
    const std::vector<Point> polygon = points_of(a.obstacles[k], "an obstacle");
    require_finite(polygon, "obstacles[" + std::to_string(k) + "].polygon");
    for (const Point& p : polygon) poly.push_back(json_point(p));
    j["obstacles"].push_back(
        {{"id", a.obstacle_ids ? (*a.obstacle_ids)[k] : "w" + std::to_string(k)},
         {"clearance", a.clearances[k]},
         {"polygon", std::move(poly)}});
  }
  if (a.interference) j["interference"] = *a.interference;
  if (a.types) {
    j["types"] = nlohmann::json::array();
    for (const auto& [name, r] : *a.types) j["types"].push_back({{"name", name}, {"radius", r}});
  }
  if (a.workspace) {
    if (a.workspace->size() != 4)
      throw std::invalid_argument("workspace must be (xmin, ymin, xmax, ymax)");
    const double* w = a.workspace->data();
    j["workspace"] = {{"min", {w[0], w[1]}}, {"max", {w[2], w[3]}}};
  }
  nlohmann::json robot = nlohmann::json::object();
  if (a.robot_start) robot["start"] = json_point(point_of(*a.robot_start, "robot_start"));
  for (const auto& [k, v] : a.robot) robot[std::string(py::str(k))] = v.cast<double>();
  if (!robot.empty()) j["robot"] = robot;
  nlohmann::json opts = nlohmann::json::object();
  for (const auto& [k, v] : a.options) opts[std::string(py::str(k))] = option_text(v);
  if (!opts.empty()) j["options"] = opts;
  return io::parse_scene(j.dump(), kArrays);
}

// Where the scene's objects, destinations and obstacles are, as arrays, for Python to read.
py::dict scene_arrays(const Scene& s) {
  std::vector<Point> o, d;
  std::vector<std::string> oid, did, otype, dtype;
  for (const auto& x : s.objects) o.push_back(x.at), oid.push_back(x.id), otype.push_back(x.type);
  for (const auto& x : s.destinations)
    d.push_back(x.at), did.push_back(x.id), dtype.push_back(x.type);
  py::list obstacles;
  for (const auto& x : s.obstacles)
    obstacles.append(py::make_tuple(x.id, array_of(x.polygon), x.clearance));
  py::dict out;
  out["objects"] = array_of(o), out["destinations"] = array_of(d);
  out["object_ids"] = oid, out["destination_ids"] = did;
  out["object_types"] = otype, out["destination_types"] = dtype;
  out["obstacles"] = obstacles;
  return out;
}

py::dict stats_of(const PlanStats& st) {
  py::dict out;
  for_each_stat(st, [&](const char* name, double v, bool count) {
    if (count)
      out[name] = static_cast<long>(v);
    else
      out[name] = v;
  });
  return out;
}

// Planning with the GIL released. Progress lines go to `progress` (with the GIL); every line is
// also where Ctrl-C is noticed: the planner is stopped by an exception and KeyboardInterrupt
// raised once it has unwound.
Plan plan_released(const Scene& scene, const PlannerOptions& options,
                   const std::optional<py::function>& progress) {
  bool interrupted = false;
  std::optional<py::error_already_set> raised;
  ProgressFn fn = [&](const std::string& line) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Clear();
      interrupted = true;
      throw std::runtime_error("interrupted");
    }
    if (!progress) return;
    try {
      (*progress)(line);
    } catch (py::error_already_set& e) {
      raised = e;
      throw std::runtime_error("progress callback raised");
    }
  };
  try {
    py::gil_scoped_release release;
    return plan_scene(scene, options, fn);
  } catch (const std::exception&) {
    if (raised) throw *raised;
    if (interrupted) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
      throw py::error_already_set();
    }
    throw;
  }
}

// scipy.optimize.linear_sum_assignment's contract: rectangular, inf forbidden, NaN and -inf
// invalid, ValueError when no complete assignment of the smaller side exists.
py::tuple linear_sum_assignment(const Array& cost, bool maximize) {
  if (cost.ndim() != 2)
    throw std::invalid_argument("expected a matrix (2-D array), got a " +
                                std::to_string(cost.ndim()) + "-D array");
  const size_t n = static_cast<size_t>(cost.shape(0)), m = static_cast<size_t>(cost.shape(1));
  const bool transpose = n > m;
  matching::CostMatrix cm;
  cm.rows = transpose ? m : n, cm.cols = transpose ? n : m;
  cm.cost.resize(n * m);
  const double* c = cost.data();
  for (size_t r = 0; r < n; ++r)
    for (size_t k = 0; k < m; ++k) {
      const double v = maximize ? -c[r * m + k] : c[r * m + k];
      if (std::isnan(v) || v == -INFINITY)
        throw std::invalid_argument("matrix contains invalid numeric entries");
      cm.cost[transpose ? k * n + r : r * m + k] = v;
    }
  matching::Assignment a;
  {
    py::gil_scoped_release release;
    a = matching::solve_assignment(cm);
  }
  if (a.status != matching::AssignmentStatus::Ok)
    throw std::invalid_argument("cost matrix is infeasible");
  const size_t pairs = std::min(n, m);
  py::array_t<long> rows(static_cast<py::ssize_t>(pairs)), cols(static_cast<py::ssize_t>(pairs));
  long* ro = rows.mutable_data();
  long* co = cols.mutable_data();
  size_t k = 0;
  if (!transpose) {
    for (size_t r = 0; r < n; ++r) ro[k] = long(r), co[k] = a.col_of_row[r], ++k;
  } else {
    for (size_t r = 0; r < n; ++r)  // rows of the original are the solver's columns
      if (a.row_of_col[r] >= 0) ro[k] = long(r), co[k] = a.row_of_col[r], ++k;
  }
  return py::make_tuple(rows, cols);
}

// The geometry kernel for Python: a C-space and, built on first use, its shortest-path finder.
class PyCSpace {
 public:
  PyCSpace(const std::vector<Array>& obstacles, const std::vector<double>& clearances,
           double max_arc_angle_deg, const std::optional<Array>& workspace) {
    if (obstacles.size() != clearances.size())
      throw std::invalid_argument("obstacles and clearances differ in number");
    std::vector<geometry::ObstacleShape> shapes;
    for (size_t k = 0; k < obstacles.size(); ++k)
      shapes.push_back({points_of(obstacles[k], "an obstacle"), clearances[k]});
    geometry::CSpaceOptions o;
    o.max_arc_angle_deg = max_arc_angle_deg;
    if (workspace) {
      if (workspace->size() != 4)
        throw std::invalid_argument("workspace must be (xmin, ymin, xmax, ymax)");
      const double* w = workspace->data();
      o.workspace = Box{{w[0], w[1]}, {w[2], w[3]}};
    }
    py::gil_scoped_release release;
    cs_.emplace(shapes, o);
  }

  // The queries read the arrays in place: no intermediate copy (fresh memory is dear).
  py::array_t<bool> segments_are_safe(const Array& p, const Array& q) const {
    const size_t n = rows_of(p, "P");
    if (rows_of(q, "Q") != n) throw std::invalid_argument("P and Q differ in length");
    py::array_t<bool> out(static_cast<py::ssize_t>(n));
    bool* o = out.mutable_data();
    const double *a = p.data(), *b = q.data();
    py::gil_scoped_release release;
    for (size_t k = 0; k < n; ++k)
      o[k] = cs_->segment_is_safe({a[2 * k], a[2 * k + 1]}, {b[2 * k], b[2 * k + 1]});
    return out;
  }

  py::array_t<bool> points_are_free(const Array& p) const {
    const size_t n = rows_of(p, "P");
    py::array_t<bool> out(static_cast<py::ssize_t>(n));
    bool* o = out.mutable_data();
    const double* a = p.data();
    py::gil_scoped_release release;
    for (size_t k = 0; k < n; ++k) o[k] = cs_->point_is_free({a[2 * k], a[2 * k + 1]});
    return out;
  }

  py::list regions() const {
    py::list out;
    for (const auto& r : cs_->regions()) {
      py::list holes;
      for (const auto& h : r.holes) holes.append(array_of(h));
      py::dict d;
      d["outer"] = array_of(r.outer), d["holes"] = holes, d["obstacle"] = r.obstacle;
      d["hull"] = r.hull;
      out.append(d);
    }
    return out;
  }

  // Shortest safe paths from `source` to each target: an (k, 2) array, or None where there is
  // none.
  py::list shortest_paths(const Array& source, const Array& targets) {
    const Point s = point_of(source, "source");
    const auto t = points_of(targets, "targets");
    std::vector<std::optional<geometry::FoundPath>> found;
    {
      py::gil_scoped_release release;
      if (!graph_) graph_.emplace(*cs_);
      found = graph_->shortest_paths(s, t, t.size());
    }
    py::list out;
    for (const auto& f : found) {
      if (!f) {
        out.append(py::none());
        continue;
      }
      Polyline path = f->path;  // the search runs from the target back to the source
      if (!path.empty() && !(path.front() == s)) std::reverse(path.begin(), path.end());
      out.append(array_of(path));
    }
    return out;
  }

  // The shortest safe path's length from each source to each target, an (n, m) array (inf where
  // there is none); the targets are located once for every source's search.
  py::array_t<double> path_lengths(const Array& sources, const Array& targets) {
    const auto s = points_of(sources, "sources"), t = points_of(targets, "targets");
    for (const auto* points : {&s, &t})
      for (const Point& p : *points)
        if (!std::isfinite(p.x) || !std::isfinite(p.y))
          throw std::invalid_argument("path_lengths: coordinates must be finite numbers");
    py::array_t<double> out(
        {static_cast<py::ssize_t>(s.size()), static_cast<py::ssize_t>(t.size())});
    double* o = out.mutable_data();
    {
      py::gil_scoped_release release;
      if (!graph_) graph_.emplace(*cs_);
      const geometry::TargetSet located = graph_->prepare(t);
      for (size_t i = 0; i < s.size(); ++i) {
        const auto found = graph_->shortest_paths(s[i], located, t.size());
        for (size_t k = 0; k < t.size(); ++k)
          o[i * t.size() + k] = found[k] ? found[k]->length : INFINITY;
      }
    }
    return out;
  }

  py::object shortest_path(const Array& a, const Array& b) {
    Array one({py::ssize_t{1}, py::ssize_t{2}});
    const Point p = point_of(b, "b");
    one.mutable_data()[0] = p.x, one.mutable_data()[1] = p.y;
    return shortest_paths(a, one)[0];
  }

  std::size_t edge_count() const { return cs_->edge_count(); }

  // For the overhead bench: seconds the bare C++ loop over the same segments takes, as a C++
  // caller holding vectors of points would run it, so that the call's overhead shows.
  double segments_loop_seconds(const Array& p, const Array& q) const {
    const auto a = points_of(p, "P"), b = points_of(q, "Q");
    if (a.size() != b.size()) throw std::invalid_argument("P and Q differ in length");
    std::vector<char> out(a.size());
    py::gil_scoped_release release;
    const auto t = std::chrono::steady_clock::now();
    for (size_t k = 0; k < a.size(); ++k) out[k] = cs_->segment_is_safe(a[k], b[k]);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  }

 private:
  std::optional<geometry::CSpace> cs_;
  std::optional<geometry::VisibilityGraph> graph_;
};

}  // namespace

PYBIND11_MODULE(_nanoplan, m) {
  m.doc() = "nanoplan: assembly planning for 2-D patterns of pushed particles";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Scene>(m, "Scene", "A scene of the contract (docs/FORMATS.md)")
      .def(
          "to_json", [](const Scene& s) { return io::write_scene(s); }, "The scene's JSON text")
      .def(
          "save",
          [](const Scene& s, const std::string& path) {
            io::write_text_file_atomically(path, io::write_scene(s));
          },
          "Writes the scene's JSON to a file", py::arg("path"))
      .def("arrays", &scene_arrays, "Objects, destinations, ids, types and obstacles as arrays")
      .def_property_readonly("units", [](const Scene& s) { return s.units; });

  m.def(
      "_scene",
      [](const Array& objects, const Array& destinations, py::kwargs kw) {
        SceneArgs a;
        auto take = [&](const char* key, auto& field) {
          if (kw.contains(key) && !kw[key].is_none())
            field = kw[key].cast<std::decay_t<decltype(field)>>();
        };
        take("object_ids", a.object_ids), take("destination_ids", a.destination_ids);
        take("object_types", a.object_types), take("destination_types", a.destination_types);
        take("radius", a.radius), take("interference", a.interference);
        take("obstacles", a.obstacles), take("clearances", a.clearances);
        take("obstacle_ids", a.obstacle_ids), take("types", a.types);
        take("priorities", a.priorities);
        take("workspace", a.workspace), take("robot_start", a.robot_start);
        take("placement_tolerance", a.placement_tolerance), take("units", a.units);
        take("options", a.options), take("robot", a.robot);
        return scene_of_arrays(objects, destinations, a);
      },
      py::arg("objects"), py::arg("destinations"));
  m.def(
      "scene_from_json", [](const std::string& text) { return io::parse_scene(text, "<json>"); },
      "A scene from the contract's JSON text");
  m.def("load_scene", &io::read_scene_file, "A scene from a JSON file", py::arg("path"));
  m.def(
      "_scene_from_tables",
      [](const std::string& objects, const std::string& destinations,
         const std::optional<std::string>& obstacles, const io::TableOptions& o) {
        const std::string ob = obstacles ? io::read_text_file(*obstacles) : "";
        return io::scene_from_tables(io::read_text_file(objects), objects,
                                     io::read_text_file(destinations), destinations, ob,
                                     obstacles.value_or(""), o);
      },
      py::arg("objects"), py::arg("destinations"), py::arg("obstacles"), py::arg("options"));
  py::class_<io::TableOptions>(m, "_TableOptions")
      .def(py::init<>())
      .def_readwrite("x_column", &io::TableOptions::x_column)
      .def_readwrite("y_column", &io::TableOptions::y_column)
      .def_readwrite("id_column", &io::TableOptions::id_column)
      .def_readwrite("type_column", &io::TableOptions::type_column)
      .def_readwrite("scale", &io::TableOptions::scale)
      .def_readwrite("image_height", &io::TableOptions::image_height)
      .def_readwrite("clearance", &io::TableOptions::clearance)
      .def_readwrite("radius", &io::TableOptions::radius)
      .def_readwrite("interference", &io::TableOptions::interference)
      .def_readwrite("units", &io::TableOptions::units);

  py::class_<Step>(m, "Step", "One push: the object, its destination (None: a buffer move)")
      .def_readonly("object", &Step::object)
      .def_readonly("destination", &Step::destination)
      .def_property_readonly("kind", [](const Step& s) { return to_string(s.kind); })
      .def_property_readonly("path", [](const Step& s) { return array_of(s.path); })
      .def("__repr__", [](const Step& s) {
        return "<Step " + s.object + " -> " + s.destination.value_or("(buffer)") + ", " +
               to_string(s.kind) + ">";
      });
  py::class_<Plan>(m, "Plan", "A plan of the contract: status, steps, cost, reasons, stats")
      .def_property_readonly("status", [](const Plan& p) { return to_string(p.status); })
      .def_readonly("steps", &Plan::steps)
      .def_readonly("message", &Plan::message)
      .def_readonly("unreachable", &Plan::unreachable)
      .def_readonly("stuck", &Plan::stuck)
      .def_property_readonly("reasons",
                             [](const Plan& p) {
                               py::dict d;
                               for (const auto& [id, r] : p.reasons) d[py::str(id)] = to_string(r);
                               return d;
                             })
      .def_property_readonly("cost",
                             [](const Plan& p) {
                               py::dict d;
                               d["push"] = p.cost.push, d["travel"] = p.cost.travel;
                               d["total"] = p.cost.total;
                               return d;
                             })
      .def_property_readonly("stats", [](const Plan& p) { return stats_of(p.stats); })
      .def(
          "to_json", [](const Plan& p) { return io::write_plan(p); }, "The plan's JSON text")
      .def(
          "save",
          [](const Plan& p, const std::string& path) {
            io::write_text_file_atomically(path, io::write_plan(p));
          },
          "Writes the plan's JSON to a file", py::arg("path"))
      .def("__repr__", [](const Plan& p) {
        return "<Plan " + std::string(to_string(p.status)) + ", " + std::to_string(p.steps.size()) +
               " steps>";
      });
  m.def("plan_from_json", [](const std::string& t) { return io::parse_plan(t, "<json>"); });
  m.def("load_plan", &io::read_plan_file, py::arg("path"));

  m.def(
      "_plan",
      [](const Scene& scene, const std::optional<py::function>& progress, const py::dict& kw) {
        return plan_released(scene, options_of(scene, kw), progress);
      },
      py::arg("scene"), py::arg("progress"), py::arg("options"));
  m.def(
      "verify",
      [](const Scene& scene, const Plan& plan, std::optional<double> tolerance) {
        verify::VerifyOptions o = verify::default_verify_options();
        if (tolerance) o.tolerance = *tolerance;
        verify::Report r;
        {
          py::gil_scoped_release release;
          r = verify::verify_plan(scene, plan, o);
        }
        return py::make_tuple(r.valid, r.violations);
      },
      "Replays the plan against the scene: (valid, violations)", py::arg("scene"), py::arg("plan"),
      py::arg("tolerance") = py::none());
  m.def(
      "render",
      [](const Scene& scene, const Plan* plan, const std::optional<std::array<double, 4>>& viewport,
         const std::string& zoom) {
        render::SvgOptions o;
        o.view.zoom = render::parse_zoom(zoom);
        if (viewport)
          o.view.viewport = render::checked_viewport(
              Box{{(*viewport)[0], (*viewport)[1]}, {(*viewport)[2], (*viewport)[3]}}, "viewport");
        verify::Report report;
        if (plan) {
          render::check_plan_of_scene(scene, *plan, "<plan>");
          report = verify::verify_plan(scene, *plan);
          if (!report.valid) o.violations = &report;
        }
        const geometry::CSpace cs(obstacle_shapes(scene), cspace_options(scene, scene.options));
        return render::render_svg(scene, cs.regions(), plan, o);
      },
      "The scene (and plan, violations marked) as SVG text; viewport (x0, y0, x1, y1) or zoom "
      "'all' | 'destinations' frame it",
      py::arg("scene"), py::arg("plan") = nullptr, py::arg("viewport") = py::none(),
      py::arg("zoom") = "all");
  m.def(
      "view",
      [](const Scene& scene, const Plan& plan) {
        render::check_plan_of_scene(scene, plan, "<plan>");
        const verify::Report report = verify::verify_plan(scene, plan);
        render::ViewerOptions o;
        o.violations = report.valid ? nullptr : &report;
        const geometry::CSpace cs(obstacle_shapes(scene), cspace_options(scene, scene.options));
        return render::render_viewer_html(scene, cs.regions(), plan, o);
      },
      "The self-contained HTML page that plays the plan (as nanoplan view writes it)",
      py::arg("scene"), py::arg("plan"));
  m.def(
      "_generate", [](const GenerateOptions& o) { return generate_scene(o); }, py::arg("options"));
  py::class_<GenerateOptions>(m, "_GenerateOptions")
      .def(py::init<>())
      .def_readwrite("layout", &GenerateOptions::layout)
      .def_readwrite("objects", &GenerateOptions::objects)
      .def_readwrite("destinations", &GenerateOptions::destinations)
      .def_readwrite("obstacles", &GenerateOptions::obstacles)
      .def_readwrite("seed", &GenerateOptions::seed)
      .def_readwrite("size", &GenerateOptions::size)
      .def_readwrite("radius", &GenerateOptions::radius)
      .def_readwrite("clearance_min", &GenerateOptions::clearance_min)
      .def_readwrite("clearance_max", &GenerateOptions::clearance_max)
      .def_readwrite("density", &GenerateOptions::density)
      .def_readwrite("grid", &GenerateOptions::grid)
      .def_readwrite("load", &GenerateOptions::load)
      .def_readwrite("block", &GenerateOptions::block)
      .def_readwrite("spacing", &GenerateOptions::spacing)
      .def_readwrite("interference", &GenerateOptions::interference);

  m.def("linear_sum_assignment", &linear_sum_assignment,
        "scipy.optimize.linear_sum_assignment's signature and results: (row_ind, col_ind)",
        py::arg("cost_matrix"), py::arg("maximize") = false);

  py::class_<PyCSpace>(m, "CSpace", "The exact C-space of obstacles with their clearances")
      .def(py::init<const std::vector<Array>&, const std::vector<double>&, double,
                    const std::optional<Array>&>(),
           py::arg("obstacles"), py::arg("clearances"), py::arg("max_arc_angle_deg") = 22.5,
           py::arg("workspace") = py::none())
      .def("segments_are_safe", &PyCSpace::segments_are_safe,
           "Per row: is the segment P[k] -> Q[k] free throughout (exact)", py::arg("P"),
           py::arg("Q"))
      .def("points_are_free", &PyCSpace::points_are_free, "Per row: is P[k] free (exact)",
           py::arg("P"))
      .def("regions", &PyCSpace::regions, "The forbidden regions: outer ring, holes, obstacle")
      .def("shortest_path", &PyCSpace::shortest_path,
           "The shortest safe path from a to b as a (k, 2) array, or None", py::arg("a"),
           py::arg("b"))
      .def("shortest_paths", &PyCSpace::shortest_paths,
           "The shortest safe path from source to each target (None where there is none)",
           py::arg("source"), py::arg("targets"))
      .def("path_lengths", &PyCSpace::path_lengths,
           "Shortest safe path lengths from each source to each target, an (n, m) array (inf where "
           "there is none; the targets located once)",
           py::arg("sources"), py::arg("targets"))
      .def_property_readonly("edge_count", &PyCSpace::edge_count)
      .def("_segments_loop_seconds", &PyCSpace::segments_loop_seconds, py::arg("P"), py::arg("Q"));
  m.def(
      "disturbs",
      [](const Array& point, const Array& path, double limit) {
        if (path.size() == 0) throw std::invalid_argument("path must hold at least one point");
        return geometry::disturbs(point_of(point, "point"), points_of(path, "path"), limit);
      },
      "The exact interference test: does pushing along path come closer to point than limit",
      py::arg("point"), py::arg("path"), py::arg("limit"));
  m.def("option_names", &planner_option_names, "The planner options' names");
  m.def(
      "moves",
      [](const Scene& scene, const Plan& plan) {
        const std::vector<TipMove> moves = tip_moves(scene, plan.steps);
        const std::vector<std::string> problems = landing_problems(scene, plan.steps, moves);
        py::list out;
        for (const TipMove& mv : moves) {
          py::dict d;
          d["step"] = mv.step, d["object"] = plan.steps[static_cast<size_t>(mv.step)].object;
          d["kind"] = to_string(mv.kind), d["seconds"] = mv.seconds;
          d["from"] = py::make_tuple(mv.from.x, mv.from.y);
          d["to"] = py::make_tuple(mv.to.x, mv.to.y);
          out.append(d);
        }
        return py::make_tuple(out, execution_time(scene, plan.steps).total_s, problems);
      },
      "The tip's trajectory under the scene's time model: (moves, execution_s, landing problems)",
      py::arg("scene"), py::arg("plan"));
  m.def(
      "scene_after",
      [](const Scene& s, const Plan& p, std::size_t k) { return scene_after(s, p.steps, k); },
      "The scene after the first k steps of the plan", py::arg("scene"), py::arg("plan"),
      py::arg("k"));
}
