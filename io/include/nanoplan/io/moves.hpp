#pragma once
/// \file The tip's trajectory as `nanoplan moves` writes it: JSON (`nanoplan-moves/1`) and CSV
/// (docs/FORMATS.md, Tip moves).

#include <nanoplan/model/model.hpp>
#include <nanoplan/model/names.hpp>

#include <string>
#include <vector>

namespace nanoplan::io {

/// The moves as JSON: the execution-time totals, then one entry per move (step, object, kind,
/// from, to, seconds, start_s). `steps` are the plan's, which the moves index.
std::string write_moves_json(const Scene& scene, const std::vector<Step>& steps,
                             const std::vector<TipMove>& moves);

/// The same moves as CSV with the header `step,object,kind,x0,y0,x1,y1,seconds,start_s`.
std::string write_moves_csv(const std::vector<Step>& steps, const std::vector<TipMove>& moves);

/// The kind's name (`travel`, `land`, `push`, `turn`, `lift`), kept here for callers of 0.7.
using nanoplan::to_string;

}  // namespace nanoplan::io
