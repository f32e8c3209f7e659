// SPDX-License-Identifier: Apache-2.0
// Layout: corner and centre nodes in two padded (X, Y, Z) grids with one ghost
// layer on every side, so that node (i, j, k) of either kind is element
// ((k + 1) Y + j + 1) X + i + 1 of its arrays and every neighbour of a real node
// is an element (ghosts hold zero displacement and bars to them zero
// stiffness). Centre (i, j, k) is the centre of cell (i, j, k). Per-bar
// stiffness (float) lives at the bar's start node: edges at the corner they
// leave in +x / +y / +z, centre bars likewise at their centre, the eight
// diagonals at their centre.
#include "reference_kernel.hpp"

#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <vector>

namespace ldem::bench {
namespace {

// 64-byte aligned storage, so that rows start on a cache line.
template <typename T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() = default;
  template <typename U>
  explicit AlignedAllocator(const AlignedAllocator<U>&) {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{64}));
  }
  void deallocate(T* p, std::size_t) { ::operator delete (p, std::align_val_t{64}); }
  bool operator==(const AlignedAllocator&) const { return true; }
};
template <typename T>
using Array = std::vector<T, AlignedAllocator<T>>;

struct Nodes {
  std::array<Array<double>, 3> u, u_next, v;
  Array<double> dt_over_mass;
};

struct ReferenceLattice {
  std::uint32_t nx, ny, nz;
  std::size_t X, Y, Z;  // padded extents; X a multiple of 8
  double h;             // half the cell size
  Nodes corner, centre;
  std::array<Array<float>, 3> edge, centre_bar;  // by axis
  std::array<Array<float>, 8> diagonal;          // D = ox + 2 oy + 4 oz

  std::size_t at(long i, long j, long k) const {
    return (std::size_t(k + 1) * Y + std::size_t(j + 1)) * X + std::size_t(i + 1);
  }
};

// Bar end seen from node A: X = (sx, sy, sz) h points to B; the force on A is
// k (l - L0) along the current bar, with l^2 - L0^2 = 2 X.du + du.du.
inline void bar_end(double k, double sx, double sy, double sz, double l0, double ax, double ay,
                    double az, double bx, double by, double bz, double& fx, double& fy,
                    double& fz) {
  const double dux = bx - ax, duy = by - ay, duz = bz - az;
  const double dx = sx + dux, dy = sy + duy, dz = sz + duz;
  const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double stretch =
      2.0 * (sx * dux + sy * duy + sz * duz) + (dux * dux + duy * duy + duz * duz);
  const double s = k * stretch / ((l + l0) * l);
  fx += s * dx;
  fy += s * dy;
  fz += s * dz;
}

// The six bars along the axes from node a to its neighbours of the same
// kind, stiffness kx / ky / kz at each bar's start node (strides 1, sy, sz).
inline void axis_bars(const float* kx, const float* ky, const float* kz, const double* ux,
                      const double* uy, const double* uz, std::size_t a, std::size_t sy,
                      std::size_t sz, double l, double ax, double ay, double az, double& gx,
                      double& gy, double& gz) {
  bar_end(kx[a], l, 0, 0, l, ax, ay, az, ux[a + 1], uy[a + 1], uz[a + 1], gx, gy, gz);
  bar_end(kx[a - 1], -l, 0, 0, l, ax, ay, az, ux[a - 1], uy[a - 1], uz[a - 1], gx, gy, gz);
  bar_end(ky[a], 0, l, 0, l, ax, ay, az, ux[a + sy], uy[a + sy], uz[a + sy], gx, gy, gz);
  bar_end(ky[a - sy], 0, -l, 0, l, ax, ay, az, ux[a - sy], uy[a - sy], uz[a - sy], gx, gy, gz);
  bar_end(kz[a], 0, 0, l, l, ax, ay, az, ux[a + sz], uy[a + sz], uz[a + sz], gx, gy, gz);
  bar_end(kz[a - sz], 0, 0, -l, l, ax, ay, az, ux[a - sz], uy[a - sz], uz[a - sz], gx, gy, gz);
}

// The displacement arrays of both node kinds.
struct Displacements {
  explicit Displacements(const ReferenceLattice& L)
      : cx(L.corner.u[0].data()),
        cy(L.corner.u[1].data()),
        cz(L.corner.u[2].data()),
        zx(L.centre.u[0].data()),
        zy(L.centre.u[1].data()),
        zz(L.centre.u[2].data()) {}
  const double *cx, *cy, *cz, *zx, *zy, *zz;
};

// M(D, ox, oy, oz) for the eight diagonals, D = ox + 2 oy + 4 oz.
#define LDEM_FOR_EACH_DIAGONAL(M) \
  M(0, 0, 0, 0)                   \
  M(1, 1, 0, 0) M(2, 0, 1, 0) M(3, 1, 1, 0) M(4, 0, 0, 1) M(5, 1, 0, 1) M(6, 0, 1, 1) M(7, 1, 1, 1)

