#pragma once
// A step's body-level contact problem written out as an assembled Delassus problem
//     u' = W r + q,   W = H M^-1 H^T,   q = H v_free + c,
// with, for every active point, (r, u') satisfying Signorini + Coulomb (physics.md 4.1): the form
// of the recorded FC2D problems (solver/delassus.hpp, io/fc2d_writer.hpp), so that a mill step can
// be solved again by cdbcm-fc2d, by another solver (Siconos' fc2d_driver) or by a prototype, from
// the same numbers.
//
// The body-level sweep never forms W: it keeps the bodies' velocities (solver/nlgs.hpp). Here
//  - v_free is the bodies' velocity without any contact impulse: the warm-started velocities the
//    solver starts from, less M^-1 H^T r for the warm-start impulses r of the active points;
//  - c is the law's own velocity offset (laws/local_branch.hpp: restitution E u-, or g_m / h of a
//    predictive positive gap), so that the complementarity acts on u' = u+ + c exactly as the
//    local solve does;
//  - W_ab = sum over the movable bodies k the two points share of G_a,k M_k^-1 G_b,k^T, with G the
//    point's rows of H^T on k (t: (-n_y, n_x, r x t), n: (n_x, n_y, r x n), negated on the
//    antagonist). Walls and kinematic drums (zero inverse mass and inertia) add nothing.
// The contacts are the active points in the order of `active`; the warm start comes with them.

#include <concepts>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "cdbcm/body/body_store.hpp"
#include "cdbcm/error.hpp"
#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/laws/local_branch.hpp"
#include "cdbcm/solver/contact_row.hpp"
#include "cdbcm/solver/delassus.hpp"

namespace cdbcm::solver {

/// A step's contact problem (file comment) with the impulses the step's solve starts from.
struct step_problem {
  delassus_problem problem;           ///< W, q (m/s per N s/m, m/s) and mu per active point
  std::vector<laws::impulse2> start;  ///< the warm start of each contact (N s/m)
  std::vector<std::uint32_t> row;     ///< the contact row each contact comes from
};

namespace detail {
/// Whether a point state gives a Coulomb coefficient: its own mu, none (frictionless), or, for a
/// cohesive law's state (bonded, friction), the coefficient of the friction law that takes over.
template <class S>
consteval bool has_coulomb_mu() {
  if constexpr (requires(const S& s) {
                  { s.mu } -> std::convertible_to<double>;
                })
    return true;
  else if constexpr (requires(const S& s) {
                       { s.bonded } -> std::convertible_to<bool>;
                       s.friction;
                     })
    return has_coulomb_mu<decltype(S::friction)>();
  else
    return std::is_empty_v<S>;
}

/// The Coulomb coefficient of point `index` (has_coulomb_mu). An intact bonded point has none: a
/// step with bonds in its sweep is not a Coulomb problem, and is refused, naming the point.
template <class S>
double coulomb_mu(const S& s, std::size_t index) {
  if constexpr (requires { s.mu; })
    return s.mu;
  else if constexpr (requires { s.bonded; }) {
    if (s.bonded)
      throw input_error("step_problem contact " + std::to_string(index),
                        "is an intact bonded point: a step with bonds in its sweep is not a Coulomb (FC2D) "
                        "problem");
    return coulomb_mu(s.friction, index);
  } else
    return 0.0;
}
}  // namespace detail

/// Whether a law's problem can be written as a Coulomb problem: a law with linear branches (for
/// the offset c) whose point state gives a Coulomb coefficient (detail::has_coulomb_mu).
template <class Law>
concept CoulombExportable = laws::ContactLaw<Law> && laws::HasLinearBranch<Law> &&
    detail::has_coulomb_mu<typename Law::point_state>();

namespace detail {
/// A point's two rows of H^T on one body, signed for its side: (t, n) x (vx, vy, omega).
struct point_incidence {
  std::uint32_t contact = 0;
  double g[2][3] = {};
};
}  // namespace detail

/// Assembles the problem of the points `active` of `rows` (file comment). `bodies` are the
/// warm-started velocities the solve starts from; nothing is modified. Throws input_error naming
/// the contact if one is an intact bonded point (detail::coulomb_mu).
template <CoulombExportable Law>
step_problem assemble_step_problem(std::span<const contact_row> rows,
                                   std::span<const typename Law::point_state> states,
                                   std::span<const std::uint32_t> active,
                                   std::span<const body::body_velocity> bodies, const Law& law,
                                   double theta_h, double time_step) {
  step_problem out;
  const std::size_t n = active.size();
  std::vector<body::body_velocity> free(bodies.begin(), bodies.end());
  for (const std::uint32_t a : active) {
    const contact_row& c = rows[a];
    apply_impulse(c, free[c.i], free[c.j], -c.r_t, -c.r_n);
  }
  // The incidences of the movable bodies, grouped by body (counting sort).
  const auto movable = [&](body::body_index b) { return body::is_movable(bodies[b]); };
  std::vector<std::uint32_t> start(bodies.size() + 1, 0);
  for (const std::uint32_t a : active) {
    if (movable(rows[a].i)) ++start[rows[a].i + 1];
    if (movable(rows[a].j) && rows[a].j != rows[a].i) ++start[rows[a].j + 1];
  }
  for (std::size_t b = 0; b < bodies.size(); ++b) start[b + 1] += start[b];
  std::vector<detail::point_incidence> incidence(start.back());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);

