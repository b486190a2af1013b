#pragma once
// Internal: the clauses of a knowledge file before they are checked and compiled.
#include <string>
#include <string_view>
#include <vector>

namespace facet::semantic::detail {

struct Clause {
  std::string name;               ///< relation or declaration name
  std::vector<std::string> args;  ///< labels
  std::size_t line = 0;           ///< 1-based
  bool denied = false;            ///< written as \+ name(args)
};

/// Throws FormatError naming the line.
std::vector<Clause> ParseClauses(std::string_view text, const std::string& source);

}  // namespace facet::semantic::detail
