#pragma once
// Optional requirement (9) of ContactLaw: whether two points obey the same local law, so that the
// points of one straight side between two rigid bodies may be solved as the side's two extreme
// points (solver/side_merge.hpp).
//
// law.same_local_law(a, b) -> bool promises: for every local problem p, solve_local(p, a) and
// solve_local(p, b) agree, the solution depends on p only through W, b + c with c affine in
// (gap, restitution_shift) on each side of gap = 0, and the admissible impulses form a convex
// cone (a sum of admissible impulses is admissible). A frictional Signorini-Coulomb point with
// coefficient mu qualifies; an intact cohesive point does not (its thresholds are per point).

#include <concepts>

namespace cdbcm::laws {

/// Optional requirement (9) of ContactLaw (see the file comment).
template <class L>
concept HasMergeablePoints = requires(const L& law, const typename L::point_state& s) {
  { law.same_local_law(s, s) } -> std::same_as<bool>;
};

}  // namespace cdbcm::laws
