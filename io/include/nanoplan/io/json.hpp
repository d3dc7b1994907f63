#pragma once
/// \file Reading and writing the contract's JSON: scenes (`nanoplan-scene/1`) and plans
/// (`nanoplan-plan/1`). Every rule of docs/FORMATS.md is enforced; violations throw InputError.

#include <nanoplan/model/model.hpp>

#include <string>

namespace nanoplan::io {

/// Parses a scene from JSON text; `file` names the source in error messages.
Scene parse_scene(const std::string& text, const std::string& file = "");
/// Reads and parses a scene file (`-`: standard input, named `<stdin>` in messages).
Scene read_scene_file(const std::string& path);
/// Serialises a scene (as `nanoplan generate` writes it).
std::string write_scene(const Scene& scene);

/// Parses a plan from JSON text; `file` names the source in error messages.
Plan parse_plan(const std::string& text, const std::string& file = "");
/// Reads and parses a plan file (`-`: standard input).
Plan read_plan_file(const std::string& path);
/// Serialises a plan; doubles are written so that they read back bit for bit.
std::string write_plan(const Plan& plan);

/// Reads a whole file (`-`: all of standard input) or throws InputError naming it.
std::string read_text_file(const std::string& path);
/// The name messages give an input path: `<stdin>` for `-`, else the path.
std::string input_name(const std::string& path);
/// Writes `content` to `path` through a temporary file and a rename, so that nothing is
/// half-written; throws InputError when the file cannot be written.
void write_text_file_atomically(const std::string& path, const std::string& content);

}  // namespace nanoplan::io
