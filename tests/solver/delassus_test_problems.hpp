#pragma once
// Test problems with a known solution, shared by the solver tests.

#include <cstdint>
#include <vector>

#include "cdbcm/random.hpp"
#include "cdbcm/solver/delassus.hpp"

namespace cdbcm::test {

using laws::impulse2;
using laws::velocity2;
using solver::delassus_matrix;
using solver::delassus_problem;

// A random coupled problem whose solution r* is chosen first: each contact is open (r = 0,
// u_n > 0), sticking (r inside the cone, u = 0) or sliding (|r_t| = mu r_n, u_n = 0, r_t
// opposing u_t); then q = u* - W r*. The natural-map error of r* is zero in exact arithmetic.
struct constructed {
  delassus_problem p;
  std::vector<impulse2> r;
};

inline constructed construct(cdbcm::rng& g, std::size_t nc, double mu_max) {
  const std::size_t n = 2 * nc;
  std::vector<double> a(n * n), w(n * n, 0.0);
  for (auto& x : a) x = g.uniform(-1, 1);
  for (std::size_t i = 0; i < n; ++i)  // W = A A^T / n + I / 2: symmetric positive definite
    for (std::size_t j = 0; j < n; ++j) {
      double s = i == j ? 0.5 : 0.0;
      for (std::size_t k = 0; k < n; ++k) s += a[i * n + k] * a[j * n + k] / static_cast<double>(n);
      w[i * n + j] = s;
    }
  constructed out;
  std::vector<cdbcm::solver::block_entry> e;
  for (std::uint32_t c = 0; c < nc; ++c)
    for (std::uint32_t d = 0; d < nc; ++d)  // (t, n) order: index 2c is t, 2c + 1 is n
      e.push_back({c,
                   d,
                   {w[2 * c * n + 2 * d], w[2 * c * n + 2 * d + 1], w[(2 * c + 1) * n + 2 * d],
                    w[(2 * c + 1) * n + 2 * d + 1]}});
  out.p.W = delassus_matrix::from_entries(nc, e);
  std::vector<velocity2> u(nc);
  out.r.resize(nc);
  out.p.mu.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    const double mu = g.uniform(0, mu_max);
    out.p.mu[c] = mu;
    switch (g.below(3)) {
      case 0:
        u[c] = {g.uniform(-1, 1), g.uniform(0.1, 1)};
        break;   // open
      case 1: {  // stick
        const double rn = g.uniform(0.1, 1);
        out.r[c] = {g.uniform(-0.9, 0.9) * mu * rn, rn};
        break;
      }
      default: {  // slide
        const double rn = g.uniform(0.1, 1), s = g.below(2) ? 1.0 : -1.0;
        out.r[c] = {-s * mu * rn, rn};
        u[c] = {s * g.uniform(0.1, 1), 0};
      }
    }
  }
  out.p.q.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    velocity2 wr{0, 0};
    for (std::size_t d = 0; d < nc; ++d) {
      const auto v = out.p.W.block(c, d).apply(out.r[d]);
      wr.t += v.t, wr.n += v.n;
    }
    out.p.q[c] = {u[c].t - wr.t, u[c].n - wr.n};
  }
  return out;
}

}  // namespace cdbcm::test
