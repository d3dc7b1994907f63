#pragma once
/// \file Forwards to the renderer's own module, kept for consumers of nanoplan 0.1.
#include <nanoplan/render/svg.hpp>

namespace nanoplan::io {
using render::parse_stage;        ///< see nanoplan::render
using render::render_stages_svg;  ///< see nanoplan::render
using render::render_svg;         ///< see nanoplan::render
using render::Stage;              ///< see nanoplan::render
}  // namespace nanoplan::io
