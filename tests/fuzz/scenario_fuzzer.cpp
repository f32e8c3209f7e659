// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: bytes -> scenario parser (text format or JSON, by the
// first byte) -> validate() -> for small valid models, prepare(). Whatever
// the input, each must return a Status, never crash, hang or read out of
// bounds (run under ASan + UBSan; scripts/run-fuzz.sh).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io/scenario_file.hpp"
#include "model/validate.hpp"
#include "solver/prepare.hpp"

namespace {

// prepare() assembles the lattice and runs up to 80 force sweeps: bounded
// to small lattices so that each input stays fast.
constexpr std::uint64_t kMaxPreparedNodes = 20000;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const ldem::ScenarioFormat format =
      (data[0] & 1) != 0 ? ldem::ScenarioFormat::Json : ldem::ScenarioFormat::TextProto;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  const ldem::Result<ldem::v1::Scenario> scenario = ldem::parse_scenario(text, format, "fuzz");
  if (!scenario.ok()) return 0;
  const ldem::Result<ldem::Model> model = ldem::validate(scenario.value());
  if (!model.ok() || model->report.nodes > kMaxPreparedNodes) return 0;
  (void)ldem::prepare(model.value());
  return 0;
}
