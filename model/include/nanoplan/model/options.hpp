#pragma once
/// \file The planner options by name: the one table the command line, the scene reader and the
/// Python module read names, ranges and help texts from.

#include <nanoplan/model/model.hpp>

#include <string>
#include <vector>

namespace nanoplan {

/// Every planner option's name, in documentation order.
const std::vector<std::string>& planner_option_names();

/// One line of help for option `name` (its values and default); empty for an unknown name.
std::string planner_option_help(const std::string& name);

/// The options that differ from their defaults, each as (name, text form), in table order; the
/// text form reads back with set_planner_option.
std::vector<std::pair<std::string, std::string>> changed_planner_options(
    const PlannerOptions& options);

/// Sets option `name` of `options` from its text form (`"22.5"`, `"geodesic"`, `"true"`).
/// Throws InputError(file, path, problem) for an unknown name or a value out of range.
void set_planner_option(PlannerOptions& options, const std::string& name, const std::string& value,
                        const std::string& file, const std::string& path);

}  // namespace nanoplan
