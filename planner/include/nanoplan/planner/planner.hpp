#pragma once
/// \file The planning pipeline (the paper's Planning(O, P, D)): C-space, eligibility, direct
/// assignment, FindPaths for uncovered destinations, re-assignment, repair, precedence, cycle
/// resolution, order, report.

#include <nanoplan/geometry/cspace.hpp>
#include <nanoplan/planner/model.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace nanoplan {

/// Intermediate results of the pipeline, the panels of the paper's figure 1.
struct PlanStages {
  std::vector<Step> direct;    ///< pushes after the direct assignment, unordered
  std::vector<Step> extended;  ///< pushes after the extended assignment and repair, unordered
  std::vector<geometry::Region> cspace;  ///< C-space regions the planner worked on
  Plan plan;                             ///< the final plan
};

/// An internal failure of the planner (out of memory, a broken invariant), with the stage it
/// happened in; never bad input and never a legitimate failure (those are plan statuses).
class PlanningError : public std::runtime_error {
 public:
  /// `stage: what`.
  PlanningError(const std::string& stage, const std::string& what)
      : std::runtime_error(stage + ": " + what), stage_(stage) {}
  /// The stage that failed (`c-space`, `assignment`, `repair`, `sequencing`, `report`).
  const std::string& stage() const { return stage_; }

 private:
  std::string stage_;
};

/// Receives progress lines from long stages (may be empty).
using ProgressFn = std::function<void(const std::string&)>;

/// The geometry view of the scene's obstacles.
std::vector<geometry::ObstacleShape> obstacle_shapes(const Scene& scene);

/// The options the planner builds the scene's C-space with (arc angle, workspace).
geometry::CSpaceOptions cspace_options(const Scene& scene, const PlannerOptions& options);

/// Plans `scene` with `options`. Never throws for a legitimate failure: an infeasible scene gives
/// a plan with status infeasible, its reasons and the best valid partial plan.
/// \pre the scene passed the reader's checks (io::parse_scene), or was built to the same rules.
Plan plan_scene(const Scene& scene, const PlannerOptions& options, const ProgressFn& progress = {});

/// Plans with the scene's own options.
Plan plan_scene(const Scene& scene);

/// A push of an earlier plan to keep when planning again: scene indices, and the path from the
/// object's position to the destination's.
struct KeptPush {
  int object = -1;       ///< index into the scene's objects
  int destination = -1;  ///< index into the scene's destinations
  Polyline path;         ///< from the object's position to the destination's
};

/// Plans `scene` as plan_scene does, except that each kept push still valid stays as it is: its
/// object usable and not placed, its destination of the object's type, open and not placed, its
/// path exactly safe, each object and destination kept once. Only the rest is assigned; if the
/// plan is then not `ok`, the scene is planned afresh and the plan that fills more is returned.
/// Invalid kept pushes are ignored, not errors.
Plan plan_scene_keeping(const Scene& scene, const PlannerOptions& options,
                        const std::vector<KeptPush>& kept, const ProgressFn& progress = {});

/// Plans and keeps the intermediate stages (for `nanoplan render --stage`).
PlanStages plan_stages(const Scene& scene, const PlannerOptions& options);

}  // namespace nanoplan