  out.problem.q.resize(n);
  out.problem.mu.resize(n);
  out.start.resize(n);
  out.row.assign(active.begin(), active.end());
  for (std::uint32_t k = 0; k < n; ++k) {
    const contact_row& c = rows[active[k]];
    const typename Law::point_state& s = states[active[k]];
    const laws::local_problem p =
        local_problem_of(c, relative_velocity(c, free[c.i], free[c.j]), theta_h, time_step);
    const laws::velocity2 offset = law.branch(p, s, laws::contact_status::open).offset;
    // The local problem's b is the velocity without this point's impulse; at v_free every impulse
    // is out, so b + W_aa r_a is the free relative velocity itself.
    out.problem.q[k] = {p.b_t + c.w_tt * c.r_t + c.w_tn * c.r_n + offset.t,
                        p.b_n + c.w_tn * c.r_t + c.w_nn * c.r_n + offset.n};
    out.problem.mu[k] = detail::coulomb_mu(s, k);
    out.start[k] = {c.r_t, c.r_n};
    const auto add = [&](body::body_index b, double sign, double rt, double rn) {
      detail::point_incidence& e = incidence[fill[b]++];
      e.contact = k;
      e.g[0][0] = -sign * c.ny, e.g[0][1] = sign * c.nx, e.g[0][2] = sign * rt;
      e.g[1][0] = sign * c.nx, e.g[1][1] = sign * c.ny, e.g[1][2] = sign * rn;
    };
    if (movable(c.i)) add(c.i, 1.0, c.rti, c.rni);
    if (movable(c.j) && c.j != c.i) add(c.j, -1.0, c.rtj, c.rnj);
  }
  std::vector<block_entry> entries;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const double m[3] = {bodies[b].inv_mass, bodies[b].inv_mass, bodies[b].inv_inertia};
    for (std::uint32_t x = start[b]; x < start[b + 1]; ++x)
      for (std::uint32_t y = start[b]; y < start[b + 1]; ++y) {
        const auto& ga = incidence[x].g;
        const auto& gb = incidence[y].g;
        double w[2][2];
        for (int r = 0; r < 2; ++r)
          for (int s = 0; s < 2; ++s)
            w[r][s] = ga[r][0] * m[0] * gb[s][0] + ga[r][1] * m[1] * gb[s][1] + ga[r][2] * m[2] * gb[s][2];
        entries.push_back({incidence[x].contact, incidence[y].contact, {w[0][0], w[0][1], w[1][0], w[1][1]}});
      }
  }
  out.problem.W = delassus_matrix::from_entries(n, std::move(entries));
  return out;
}

}  // namespace cdbcm::solver
