// SPDX-License-Identifier: Apache-2.0
// Study file reading, on the scenario file's parser.
#include "io/study_file.hpp"

#include "io/scenario_file.hpp"
#include "io/stations_file.hpp"

namespace ldem {

Result<v1::Study> load_study(const std::filesystem::path& path) {
  Result<ScenarioFormat> format = scenario_format_for(path);
  if (!format.ok()) return format.status();
  Result<std::string> text = read_input_file(path);
  if (!text.ok()) return text.status();
  v1::Study study;
  LDEM_RETURN_IF_ERROR(parse_message(text.value(), format.value(), path.string(), study));
  if (study.has_base()) {
    LDEM_RETURN_IF_ERROR(resolve_stations_file(*study.mutable_base(), path.parent_path()));
  }
  return study;
}

}  // namespace ldem
