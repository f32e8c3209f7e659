// SPDX-License-Identifier: Apache-2.0
// Point and line probes (SPEC 2.7): u^n and (v^{n-1/2} + v^{n+1/2})/2 at t_n
// of the node nearest each requested point, every probe_interval.
#pragma once

#include "recorders/recorder.hpp"
#include "recorders/records.hpp"

namespace ldem {

class ProbeRecorder final : public Recorder {
 public:
  ProbeRecorder(const Model& model, const Lattice& lattice);
  void before_step(const Simulation& sim) override;
  Status after_step(const Simulation& sim, bool last_step) override;
  void save(CheckpointWriter& out) const override;
  void restore(CheckpointReader& in) override;
  std::vector<ProbeRecord> take_probes() { return std::move(probes_); }
  std::vector<LineRecord> take_lines() { return std::move(lines_); }

 private:
  struct Watched {
    NodeKind kind;
    std::size_t slot;
    std::array<double, 3> v_old;
  };
  SampleClock clock_;
  std::vector<ProbeRecord> probes_;
  std::vector<LineRecord> lines_;
  std::vector<Watched> watched_;  // probes first, then each line's points
};

}  // namespace ldem
