// SPDX-License-Identifier: Apache-2.0
#include "export/sac_file.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <numeric>

namespace ldem::cli {
namespace {

// Word indices of the header fields written (SAC's sac.h order).
enum FloatField {
  kDelta = 0,
  kDepMin = 1,
  kDepMax = 2,
  kB = 5,
  kE = 6,
  kStel = 33,
  kUser0 = 40,
  kDepMen = 56,
  kCmpAz = 57,
  kCmpInc = 58
};
enum IntField {
  kNzYear = 0,
  kNzJday = 1,
  kNzHour = 2,
  kNzMin = 3,
  kNzSec = 4,
  kNzMsec = 5,
  kNvhdr = 6,
  kNpts = 9,
  kIfType = 15,
  kIdep = 16,
  kIzType = 17,
  kLeven = 35,
  kLpsPol = 36,
  kLovrOk = 37,
  kLcalDa = 38
};
// Enumerated values (sac.h).
constexpr std::int32_t kITime = 1, kIDisp = 6, kIVel = 7, kIAcc = 8, kIB = 9;
constexpr float kUndefinedFloat = -12345.0F;
constexpr std::int32_t kUndefinedInt = -12345;
// Character fields: KSTNM (8), KEVNM (16), then 21 fields of 8.
constexpr std::size_t kKstnm = 0, kKuser0 = 8 * 17, kKcmpnm = 8 * 20, kKnetwk = 8 * 21;

void put_text(std::array<char, 192>& chars, std::size_t at, std::size_t width,
              const std::string& text) {
  std::memset(chars.data() + at, ' ', width);
  std::memcpy(chars.data() + at, text.data(), std::min(width, text.size()));
}

template <typename T, std::size_t N>
void append(std::string& out, const std::array<T, N>& words) {
  out.append(reinterpret_cast<const char*>(words.data()), N * sizeof(T));
}

}  // namespace

std::string sac_file(const Trace& trace, const std::string& network, const std::string& station,
                     const std::string& channel) {
  static_assert(sizeof(float) == 4, "SAC stores float32");
  std::array<float, 70> floats;
  floats.fill(kUndefinedFloat);
  std::array<std::int32_t, 40> ints;
  ints.fill(kUndefinedInt);
  std::array<char, 192> chars;
  for (std::size_t at = 0; at < chars.size(); at += 8) put_text(chars, at, 8, "-12345");
  put_text(chars, 8, 16, "-12345");  // KEVNM is the one field of 16

  const std::vector<double>& s = trace.samples;
  floats[kDelta] = float(trace.delta);
  floats[kB] = float(trace.begin);
  floats[kE] = float(trace.begin + trace.delta * double(s.empty() ? 0 : s.size() - 1));
  if (!s.empty()) {
    const auto [min, max] = std::minmax_element(s.begin(), s.end());
    floats[kDepMin] = float(*min);
    floats[kDepMax] = float(*max);
    floats[kDepMen] = float(std::accumulate(s.begin(), s.end(), 0.0) / double(s.size()));
  }
  floats[kStel] = float(trace.position.z);
  floats[kUser0] = float(trace.position.x);
  floats[kUser0 + 1] = float(trace.position.y);
  floats[kUser0 + 2] = float(trace.position.z);
  // Azimuth from north, incidence from up: x east, y north, z up.
  floats[kCmpAz] = trace.axis == 0 ? 90.0F : 0.0F;
  floats[kCmpInc] = trace.axis == 2 ? 0.0F : 90.0F;

  ints[kNzYear] = 1970;
  ints[kNzJday] = 1;
  ints[kNzHour] = ints[kNzMin] = ints[kNzSec] = ints[kNzMsec] = 0;
  ints[kNvhdr] = 6;
  ints[kNpts] = std::int32_t(s.size());
  ints[kIfType] = kITime;
  ints[kIdep] = trace.quantity == "displacement" ? kIDisp
                : trace.quantity == "velocity"   ? kIVel
                                                 : kIAcc;
  ints[kIzType] = kIB;
  ints[kLeven] = 1;
  ints[kLpsPol] = 1;
  ints[kLovrOk] = 1;
  ints[kLcalDa] = 0;  // no geographic coordinates to compute distances from

  put_text(chars, kKstnm, 8, station);
  put_text(chars, kKuser0, 8, "x (m)");
  put_text(chars, kKuser0 + 8, 8, "y (m)");
  put_text(chars, kKuser0 + 16, 8, "z (m)");
  put_text(chars, kKcmpnm, 8, channel);
  put_text(chars, kKnetwk, 8, network);

  std::string out;
  out.reserve(632 + 4 * s.size());
  append(out, floats);
  append(out, ints);
  out.append(chars.data(), chars.size());
  std::vector<float> data(s.begin(), s.end());
  out.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(float));
  return out;
}

}  // namespace ldem::cli
