// The planner options by name. Each option is one row: its name, its help text, and how its text
// form is read and range-checked; validate() checks a whole struct with the same ranges.
#include <nanoplan/model/names.hpp>
#include <nanoplan/model/options.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace nanoplan {
namespace {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);  // for messages: 0.1 reads as 0.1
  return buf;
}

// A closed or half-open range of a numeric option, with the message that names it.
struct Range {
  double lo, hi;
  bool lo_open;
  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && v <= hi; }
  std::string describe(const std::string& name) const {
    return name + " must be in " + (lo_open ? "(" : "[") + format_number(lo) + ", " +
           format_number(hi) + "]";
  }
};
constexpr Range kArcAngle{0.1, 180, false};  // below 0.1: millions of corner segments
constexpr Range kPrmGrowth{1, 100, true};
constexpr Range kTurnPenalty{0, 1e15, false};
constexpr Range kMargin{0, 1e15, false};
constexpr long long kMaxPrmSamples = 10'000'000, kMaxRepairRounds = 1000, kMaxOrderWork = 1'000'000;
constexpr long long kMaxFindPathsNearest = 1'000'000'000;

// Reads `value` as the option's type, or says why not.
class OptionText {
 public:
  OptionText(const std::string& name, const std::string& value, const std::string& file,
             const std::string& path)
      : name_(name), value_(value), file_(file), path_(path) {}
  [[noreturn]] void bad(const std::string& why) const { throw InputError(file_, path_, why); }
  double number(const Range& r) const {
    char* end = nullptr;
    const double d = std::strtod(value_.c_str(), &end);
    if (value_.empty() || *end != '\0' || !std::isfinite(d))
      bad("expected a number, got \"" + value_ + "\"");
    if (!r.contains(d)) bad(r.describe(name_));
    return d;
  }
  long long integer(long long lo, long long hi) const {
    char* end = nullptr;
    const long long v = std::strtoll(value_.c_str(), &end, 10);
    if (value_.empty() || *end != '\0') bad("expected an integer, got \"" + value_ + "\"");
    if (v < lo || v > hi) bad(name_ + " out of range");
    return v;
  }
  bool boolean() const {
    if (value_ == "true") return true;
    if (value_ == "false") return false;
    bad(name_ + " must be true or false");
  }
  // One of the names `to_string` gives the enum's values.
  template <class Enum>
  Enum choice(std::initializer_list<Enum> values) const {
    for (Enum v : values)
      if (value_ == to_string(v)) return v;
    bad(name_ + " must be " + commas(values) + ", got \"" + value_ + "\"");
  }

 private:
  template <class Enum>
  static std::string commas(std::initializer_list<Enum> values) {
    std::string out;
    size_t i = 0;
    for (Enum v : values) {
      out += (i == 0 ? "" : i + 1 == values.size() ? " or " : ", ");
      out += std::string("\"") + to_string(v) + "\"";
      ++i;
    }
    return out;
  }
  const std::string &name_, &value_, &file_, &path_;
};

struct OptionRow {
  const char* name;
  const char* help;
  void (*set)(PlannerOptions&, const OptionText&);
};

