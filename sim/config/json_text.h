// SPDX-License-Identifier: Apache-2.0
// driftlab's JSON files (metrics.json, sweep.json, invocation.json) are
// written and read with nlohmann/json. Numbers are written in the shortest
// form that reads back to the same double, so an epoch stamp keeps its
// fraction and a value read back equals the value written, bit for bit.
// Objects keep the order their keys were written in.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace driftlab {

using JsonValue = nlohmann::ordered_json;

// The version of the layout of metrics.json and sweep.json; docs/schema/
// holds the JSON Schema of each. A reader refuses a file of a newer layout.
constexpr int kJsonSchemaVersion = 1;

// A finite value as a number; NaN and infinities (which JSON lacks) as null.
JsonValue json_number(double value);
// 1 as true, 0 as false, anything else (NaN: not applicable) as null.
JsonValue json_flag(double value);
// Indented by two spaces, with a final newline.
std::string json_document(const JsonValue& value);
// One line, no final newline.
std::string json_line(const JsonValue& value);

// Parses a JSON file; throws ConfigError naming the file, line and column of
// a syntax error, or the file when it cannot be read.
JsonValue read_json_file(const std::string& path);
// `value` at `key` of `object`, of the JSON type `type` ("object", "array",
// "string", "number", "boolean"); ConfigError "FILE: WHERE.KEY must be a TYPE"
// (or "is missing") otherwise.
const JsonValue& json_member(const JsonValue& object, const std::string& key, const char* type,
                             const std::string& file, const std::string& where);
// A number, or NaN for null; a boolean as 1 or 0.
double json_to_double(const JsonValue& value, const std::string& file, const std::string& where);

}  // namespace driftlab
