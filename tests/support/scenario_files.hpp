// SPDX-License-Identifier: Apache-2.0
// The scenario files of tests/data, loaded for the validator's and
// prepare()'s tests (a load failure fails the test that asked).
#pragma once

#include <gtest/gtest.h>

#include "io/scenario_file.hpp"

namespace ldem {

/// tests/data/small_valid.textproto: Simulation 1 in miniature (351 nodes).
inline v1::Scenario small_valid() {
  Result<v1::Scenario> s = load_scenario(LDEM_TEST_DATA_DIR "/small_valid.textproto");
  EXPECT_TRUE(s.ok()) << s.status().to_string();
  return s.ok() ? s.value() : v1::Scenario{};
}

}  // namespace ldem
