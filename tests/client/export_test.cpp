// SPDX-License-Identifier: Apache-2.0
// `ldemctl export` end to end on a real run: the SAC header read at the byte
// offsets of the SAC file format, the miniSEED read back by libmseed, the CSV
// parsed, each against the result file read with the HDF5 C API; and the
// bad requests, each with its reason and exit code.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <libmseed.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/ldemctl_runner.hpp"

namespace {

namespace fs = std::filesystem;
using Outcome = ldem::testing::CliOutcome;
using ldem::testing::run_ldemctl;

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A whole float64 dataset of the result file.
std::vector<double> dataset(const fs::path& file, const std::string& path) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  std::vector<double> values(std::size_t(H5Sget_simple_extent_npoints(space)));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return values;
}

// Component `axis` of an (n, 3) dataset.
std::vector<double> column(const std::vector<double>& rows, int axis) {
  std::vector<double> out;
  for (std::size_t i = axis; i < rows.size(); i += 3) out.push_back(rows[i]);
  return out;
}

// SAC header words at their byte offsets (the SAC file format: 70 float32,
// then 40 int32, then the character fields from byte 440).
float sac_float(const std::string& file, int word) {
  float v;
  std::memcpy(&v, file.data() + 4 * word, 4);
  return v;
}
std::int32_t sac_int(const std::string& file, int word) {
  std::int32_t v;
  std::memcpy(&v, file.data() + 280 + 4 * word, 4);
  return v;
}
std::string sac_text(const std::string& file, int byte, int width) {
  std::string text = file.substr(440 + byte, width);
  return text.substr(0, text.find_last_not_of(' ') + 1);
}

class ExportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("ldemctl_export_test_" + std::to_string(getpid())));
    fs::create_directories(*dir_);
    const Outcome o = run_ldemctl("-q run " + std::string(LDEM_TEST_DATA_DIR) +
                                  "/small_valid.textproto --out " + result().string());
    ASSERT_EQ(o.exit_code, 0) << o.output;
  }
  // A failed run in SetUpTestSuite would only skip the tests: fail each instead.
  void SetUp() override { ASSERT_TRUE(fs::exists(result())) << "the run in SetUpTestSuite failed"; }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path result() { return *dir_ / "small.h5"; }
  static fs::path* dir_;
};

fs::path* ExportTest::dir_ = nullptr;

