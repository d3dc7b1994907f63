#pragma once
/// \file The bare assignment problem of `nanoplan assign`, read from its text format.

#include <nanoplan/matching/hungarian.hpp>
#include <nanoplan/model/model.hpp>

#include <string>

namespace nanoplan::io {

/// Reads `rows cols` then rows x cols costs (`inf` forbidden); throws InputError naming the line
/// and column of the first problem.
matching::CostMatrix parse_matrix(const std::string& text, const std::string& file);

}  // namespace nanoplan::io