const OptionRow kOptions[] = {
    {"max_arc_angle_deg",
     "in [0.1, 180]: largest angle one tangent segment of a C-space corner spans; 180 is the "
     "paper's single chamfer (default 22.5)",
     [](PlannerOptions& o, const OptionText& t) { o.max_arc_angle_deg = t.number(kArcAngle); }},
    {"margin",
     ">= 0: detours keep this much more than the clearance where there is room, with corners "
     "of as few segments as fit in that band; where there is no room, the clearance (default 0)",
     [](PlannerOptions& o, const OptionText& t) { o.margin = t.number(kMargin); }},
    {"assignment",
     "paper (direct pushes first, detours for the uncovered) or geodesic (every pair costs its "
     "shortest safe path) (default paper)",
     [](PlannerOptions& o, const OptionText& t) {
       o.assignment = t.choice({AssignmentMode::Paper, AssignmentMode::Geodesic});
     }},
    {"path_finder", "visibility (visibility graph + Dijkstra) or prm (default visibility)",
     [](PlannerOptions& o, const OptionText& t) {
       o.path_finder = t.choice({PathFinderKind::Visibility, PathFinderKind::Prm});
     }},
    {"seed", "seed of everything random, >= 0 (default 1)",
     [](PlannerOptions& o, const OptionText& t) {
       o.seed = static_cast<std::uint64_t>(t.integer(0, std::numeric_limits<long long>::max()));
     }},
    {"prm_max_samples", "PRM samples per destination before giving up, 1 to 1e7 (default 4000)",
     [](PlannerOptions& o, const OptionText& t) {
       o.prm_max_samples = static_cast<int>(t.integer(1, kMaxPrmSamples));
     }},
    {"prm_growth", "in (1, 100]: factor the PRM sampling disc grows by (default 1.6)",
     [](PlannerOptions& o, const OptionText& t) { o.prm_growth = t.number(kPrmGrowth); }},
    {"repair_rounds", "0 to 1000: rounds of rerouting around never-moved objects (default 8)",
     [](PlannerOptions& o, const OptionText& t) {
       o.repair_rounds = static_cast<int>(t.integer(0, kMaxRepairRounds));
     }},
    {"resolve_cycles", "true or false: break precedence cycles (default true)",
     [](PlannerOptions& o, const OptionText& t) { o.resolve_cycles = t.boolean(); }},
    {"lattice",
     "true or false: a trap grid (objects and a full block of sites on one square grid, no "
     "obstacles, one type) is planned by moves along the grid (default true)",
     [](PlannerOptions& o, const OptionText& t) { o.lattice = t.boolean(); }},
    {"cost", "length, squared or turns (length plus turn_penalty per detour turn) (default length)",
     [](PlannerOptions& o, const OptionText& t) {
       o.cost = t.choice({CostKind::Length, CostKind::SquaredLength, CostKind::LengthPlusTurns});
     }},
    {"turn_penalty", "in [0, 1e15]: added per detour turn with cost turns (default 0)",
     [](PlannerOptions& o, const OptionText& t) { o.turn_penalty = t.number(kTurnPenalty); }},
    {"solver",
     "auto, dense or sparse: the assignment solver; sparse keeps a few candidate edges per "
     "destination and certifies the optimum over every pair, auto picks it for large problems "
     "(default auto)",
     [](PlannerOptions& o, const OptionText& t) {
       o.solver = t.choice({SolverKind::Auto, SolverKind::Dense, SolverKind::Sparse});
     }},
    {"order",
     "improved or nearest_next: improved runs local search on the paper's nearest-next order "
     "(exact up to 12 pushes), keeping every precedence arc (default improved)",
     [](PlannerOptions& o, const OptionText& t) {
       o.order = t.choice({OrderKind::Improved, OrderKind::NearestNext});
     }},
    {"order_work", "0 to 1e6: the order improver's work budget per push (default 2000)",
     [](PlannerOptions& o, const OptionText& t) {
       o.order_work = static_cast<int>(t.integer(0, kMaxOrderWork));
     }},
    {"find_paths_nearest",
     "0 to 1e9: FindPaths' first search from a destination settles this many nearest objects, "
     "further searches only those the optimum could use; 0 searches to every object at once "
     "(default 256)",
     [](PlannerOptions& o, const OptionText& t) {
       o.find_paths_nearest = static_cast<int>(t.integer(0, kMaxFindPathsNearest));
     }},
    {"fallback",
     "chains, squared or none: when destinations stay empty on a precedence cycle or a planner "
     "limit, squared plans again with squared length, objects already in place free to move, and "
     "keeps that plan if it fills more; chains also fills what stays empty by shifting chains and "
     "clearing moves (a first plan with few holes before squared, the better plan after) "
     "(default chains)",
     [](PlannerOptions& o, const OptionText& t) {
       o.fallback = t.choice({FallbackKind::Chains, FallbackKind::Squared, FallbackKind::None});
     }},
};

}  // namespace

const std::vector<std::string>& planner_option_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const OptionRow& row : kOptions) out.push_back(row.name);
    return out;
  }();
  return names;
}

std::string planner_option_help(const std::string& name) {
  for (const OptionRow& row : kOptions)
    if (name == row.name) return row.help;
  return "";
}

void set_planner_option(PlannerOptions& options, const std::string& name, const std::string& value,
                        const std::string& file, const std::string& path) {
  const OptionText text(name, value, file, path);
  for (const OptionRow& row : kOptions)
    if (name == row.name) return row.set(options, text);
  text.bad("unknown option \"" + name + "\"");
}

