// SPDX-License-Identifier: Apache-2.0
// Lanczos on M^{-1/2} K M^{-1/2}: the largest Ritz value converges fast at the
// edge of the spectrum, where power iteration crawls (the top of a lattice's
// spectrum is dense). Loss of orthogonality only duplicates Ritz values.
#include "solver/stable_step.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>
#include <vector>

#include "solver/lattice_kernel.hpp"

namespace ldem {
namespace {

// The free DOFs as one flat vector: corner slots then centre slots, per axis.
class DofSpace {
 public:
  explicit DofSpace(const Lattice& lat) : lat_(lat) {
    const std::size_t nc = lat.grid.corner_slots(), nz = lat.grid.centre_slots();
    inv_sqrt_mass_.assign(3 * (nc + nz), 0.0);
    for (int a = 0; a < 3; ++a) {
      for (std::size_t s = 0; s < nc; ++s) {
        const double m = lat.corners.mass[s];
        if (m > 0 && !lat.corners.fixed[a][s])
          inv_sqrt_mass_[index(NodeKind::Corner, a, s)] = 1 / std::sqrt(m);
      }
      for (std::size_t s = 0; s < nz; ++s) {
        const double m = lat.centres.mass[s];
        if (m > 0 && !lat.centres.fixed[a][s])
          inv_sqrt_mass_[index(NodeKind::Centre, a, s)] = 1 / std::sqrt(m);
      }
    }
    state_.corners.resize(nc);
    state_.centres.resize(nz);
  }

  std::size_t size() const { return inv_sqrt_mass_.size(); }
  bool is_free(std::size_t i) const { return inv_sqrt_mass_[i] > 0; }

  // y = M^{-1/2} K M^{-1/2} x, with K u = -F_int(u) of the linearised kernel.
  void apply(const std::vector<double>& x, std::vector<double>& y) {
    const std::size_t nc = lat_.grid.corner_slots(), nz = lat_.grid.centre_slots();
    for (int a = 0; a < 3; ++a) {
      for (std::size_t s = 0; s < nc; ++s) {
        const std::size_t i = index(NodeKind::Corner, a, s);
        state_.corners.u[a][s] = x[i] * inv_sqrt_mass_[i];
      }
      for (std::size_t s = 0; s < nz; ++s) {
        const std::size_t i = index(NodeKind::Centre, a, s);
        state_.centres.u[a][s] = x[i] * inv_sqrt_mass_[i];
      }
    }
    internal_forces(lat_, state_, Geometry::Linearised, corner_f_, centre_f_);
    y.resize(size());
    for (int a = 0; a < 3; ++a) {
      for (std::size_t s = 0; s < nc; ++s) {
        const std::size_t i = index(NodeKind::Corner, a, s);
        y[i] = -corner_f_[a][s] * inv_sqrt_mass_[i];
      }
      for (std::size_t s = 0; s < nz; ++s) {
        const std::size_t i = index(NodeKind::Centre, a, s);
        y[i] = -centre_f_[a][s] * inv_sqrt_mass_[i];
      }
    }
  }

 private:
  std::size_t index(NodeKind kind, int axis, std::size_t slot) const {
    const std::size_t nc = lat_.grid.corner_slots(), nz = lat_.grid.centre_slots();
    return kind == NodeKind::Corner ? axis * nc + slot : 3 * nc + axis * nz + slot;
  }
  const Lattice& lat_;
  std::vector<double> inv_sqrt_mass_;
  State state_;
  ForceField corner_f_, centre_f_;
};

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

StabilityEstimate estimate_stability(const Lattice& lattice, int max_iterations,
                                     std::stop_token stop) {
  DofSpace space(lattice);
  const std::size_t n = space.size();
  // A deterministic start vector with components of every wavelength.
  std::vector<double> q(n, 0.0), q_prev(n, 0.0), w;
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= h >> 12;
    h ^= h << 25;
    h ^= h >> 27;
    if (space.is_free(i)) q[i] = double(h * 0x2545F4914F6CDD1Dull >> 11) * 0x1.0p-53 - 0.5;
  }
  const double q_norm = std::sqrt(dot(q, q));
  StabilityEstimate est;
  if (q_norm == 0) return est;  // nothing can move
  for (double& v : q) v /= q_norm;

  std::vector<double> alpha, beta;
  double beta_prev = 0;
  double theta = 0, bound = 0;
  for (int it = 0; it < max_iterations; ++it) {
    if (stop.stop_requested()) {
      est.cancelled = true;
      return est;
    }
    space.apply(q, w);
    const double a = dot(w, q);
    for (std::size_t i = 0; i < n; ++i) w[i] -= a * q[i] + beta_prev * q_prev[i];
    const double b = std::sqrt(dot(w, w));
    alpha.push_back(a);
    beta.push_back(b);
    est.iterations = it + 1;

    const int m = int(alpha.size());
    Eigen::VectorXd diag(m), sub(std::max(m - 1, 1));
    for (int i = 0; i < m; ++i) diag[i] = alpha[i];
    for (int i = 0; i + 1 < m; ++i) sub[i] = beta[i];
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver;
    solver.computeFromTridiagonal(diag, sub.head(m - 1), Eigen::ComputeEigenvectors);
    theta = solver.eigenvalues()[m - 1];
    bound = std::abs(b * solver.eigenvectors()(m - 1, m - 1));
    if (b <= 1e-14 * std::abs(theta) || (m >= 20 && bound <= 1e-4 * theta)) break;

    q_prev.swap(q);
    for (std::size_t i = 0; i < n; ++i) q[i] = w[i] / b;
    beta_prev = b;
  }
  const double lambda = theta + bound;
  est.omega_max = std::sqrt(lambda);
  est.dt_limit = lambda > 0 ? 2 / est.omega_max : 0;
  est.relative_bound = theta > 0 ? bound / theta : 0;
  return est;
}

}  // namespace ldem
