// Compile-time contract of the policy families: every shipped model satisfies its concept, and
// types that miss one numbered requirement do not. Nearly all of it is static_assert; the doctest
// cases exist so the binary registers with CTest and so the runtime-visible parts (names) agree.
#include <doctest/doctest.h>

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "cdbcm/cdbcm.hpp"

namespace {

using cdbcm::SimulatorConfig;
using cdbcm::laws::ContactLaw;
using cdbcm::laws::HasPointStateFactory;
using cdbcm::laws::local_problem;
using cdbcm::laws::local_solution;
using cdbcm::laws::pair_kind;
using cdbcm::laws::velocity2;
using cdbcm::restitution::RestitutionRule;
using cdbcm::solver::sweep::SweepOrder;
using cdbcm::tessellation::TessellationGenerator;

// --- shipped models ------------------------------------------------------------------------------
static_assert(ContactLaw<cdbcm::laws::signorini_coulomb>);
static_assert(ContactLaw<cdbcm::laws::frictionless>);
// signorini_coulomb seeds wall points with their own friction coefficient; frictionless has no
// per-point memory, so it relies on value-initialisation.
static_assert(HasPointStateFactory<cdbcm::laws::signorini_coulomb>);
static_assert(!HasPointStateFactory<cdbcm::laws::frictionless>);
// bonded_cell wraps the law that takes over once a bond breaks; it is a contact law itself for any
// frictional law it wraps.
static_assert(ContactLaw<cdbcm::laws::bonded_cell<>>);
static_assert(ContactLaw<cdbcm::laws::bonded_cell<cdbcm::laws::frictionless>>);
// Only a law that keeps bonds may be given bonded points.
static_assert(cdbcm::laws::BondingLaw<cdbcm::laws::bonded_cell<>>);
static_assert(!cdbcm::laws::BondingLaw<cdbcm::laws::signorini_coulomb>);
static_assert(!cdbcm::laws::BondingLaw<cdbcm::laws::frictionless>);

static_assert(RestitutionRule<cdbcm::restitution::weighted_mean>);
static_assert(RestitutionRule<cdbcm::restitution::none>);

static_assert(SweepOrder<cdbcm::solver::sweep::forward>);
static_assert(SweepOrder<cdbcm::solver::sweep::alternating>);
static_assert(SweepOrder<cdbcm::solver::sweep::shuffled>);
// The parallel policy is a sweep order too (the serial fallback of arrange()), and the serial ones
// are not parallel ones: nlgs_solve keeps their loop.
static_assert(SweepOrder<cdbcm::solver::sweep::partitioned>);
static_assert(cdbcm::solver::sweep::ParallelSweepOrder<cdbcm::solver::sweep::partitioned>);
static_assert(!cdbcm::solver::sweep::ParallelSweepOrder<cdbcm::solver::sweep::shuffled>);
static_assert(!cdbcm::solver::sweep::ParallelSweepOrder<cdbcm::solver::sweep::forward>);

static_assert(SimulatorConfig<cdbcm::default_config>);

// The experiment pattern of config.hpp: derive from default_config and replace one type.
struct alternating_config : cdbcm::default_config {
  using sweep_order = cdbcm::solver::sweep::alternating;
};
struct frictionless_config : cdbcm::default_config {
  using contact_law = cdbcm::laws::frictionless;
  using restitution = cdbcm::restitution::none;
};
static_assert(SimulatorConfig<alternating_config>);
static_assert(SimulatorConfig<frictionless_config>);
struct bonded_config : cdbcm::default_config {
  using contact_law = cdbcm::laws::bonded_cell<>;
};
static_assert(SimulatorConfig<bonded_config>);

// --- a reference model of each family, then one requirement broken at a time --------------------
// Each non-model below differs from its reference model in exactly one place, so that a failure of
// the reference assert shows the test itself is wrong rather than the concept.

struct law_ok {
  static constexpr std::string_view name = "law_ok";
  struct point_state {};
  bool is_active(const local_problem&, const point_state&) const { return true; }
  local_solution solve_local(const local_problem&, const point_state&) const { return {}; }
  void validate() const {}
};
static_assert(ContactLaw<law_ok>);

struct law_without_name {  // (2)
  struct point_state {};
  bool is_active(const local_problem&, const point_state&) const { return true; }
  local_solution solve_local(const local_problem&, const point_state&) const { return {}; }
  void validate() const {}
};
static_assert(!ContactLaw<law_without_name>);

struct law_without_point_state {  // (3)
  static constexpr std::string_view name = "law_without_point_state";
  bool is_active(const local_problem&, int) const { return true; }
  local_solution solve_local(const local_problem&, int) const { return {}; }
  void validate() const {}
};
static_assert(!ContactLaw<law_without_point_state>);

struct law_with_owning_state {  // (3): the simulator copies point states bytewise
  static constexpr std::string_view name = "law_with_owning_state";
  struct point_state {
    std::vector<double> history;
  };
  bool is_active(const local_problem&, const point_state&) const { return true; }
  local_solution solve_local(const local_problem&, const point_state&) const { return {}; }
  void validate() const {}
};
static_assert(!ContactLaw<law_with_owning_state>);

struct law_with_int_activity {  // (4): must be exactly bool
  static constexpr std::string_view name = "law_with_int_activity";
  struct point_state {};
  int is_active(const local_problem&, const point_state&) const { return 1; }
  local_solution solve_local(const local_problem&, const point_state&) const { return {}; }
  void validate() const {}
};
static_assert(!ContactLaw<law_with_int_activity>);

struct law_returning_impulse {  // (5): returns the impulse alone, without the status
  static constexpr std::string_view name = "law_returning_impulse";
  struct point_state {};
  bool is_active(const local_problem&, const point_state&) const { return true; }
  cdbcm::laws::impulse2 solve_local(const local_problem&, const point_state&) const { return {}; }
  void validate() const {}
};
static_assert(!ContactLaw<law_returning_impulse>);

struct law_with_mutating_solve {  // (5): called through a const law
  static constexpr std::string_view name = "law_with_mutating_solve";
  struct point_state {};
  bool is_active(const local_problem&, const point_state&) const { return true; }
  local_solution solve_local(const local_problem&, const point_state&) { return {}; }
  void validate() const {}
};
static_assert(!ContactLaw<law_with_mutating_solve>);

struct law_without_validate {  // (6)
  static constexpr std::string_view name = "law_without_validate";
  struct point_state {};
  bool is_active(const local_problem&, const point_state&) const { return true; }
  local_solution solve_local(const local_problem&, const point_state&) const { return {}; }
};
static_assert(!ContactLaw<law_without_validate>);

struct law_without_default_constructor {  // (1)
  [[maybe_unused]] static constexpr std::string_view name =
      "law_without_default_constructor";  // never read: (1) fails first
  struct point_state {};
  explicit law_without_default_constructor(double m) : mu(m) {}
  bool is_active(const local_problem&, const point_state&) const { return true; }
  local_solution solve_local(const local_problem&, const point_state&) const { return {}; }
  void validate() const {}
  double mu;
};
static_assert(!ContactLaw<law_without_default_constructor>);

struct law_with_wrong_factory : law_ok {  // (7): the factory must return point_state itself
  int make_point_state(pair_kind) const { return 0; }
};
static_assert(ContactLaw<law_with_wrong_factory>);
static_assert(!HasPointStateFactory<law_with_wrong_factory>);
static_assert(!HasPointStateFactory<law_ok>);

struct rule_ok {
  static constexpr std::string_view name = "rule_ok";
  velocity2 shift(const velocity2&) const { return {0, 0}; }
  void validate() const {}
};
static_assert(RestitutionRule<rule_ok>);

struct rule_without_name {  // (2)
  velocity2 shift(const velocity2&) const { return {0, 0}; }
  void validate() const {}
};
static_assert(!RestitutionRule<rule_without_name>);

struct rule_shifting_a_scalar {  // (3): takes the normal velocity only
  static constexpr std::string_view name = "rule_shifting_a_scalar";
  velocity2 shift(double) const { return {0, 0}; }
  void validate() const {}
};
static_assert(!RestitutionRule<rule_shifting_a_scalar>);

struct rule_returning_a_scalar {  // (3)
  static constexpr std::string_view name = "rule_returning_a_scalar";
  double shift(const velocity2&) const { return 0; }
  void validate() const {}
};
static_assert(!RestitutionRule<rule_returning_a_scalar>);

struct rule_without_validate {  // (4)
  static constexpr std::string_view name = "rule_without_validate";
  velocity2 shift(const velocity2&) const { return {0, 0}; }
};
static_assert(!RestitutionRule<rule_without_validate>);

struct sweep_ok {
  static constexpr std::string_view name = "sweep_ok";
  void begin_step(std::uint64_t) {}
  void arrange(std::span<std::uint32_t>, int) {}
};
static_assert(SweepOrder<sweep_ok>);

struct sweep_without_name {  // (2)
  void begin_step(std::uint64_t) {}
  void arrange(std::span<std::uint32_t>, int) {}
};
static_assert(!SweepOrder<sweep_without_name>);

struct sweep_without_begin_step {  // (3)
  static constexpr std::string_view name = "sweep_without_begin_step";
  void arrange(std::span<std::uint32_t>, int) {}
};
static_assert(!SweepOrder<sweep_without_begin_step>);

struct sweep_without_arrange {  // (4)
  static constexpr std::string_view name = "sweep_without_arrange";
  void begin_step(std::uint64_t) {}
};
static_assert(!SweepOrder<sweep_without_arrange>);

struct sweep_arranging_a_vector {  // (4): would have to allocate, and cannot take a span
  static constexpr std::string_view name = "sweep_arranging_a_vector";
  void begin_step(std::uint64_t) {}
  void arrange(std::vector<std::uint32_t>&, int) {}
};
static_assert(!SweepOrder<sweep_arranging_a_vector>);

struct sweep_not_copyable {  // (1)
  [[maybe_unused]] static constexpr std::string_view name =
      "sweep_not_copyable";  // never read: (1) fails first
  sweep_not_copyable() = default;
  sweep_not_copyable(const sweep_not_copyable&) = delete;
  sweep_not_copyable& operator=(const sweep_not_copyable&) = delete;
  void begin_step(std::uint64_t) {}
  void arrange(std::span<std::uint32_t>, int) {}
};
static_assert(!SweepOrder<sweep_not_copyable>);

// ParallelSweepOrder (sweep/parallel_concepts.hpp): a reference model, then (5)-(8) broken.
using cdbcm::solver::contact_row;
using cdbcm::solver::sweep::ParallelSweepOrder;
using row_span = std::span<const contact_row>;
using index_span = std::span<const std::uint32_t>;
using body_span = std::span<const cdbcm::body::body_velocity>;
struct parallel_ok : sweep_ok {
  void partition(row_span, index_span, body_span) {}
  std::uint32_t parts() const { return 1; }
  index_span part(std::uint32_t, int) { return {}; }
  index_span boundary(int) { return {}; }
};
static_assert(ParallelSweepOrder<parallel_ok>);
struct parallel_without_partition : sweep_ok {  // (5)
  std::uint32_t parts() const { return 1; }
  index_span part(std::uint32_t, int) { return {}; }
  index_span boundary(int) { return {}; }
};
static_assert(!ParallelSweepOrder<parallel_without_partition>);
struct parallel_parts_not_const : sweep_ok {  // (6): queried through a const policy
  void partition(row_span, index_span, body_span) {}
  std::uint32_t parts() { return 1; }
  index_span part(std::uint32_t, int) { return {}; }
  index_span boundary(int) { return {}; }
};
static_assert(!ParallelSweepOrder<parallel_parts_not_const>);
struct parallel_part_by_value : sweep_ok {  // (7): must hand out a view of its indices
  void partition(row_span, index_span, body_span) {}
  std::uint32_t parts() const { return 1; }
  std::vector<double> part(std::uint32_t, int) { return {}; }
  index_span boundary(int) { return {}; }
};
static_assert(!ParallelSweepOrder<parallel_part_by_value>);
struct parallel_without_boundary : sweep_ok {  // (8)
  void partition(row_span, index_span, body_span) {}
  std::uint32_t parts() const { return 1; }
  index_span part(std::uint32_t, int) { return {}; }
};
static_assert(!ParallelSweepOrder<parallel_without_boundary>);
struct parallel_not_a_sweep_order {  // (1)-(4): a refinement, not a separate family
  void partition(row_span, index_span, body_span) {}
  std::uint32_t parts() const { return 1; }
  index_span part(std::uint32_t, int) { return {}; }
  index_span boundary(int) { return {}; }
};
static_assert(!ParallelSweepOrder<parallel_not_a_sweep_order>);

static_assert(TessellationGenerator<cdbcm::tessellation::voronoi>);
static_assert(TessellationGenerator<cdbcm::tessellation::lattice>);

// Local models of the tessellation family, one requirement broken at a time.
struct tessellation_ok {
  static constexpr std::string_view name = "tessellation_ok";
  std::vector<cdbcm::geometry::convex_polygon> tessellate(const cdbcm::geometry::convex_polygon& parent,
                                                          std::uint64_t) const {
    return {parent};
  }
  void validate() const {}
};
static_assert(TessellationGenerator<tessellation_ok>);

struct tessellation_without_name {  // (2)
  std::vector<cdbcm::geometry::convex_polygon> tessellate(const cdbcm::geometry::convex_polygon& parent,
                                                          std::uint64_t) const {
    return {parent};
  }
  void validate() const {}
};
static_assert(!TessellationGenerator<tessellation_without_name>);

struct tessellation_without_seed {  // (3): reproducibility needs the seed
  static constexpr std::string_view name = "tessellation_without_seed";
  std::vector<cdbcm::geometry::convex_polygon> tessellate(
      const cdbcm::geometry::convex_polygon& parent) const {
    return {parent};
  }
  void validate() const {}
};
static_assert(!TessellationGenerator<tessellation_without_seed>);

// --- configs -------------------------------------------------------------------------------------
struct config_ok {
  using contact_law = law_ok;
  using restitution = rule_ok;
  using sweep_order = sweep_ok;
};
static_assert(SimulatorConfig<config_ok>);

struct config_without_sweep_order {
  using contact_law = law_ok;
  using restitution = rule_ok;
};
static_assert(!SimulatorConfig<config_without_sweep_order>);

struct config_without_contact_law {
  using restitution = rule_ok;
  using sweep_order = sweep_ok;
};
static_assert(!SimulatorConfig<config_without_contact_law>);

struct config_without_restitution {
  using contact_law = law_ok;
  using sweep_order = sweep_ok;
};
static_assert(!SimulatorConfig<config_without_restitution>);

// A member may be present and still be the wrong kind of policy.
struct config_with_swapped_policies : cdbcm::default_config {
  using restitution = cdbcm::solver::sweep::forward;
};
static_assert(!SimulatorConfig<config_with_swapped_policies>);

struct config_with_bad_law : cdbcm::default_config {
  using contact_law = law_returning_impulse;
};
static_assert(!SimulatorConfig<config_with_bad_law>);

struct config_with_bad_sweep : cdbcm::default_config {
  using sweep_order = sweep_without_arrange;
};
static_assert(!SimulatorConfig<config_with_bad_sweep>);

// simulation<> is constrained, not merely asserted inside: a bad config is rejected at the point of
// naming the type, which is what lets a user test a config with a requires-expression.
template <class C>
concept SimulationAccepts = requires {
  typename cdbcm::simulation<C>;
};
static_assert(SimulationAccepts<cdbcm::default_config>);
static_assert(SimulationAccepts<alternating_config>);
static_assert(SimulationAccepts<config_ok>);
static_assert(!SimulationAccepts<config_without_sweep_order>);
static_assert(!SimulationAccepts<config_with_bad_law>);

static_assert(std::is_same_v<cdbcm::simulation<>::config, cdbcm::default_config>);
static_assert(
    std::is_same_v<cdbcm::simulation<alternating_config>::sweep_type, cdbcm::solver::sweep::alternating>);
static_assert(
    std::is_same_v<cdbcm::simulation<alternating_config>::law_type, cdbcm::laws::signorini_coulomb>);

}  // namespace