// Leapfrog on one row of n nodes starting at element o.
inline void update(Nodes& nodes, std::size_t o, std::size_t n, double dt, const double* fx,
                   const double* fy, const double* fz) {
  double* __restrict vx = nodes.v[0].data() + o;
  double* __restrict vy = nodes.v[1].data() + o;
  double* __restrict vz = nodes.v[2].data() + o;
  const double* __restrict ux = nodes.u[0].data() + o;
  const double* __restrict uy = nodes.u[1].data() + o;
  const double* __restrict uz = nodes.u[2].data() + o;
  double* __restrict wx = nodes.u_next[0].data() + o;
  double* __restrict wy = nodes.u_next[1].data() + o;
  double* __restrict wz = nodes.u_next[2].data() + o;
  const double* __restrict m = nodes.dt_over_mass.data() + o;
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += m[i] * fx[i];
    vy[i] += m[i] * fy[i];
    vz[i] += m[i] * fz[i];
    wx[i] = ux[i] + dt * vx[i];
    wy[i] = uy[i] + dt * vy[i];
    wz[i] = uz[i] + dt * vz[i];
  }
}

void corner_row(ReferenceLattice& L, long j, long k, double dt, double* __restrict fx,
                double* __restrict fy, double* __restrict fz) {
  const std::size_t o = L.at(0, j, k), sy = L.X, sz = L.X * L.Y, n = L.nx + 1;
  const double h = L.h, l = 2 * h, ld = std::sqrt(3.0) * h;
  const Displacements u(L);
  const double* __restrict cx = u.cx, * __restrict cy = u.cy, * __restrict cz = u.cz;
  const double* __restrict zx = u.zx, * __restrict zy = u.zy, * __restrict zz = u.zz;
  const float* __restrict ex = L.edge[0].data();
  const float* __restrict ey = L.edge[1].data();
  const float* __restrict ez = L.edge[2].data();
  const float* d[8];
  for (int D = 0; D < 8; ++D) d[D] = L.diagonal[D].data();
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = o + i;
    const double ax = cx[a], ay = cy[a], az = cz[a];
    double gx = 0, gy = 0, gz = 0;
    axis_bars(ex, ey, ez, cx, cy, cz, a, sy, sz, l, ax, ay, az, gx, gy, gz);
    // The diagonal D from centre (i - ox, j - oy, k - oz) ends here.
#define LDEM_REFERENCE_DIAGONAL(D, ox, oy, oz)                                                   \
  {                                                                                              \
    const std::size_t b = a - (ox) - (oy)*sy - (oz)*sz;                                          \
    bar_end(d[D][b], (1 - 2 * (ox)) * h, (1 - 2 * (oy)) * h, (1 - 2 * (oz)) * h, ld, ax, ay, az, \
            zx[b], zy[b], zz[b], gx, gy, gz);                                                    \
  }
    LDEM_FOR_EACH_DIAGONAL(LDEM_REFERENCE_DIAGONAL)
#undef LDEM_REFERENCE_DIAGONAL
    fx[i] = gx;
    fy[i] = gy;
    fz[i] = gz;
  }
  update(L.corner, o, n, dt, fx, fy, fz);
}

void centre_row(ReferenceLattice& L, long j, long k, double dt, double* __restrict fx,
                double* __restrict fy, double* __restrict fz) {
  const std::size_t o = L.at(0, j, k), sy = L.X, sz = L.X * L.Y, n = L.nx;
  const double h = L.h, l = 2 * h, ld = std::sqrt(3.0) * h;
  const Displacements u(L);
  const double* __restrict cx = u.cx, * __restrict cy = u.cy, * __restrict cz = u.cz;
  const double* __restrict zx = u.zx, * __restrict zy = u.zy, * __restrict zz = u.zz;
  const float* __restrict bx = L.centre_bar[0].data();
  const float* __restrict by = L.centre_bar[1].data();
  const float* __restrict bz = L.centre_bar[2].data();
  const float* d[8];
  for (int D = 0; D < 8; ++D) d[D] = L.diagonal[D].data();
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = o + i;
    const double ax = zx[a], ay = zy[a], az = zz[a];
    double gx = 0, gy = 0, gz = 0;
    // Diagonal D to corner (i + ox, j + oy, k + oz).
#define LDEM_REFERENCE_DIAGONAL(D, ox, oy, oz)                                                    \
  {                                                                                               \
    const std::size_t b = a + (ox) + (oy)*sy + (oz)*sz;                                           \
    bar_end(d[D][a], (2 * (ox)-1) * h, (2 * (oy)-1) * h, (2 * (oz)-1) * h, ld, ax, ay, az, cx[b], \
            cy[b], cz[b], gx, gy, gz);                                                            \
  }
    LDEM_FOR_EACH_DIAGONAL(LDEM_REFERENCE_DIAGONAL)
#undef LDEM_REFERENCE_DIAGONAL
    axis_bars(bx, by, bz, zx, zy, zz, a, sy, sz, l, ax, ay, az, gx, gy, gz);
    fx[i] = gx;
    fy[i] = gy;
    fz[i] = gz;
  }
  update(L.centre, o, n, dt, fx, fy, fz);
}