std::vector<std::pair<std::string, std::string>> changed_planner_options(const PlannerOptions& o) {
  const PlannerOptions d;
  std::vector<std::pair<std::string, std::string>> out;
  auto number = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);  // reads back bit for bit
    return std::string(buf);
  };
  if (o.max_arc_angle_deg != d.max_arc_angle_deg)
    out.push_back({"max_arc_angle_deg", number(o.max_arc_angle_deg)});
  if (o.assignment != d.assignment) out.push_back({"assignment", to_string(o.assignment)});
  if (o.path_finder != d.path_finder) out.push_back({"path_finder", to_string(o.path_finder)});
  if (o.seed != d.seed) out.push_back({"seed", std::to_string(o.seed)});
  if (o.prm_max_samples != d.prm_max_samples)
    out.push_back({"prm_max_samples", std::to_string(o.prm_max_samples)});
  if (o.prm_growth != d.prm_growth) out.push_back({"prm_growth", number(o.prm_growth)});
  if (o.repair_rounds != d.repair_rounds)
    out.push_back({"repair_rounds", std::to_string(o.repair_rounds)});
  if (o.resolve_cycles != d.resolve_cycles)
    out.push_back({"resolve_cycles", o.resolve_cycles ? "true" : "false"});
  if (o.cost != d.cost) out.push_back({"cost", to_string(o.cost)});
  if (o.turn_penalty != d.turn_penalty) out.push_back({"turn_penalty", number(o.turn_penalty)});
  if (o.solver != d.solver) out.push_back({"solver", to_string(o.solver)});
  if (o.order != d.order) out.push_back({"order", to_string(o.order)});
  if (o.order_work != d.order_work) out.push_back({"order_work", std::to_string(o.order_work)});
  if (o.find_paths_nearest != d.find_paths_nearest)
    out.push_back({"find_paths_nearest", std::to_string(o.find_paths_nearest)});
  if (o.fallback != d.fallback) out.push_back({"fallback", to_string(o.fallback)});
  if (o.margin != d.margin) out.push_back({"margin", number(o.margin)});
  if (o.lattice != d.lattice) out.push_back({"lattice", o.lattice ? "true" : "false"});
  return out;
}

void PlannerOptions::validate() const {
  auto fail = [](const std::string& why) { throw std::invalid_argument("PlannerOptions." + why); };
  if (!kArcAngle.contains(max_arc_angle_deg)) fail(kArcAngle.describe("max_arc_angle_deg"));
  if (!kPrmGrowth.contains(prm_growth)) fail(kPrmGrowth.describe("prm_growth"));
  if (!kTurnPenalty.contains(turn_penalty)) fail(kTurnPenalty.describe("turn_penalty"));
  if (!kMargin.contains(margin)) fail(kMargin.describe("margin"));
  if (prm_max_samples < 1 || prm_max_samples > kMaxPrmSamples)
    fail("prm_max_samples must be in [1, 10000000]");
  if (repair_rounds < 0 || repair_rounds > kMaxRepairRounds)
    fail("repair_rounds must be in [0, 1000]");
  if (assignment != AssignmentMode::Paper && assignment != AssignmentMode::Geodesic)
    fail("assignment is not an AssignmentMode");
  if (path_finder != PathFinderKind::Visibility && path_finder != PathFinderKind::Prm)
    fail("path_finder is not a PathFinderKind");
  if (cost != CostKind::Length && cost != CostKind::SquaredLength &&
      cost != CostKind::LengthPlusTurns)
    fail("cost is not a CostKind");
  if (solver != SolverKind::Auto && solver != SolverKind::Dense && solver != SolverKind::Sparse)
    fail("solver is not a SolverKind");
  if (order != OrderKind::Improved && order != OrderKind::NearestNext)
    fail("order is not an OrderKind");
  if (order_work < 0 || order_work > kMaxOrderWork) fail("order_work must be in [0, 1000000]");
  if (find_paths_nearest < 0 || find_paths_nearest > kMaxFindPathsNearest)
    fail("find_paths_nearest must be in [0, 1000000000]");
  if (fallback != FallbackKind::None && fallback != FallbackKind::Squared &&
      fallback != FallbackKind::Chains)
    fail("fallback is not a FallbackKind");
}

}  // namespace nanoplan
