// SPDX-License-Identifier: Apache-2.0
// The XDMF sidecar of a small run: written beside the result file, and loaded
// headless by VTK's XDMF reader (tests/core/io/xdmf_load_check.py) its arrays
// (snapshots, material map, a damage run's bars) equal the HDF5 datasets.
// Skipped only when that reader is not installed.
#include "io/xdmf_sidecar.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/scenario_file.hpp"
#include "model/validate.hpp"
#include "run/run.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

constexpr int kSkipped = 77;  // xdmf_load_check.py: no VTK XDMF reader

fs::path temp_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ldem_xdmf_" + std::to_string(getpid()) + "_" + name);
  fs::create_directories(dir);
  return dir;
}

/// Runs tests/data/<scenario>.textproto into `dir`/small.h5.
fs::path run_small(const fs::path& dir, bool snapshots, const char* scenario_name = "small_valid") {
  auto scenario =
      load_scenario(std::string(LDEM_TEST_DATA_DIR) + "/" + scenario_name + ".textproto");
  EXPECT_TRUE(scenario.ok()) << scenario.status().to_string();
  auto model = validate(scenario.value());
  EXPECT_TRUE(model.ok()) << model.status().to_string();
  if (!snapshots) {
    model->outputs.snapshot_times.clear();
  }
  RunObserver quiet;
  RunRequest request;
  request.model = &model.value();
  request.output = dir / "small.h5";
  auto outcome = run(request, quiet);
  EXPECT_TRUE(outcome.ok()) << outcome.status().to_string();
  return request.output;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Exit status of the load check, 77 when skipped.
int load_check(const fs::path& xmf, const fs::path& h5) {
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " " + LDEM_SOURCE_DIR +
                              "/tests/core/io/xdmf_load_check.py '" + xmf.string() + "' '" +
                              h5.string() + "'";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(XdmfSidecar, IsWrittenBesideTheResultFileAndNamesItByFileName) {
  const fs::path dir = temp_dir("beside");
  const fs::path h5 = run_small(dir, true);
  const fs::path xmf = dir / "small.xmf";
  ASSERT_EQ(xdmf_sidecar_path(h5), xmf);
  ASSERT_TRUE(fs::exists(xmf));
  EXPECT_FALSE(fs::exists(dir / "small.xmf.partial"));
  const std::string text = slurp(xmf);
  EXPECT_NE(text.find("small.h5:/snapshots/corner_displacement"), std::string::npos);
  EXPECT_EQ(text.find(dir.string()), std::string::npos) << "the sidecar must not hold the path";
  EXPECT_NE(text.find("CollectionType=\"Temporal\""), std::string::npos);
  // The snapshots at 0.02 and 0.04 s are the two time steps.
  EXPECT_NE(text.find("<Time Value=\"0.02"), std::string::npos);
  fs::remove_all(dir);
}

TEST(XdmfSidecar, LoadsHeadlessAndItsArraysEqualTheHdf5Datasets) {
  const fs::path dir = temp_dir("load");
  const fs::path h5 = run_small(dir, true);
  const int rc = load_check(dir / "small.xmf", h5);
  fs::remove_all(dir);
  if (rc == kSkipped) {
    GTEST_SKIP() << "VTK's XDMF reader is not installed (python3-paraview)";
  }
  EXPECT_EQ(rc, 0);
}

TEST(XdmfSidecar, WithoutSnapshotsTheLatticeAndMaterialMapStillLoad) {
  const fs::path dir = temp_dir("static");
  const fs::path h5 = run_small(dir, false);
  EXPECT_EQ(slurp(dir / "small.xmf").find("Temporal"), std::string::npos);
  const int rc = load_check(dir / "small.xmf", h5);
  fs::remove_all(dir);
  if (rc == kSkipped) {
    GTEST_SKIP() << "VTK's XDMF reader is not installed (python3-paraview)";
  }
  EXPECT_EQ(rc, 0);
}

TEST(XdmfSidecar, DamageRunAddsItsBarsAsPointsWithTheirDamage) {
  const fs::path dir = temp_dir("damage");
  const fs::path h5 = run_small(dir, true, "small_damage");
  EXPECT_NE(slurp(dir / "small.xmf").find("small.h5:/damage/stiffness_ratio"), std::string::npos);
  const int rc = load_check(dir / "small.xmf", h5);
  fs::remove_all(dir);
  if (rc == kSkipped) {
    GTEST_SKIP() << "VTK's XDMF reader is not installed (python3-paraview)";
  }
  EXPECT_EQ(rc, 0);
}

TEST(XdmfSidecar, MissingResultFileIsNotFoundAndNamesIt) {
  const fs::path dir = temp_dir("missing");
  const Status s = write_xdmf_sidecar(dir / "none.h5");
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_NE(s.message().find("none.h5"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "none.xmf"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ldem
