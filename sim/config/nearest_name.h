// SPDX-License-Identifier: Apache-2.0
// "Did you mean ...?": the known name nearest a mistyped one, for the
// command line's subcommands and the config files' keys.
#pragma once

#include <string>
#include <vector>

namespace driftlab {

// Edits (insertions, deletions, substitutions, swaps of two neighbours) that
// turn `a` into `b`: the optimal string alignment distance.
std::size_t edit_distance(const std::string& a, const std::string& b);
// The name in `known` fewest edits from `word`, if it is within a third of
// the word's length (at least 1 edit, at most 3); ties go to the first.
// Empty when none is that near.
std::string nearest_name(const std::string& word, const std::vector<std::string>& known);

}  // namespace driftlab
