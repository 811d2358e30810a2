// SPDX-License-Identifier: Apache-2.0
// "Did you mean": the edit distance's exact values, and which names are near enough to offer.
#include <gtest/gtest.h>

#include "sim/config/nearest_name.h"

namespace driftlab {
namespace {

TEST(NearestName, EditDistanceCountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "run"), 3u);
  EXPECT_EQ(edit_distance("run", "run"), 0u);
  EXPECT_EQ(edit_distance("duraton_s", "duration_s"), 1u);
  EXPECT_EQ(edit_distance("sewep", "sweep"), 1u);  // a swap of neighbours is one edit
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);        // optimal string alignment, not full Damerau
}

TEST(NearestName, OffersTheClosestNameWithinAThirdOfTheWord) {
  const std::vector<std::string> commands{"run", "replay", "sweep", "merge", "render", "plot", "bench"};
  EXPECT_EQ(nearest_name("runn", commands), "run");
  EXPECT_EQ(nearest_name("swep", commands), "sweep");
  EXPECT_EQ(nearest_name("rendr", commands), "render");
  EXPECT_EQ(nearest_name("frobnicate", commands), "");
  EXPECT_EQ(nearest_name("xyz", commands), "");  // 3 letters allow 1 edit
  EXPECT_EQ(nearest_name("run", commands), "");  // a known name is no typo
  EXPECT_EQ(nearest_name("durration", {"duration_s", "seed"}), "duration_s");
}

}  // namespace
}  // namespace driftlab
