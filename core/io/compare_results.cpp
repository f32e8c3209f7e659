// SPDX-License-Identifier: Apache-2.0
// Two result files -> the reduction-ratio table (the obstacle found from the
// lattices, as docs/compare.md describes).
#include "io/compare_results.hpp"

#include <vector>

#include "analysis/obstacle_points.hpp"
#include "io/lattice_reader.hpp"
#include "io/result_reader.hpp"

namespace ldem {

Result<ReductionTable> compare_results(const CompareRequest& request) {
  Result<LineRecord> baseline = read_line(request.baseline, request.line);
  if (!baseline.ok()) return baseline.status();
  Result<LineRecord> barrier = read_line(request.barrier, request.line);
  if (!barrier.ok()) return barrier.status();
  double lambda_min = 0;
  if (request.lambda_min) {
    lambda_min = *request.lambda_min;
  } else {
    Result<double> from_file = read_model_attribute(request.baseline, "lambda_min");
    if (!from_file.ok()) return from_file.status();
    lambda_min = from_file.value();
  }
  // The obstacle is where the two lattices differ; points on or in it are
  // flagged and left out of the window and the summary.
  std::vector<PointSite> sites;
  std::string obstacle_warning;
  Result<LatticeRecord> baseline_lattice = read_lattice(request.baseline);
  if (!baseline_lattice.ok()) return baseline_lattice.status();
  Result<LatticeRecord> barrier_lattice = read_lattice(request.barrier);
  if (!barrier_lattice.ok()) return barrier_lattice.status();
  Result<std::vector<bool>> obstacle =
      obstacle_cells(baseline_lattice.value(), barrier_lattice.value());
  if (obstacle.ok()) {
    std::vector<Vec3> positions;
    for (const RecordedNode& node : barrier->nodes) positions.push_back(node.position);
    sites = classify_points(barrier_lattice.value(), obstacle.value(), positions);
  } else {
    obstacle_warning =
        obstacle.status().message() + ", so no point is flagged as on or inside the obstacle";
  }
  Result<ReductionTable> table =
      reduction_ratio(baseline.value(), barrier.value(), request.origin_x, lambda_min,
                      request.window_half_width, request.window, sites);
  if (!table.ok()) {
    const Status& status = table.status();
    return Status(status.code(),
                  "cannot compare " + request.baseline.string() + " (baseline) with " +
                      request.barrier.string() + " (barrier) along line " + request.line + ": " +
                      status.message(),
                  status.reason(), status.violations());
  }
  if (!obstacle_warning.empty()) table->warnings.push_back(obstacle_warning);
  return table;
}

}  // namespace ldem
