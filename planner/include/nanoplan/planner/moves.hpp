#pragma once
/// \file After planning: the tip's landings checked against the scene, and the scene as
/// re-imaging found it, for the closed loop of `nanoplan moves` and `nanoplan replan`.

#include <nanoplan/model/model.hpp>

#include <string>
#include <vector>

namespace nanoplan {

/// One line per landing of `moves` (tip_moves of `steps`) that is not free: the tip, a disc of
/// robot.tip_radius, closer to another particle (where the steps so far left it) than their
/// radii's sum, or the landing point in forbidden space. Exact tests. \pre as tip_moves.
std::vector<std::string> landing_problems(const Scene& scene, const std::vector<Step>& steps,
                                          const std::vector<TipMove>& moves);

/// `expected` (the scene the plan's first steps should have left) with its objects replaced by
/// `observed` ones: matched by id when `named`, else by the assignment of least summed squared
/// distance that matches as many as possible; a matched object keeps its id and type and takes
/// the observed position, an observed particle matched to none is added (id `new1`, `new2`,
/// ...), an expected object matched to none is dropped. \pre without ids, at most 25 million
/// pairs (std::invalid_argument).
Scene reimaged(const Scene& expected, const std::vector<Object>& observed, bool named);

}  // namespace nanoplan
