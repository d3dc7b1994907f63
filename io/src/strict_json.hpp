#pragma once
// The strict JSON reading under the contract's readers (private to the io module): one SAX pass
// that rejects what nlohmann lets through (duplicate keys, deep nesting, numbers a double cannot
// hold) with the JSON path named, and that reads a scene's `objects` and `destinations` straight
// into records while they keep their plain shape (a million objects make no document nodes).

#include <nanoplan/model/model.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace nanoplan::io {

/// A parsed document; in a scene read with `capture_placed`, the top-level `objects` and
/// `destinations` arrays whose every element has the plain shape are here instead, and the
/// document holds an empty array in their place.
struct StrictDocument {
  nlohmann::json doc;                                    ///< the document
  std::optional<std::vector<Object>> objects;            ///< `objects`, when read straight
  std::optional<std::vector<Destination>> destinations;  ///< `destinations`, when read straight
};

/// Parses `text` strictly (throws InputError naming `file` and the JSON path). With
/// `capture_placed`, a plain `objects` or `destinations` element is {"id": string, "at": [x, y],
/// "type"?: string} (and "priority"?: an integer in [-1e9, 1e9] for destinations), each number
/// finite and within `max_magnitude`; an array with any other element is left in the document,
/// where the scene reader checks it and names its problem.
StrictDocument parse_strict(const std::string& text, const std::string& file,
                            bool capture_placed = false, double max_magnitude = 0);

}  // namespace nanoplan::io
