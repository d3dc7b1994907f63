#pragma once
/// \file Lab mistakes a scene can carry that are not errors: duplicated detections, a radius out
/// of proportion to the field, objects and destinations in different units.

#include <nanoplan/model/model.hpp>

#include <string>
#include <vector>

namespace nanoplan {

/// One-line warnings about `scene` (empty when nothing looks wrong). The plan is still made:
/// `nanoplan plan` prints them on stderr.
std::vector<std::string> scene_warnings(const Scene& scene);

}  // namespace nanoplan
