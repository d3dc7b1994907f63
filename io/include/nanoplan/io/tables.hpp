#pragma once
/// \file Scenes from the tables image analysis exports (Gwyddion, ImageJ): particle positions as
/// CSV with a header row, obstacles as a JSON polygon list or `obstacle,x,y[,clearance]` rows.

#include <nanoplan/model/model.hpp>

#include <optional>
#include <string>

namespace nanoplan::io {

/// How to read the tables and build the scene, at their documented defaults.
struct TableOptions {
  std::string x_column =
      "x";  ///< header of the x column (case, spaces and a unit in () or [] ignored)
  std::string y_column = "y";        ///< header of the y column (likewise)
  std::string id_column = "id";      ///< header of the id column, if the table has one
  std::string type_column = "type";  ///< header of the type column, if the table has one
  double scale = 1;  ///< every coordinate is multiplied by this (> 0): a unit change
  std::optional<double>
      image_height;      ///< image coordinates, y down: y becomes height - y, then scaled
  double clearance = 0;  ///< clearance of obstacles whose rows or objects give none (>= 0)
  double radius = 1;     ///< the scene's object_radius (> 0)
  std::optional<double> interference;  ///< the scene's interference distance, if fixed
  std::string units = "nm";            ///< the scene's informational unit
  TipModel tip;  ///< the scene's `robot` time model (unchanged defaults: none is written)
};

/// The documented defaults.
inline TableOptions default_table_options() {
  return TableOptions{};
}

/// Builds a scene from the text of an objects table, a destinations table and, optionally, an
/// obstacles file (a JSON array of {id, clearance, polygon} or CSV rows `obstacle,x,y[,clearance]`
/// with a header row; rows of one obstacle are consecutive). The `*_name` arguments name the
/// sources in messages. The separator of each CSV is the header row's: tab, `;` or `,`. Ids
/// missing from a table become `o1`, `o2`, ... and `d1`, `d2`, ...; types missing become
/// `default`. The result passes parse_scene; bad input throws InputError naming the file, the
/// line and the column.
Scene scene_from_tables(const std::string& objects, const std::string& objects_name,
                        const std::string& destinations, const std::string& destinations_name,
                        const std::string& obstacles, const std::string& obstacles_name,
                        const TableOptions& options);

/// Particles observed after re-imaging: where they are, and whether the source named them.
struct Observed {
  std::vector<Object> objects;  ///< positions (and types) as seen; ids empty unless `named`
  bool named = false;           ///< every particle came with an id
};

/// Reads re-imaged positions: a scene-like JSON object `{"objects": [{"id", "at", "type"}]}`
/// (ids and types optional, coordinates as in a scene) or a CSV table as for objects (columns,
/// scale and image height of `options`). Ids count only when every particle has one. Bad input
/// throws InputError naming the file and the field or line.
Observed read_observed(const std::string& text, const std::string& name,
                       const TableOptions& options);

}  // namespace nanoplan::io
