#include "model/spatial_gravity.hpp"

#include <cmath>

namespace ejtune {

double spatialGravityThirdDerivative(const SpatialChain& chain, const SpatialFrames<double>& f,
                                     const GravityMoments<double>& m, int i, int j, int k) {
  int idx[3] = {i, j, k};
  std::sort(idx, idx + 3);
  const Vec3<double> inner = f.axis[idx[1]].cross(m.lever[idx[2]]);
  return chain.gravity() * crossZ(f.axis[idx[0]], inner);
}

void spatialGravityJacobianEnclosure(const SpatialChain& chain, const ConstVecRef& lower,
                                     const ConstVecRef& upper, MatRef center, MatRef radius) {
  const int n = chain.dof();
  const double g0 = chain.gravity();
  const VecN qc = 0.5 * (lower + upper);
  const VecN r = 0.5 * (upper - lower);

  SpatialFrames<double> f;
  computeFrames(chain, qc, f);
  GravityMoments<double> m;
  computeGravityMoments(chain, f, m);

  // u_cd = z_c × w_d (c ≤ d): T_bcd = g0 (z_b × u_cd)_z for b ≤ c.
  std::array<std::array<Vec3<double>, kMaxDof>, kMaxDof> u;
  for (int d = 0; d < n; ++d)
    for (int c = 0; c <= d; ++c) u[c][d] = f.axis[c].cross(m.lever[d]);
  auto third = [&](int i, int j, int k) {  // T at the centre, any index order
    if (i > j) std::swap(i, j);
    if (j > k) std::swap(j, k);
    if (i > j) std::swap(i, j);
    return g0 * crossZ(f.axis[i], u[j][k]);
  };

  // h_a: ‖(z_a)_xy‖ bound; z_1 is fixed in the base, the others may point anywhere.
  std::array<double, kMaxDof> h;
  h.fill(1.0);
  h[0] = std::min(1.0, f.axis[0].head<2>().norm());
  // W_d: bound on ‖w_d‖ over the box, from the tip.
  std::array<double, kMaxDof> W;
  for (int d = n - 1; d >= 0; --d) {
    double bound = m.lever[d].norm();
    for (int j = d + 1; j < n; ++j) bound += W[j] * r[j];
    W[d] = std::min(bound, chain.momentBound(d));
  }
  const double margin = 1e-12 * g0 * chain.subtreeMomentBound(0);
  // The remainder ½ g0 Σ_ij h_min(i,j,c) W_max(i,j,d) r_i r_j: h is 1 except h_1, so per d
  // Σ_all = Σ_ij W_max(i,j,d) r_i r_j and Σ_first = the part with i or j the first joint give
  // h_1 Σ_all for c = first joint and Σ_all − (1 − h_1) Σ_first otherwise.
  std::array<double, kMaxDof> sum_all, sum_first;
  for (int d = 0; d < n; ++d) {
    double all = 0.0, first = 0.0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const double term = W[std::max(std::max(i, j), d)] * r[i] * r[j];
        all += term;
        if (i == 0 || j == 0) first += term;
      }
    }
    sum_all[d] = all;
    sum_first[d] = first;
  }
  for (int d = 0; d < n; ++d) {
    for (int c = 0; c <= d; ++c) {
      const double value = g0 * crossZ(f.axis[c], m.lever[d]);
      double linear = 0.0;
      for (int j = 0; j < n; ++j) linear += std::abs(third(c, d, j)) * r[j];
      const double quadratic =
          0.5 * g0 * (c == 0 ? h[0] * sum_all[d] : sum_all[d] - (1.0 - h[0]) * sum_first[d]);
      const double taylor_radius = linear + quadratic + margin;
      // Intersect with the global |G_cd| ≤ g0 h_c W_d.
      const double cap = g0 * h[c] * W[d] + margin;
      const double lo = std::max(value - taylor_radius, -cap);
      const double hi = std::min(value + taylor_radius, cap);
      center(c, d) = center(d, c) = 0.5 * (lo + hi);
      radius(c, d) = radius(d, c) = 0.5 * (hi - lo);
    }
  }
}

}  // namespace ejtune