TEST_F(ExportTest, SacHasTheTraceAndAHeaderThatDescribesIt) {
  const fs::path out = *dir_ / "sac";
  const Outcome o = run_ldemctl("export " + result().string() +
                                " --probe A --quantity velocity --component z --format sac --out " +
                                out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const fs::path file = out / "A.FXZ.velocity.sac";
  EXPECT_NE(o.output.find("wrote " + file.string()), std::string::npos) << o.output;
  const std::string sac = read_bytes(file);
  const std::vector<double> time = dataset(result(), "/probes/A/time");
  const std::vector<double> v = column(dataset(result(), "/probes/A/velocity"), 2);
  ASSERT_EQ(sac.size(), 632 + 4 * v.size());
  EXPECT_EQ(sac_int(sac, 6), 6);                                 // NVHDR
  EXPECT_EQ(sac_int(sac, 9), std::int32_t(v.size()));            // NPTS
  EXPECT_EQ(sac_int(sac, 15), 1);                                // IFTYPE = ITIME
  EXPECT_EQ(sac_int(sac, 16), 7);                                // IDEP = IVEL
  EXPECT_EQ(sac_int(sac, 35), 1);                                // LEVEN
  EXPECT_EQ(sac_int(sac, 0), 1970);                              // NZYEAR
  EXPECT_FLOAT_EQ(sac_float(sac, 0), float(time[1] - time[0]));  // DELTA
  EXPECT_FLOAT_EQ(sac_float(sac, 5), float(time.front()));       // B
  EXPECT_FLOAT_EQ(sac_float(sac, 6), float(time.back()));        // E
  // The receiver's node: probe A asks for (4.75, 0.25, 2.75), a centre node.
  EXPECT_FLOAT_EQ(sac_float(sac, 40), 4.75F);  // USER0 = x
  EXPECT_FLOAT_EQ(sac_float(sac, 41), 0.25F);  // USER1 = y
  EXPECT_FLOAT_EQ(sac_float(sac, 42), 2.75F);  // USER2 = z
  EXPECT_FLOAT_EQ(sac_float(sac, 58), 0.0F);   // CMPINC: vertical
  EXPECT_EQ(sac_text(sac, 0, 8), "A");         // KSTNM
  EXPECT_EQ(sac_text(sac, 160, 8), "FXZ");     // KCMPNM
  EXPECT_EQ(sac_text(sac, 168, 8), "XX");      // KNETWK
  double peak = 0;
  for (std::size_t n = 0; n < v.size(); ++n) {
    float sample;
    std::memcpy(&sample, sac.data() + 632 + 4 * n, 4);
    ASSERT_EQ(sample, float(v[n])) << "sample " << n;
    peak = std::max(peak, std::abs(v[n]));
  }
  EXPECT_GT(peak, 0);  // the wave arrived: the comparison was of a real trace
  EXPECT_FLOAT_EQ(sac_float(sac, 2), float(*std::max_element(v.begin(), v.end())));  // DEPMAX
}

TEST_F(ExportTest, MiniSeedReadsBackWithLibmseedAsThreeTracesOfTheRecord) {
  const fs::path file = *dir_ / "a.mseed";
  const Outcome o =
      run_ldemctl("export " + result().string() +
                  " --probe A --quantity acceleration --format mseed --out " + file.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  MSTraceGroup* group = nullptr;
  ASSERT_EQ(ms_readtraces(&group, const_cast<char*>(file.c_str()), 0, -1.0, -1.0, 1, 1, 1, 0),
            MS_NOERROR);
  const std::vector<double> time = dataset(result(), "/probes/A/time");
  const std::vector<double> a = dataset(result(), "/probes/A/acceleration");
  ASSERT_EQ(group->numtraces, 3);
  int axis = 0;
  for (MSTrace* t = group->traces; t != nullptr; t = t->next, ++axis) {
    EXPECT_STREQ(t->network, "XX");
    EXPECT_STREQ(t->station, "A");
    EXPECT_EQ(std::string(t->channel), std::string("FX") + "ENZ"[axis]);
    EXPECT_NEAR(t->samprate, 1 / (time[1] - time[0]), 1e-6 / (time[1] - time[0]));
    EXPECT_EQ(t->starttime, hptime_t(std::llround(time.front() * HPTMODULUS)));
    ASSERT_EQ(t->sampletype, 'd');
    ASSERT_EQ(std::size_t(t->numsamples), time.size());
    const auto* samples = static_cast<const double*>(t->datasamples);
    for (std::size_t n = 0; n < time.size(); ++n) {
      ASSERT_EQ(samples[n], a[3 * n + axis]) << "axis " << axis << " sample " << n;
    }
  }
  mst_freegroup(&group);
}

TEST_F(ExportTest, CsvHoldsEveryDigitOfAComponentWithItsUnits) {
  const fs::path file = *dir_ / "line.csv";
  const Outcome o =
      run_ldemctl("export " + result().string() +
                  " --line surface --component z --format csv --out " + file.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  std::istringstream in(read_bytes(file));
  std::string line;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) continue;
    std::istringstream fields(line);
    std::string field;
    if (header.empty()) {
      while (std::getline(fields, field, ',')) header.push_back(field);
      continue;
    }
    std::vector<double> row;
    while (std::getline(fields, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  ASSERT_EQ(header.size(), 10u);  // time and the line's 9 points
  EXPECT_EQ(header[0], "time [s]");
  EXPECT_EQ(header[4], "surface_003.z [m]");
  const std::vector<double> time = dataset(result(), "/lines/surface/time");
  const std::vector<double> u = dataset(result(), "/lines/surface/displacement");  // (n, 9, 3)
  ASSERT_EQ(rows.size(), time.size());
  for (std::size_t n = 0; n < rows.size(); ++n) {
    ASSERT_EQ(rows[n][0], time[n]);
    for (std::size_t p = 0; p < 9; ++p) ASSERT_EQ(rows[n][1 + p], u[(n * 9 + p) * 3 + 2]);
  }
}

TEST_F(ExportTest, ReceiversWhoseNamesAreNoSeedCodesAreNumberedAndListed) {
  const fs::path file = *dir_ / "line.mseed";
  const Outcome o =
      run_ldemctl("export " + result().string() +
                  " --line surface --component z --format mseed --out " + file.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("station S0001 = surface_000"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("station S0009 = surface_008"), std::string::npos) << o.output;
}

TEST_F(ExportTest, BadRequestsSayWhyWithTheirExitCodes) {
  Outcome o = run_ldemctl("export " + result().string() + " --probe nowhere");
  EXPECT_EQ(o.exit_code, 7) << o.output;
  EXPECT_NE(o.output.find("has no probe nowhere"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("its probes: A"), std::string::npos) << o.output;
  o = run_ldemctl("export " + result().string() + " --line surface --quantity acceleration");
  EXPECT_EQ(o.exit_code, 3) << o.output;
  EXPECT_NE(o.output.find("lines record displacement and velocity only"), std::string::npos);
  o = run_ldemctl("export " + result().string());
  EXPECT_EQ(o.exit_code, 3) << o.output;
  EXPECT_NE(o.output.find("nothing to export"), std::string::npos) << o.output;
  o = run_ldemctl("export " + result().string() + " --probe A --format wav");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  o = run_ldemctl("export " + result().string() + " --probe A --network LONG");
  EXPECT_EQ(o.exit_code, 3) << o.output;
  EXPECT_NE(o.output.find("--network"), std::string::npos) << o.output;
}

TEST_F(ExportTest, UnevenSamplesAreRefusedForSeismogramFormatsButNotForCsv) {
  // A probe interval of 1.5 steps samples every one or two steps.
  std::string text = read_bytes(fs::path(LDEM_TEST_DATA_DIR) / "small_valid.textproto");
  const fs::path uneven_scenario = *dir_ / "uneven.textproto";
  text.replace(text.find("outputs {"), 9, "outputs {\n  probe_interval: 0.00095");
  std::ofstream(uneven_scenario) << text;
  const fs::path uneven = *dir_ / "uneven.h5";
  Outcome o = run_ldemctl("-q run " + uneven_scenario.string() + " --out " + uneven.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  o = run_ldemctl("export " + uneven.string() + " --probe A --format sac --out " +
                  (*dir_ / "uneven_sac").string());
  EXPECT_EQ(o.exit_code, 5) << o.output;
  EXPECT_NE(o.output.find("not evenly spaced"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(*dir_ / "uneven_sac" / "A.FXZ.displacement.sac"));
  o = run_ldemctl("export " + uneven.string() + " --probe A --format csv --out " +
                  (*dir_ / "uneven.csv").string());
  EXPECT_EQ(o.exit_code, 0) << o.output;
}

}  // namespace
