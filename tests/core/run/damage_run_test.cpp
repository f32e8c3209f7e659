// SPDX-License-Identifier: Apache-2.0
// A damaging run through validate() and run(): two loading stages, a stiff
// barrier, absorbing faces and damage. 1 and 2 threads give bitwise identical
// result files; the energy balance, with fracture, closes; stages, the damage
// and the fracture series are in the file.
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "io/scenario_file.hpp"
#include "model/validate.hpp"
#include "run/run.hpp"
#include "support/hdf5_compare.hpp"

namespace ldem {
namespace {

// Section 4 in miniature: a strong pulse that cracks the ground under the
// patch, then a weak burst, beside a concrete barrier.
constexpr const char* kScenario = R"pb(
  name: "damage_run"
  domain {
    origin { x: 0 y: -0.5 z: 0 }
    cells_x: 16
    cells_y: 2
    cells_z: 8
    cell_size: 0.5
  }
  materials {
    name: "ground"
    young_modulus: 0.33e9
    poisson_ratio: 0.25
    density: 1750
    damping_ratio: 0.01
    damage {
      mean_fracture_energy: 50
      fracture_energy_cv: 0.8
      peak_strain: 1.5e-4
      correlation_length { x: 0.5 y: 0.5 z: 0.5 }
      seed: 5
    }
  }
  materials {
    name: "concrete"
    young_modulus: 11.3e9
    poisson_ratio: 0.25
    density: 2397.5
    damping_ratio: 0.05
  }
  ground_material: "ground"
  regions {
    material: "concrete"
    box {
      min { x: 4 y: -0.5 z: 2 }
      max { x: 4.5 y: 0.5 z: 4 }
    }
  }
  boundaries {
    x_min: BOUNDARY_KIND_SYMMETRY
    x_max: BOUNDARY_KIND_ABSORBING
    y_min: BOUNDARY_KIND_SYMMETRY
    y_max: BOUNDARY_KIND_SYMMETRY
    z_min: BOUNDARY_KIND_ABSORBING
    z_max: BOUNDARY_KIND_FREE
    absorbing_layer { thickness: 1 peak_damping: 300 }
  }
  damping { reference_frequency: 50 }
  stages {
    name: "pulse"
    duration: 0.03
    excitations {
      name: "pulse"
      amplitude: 5e6
      time_function { parabolic_pulse { start_time: 0 end_time: 0.01 } }
      pressure {
        face: FACE_Z_MAX
        rectangle {
          min { x: 0 y: -0.5 }
          max { x: 1 y: 0.5 }
        }
      }
    }
  }
  stages {
    name: "burst"
    duration: 0.03
    excitations {
      name: "burst"
      amplitude: 1e5
      time_function { sine_burst { frequency: 50 start_time: 0 end_time: 0.02 } }
      pressure {
        face: FACE_Z_MAX
        rectangle {
          min { x: 0 y: -0.5 }
          max { x: 1 y: 0.5 }
        }
      }
    }
  }
  outputs {
    energy_interval: 0.001
    probes {
      name: "A"
      point { x: 6 y: 0 z: 4 }
    }
    lines {
      name: "surface"
      start { x: 0.5 y: 0 z: 4 }
      end { x: 7.5 y: 0 z: 4 }
      count: 8
    }
    snapshot_times: 0.02
    snapshot_times: 0.05
  }
)pb";

Model damaging_model() {
  v1::Scenario s;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(kScenario, &s));
  Result<Model> m = validate(s);
  EXPECT_TRUE(m.ok()) << m.status().to_string();
  return m.ok() ? std::move(m).value() : Model{};
}

RunOutcome run_with(const Model& model, int threads, const std::filesystem::path& output) {
  RunObserver quiet;
  RunRequest request;
  request.model = &model;
  request.output = output;
  request.threads = threads;
  Result<RunOutcome> out = run(request, quiet);
  EXPECT_TRUE(out.ok()) << out.status().to_string();
  return out.ok() ? std::move(out).value() : RunOutcome{};
}

TEST(DamageRun, OneAndTwoThreadsGiveTheSameFileAndTheBalanceCloses) {
  const Model model = damaging_model();
  const auto dir =
      std::filesystem::temp_directory_path() / ("ldem_damage_run_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const RunOutcome one = run_with(model, 1, dir / "one.h5");
  const RunOutcome two = run_with(model, 2, dir / "two.h5");
  // Wall time, thread count, rate and creation date differ by nature.
  const std::vector<std::string> diff =
      testing::hdf5_differences(dir / "one.h5", dir / "two.h5",
                                {"@created", "/run@wall_seconds", "/run@kernel_seconds",
                                 "/run@threads", "/run@bar_updates_per_second"});
  EXPECT_TRUE(diff.empty()) << diff.size() << " differ, first " << (diff.empty() ? "" : diff[0]);

  const DamageRecord& d = one.records.damage;
  std::size_t broken = 0;
  for (std::uint8_t b : d.broken) broken += b;
  EXPECT_GT(broken, 0u) << "the 5 MPa pulse must crack the ground";
  const EnergySeries& e = one.records.energy;
  ASSERT_FALSE(e.fracture.empty());
  EXPECT_GT(e.fracture.back(), 0.0);
  EXPECT_NEAR(e.fracture.back(), d.dissipated, 1e-9 * d.dissipated);
  // The stage-1 cracks are all there is: the burst is 50 times weaker.
  EXPECT_LT(one.info.max_relative_residual, 1e-3);
  std::printf("%zu of %zu bars broken, fracture %.4g J of %.4g J work, residual %.2e\n", broken,
              d.family.size(), e.fracture.back(), e.external_work.back(),
              one.info.max_relative_residual);

  // /stages holds both stages in run time.
  const hid_t f = H5Fopen((dir / "one.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t starts = H5Dopen2(f, "/stages/start_time", H5P_DEFAULT);
  ASSERT_GE(starts, 0);
  double t[2] = {-1, -1};
  EXPECT_GE(H5Dread(starts, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t), 0);
  EXPECT_EQ(t[0], 0.0);
  EXPECT_DOUBLE_EQ(t[1], 0.03);
  H5Dclose(starts);
  EXPECT_GT(H5Lexists(f, "/damage/stiffness_ratio", H5P_DEFAULT), 0);
  EXPECT_GT(H5Lexists(f, "/energy/fracture", H5P_DEFAULT), 0);
  H5Fclose(f);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ldem
