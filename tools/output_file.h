// SPDX-License-Identifier: Apache-2.0
// A single output file (a rendered PNG, fit's YAML block, a JUnit report):
// written whole, into a temporary beside it and then renamed, so that nothing
// half-written passes for a result, and never over a file of the user's.
#pragma once

#include <string>

namespace driftlab {

// How each kind of file driftlab writes begins.
inline const std::string kPngSignature = "\x89PNG\r\n\x1a\n";
inline const std::string kFitBlockSignature = "# driftlab fit ";
inline const std::string kJunitSignature = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"driftlab ";  // sweep, score

// Writes `text` to `path`. An existing `path` is replaced only when it begins
// with `signature` (what every file of this kind that driftlab writes begins
// with); anything else there, a folder or a special file, is refused with a
// std::runtime_error naming the path, and left as it is.
void write_output_file(const std::string& path, const std::string& text, const std::string& signature);
// The same refusal, and one for a folder to write it in that is not there,
// before the work that makes the file starts.
void check_output_file(const std::string& path, const std::string& signature);

}  // namespace driftlab
