// SPDX-License-Identifier: Apache-2.0
// Status and Result<T>: what an error carries and how it reads.
#include "common/status.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace ldem {
namespace {

TEST(Status, DefaultIsOkAndCarriesNothing) {
  const Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kOk);
  EXPECT_TRUE(s.message().empty());
  EXPECT_TRUE(s.reason().empty());
  EXPECT_TRUE(s.violations().empty());
}

TEST(Status, InvalidArgumentCountsItsProblemsAndListsThemByField) {
  const Status one = Status::invalid_argument({{"domain.cell_size", "must be > 0, got -1"}});
  EXPECT_FALSE(one.ok());
  EXPECT_EQ(one.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(one.reason(), "INVALID_SCENARIO");
  EXPECT_EQ(one.message(), "invalid scenario: 1 problem");
  const Status two = Status::invalid_argument({{"a", "first"}, {"b.c[2]", "second"}});
  EXPECT_EQ(two.message(), "invalid scenario: 2 problems");
  EXPECT_EQ(two.to_string(),
            "INVALID_ARGUMENT: invalid scenario: 2 problems\n  a: first\n  b.c[2]: second");
}

TEST(Status, CodesAreNamedAsGrpcNamesThem) {
  EXPECT_STREQ(status_code_name(StatusCode::kOk), "OK");
  EXPECT_STREQ(status_code_name(StatusCode::kFailedPrecondition), "FAILED_PRECONDITION");
  EXPECT_STREQ(status_code_name(StatusCode::kResourceExhausted), "RESOURCE_EXHAUSTED");
  EXPECT_STREQ(status_code_name(StatusCode::kDataLoss), "DATA_LOSS");
  const Status s(StatusCode::kUnavailable, "disk full", "IO_ERROR");
  EXPECT_EQ(s.to_string(), "UNAVAILABLE: disk full");
  EXPECT_EQ(s.reason(), "IO_ERROR");
}

TEST(Result, HoldsAValueOrTheStatusThatExplainsItsAbsence) {
  Result<std::string> value(std::string("lattice"));
  ASSERT_TRUE(value.ok());
  EXPECT_TRUE(value.status().ok());
  EXPECT_EQ(value.value(), "lattice");
  EXPECT_EQ(value->size(), 7u);

  const Result<std::string> error(Status(StatusCode::kNotFound, "no such file"));
  EXPECT_FALSE(error.ok());
  EXPECT_EQ(error.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(error.status().message(), "no such file");
}

TEST(Result, MovesAMoveOnlyValueOut) {
  Result<std::unique_ptr<int>> r(std::make_unique<int>(42));
  ASSERT_TRUE(r.ok());
  const std::unique_ptr<int> taken = std::move(r).value();
  ASSERT_NE(taken, nullptr);
  EXPECT_EQ(*taken, 42);
}

}  // namespace
}  // namespace ldem
