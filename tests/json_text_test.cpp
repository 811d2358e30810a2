// SPDX-License-Identifier: Apache-2.0
// driftlab's JSON files: numbers read back bit for bit, flags as booleans,
// syntax errors at their line and column, a newer layout refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "sim/config/config_error.h"
#include "sim/config/json_text.h"
#include "sim/sweep/sweep_folder.h"
#include "tests/test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::TempDir;

std::uint64_t bits_of(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

TEST(JsonText, EveryFiniteDoubleReadsBackBitForBit) {
  // 100,000 doubles drawn over every exponent (random bit patterns), and the
  // values the old %.10g text lost: an epoch stamp's fraction, 0.1 + 0.2.
  std::mt19937_64 bits(20261217);
  std::vector<double> values = {1765966567.123456789, 0.1 + 0.2, std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::max(), -0.0, 1e-300};
  while (values.size() < 100000) {
    const std::uint64_t pattern = bits();
    double x;
    std::memcpy(&x, &pattern, sizeof x);
    if (std::isfinite(x)) values.push_back(x);
  }
  for (const double x : values) {
    const std::string text = json_line(json_number(x));
    const double back = JsonValue::parse(text).get<double>();
    ASSERT_EQ(bits_of(back), bits_of(x)) << text;
  }
  EXPECT_EQ(json_line(json_number(1765966567.123456789)), "1765966567.1234567");
}

TEST(JsonText, NonFiniteValuesAreNullAndFlagsAreBooleans) {
  EXPECT_EQ(json_line(json_number(std::nan(""))), "null");
  EXPECT_EQ(json_line(json_number(-std::numeric_limits<double>::infinity())), "null");
  EXPECT_EQ(json_line(json_flag(1.0)), "true");
  EXPECT_EQ(json_line(json_flag(0.0)), "false");
  EXPECT_EQ(json_line(json_flag(std::nan(""))), "null");
  EXPECT_TRUE(std::isnan(json_to_double(JsonValue(), "f", "x")));
  EXPECT_EQ(json_to_double(JsonValue(true), "f", "x"), 1.0);
  EXPECT_THROW(json_to_double(JsonValue("3"), "f", "x"), ConfigError);
}

TEST(JsonText, ASyntaxErrorNamesItsLineAndColumn) {
  TempDir dir;
  const std::string file = dir.write("bad.json", "{\n  \"a\": 1,\n  \"b\": ]\n}\n");
  try {
    read_json_file(file);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file + ":3:8: not valid JSON", 0), 0u) << e.what();
  }
}

TEST(JsonText, ASweepFolderOfANewerLayoutIsRefused) {
  TempDir dir;
  dir.write("s/sweep.json", "{\"schema_version\": 2, \"plan\": {}}\n");
  dir.write("s/sweep.csv", "run\n");
  try {
    read_sweep_folder(dir.path("s"));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("schema_version 2 is not one this driftlab reads"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace driftlab