void step(ReferenceLattice& L, double dt) {
  const long corner_rows = long(L.ny + 1) * (L.nz + 1), centre_rows = long(L.ny) * L.nz;
#pragma omp parallel
  {
    std::vector<double> f(3 * L.X);
#pragma omp for schedule(static) nowait
    for (long r = 0; r < corner_rows; ++r) {
      corner_row(L, r % (L.ny + 1), r / (L.ny + 1), dt, f.data(), f.data() + L.X,
                 f.data() + 2 * L.X);
    }
#pragma omp for schedule(static)
    for (long r = 0; r < centre_rows; ++r) {
      centre_row(L, r % L.ny, r / L.ny, dt, f.data(), f.data() + L.X, f.data() + 2 * L.X);
    }
  }
  for (Nodes* n : {&L.corner, &L.centre}) std::swap(n->u, n->u_next);
}

// Dense sand (E 0.33 GPa, rho 1750 kg/m3) on 0.5 m cells: stiffness of the
// order of the core's, varied by bar so that it is per-bar data; a small
// deterministic displacement field so that every bar carries force.
ReferenceLattice build(std::uint32_t nx, std::uint32_t ny, std::uint32_t nz) {
  ReferenceLattice L{nx, ny, nz, ((nx + 3 + 7) / 8) * 8, ny + 3, nz + 3, 0.25, {}, {}, {}, {}, {}};
  const std::size_t size = L.X * L.Y * L.Z;
  for (Nodes* n : {&L.corner, &L.centre}) {
    for (int a = 0; a < 3; ++a) {
      n->u[a].assign(size, 0.0);
      n->u_next[a].assign(size, 0.0);
      n->v[a].assign(size, 0.0);
    }
    n->dt_over_mass.assign(size, 0.0);
  }
  for (auto& f : L.edge) f.assign(size, 0.0f);
  for (auto& f : L.centre_bar) f.assign(size, 0.0f);
  for (auto& f : L.diagonal) f.assign(size, 0.0f);
  const double k_ref = 0.4 * 0.33e9 * 0.5, dt = 1e-4, m_corner = 1750 * 0.125 / 8;
  auto vary = [](std::size_t a, int family) { return float(1.0 + 0.1 * ((a * 7 + family) % 5)); };
  for (std::uint32_t k = 0; k <= nz; ++k) {
    for (std::uint32_t j = 0; j <= ny; ++j) {
      for (std::uint32_t i = 0; i <= nx; ++i) {
        const std::size_t a = L.at(i, j, k);
        if (i < nx) L.edge[0][a] = float(k_ref) * vary(a, 0);
        if (j < ny) L.edge[1][a] = float(k_ref) * vary(a, 1);
        if (k < nz) L.edge[2][a] = float(k_ref) * vary(a, 2);
        L.corner.dt_over_mass[a] = dt / m_corner;
        L.corner.u[0][a] = 1e-5 * std::sin(0.3 * i + 0.2 * j);
        L.corner.u[2][a] = 1e-5 * std::cos(0.1 * k + 0.4 * i);
        if (i < nx && j < ny && k < nz) {
          for (int D = 0; D < 8; ++D) L.diagonal[D][a] = float(k_ref) * vary(a, 3 + D);
          if (i + 1 < nx) L.centre_bar[0][a] = float(k_ref) * vary(a, 11);
          if (j + 1 < ny) L.centre_bar[1][a] = float(k_ref) * vary(a, 12);
          if (k + 1 < nz) L.centre_bar[2][a] = float(k_ref) * vary(a, 13);
          L.centre.dt_over_mass[a] = dt / (8 * m_corner);
          L.centre.u[1][a] = 1e-5 * std::sin(0.25 * k + 0.3 * j);
        }
      }
    }
  }
  return L;
}

std::uint64_t count_bars(const ReferenceLattice& L) {
  std::uint64_t bars = 0;
  for (const auto* families : {&L.edge, &L.centre_bar}) {
    for (const auto& f : *families)
      bars += std::count_if(f.begin(), f.end(), [](float k) { return k != 0; });
  }
  for (const auto& f : L.diagonal)
    bars += std::count_if(f.begin(), f.end(), [](float k) { return k != 0; });
  return bars;
}

#undef LDEM_FOR_EACH_DIAGONAL

}  // namespace

ReferenceTiming time_reference_kernel(std::uint32_t nx, std::uint32_t ny, std::uint32_t nz,
                                      int threads, int steps) {
  omp_set_num_threads(threads);
  ReferenceLattice L = build(nx, ny, nz);
  ReferenceTiming t;
  t.nodes = std::uint64_t(nx + 1) * (ny + 1) * (nz + 1) + std::uint64_t(nx) * ny * nz;
  t.bars = count_bars(L);
  const double dt = 1e-4;
  for (int i = 0; i < 3; ++i) step(L, dt);
  std::vector<double> per_step;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i) step(L, dt);
    per_step.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / steps);
  }
  std::sort(per_step.begin(), per_step.end());
  t.seconds_per_step = per_step[per_step.size() / 2];
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  t.resident_bytes = double(u.ru_maxrss) * 1024.0;
  return t;
}

}  // namespace ldem::bench
