// SPDX-License-Identifier: Apache-2.0
// The study result file, through io/hdf5_access, built under a temporary
// name so that a reader never sees a part of it.
#include "study/study_result_writer.hpp"

#include <google/protobuf/text_format.h>

#include <cmath>
#include <cstdio>
#include <system_error>

#include "common/atomic_file.hpp"
#include "io/hdf5_access.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;
using hdf5::Handle;

std::vector<hsize_t> dims_of(const std::vector<std::size_t>& shape) {
  return std::vector<hsize_t>(shape.begin(), shape.end());
}

Status write_u64(hid_t parent, const std::string& name, const std::vector<std::uint64_t>& values) {
  return hdf5::write_dataset(parent, name, values.data(), {values.size()}, {}, false, "1");
}

Status write_axes(hid_t file, const StudyPlan& plan) {
  Result<Handle> axes = hdf5::create_group(file, "axes");
  if (!axes.ok()) return axes.status();
  std::vector<std::string> names;
  for (std::size_t a = 0; a < plan.axes.size(); ++a) {
    const StudyAxis& axis = plan.axes[a];
    names.push_back(axis.name);
    std::vector<double> numbers;
    std::vector<std::string> texts;
    for (const v1::FieldValue& value : axis.values) {
      if (value.kind_case() == v1::FieldValue::kNumber) {
        numbers.push_back(value.number());
      } else {
        texts.push_back(value.kind_case() == v1::FieldValue::kText ? value.text()
                                                                   : field_value_text(value));
      }
    }
    LDEM_RETURN_IF_ERROR(numbers.empty() ? hdf5::write_strings(axes->get(), axis.name, texts)
                                         : hdf5::write_doubles(axes->get(), axis.name, numbers,
                                                               {numbers.size()}, "1"));
    Handle dataset(H5Dopen2(axes->get(), axis.name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) return hdf5::write_error("cannot open /axes/" + axis.name);
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(dataset.get(), "field_path", axis.path.text));
    LDEM_RETURN_IF_ERROR(hdf5::write_scalar_attribute<std::uint32_t>(
        dataset.get(), "dimension", static_cast<std::uint32_t>(a)));
  }
  return hdf5::write_strings(file, "axis_names", names);
}

Status write_members(hid_t file, const StudyPlan& plan) {
  Result<Handle> members = hdf5::create_group(file, "members");
  if (!members.ok()) return members.status();
  std::vector<std::uint64_t> index, point, realisation;
  std::vector<std::string> labels;
  for (const StudyMember& m : plan.members) {
    index.push_back(m.index);
    point.push_back(m.point);
    realisation.push_back(m.realisation);
    labels.push_back(member_label(plan, m));
  }
  LDEM_RETURN_IF_ERROR(write_u64(members->get(), "index", index));
  LDEM_RETURN_IF_ERROR(write_u64(members->get(), "point", point));
  LDEM_RETURN_IF_ERROR(write_u64(members->get(), "realisation", realisation));
  return hdf5::write_strings(members->get(), "label", labels);
}

Status write_summaries(hid_t file, const StudyAggregate& aggregate) {
  Result<Handle> summaries = hdf5::create_group(file, "summaries");
  if (!summaries.ok()) return summaries.status();
  Result<Handle> statistics = hdf5::create_group(file, "statistics");
  if (!statistics.ok()) return statistics.status();
  std::vector<hsize_t> member_dims = dims_of(aggregate.point_shape);
  member_dims.push_back(aggregate.realisations);
  const std::vector<hsize_t> point_dims = dims_of(aggregate.point_shape);
  for (std::size_t q = 0; q < aggregate.quantities.size(); ++q) {
    const SummaryQuantity& quantity = aggregate.quantities[q];
    const char* units = quantity.units.c_str();
    LDEM_RETURN_IF_ERROR(hdf5::write_doubles(summaries->get(), quantity.name, aggregate.values[q],
                                             member_dims, units));
    Result<Handle> group = hdf5::create_group(statistics->get(), quantity.name);
    if (!group.ok()) return group.status();
    const std::vector<SampleStatistics>& stats = aggregate.statistics[q];
    auto column = [&](double SampleStatistics::*field) {
      std::vector<double> out;
      for (const SampleStatistics& s : stats) out.push_back(s.*field);
      return out;
    };
    std::vector<std::uint64_t> count;
    for (const SampleStatistics& s : stats) count.push_back(s.count);
    LDEM_RETURN_IF_ERROR(
        hdf5::write_dataset(group->get(), "count", count.data(), point_dims, {}, false, "1"));
    LDEM_RETURN_IF_ERROR(hdf5::write_doubles(group->get(), "mean", column(&SampleStatistics::mean),
                                             point_dims, units));
    LDEM_RETURN_IF_ERROR(hdf5::write_doubles(group->get(), "std", column(&SampleStatistics::std),
                                             point_dims, units));
    LDEM_RETURN_IF_ERROR(
        hdf5::write_doubles(group->get(), "cv", column(&SampleStatistics::cv), point_dims, "1"));
    LDEM_RETURN_IF_ERROR(hdf5::write_doubles(group->get(), "q05", column(&SampleStatistics::q05),
                                             point_dims, units));
    LDEM_RETURN_IF_ERROR(hdf5::write_doubles(group->get(), "q50", column(&SampleStatistics::q50),
                                             point_dims, units));
    LDEM_RETURN_IF_ERROR(hdf5::write_doubles(group->get(), "q95", column(&SampleStatistics::q95),
                                             point_dims, units));
  }
  return {};
}

