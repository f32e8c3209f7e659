// SPDX-License-Identifier: Apache-2.0
// edit_distance against hand-counted Levenshtein distances; nearest_name
// suggests slips and truncations, never a far-fetched name.
#include "common/nearest_name.hpp"

#include <gtest/gtest.h>

namespace ldem {
namespace {

TEST(NearestName, EditDistanceCountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);  // k->s, e->i, +g
  EXPECT_EQ(edit_distance("cell_szie", "cell_size"), 2u);
  EXPECT_EQ(edit_distance("Domain", "domain"), 0u);  // case-blind
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
}

TEST(NearestName, SuggestsTheNearestSlipOnly) {
  const std::vector<std::string> fields{"cells_x", "cells_y", "cells_z", "cell_size", "origin"};
  EXPECT_EQ(nearest_name("cell_szie", fields), "cell_size");
  EXPECT_EQ(nearest_name("cels_y", fields), "cells_y");
  EXPECT_EQ(nearest_name("orig", fields), "origin");  // a truncated word
  EXPECT_EQ(nearest_name("name", fields), std::nullopt);
  EXPECT_EQ(nearest_name("material", {"materials", "ground_material"}), "materials");
  const std::vector<std::string> commands{"submit", "status", "watch", "fetch", "cancel"};
  EXPECT_EQ(nearest_name("sbumit", commands), "submit");
  EXPECT_EQ(nearest_name("bogus", commands), std::nullopt);
}

}  // namespace
}  // namespace ldem
