// SPDX-License-Identifier: Apache-2.0
#include "recorders/probe_recorder.hpp"

namespace ldem {
namespace {

RecordedNode record_node(const Lattice& lattice, const Vec3& point) {
  const NodeRef node = lattice.nearest_node(point);
  return {node, lattice.position(node), point};
}

}  // namespace

ProbeRecorder::ProbeRecorder(const Model& model, const Lattice& lattice)
    : clock_(model.outputs.probe_interval) {
  for (const PointProbeModel& p : model.outputs.probes) {
    ProbeRecord r;
    r.name = p.name;
    r.node = record_node(lattice, p.point);
    watched_.push_back({r.node.node.kind, lattice.grid.slot(r.node.node), {}});
    probes_.push_back(std::move(r));
  }
  for (const LineProbeModel& line : model.outputs.lines) {
    LineRecord r;
    r.name = line.name;
    for (std::uint32_t p = 0; p < line.count; ++p) {
      r.nodes.push_back(record_node(lattice, line.point(p)));
      watched_.push_back({r.nodes.back().node.kind, lattice.grid.slot(r.nodes.back().node), {}});
    }
    lines_.push_back(std::move(r));
  }
}

void ProbeRecorder::before_step(const Simulation& sim) {
  if (!clock_.due(sim.time())) return;
  for (Watched& w : watched_) {
    const NodeState& s = sim.state().nodes(w.kind);
    w.v_old = {s.v[0][w.slot], s.v[1][w.slot], s.v[2][w.slot]};
  }
}

Status ProbeRecorder::after_step(const Simulation& sim, bool /*last_step*/) {
  const double t = sim.time();
  if (!clock_.due(t)) return {};
  clock_.mark(t);
  std::size_t w = 0;
  using Rows = std::vector<std::array<double, 3>>;
  // Lines record no acceleration (`a` null).
  auto sample = [&](Rows& u, Rows& v, Rows* a) {
    const Watched& node = watched_[w++];
    const NodeState& s = sim.state().nodes(node.kind);
    u.push_back({s.u[0][node.slot], s.u[1][node.slot], s.u[2][node.slot]});
    v.push_back({0.5 * (node.v_old[0] + s.v[0][node.slot]),
                 0.5 * (node.v_old[1] + s.v[1][node.slot]),
                 0.5 * (node.v_old[2] + s.v[2][node.slot])});
    if (a != nullptr) {
      a->push_back({(s.v[0][node.slot] - node.v_old[0]) / sim.dt(),
                    (s.v[1][node.slot] - node.v_old[1]) / sim.dt(),
                    (s.v[2][node.slot] - node.v_old[2]) / sim.dt()});
    }
  };
  for (ProbeRecord& p : probes_) {
    p.time.push_back(t);
    sample(p.displacement, p.velocity, &p.acceleration);
  }
  for (LineRecord& line : lines_) {
    line.time.push_back(t);
    for (std::size_t p = 0; p < line.nodes.size(); ++p) {
      sample(line.displacement, line.velocity, nullptr);
    }
  }
  return {};
}

// The v_old copies are not stored: before_step() takes them afresh before
// every after_step() that reads them. Names and nodes come from the model.
void ProbeRecorder::save(CheckpointWriter& out) const {
  out.put_scalar("probes/next_due", clock_.next_due());
  for (std::size_t i = 0; i < probes_.size(); ++i) {
    const std::string prefix = "probes/" + std::to_string(i) + "/";
    out.put_string(prefix + "name", probes_[i].name);
    out.put(prefix + "time", probes_[i].time);
    out.put(prefix + "displacement", probes_[i].displacement);
    out.put(prefix + "velocity", probes_[i].velocity);
    out.put(prefix + "acceleration", probes_[i].acceleration);
  }
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    const std::string prefix = "lines/" + std::to_string(i) + "/";
    out.put_string(prefix + "name", lines_[i].name);
    out.put(prefix + "time", lines_[i].time);
    out.put(prefix + "displacement", lines_[i].displacement);
    out.put(prefix + "velocity", lines_[i].velocity);
  }
}

void ProbeRecorder::restore(CheckpointReader& in) {
  clock_.resume_at(in.read_scalar<double>("probes/next_due"));
  auto check_name = [&in](const std::string& prefix, const std::string& expected) {
    const std::string stored = in.read_string(prefix + "name");
    if (in.status().ok() && stored != expected) {
      in.fail(Status(StatusCode::kDataLoss,
                     "checkpoint " + in.path().string() + ": " + prefix + " is '" + stored +
                         "', expected '" + expected + "'",
                     "CHECKPOINT_CORRUPT"));
    }
  };
  for (std::size_t i = 0; i < probes_.size(); ++i) {
    const std::string prefix = "probes/" + std::to_string(i) + "/";
    check_name(prefix, probes_[i].name);
    in.read(prefix + "time", probes_[i].time);
    in.read(prefix + "displacement", probes_[i].displacement);
    in.read(prefix + "velocity", probes_[i].velocity);
    in.read(prefix + "acceleration", probes_[i].acceleration);
  }
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    const std::string prefix = "lines/" + std::to_string(i) + "/";
    check_name(prefix, lines_[i].name);
    in.read(prefix + "time", lines_[i].time);
    in.read(prefix + "displacement", lines_[i].displacement);
    in.read(prefix + "velocity", lines_[i].velocity);
  }
}

}  // namespace ldem