Status write_contents(hid_t file, const v1::Study& study, const StudyPlan& plan,
                      const StudyAggregate& aggregate) {
  Result<Handle> root = hdf5::open_group(file, "/");
  if (!root.ok()) return root.status();
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(root->get(), "format", std::string("ldem-study")));
  LDEM_RETURN_IF_ERROR(
      hdf5::write_scalar_attribute<std::uint32_t>(root->get(), "format_version", 1));
  LDEM_RETURN_IF_ERROR(
      hdf5::write_attribute(root->get(), "software_version", std::string(LDEM_VERSION)));
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(root->get(), "name", study.name()));
  LDEM_RETURN_IF_ERROR(
      hdf5::write_attribute(root->get(), "combine", std::string(plan.zip ? "zip" : "product")));
  LDEM_RETURN_IF_ERROR(
      hdf5::write_scalar_attribute<std::uint32_t>(root->get(), "realisations", plan.realisations));
  LDEM_RETURN_IF_ERROR(
      hdf5::write_scalar_attribute<std::uint64_t>(root->get(), "members", plan.members.size()));
  Result<Handle> study_group = hdf5::create_group(file, "study");
  if (!study_group.ok()) return study_group.status();
  std::string text;
  google::protobuf::TextFormat::PrintToString(study, &text);
  LDEM_RETURN_IF_ERROR(hdf5::write_strings(study_group->get(), "text", {text}, true));
  LDEM_RETURN_IF_ERROR(write_axes(file, plan));
  LDEM_RETURN_IF_ERROR(write_members(file, plan));
  return write_summaries(file, aggregate);
}

std::string exact(double value) {
  if (!std::isfinite(value)) return {};
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

/// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

/// One CSV line of `fields`, each quoted when it needs to be.
std::string csv_line(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) line += ',';
    line += csv_field(fields[i]);
  }
  line += '\n';
  return line;
}

}  // namespace

Status write_study_result(const fs::path& path, const v1::Study& study, const StudyPlan& plan,
                          const StudyAggregate& aggregate) {
  (void)H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  fs::path partial = path;
  partial += ".partial";
  const auto failed = [&](const Status& status) {
    std::error_code ec;
    fs::remove(partial, ec);
    return Status(StatusCode::kUnavailable,
                  "study result " + path.string() + ": " + status.message());
  };
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.valid() || H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG) < 0) {
    return failed(hdf5::write_error("cannot make the file access properties"));
  }
  Handle file(H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (!file.valid()) return failed(hdf5::write_error("cannot create " + partial.string()));
  if (Status written = write_contents(file.get(), study, plan, aggregate); !written.ok()) {
    file.close();
    return failed(written);
  }
  if (file.close() < 0) return failed(hdf5::write_error("cannot close " + partial.string()));
  if (Status synced = fsync_path(partial); !synced.ok()) return failed(synced);
  if (Status renamed = rename_durably(partial, path); !renamed.ok()) return failed(renamed);
  return {};
}

std::string study_table_csv(const StudyPlan& plan, const StudyAggregate& aggregate) {
  std::vector<std::string> header{"member", "realisation"};
  for (const StudyAxis& axis : plan.axes) header.push_back(axis.name);
  for (const SummaryQuantity& quantity : aggregate.quantities) header.push_back(quantity.name);
  std::string out = csv_line(header);
  for (const StudyMember& member : plan.members) {
    std::vector<std::string> row{std::to_string(member.index), std::to_string(member.realisation)};
    for (std::size_t a = 0; a < plan.axes.size(); ++a) {
      const v1::FieldValue& value = plan.axes[a].values[member.value_index[a]];
      row.push_back(value.kind_case() == v1::FieldValue::kNumber ? exact(value.number())
                    : value.kind_case() == v1::FieldValue::kText ? value.text()
                                                                 : field_value_text(value));
    }
    for (std::size_t q = 0; q < aggregate.quantities.size(); ++q) {
      row.push_back(exact(aggregate.values[q][member.index]));
    }
    out += csv_line(row);
  }
  return out;
}

}  // namespace ldem