TEST_SUITE("static/concepts") {
  TEST_CASE("shipped policy names are distinct within each family") {
    // Names label manifests and benchmark series, so two models of one family must not share one.
    CHECK(cdbcm::laws::signorini_coulomb::name != cdbcm::laws::frictionless::name);
    CHECK(cdbcm::restitution::weighted_mean::name != cdbcm::restitution::none::name);
    CHECK(cdbcm::solver::sweep::forward::name != cdbcm::solver::sweep::alternating::name);
    CHECK(cdbcm::solver::sweep::forward::name != cdbcm::solver::sweep::shuffled::name);
    CHECK(cdbcm::solver::sweep::alternating::name != cdbcm::solver::sweep::shuffled::name);
    CHECK(cdbcm::solver::sweep::partitioned::name != cdbcm::solver::sweep::shuffled::name);
    CHECK(cdbcm::solver::sweep::partitioned::name != cdbcm::solver::sweep::forward::name);
    CHECK(cdbcm::tessellation::voronoi::name != cdbcm::tessellation::lattice::name);
  }

  TEST_CASE("a config derived from default_config builds a simulation with its swapped policy") {
    const cdbcm::simulation<alternating_config> sim;
    CHECK(sim.step_count() == 0);
    CHECK(decltype(sim)::sweep_type::name == std::string_view{"alternating"});
    CHECK(decltype(sim)::law_type::name == cdbcm::default_config::contact_law::name);
  }
}
