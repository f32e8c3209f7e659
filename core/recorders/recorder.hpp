// SPDX-License-Identifier: Apache-2.0
// Recorders observe the simulation between steps, each at its own interval
// (HOOMD's analyzers, SPECFEM++'s periodic tasks). They never change state.
#pragma once

#include <cmath>

#include "common/checkpoint_file.hpp"
#include "common/status.hpp"
#include "solver/simulation.hpp"

namespace ldem {

class Recorder {
 public:
  virtual ~Recorder() = default;
  /// Before compute_step() of step n: keep what a sample at n needs (v^{n-1/2}).
  virtual void before_step(const Simulation& sim) { (void)sim; }
  /// After compute_step() of step n: u = u^n, u_next = u^{n+1}, v = v^{n+1/2}.
  virtual Status after_step(const Simulation& sim, bool last_step) = 0;
  /// Between steps: stores everything the recorder holds that a resumed run
  /// needs to continue bit for bit (series so far, sample clocks), under names
  /// that start with the recorder's own prefix.
  virtual void save(CheckpointWriter& out) const = 0;
  /// Restores what save() stored into a recorder made for the same model
  /// (errors are kept in `in`).
  virtual void restore(CheckpointReader& in) = 0;
};

/// When to sample a series with a fixed interval in simulated time,
/// independent of the time step (SPEC 2.2): at the first step at or after
/// each multiple of the interval, so the k-th sample is within one step of
/// k * interval and the spacing never drifts. An interval <= 0 samples every step.
class SampleClock {
 public:
  explicit SampleClock(double interval) : interval_(interval) {}
  /// Whether time t (s) is due for a sample.
  bool due(double t) const { return !(interval_ > 0) || t >= next_ - 1e-9 * interval_; }
  /// Marks t as sampled; the next sample is due at the next multiple after it.
  void mark(double t) {
    if (interval_ > 0) next_ = (std::floor(t / interval_ + 1e-9) + 1) * interval_;
  }
  /// When the next sample is due (s), for a checkpoint, and setting it back.
  double next_due() const { return next_; }
  void resume_at(double next_due) { next_ = next_due; }

 private:
  double interval_;
  double next_ = 0;
};

}  // namespace ldem
