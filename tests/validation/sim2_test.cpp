// SPDX-License-Identifier: Apache-2.0
// Simulation 2 of the paper on its full lattice (SPEC 3, barriers issue):
// the reduction ratio r_uz (Eq. 20) behind the concrete barrier, undamped and
// damped, through result files as a user gets them. Label `validation`.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "analysis/reduction_ratio.hpp"
#include "io/result_reader.hpp"
#include "io/scenario_file.hpp"
#include "model/validate.hpp"
#include "run/run.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

class Simulation2 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("ldem_sim2_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static fs::path run_example(const std::string& name) {
    auto scenario =
        load_scenario(std::string(LDEM_SOURCE_DIR) + "/examples/" + name + ".textproto");
    if (!scenario.ok()) {
      ADD_FAILURE() << scenario.status().to_string();
      return {};
    }
    auto model = validate(scenario.value());
    if (!model.ok()) {
      ADD_FAILURE() << model.status().to_string();
      return {};
    }
    RunObserver quiet;
    RunRequest request;
    request.model = &model.value();
    request.output = dir_ / (name + ".h5");
    auto out = run(request, quiet);
    EXPECT_TRUE(out.ok()) << out.status().to_string();
    return request.output;
  }

  // Runs both, prints the table, and returns it.
  static ReductionTable reduction(const std::string& baseline, const std::string& barrier) {
    const fs::path a = run_example(baseline), b = run_example(barrier);
    auto la = read_line(a, "surface");
    auto lb = read_line(b, "surface");
    auto lambda = read_model_attribute(a, "lambda_min");
    if (!la.ok() || !lb.ok() || !lambda.ok()) {
      ADD_FAILURE() << "cannot read the result files of " << baseline << " and " << barrier;
      return {};
    }
    auto table = reduction_ratio(la.value(), lb.value(), 25.0, lambda.value());
    if (!table.ok()) {
      ADD_FAILURE() << table.status().to_string();
      return {};
    }
    std::printf("%s vs %s: x'/lambda_min r_uz\n", baseline.c_str(), barrier.c_str());
    std::optional<double> first_above;
    for (const ReductionRow& r : table->rows) {
      if (r.x_prime > 0 && r.r_uz && *r.r_uz > 1 && !first_above)
        first_above = r.x_prime_over_lambda_min;
      if (int(r.point) % 4 == 1 && r.r_uz) {
        std::printf("  %6.3f %6.3f\n", r.x_prime_over_lambda_min, *r.r_uz);
      }
    }
    if (first_above) {
      std::printf("  r_uz first rises above 1 behind the barrier at x'/lambda_min = %.3f\n",
                  *first_above);
    } else {
      std::printf("  r_uz stays below 1 behind the barrier up to x'/lambda_min = %.3f\n",
                  table->rows.back().x_prime_over_lambda_min);
    }
    return std::move(table).value();
  }

  static void expect_shielding_just_behind(const ReductionTable& t) {
    // "Immediately behind the barrier": beyond its 0.5 m width up to 2.5 m
    // (x' = 0.75..2.25 m, ~0.15..0.45 lambda_min); the point at x' = 0.25 m
    // lies inside the barrier (or the trench, whose node never moves).
    int checked = 0;
    for (const ReductionRow& r : t.rows) {
      if (r.x_prime > 0.5 && r.x_prime <= 2.5) {
        ASSERT_TRUE(r.r_uz.has_value());
        EXPECT_LT(*r.r_uz, 1.0) << "x' = " << r.x_prime;
        ++checked;
      }
    }
    EXPECT_EQ(checked, 4);
  }

  static fs::path dir_;
};

fs::path Simulation2::dir_;

TEST_F(Simulation2, UndampedBarrierShieldsTheGroundJustBehindIt) {
  expect_shielding_just_behind(reduction("sim2_baseline", "sim2_barrier"));
}

TEST_F(Simulation2, DampedBarrierShieldsTheGroundJustBehindIt) {
  expect_shielding_just_behind(reduction("sim2_baseline_damped", "sim2_barrier_damped"));
}

TEST_F(Simulation2, OpenTrenchShieldsTheGroundJustBehindIt) {
  expect_shielding_just_behind(reduction("sim2_baseline", "sim2_trench"));
}

}  // namespace
}  // namespace ldem
