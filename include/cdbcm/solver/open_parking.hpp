#pragma once
// Open points parked out of the sweep: a point that starts the solve open, with no impulse, and
// whose gap its current relative velocity would not half close in the step is not swept; it is
// watched instead, and released into the sweep the moment its law asks for an impulse.
//
// Why. The alert distance keeps every pair that may touch within a step in the contact problem,
// so most points of a flowing bed are open: 57 % of the points of the full-scale mill's solve, with
// or without rigid fragments (docs/performance.md, "Open points parked"). Each sweep visits them
// to find, nearly always, that they stay open.
//
// Exactness. A parked point carries R = 0. At every checked sweep (solver_parameters::check_every)
// its local problem is built from the bodies' current velocities and handed to its law: if the law
// returns a zero impulse (an open point: u_n + gap / (theta h) > 0 for Signorini), R = 0 is the
// point's solution at those velocities, exactly as a visit would have found; otherwise the point
// joins the sweep and the solve cannot stop at that check. So when the solve stops converged,
// every parked point satisfies its law with the final velocities, as a swept point does. The
// convergence measure keeps its meaning: at the checked sweeps a parked point's relative-velocity
// change since the recording sweep enters e_mean and e_max as a visit's would (the velocity norm;
// it carries no impulse, so the impulse norm sees nothing of it), and N_a counts it.
//
// The parking rule is a prediction and decides only speed: gap > 0, R = 0 (exactly, the law's own
// zero), the law returns zero at the start velocities, and gap + theta h u_n > gap / 2 (the point
// is not approaching fast enough to close half its gap in the step). On the full-scale mill under
// 1 % of the parked points are released during a solve.

#include <cstdint>
#include <span>
#include <vector>

#include "cdbcm/body/body_store.hpp"
#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/laws/local_problem.hpp"
#include "cdbcm/solver/contact_row.hpp"

namespace cdbcm::solver {

/// The sums a checked sweep measures (solver/nlgs.hpp's sweep_sums, with the same meaning).
struct parked_sums {
  double change = 0;      ///< sum of the squared relative-velocity changes ((m/s)^2)
  double max_change = 0;  ///< largest of them
};

/// The parked points of one solve and their checks. Its arrays are kept from solve to solve: no
/// allocation once they have grown. Body is the velocity record the solve sweeps (a
/// body::body_velocity, or one derived from it such as the parallel sweep's line_velocity).
class open_parking {
 public:
  /// Splits `active` into the points to sweep (appended to `swept`, in the order of `active`) and
  /// the points to park (the file comment's rule).
  template <laws::ContactLaw Law, class Body>
  void split(std::span<const contact_row> rows, std::span<const typename Law::point_state> states,
             std::span<const std::uint32_t> active, std::span<const Body> bodies, const Law& law,
             double theta_h, double time_step, std::vector<std::uint32_t>& swept) {
    parked_.clear();
    for (const std::uint32_t a : active) {
      const contact_row& c = rows[a];
      if (parkable(c, states[a], bodies, law, theta_h, time_step))
        parked_.push_back(a);
      else
        swept.push_back(a);
    }
  }

  /// Points parked now.
  std::size_t parked() const { return parked_.size(); }
  /// Points released into the sweep during the last solve.
  std::uint32_t released() const { return released_; }
  /// Starts the count of released points.
  void reset_released() { released_ = 0; }

  /// Records each parked point's relative velocity (the sweep before a checked one, velocity norm).
  template <class Body>
  void record(std::span<const contact_row> rows, std::span<const Body> bodies,
              std::span<laws::velocity2> settled) const {
    for (const std::uint32_t a : parked_) {
      const contact_row& c = rows[a];
      settled[a] = relative_velocity(c, bodies[c.i], bodies[c.j]);
    }
  }

  /// At a checked sweep: adds each parked point's velocity change since record() to the returned
  /// sums (if `by_velocity`), and moves every parked point whose law now asks for an impulse to the
  /// end of `swept`, in parking order. Returns the sums; `released_now` is set if any point moved.
  template <laws::ContactLaw Law, class Body>
  parked_sums check(std::span<const contact_row> rows, std::span<const typename Law::point_state> states,
                    std::span<const Body> bodies, const Law& law, double theta_h, double time_step,
                    bool by_velocity, std::span<const laws::velocity2> settled,
                    std::vector<std::uint32_t>& swept, bool& released_now) {
    parked_sums sums;
    released_now = false;
    std::size_t kept = 0;
    for (std::size_t k = 0; k < parked_.size(); ++k) {
      const std::uint32_t a = parked_[k];
      const contact_row& c = rows[a];
      const laws::velocity2 u = relative_velocity(c, bodies[c.i], bodies[c.j]);
      if (by_velocity) {
        const laws::velocity2 last = settled[a];
        const double du2 = (u.t - last.t) * (u.t - last.t) + (u.n - last.n) * (u.n - last.n);
        sums.change += du2;
        sums.max_change = du2 > sums.max_change ? du2 : sums.max_change;
      }
      if (zero_impulse(c, u, states[a], law, theta_h, time_step)) {
        parked_[kept++] = a;
      } else {
        swept.push_back(a);
        released_now = true;
        ++released_;
      }
    }
    parked_.resize(kept);
    return sums;
  }

 private:
  template <class Law>
  static bool zero_impulse(const contact_row& c, const laws::velocity2& u,
                           const typename Law::point_state& state, const Law& law, double theta_h,
                           double time_step) {
    // R = 0 here, so b = u: the law's solution with the other points' impulses as they are.
    const laws::local_solution s = law.solve_local(local_problem_of(c, u, theta_h, time_step), state);
    return s.r.t == 0 && s.r.n == 0;
  }

  template <class Law, class Body>
  static bool parkable(const contact_row& c, const typename Law::point_state& state,
                       std::span<const Body> bodies, const Law& law, double theta_h, double time_step) {
    if (!(c.gap > 0) || c.r_t != 0 || c.r_n != 0) return false;
    const laws::velocity2 u = relative_velocity(c, bodies[c.i], bodies[c.j]);
    if (!(c.gap + theta_h * u.n > 0.5 * c.gap)) return false;
    return zero_impulse(c, u, state, law, theta_h, time_step);
  }

  std::vector<std::uint32_t> parked_;
  std::uint32_t released_ = 0;
};

}  // namespace cdbcm::solver
