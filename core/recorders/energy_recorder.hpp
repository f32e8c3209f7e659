// SPDX-License-Identifier: Apache-2.0
// The energy balance series (SPEC 2.7): sampled at t_{n+1/2}, where the
// kinetic energy of v^{n+1/2} and the mixed elastic energy of u^n, u^{n+1}
// close the discrete balance exactly (see solver/simulation.cpp).
#pragma once

#include <functional>

#include "recorders/recorder.hpp"
#include "recorders/records.hpp"

namespace ldem {

class EnergyRecorder final : public Recorder {
 public:
  using Sink = std::function<void(const EnergySeries&, std::size_t sample)>;
  EnergyRecorder(double interval, Sink on_sample)
      : clock_(interval), on_sample_(std::move(on_sample)) {}
  Status after_step(const Simulation& sim, bool last_step) override;
  void save(CheckpointWriter& out) const override;
  void restore(CheckpointReader& in) override;
  const EnergySeries& series() const { return series_; }
  EnergySeries take() { return std::move(series_); }
  /// max |residual| / max external work, over the samples so far.
  double max_relative_residual() const;

 private:
  SampleClock clock_;
  Sink on_sample_;
  EnergySeries series_;
  double max_abs_residual_ = 0, max_work_ = 0;
};

}  // namespace ldem
