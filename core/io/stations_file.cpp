// SPDX-License-Identifier: Apache-2.0
#include "io/stations_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/scenario_file.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

struct Station {
  std::string name;
  double x = 0, y = 0, z = 0;
};

Status bad_line(const fs::path& file, std::size_t line, const std::string& why) {
  return Status(StatusCode::kInvalidArgument,
                file.string() + ":" + std::to_string(line) + ": " + why, "STATIONS_FILE");
}

bool parse_number(const std::string& text, double& value) {
  std::size_t used = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == text.size() && std::isfinite(value);
}

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  if (separator == ' ') {
    while (in >> field) fields.push_back(field);
  } else {
    while (std::getline(in, field, separator)) {
      const std::size_t begin = field.find_first_not_of(" \t\r");
      const std::size_t end = field.find_last_not_of(" \t\r");
      fields.push_back(begin == std::string::npos ? "" : field.substr(begin, end - begin + 1));
    }
  }
  return fields;
}

Result<std::vector<Station>> read_stations(const fs::path& file, double top) {
  std::ifstream in(file);
  if (!in) {
    return Status(fs::exists(file) ? StatusCode::kUnavailable : StatusCode::kNotFound,
                  "outputs.stations_file: " + file.string() +
                      (fs::exists(file) ? ": cannot read" : ": no such file"));
  }
  const bool csv = file.extension() == ".csv";
  std::vector<Station> stations;
  std::string line;
  std::size_t number = 0, bytes = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++number;
    // A byte-order mark, as spreadsheet programs write at a UTF-8 CSV's start.
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    bytes += line.size() + 1;
    if (bytes > kMaxScenarioFileBytes) return bad_line(file, number, "longer than 16 MiB");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> f = split(line, csv ? ',' : ' ');
    Station s;
    if (csv) {
      if (!header_seen) {
        if (f != std::vector<std::string>{"name", "x", "y", "z"}) {
          return bad_line(file, number, "the header must be name,x,y,z, got " + line);
        }
        header_seen = true;
        continue;
      }
      if (f.size() != 4) {
        return bad_line(file, number,
                        "4 fields (name,x,y,z) expected, got " + std::to_string(f.size()));
      }
      s.name = f[0];
      if (!parse_number(f[1], s.x) || !parse_number(f[2], s.y) || !parse_number(f[3], s.z)) {
        return bad_line(file, number, "x, y and z must be numbers (m), got " + line);
      }
    } else {
      if (f.size() != 6) {
        return bad_line(file, number,
                        "6 fields (STATION NETWORK Y X ELEVATION BURIAL) expected, got " +
                            std::to_string(f.size()));
      }
      double elevation = 0, burial = 0;
      s.name = f[0];
      if (!parse_number(f[2], s.y) || !parse_number(f[3], s.x) || !parse_number(f[4], elevation) ||
          !parse_number(f[5], burial)) {
        return bad_line(file, number,
                        "Y, X, ELEVATION and BURIAL must be numbers (m), got " + line);
      }
      s.z = top - burial;
    }
    stations.push_back(std::move(s));
  }
  if (csv && !header_seen) return bad_line(file, number, "no header name,x,y,z");
  return stations;
}

}  // namespace

Status resolve_stations_file(v1::Scenario& scenario, const fs::path& base_dir) {
  const std::string& name = scenario.outputs().stations_file();
  if (name.empty()) return {};
  const fs::path file = fs::path(name).is_absolute() ? fs::path(name) : base_dir / name;
  const v1::Domain& d = scenario.domain();
  const double top = d.origin().z() + double(d.cells_z()) * d.cell_size();
  Result<std::vector<Station>> stations = read_stations(file, top);
  if (!stations.ok()) return stations.status();
  v1::Outputs* outputs = scenario.mutable_outputs();
  for (const Station& s : stations.value()) {
    v1::PointProbe* p = outputs->add_probes();
    p->set_name(s.name);
    p->mutable_point()->set_x(s.x);
    p->mutable_point()->set_y(s.y);
    p->mutable_point()->set_z(s.z);
  }
  outputs->clear_stations_file();
  return {};
}

}  // namespace ldem
