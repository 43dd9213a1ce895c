// Side by side with Box2D 2.4.1 (issue "Performance"): the paper's drum (radius 0.075 m, 50 rpm)
// with 750 regular pentagons of 2-3 mm and 25 16-gon balls of 15 mm, mu = 0.4 everywhere, no
// restitution, built in both engines from the same state. Built only when CMake finds Box2D
// (benchmarks/CMakeLists.txt; Debian/Ubuntu package libbox2d-dev).
//
// Common start: scenarios::fill_drum (drum.bench.cpp's spec) in a rigid simulation<> at
// drum_flow_parameters() but h = 1e-4 s (at most 50 sweeps), settled 0.3 s with the drum at rest;
// for the turning cases then 0.2 s at 50 rpm (a flowing bed). That state (positions, angles,
// velocities) is copied into a fresh cdbcm simulation at the measured time step and into a Box2D
// world, the two engines run the same warm-up steps, then the same number of measured steps
// (fixed iterations: one benchmark iteration is one time step, time from the engine's step call).
//
// Cases. BM_compare_drum_50rpm (h = 1e-4 s, drum.bench.cpp's numerics, 20 warm-up + 200 measured
// steps): cdbcm with tolerance 1e-4 and at most 1000 shuffled sweeps (the default config), the
// same with forward sweeps, and with at most 8 sweeps; Box2D at 1 unit = 1 mm with 8 velocity /
// 3 position iterations (its testbed's defaults) and 100 / 10, and at 1 unit = 1 cm with 8 / 3.
// BM_compare_drum_at_rest: the settled bed, drum at rest, cdbcm default and Box2D 8 / 3.
// BM_compare_cells_at_rest: the cells scene below, 3 warm-up + 40 measured steps, cdbcm's
// cell-level solve (at most 200 sweeps, the cap it was first measured with), cdbcm with rigid
// fragments (every intact pentagon one rigid body, its bonds checked exactly; tolerance 1e-4, at
// most 1000 sweeps) and Box2D 8 / 3; BM_compare_cells_at_rest_long: rigid fragments and Box2D for
// 1000 steps (0.05 s; the cell-level solve would need hours for as many).
//
// Box2D scene. Units: 1 Box2D length unit = 1 mm (units_per_metre = 1000; a case at 1 unit =
// 1 cm is run too): Box2D's tolerances are absolute lengths tuned for MKS bodies of 0.1-10 units
// (b2_linearSlop 0.005, polygon skin b2_polygonRadius 0.01, vertex welding 0.0025 units); at 1 mm
// they are 5 um, 10 um and 2.5 um, below 1 % of a pentagon, and the pentagons are 2-3 units, the
// balls 15, the drum 150 across (a kinematic chain). Time stays in seconds; gravity is
// 9.81 * units_per_metre units/s^2, velocities are scaled by units_per_metre, densities by
// 1 / units_per_metre^2 so that the masses (kg per metre of thickness) are cdbcm's. Every fixture
// has friction 0.4 (Box2D mixes sqrt(mu_a mu_b) = 0.4) and restitution 0. A 16-gon cannot be one
// b2PolygonShape (at most b2_maxPolygonVertices = 8 vertices): each ball is the exact 16-gon as
// three convex fixtures on one body (vertices 0-7, 0 and 7-13, 0 and 13-15), and any polygon of
// more than 8 vertices is fanned the same way. The drum is a kinematic body turning at the
// drum's omega carrying a b2ChainShape loop of 720 vertices on the 75 mm circle, clockwise (a
// chain collides on the right of its segments; the chords are at most 0.7 um inside the circle). Sleeping and
// continuous collision are off (no body moves more than 1/50 of a pentagon per step); warm starting on
// (default).
//
// Cells scene: each pentagon of the settled bed is cut by voronoi{d_cell = 0.5 mm, alpha = 0.5}
// (bcm/packing.bench.cpp's cells, about 10 900 of them). cdbcm: particle_set::add_particle,
// laws::bonded_cell<> (C_n = 1 MPa, beta = 1, epsilon = 1 um, mu = 0.4), one bond of two points
// per shared side, vertex-only neighbours excluded. Box2D: one body per cell, one rigid
// b2WeldJoint (stiffness 0) per cdbcm bond, anchored at the middle of the shared side, and all
// cells of one pentagon in one negative collision group (they never collide with each other,
// like cdbcm's bonded and excluded pairs). Drum at rest, h = 5e-5 s (the mill demo preset's
// step) for both.
//
// What counts as an iteration. cdbcm: one NLGS sweep visits every active point once (one local
// Coulomb or cohesive solve plus the two body updates); sweeps run until the velocity-change norm
// is below the tolerance or the cap. ns_per_contact_iteration = solve time / (active points x
// sweeps). Box2D: one velocity iteration visits every joint then every touching manifold (the
// friction of each point, then the normal impulses, the 2-point manifolds as a 2x2 block);
// ns_per_contact_iteration = b2Profile::solveVelocity / (manifold points x velocity iterations)
// (includes the joints in the cells scene). Box2D then runs up to position_iterations
// nonlinear Gauss-Seidel position passes (solvePosition, stopped early once every overlap is
// below 3 linear slops). ns_per_contact_iteration_step divides the whole step by the same
// product. The times are wall clock (manual time of the benchmark: the engine's step call; the
// stage times are the engines' own timers); the cpu_* counters use the thread's CPU time of the
// step instead, which the other processes of a shared machine do not inflate, and
// cpu_ns_per_contact_iteration scales the solver-phase figure by the step's CPU / wall ratio.
//
// Quality. max_overlap_um: largest overlap of the given polygons over the measured steps
// (cdbcm: -gap of its contact points at the step's intermediate configuration, where it
// detects; Box2D: the manifolds re-evaluated at the end of each step, -(separation + skins) so
// that it measures the cores, i.e. the polygons handed to Box2D; skin_overlap_max_um is Box2D's
// own measure, the overlap of the skins). Energy: kinetic plus gravitational energy per metre of
// thickness (J/m) at the start and the end of the measured steps; at rest a rise is energy the
// scheme creates. Cells: max_gap_um is the largest distance between two cell vertices that
// coincided when the pentagon was cut (one pair per end of each shared side), over the measured
// steps; open_pairs_1um counts the pairs farther apart than 1 um (the BCM breakage distance) at
// the end.
#include <benchmark/benchmark.h>
#include <box2d/box2d.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "cdbcm/bcm/particle_set.hpp"
#include "cdbcm/laws/bonded_cell.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/sweep/forward.hpp"
#include "cdbcm/tessellation/voronoi.hpp"
#include "cdbcm_scenarios/drum_fill.hpp"

namespace {

using cdbcm::geometry::vec2;
using steady = std::chrono::steady_clock;

struct bcm_config : cdbcm::default_config {
  using contact_law = cdbcm::laws::bonded_cell<>;
};
struct forward_config : cdbcm::default_config {  // bodies' contact order, no shuffling
  using sweep_order = cdbcm::solver::sweep::forward;
};
using rigid_simulation = cdbcm::simulation<>;
using bcm_simulation = cdbcm::simulation<bcm_config>;

constexpr double drum_omega_50rpm = 50 * 2 * std::numbers::pi / 60;  // 5.236 rad/s
constexpr double friction = 0.4;
constexpr int balls = 25;
constexpr int drum_segments = 720;
constexpr double rigid_h = 1e-4;  // drum.bench.cpp's step
constexpr double cells_h = 5e-5;  // the mill demo preset's step
constexpr double settle_h = 1e-4;
constexpr int settle_steps = 3000, shear_steps = 2000;  // 0.3 s, 0.2 s
constexpr int rigid_warm_up = 20, rigid_steps = 200;
constexpr int cells_warm_up = 3, cells_steps = 40, cells_long_steps = 1000;
const cdbcm::tessellation::voronoi cell_generator{.d_cell = 5e-4, .alpha = 0.5};

double seconds_since(steady::time_point t0) {
  return std::chrono::duration<double>(steady::now() - t0).count();
}

// CPU time of the calling thread (s): unlike the wall clock, it does not count the time the
// shared machine gives to other processes.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

cdbcm::scenarios::drum_fill_spec drum_spec() {
  cdbcm::scenarios::drum_fill_spec spec;
  spec.particles = 750;
  spec.balls = balls;
  return spec;
}

// --- the common start ------------------------------------------------------------------------

// drum_flow_parameters() at h = 1e-4 s (its 5e-4 s lets the falling charge sink up to 0.5 mm
// into itself at impact, overlaps Contact Dynamics never removes) and at most 50 sweeps.
cdbcm::simulation_parameters settle_parameters() {
  auto p = cdbcm::scenarios::drum_flow_parameters();
  p.time_step = settle_h;
  return p;
}

const rigid_simulation& settled_bed() {
  static const std::unique_ptr<rigid_simulation> sim = [] {
    auto s =
        std::make_unique<rigid_simulation>(settle_parameters(), cdbcm::laws::signorini_coulomb{friction});
    auto solver = s->parameters().solver;
    solver.max_iterations = 50;
    s->set_solver_parameters(solver);
    cdbcm::scenarios::fill_drum(*s, drum_spec());
    s->drums()[0].omega = 0;
    for (int k = 0; k < settle_steps; ++k) s->step();  // 0.3 s
    return s;
  }();
  return *sim;
}

const rigid_simulation& flowing_bed() {
  static const std::unique_ptr<rigid_simulation> sim = [] {
    auto s = std::make_unique<rigid_simulation>(settled_bed());
    s->drums()[0].omega = drum_omega_50rpm;
    for (int k = 0; k < shear_steps; ++k) s->step();  // 0.2 s at 50 rpm
    return s;
  }();
  return *sim;
}

// --- cdbcm side ------------------------------------------------------------------------------

cdbcm::simulation_parameters rigid_parameters() {  // drum.bench.cpp's numerics
  cdbcm::simulation_parameters p;
  p.time_step = rigid_h;
  p.alert_distance = 5e-5;
  p.verlet_skin = 2.5e-4;
  p.solver.tolerance = 1e-4;
  p.solver.max_iterations = 1000;
  return p;
}

// The cells scene's numerics: `cells` sweeps every cell and bonded point (at most 200 sweeps, the
// cap the cell-level case was first measured with); `rigid` solves every intact pentagon as one
// rigid body with its bonds checked exactly (solver/rigid_fragments.hpp), at the mill's converged
// defaults (tolerance 1e-4, at most 1000 sweeps).
cdbcm::simulation_parameters cells_parameters(cdbcm::solver::fragment_mode mode) {
  cdbcm::simulation_parameters p;
  p.time_step = cells_h;
  p.alert_distance = 5e-5;
  p.verlet_skin = 1.25e-4;
  p.solver.tolerance = 1e-4;
  p.solver.max_iterations = mode == cdbcm::solver::fragment_mode::rigid ? 1000 : 200;
  p.fragments.mode = mode;
  return p;
}

template <class Config = cdbcm::default_config>
std::unique_ptr<cdbcm::simulation<Config>> cdbcm_rigid_copy(const rigid_simulation& from, double omega,
                                                            int max_sweeps = 1000) {
  auto p = rigid_parameters();
  p.solver.max_iterations = max_sweeps;
  auto s = std::make_unique<cdbcm::simulation<Config>>(p, cdbcm::laws::signorini_coulomb{friction});
  s->add_drum(cdbcm::body::drum_wall{{0, 0}, drum_spec().drum_radius, omega, 0});
  const auto& b = from.bodies();
  for (cdbcm::body::body_index k = 0; k < b.size(); ++k)
    s->add_body(b.world_polygon(k), b.density(k), b.velocity(k), b.omega(k));
  return s;
}

// Two cell vertices that coincided when the parent was cut, in the frames of their cells.
struct glued_vertex {
  cdbcm::body::body_index a = 0, b = 0;
  vec2 in_a{0, 0}, in_b{0, 0};
};

struct cell_packing {
  bcm_simulation sim;
  cdbcm::bcm::particle_set particles;
  std::vector<std::int16_t> groups;  // Box2D collision group of each body (0 for the balls)
  std::vector<glued_vertex> glued;
  std::vector<std::pair<cdbcm::body::body_index, cdbcm::body::body_index>> bonds;
  std::vector<vec2> bond_anchor;  // middle of each bond's shared side (m)
  explicit cell_packing(cdbcm::solver::fragment_mode mode)
      : sim(cells_parameters(mode),
            cdbcm::laws::bonded_cell<>{.c_n = 1e6,
                                       .beta = 1.0,
                                       .epsilon = 1e-6,
                                       .mu = friction,
                                       .friction = cdbcm::laws::signorini_coulomb{friction}}) {}
};

vec2 to_world(const vec2& position, double angle, const vec2& local) {
  return position + cdbcm::geometry::rotation(angle) * local;
}

// The settled bed with every pentagon cut into bonded cells (drum at rest), before any step.
std::unique_ptr<cell_packing> make_cell_packing(
    cdbcm::solver::fragment_mode mode = cdbcm::solver::fragment_mode::cells) {
  const rigid_simulation& rigid = settled_bed();
  auto pk = std::make_unique<cell_packing>(mode);
  pk->sim.add_drum(cdbcm::body::drum_wall{{0, 0}, drum_spec().drum_radius, 0, 0});
  const auto& b = rigid.bodies();
  for (cdbcm::body::body_index k = 0; k < b.size(); ++k) {
    if (k < balls) {
      pk->sim.add_body(b.world_polygon(k), b.density(k), b.velocity(k), b.omega(k));
      pk->groups.push_back(0);
    } else {
      const auto parent = pk->particles.add_particle(pk->sim, b.world_polygon(k), b.density(k),
                                                     cell_generator, 1000 + k, b.velocity(k), b.omega(k));
      pk->groups.resize(pk->sim.bodies().size(), static_cast<std::int16_t>(-1 - static_cast<int>(parent)));
    }
  }
  const auto& cells = pk->sim.bodies();
  for (std::uint32_t k = 0; k < pk->sim.bond_count(); ++k) {
    const auto [a, c] = pk->sim.bond_bodies(k);
    pk->bonds.emplace_back(a, c);
    vec2 sum(0, 0);
    int found = 0;
    for (const vec2& va : cells.local_vertices(a))
      for (const vec2& vc : cells.local_vertices(c)) {
        const vec2 wa = to_world(cells.position(a), cells.angle(a), va);
        const vec2 wc = to_world(cells.position(c), cells.angle(c), vc);
        if ((wa - wc).norm() < 1e-9) {
          pk->glued.push_back({a, c, va, vc});
          sum += wa;
          ++found;
        }
      }
    pk->bond_anchor.push_back(found > 0 ? vec2(sum / found)
                                        : vec2(0.5 * (cells.position(a) + cells.position(c))));
  }
  return pk;
}

// Largest distance between glued vertices and the number of pairs farther apart than `open`.
template <class Pose>
std::pair<double, int> glue_gap(const std::vector<glued_vertex>& glued, Pose pose, double open) {
  double worst = 0;
  int opened = 0;
  for (const auto& g : glued) {
    const auto [xa, pa] = pose(g.a);
    const auto [xb, pb] = pose(g.b);
    const double d = (to_world(xa, pa, g.in_a) - to_world(xb, pb, g.in_b)).norm();
    worst = std::max(worst, d);
    opened += d > open;
  }
  return {worst, opened};
}

// --- Box2D side ------------------------------------------------------------------------------

// Fans a convex polygon of n vertices into convex pieces of at most b2_maxPolygonVertices.
std::vector<std::vector<std::size_t>> convex_pieces(std::size_t n) {
  std::vector<std::size_t> rest(n);
  for (std::size_t k = 0; k < n; ++k) rest[k] = k;
  std::vector<std::vector<std::size_t>> pieces;
  const auto cap = static_cast<std::size_t>(b2_maxPolygonVertices);
  while (rest.size() > cap) {
    pieces.emplace_back(rest.begin(), rest.begin() + cap);
    std::vector<std::size_t> next{rest.front()};
    next.insert(next.end(), rest.begin() + cap - 1, rest.end());
    rest = std::move(next);
  }
  pieces.push_back(std::move(rest));
  return pieces;
}

struct box2d_scene {
  double units = 1000;  // Box2D length units per metre
  std::unique_ptr<b2World> world;
  std::vector<b2Body*> bodies;  // cdbcm's order
  int split_bodies = 0;         // bodies of more than 8 vertices (several fixtures)
  int fixtures = 0;
  int welded_vertices = 0;  // vertices merged by b2PolygonShape::Set (closer than b2_linearSlop / 2)
  int joints = 0;
};

box2d_scene make_box2d(const cdbcm::body::body_store& b, double drum_omega, double units,
                       const std::vector<std::int16_t>& groups = {}) {
  box2d_scene s;
  s.units = units;
  s.world = std::make_unique<b2World>(b2Vec2(0.0f, static_cast<float>(-9.81 * units)));
  s.world->SetAllowSleeping(false);
  s.world->SetContinuousPhysics(false);

  b2BodyDef drum_def;
  drum_def.type = b2_kinematicBody;
  drum_def.angularVelocity = static_cast<float>(drum_omega);
  b2Body* drum = s.world->CreateBody(&drum_def);
  std::vector<b2Vec2> ring(drum_segments);
  const double radius = drum_spec().drum_radius * units;
  for (int k = 0; k < drum_segments; ++k) {
    const double phi = -2 * std::numbers::pi * k / drum_segments;  // clockwise: chains collide on their right
    ring[k].Set(static_cast<float>(radius * std::cos(phi)), static_cast<float>(radius * std::sin(phi)));
  }
  b2ChainShape chain;
  chain.CreateLoop(ring.data(), drum_segments);
  b2FixtureDef drum_fixture;
  drum_fixture.shape = &chain;
  drum_fixture.friction = static_cast<float>(friction);
  drum_fixture.restitution = 0;
  drum->CreateFixture(&drum_fixture);

  for (cdbcm::body::body_index k = 0; k < b.size(); ++k) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position.Set(static_cast<float>(b.position(k).x() * units),
                     static_cast<float>(b.position(k).y() * units));
    def.angle = static_cast<float>(b.angle(k));
    def.linearVelocity.Set(static_cast<float>(b.velocity(k).x() * units),
                           static_cast<float>(b.velocity(k).y() * units));
    def.angularVelocity = static_cast<float>(b.omega(k));
    def.allowSleep = false;
    def.userData.pointer = static_cast<std::uintptr_t>(k) + 1;
    b2Body* body = s.world->CreateBody(&def);
    const auto local = b.local_vertices(k);
    const auto pieces = convex_pieces(local.size());
    if (pieces.size() > 1) ++s.split_bodies;
    for (const auto& piece : pieces) {
      std::vector<b2Vec2> points;
      double area = 0;
      for (std::size_t i = 0; i < piece.size(); ++i) {
        const vec2& p = local[piece[i]];
        const vec2& q = local[piece[(i + 1) % piece.size()]];
        area += 0.5 * (p.x() * q.y() - q.x() * p.y()) * units * units;
        points.emplace_back(static_cast<float>(p.x() * units), static_cast<float>(p.y() * units));
      }
      b2PolygonShape shape;
      shape.Set(points.data(), static_cast<int32>(points.size()));
      s.welded_vertices += static_cast<int>(points.size()) - shape.m_count;
      b2MassData mass;
      shape.ComputeMass(&mass, 1.0f);
      if (std::abs(mass.mass - area) > 0.05 * area)
        throw std::runtime_error("Box2D changed the area of body " + std::to_string(k) + "'s polygon");
      b2FixtureDef fixture;
      fixture.shape = &shape;
      fixture.density = static_cast<float>(b.density(k) / (units * units));
      fixture.friction = static_cast<float>(friction);
      fixture.restitution = 0;
      fixture.filter.groupIndex = groups.empty() ? 0 : groups[k];
      body->CreateFixture(&fixture);
      ++s.fixtures;
    }
    s.bodies.push_back(body);
  }
  return s;
}

void add_welds(box2d_scene& s, const cell_packing& pk) {
  for (std::size_t k = 0; k < pk.bonds.size(); ++k) {
    b2WeldJointDef def;  // stiffness 0: rigid
    const vec2 anchor = pk.bond_anchor[k] * s.units;
    def.Initialize(s.bodies[pk.bonds[k].first], s.bodies[pk.bonds[k].second],
                   b2Vec2(static_cast<float>(anchor.x()), static_cast<float>(anchor.y())));
    def.collideConnected = false;
    s.world->CreateJoint(&def);
    ++s.joints;
  }
}

// Kinetic plus gravitational energy of the dynamic bodies (J/m).
double box2d_energy(const box2d_scene& s, double* kinetic = nullptr) {
  double ek = 0, ep = 0;
  const double u = s.units;
  for (const b2Body* body : s.bodies) {
    const double m = body->GetMass();
    const b2Vec2 v = body->GetLinearVelocity();
    const double w = body->GetAngularVelocity();
    ek += 0.5 * m * (double(v.x) * v.x + double(v.y) * v.y) / (u * u) +
          0.5 * body->GetInertia() / (u * u) * w * w -
          0.5 * m * double(body->GetLocalCenter().LengthSquared()) / (u * u) * w * w;
    ep += m * 9.81 * body->GetWorldCenter().y / u;
  }
  if (kinetic) *kinetic = ek;
  return ek + ep;
}

// Overlaps of the contact points of one step (m), split by whether a ball is involved.
struct step_overlaps {
  static constexpr double deep = 50e-6;  // m
  double max_ball = 0, max_other = 0, sum = 0;
  int points = 0, deep_points = 0;
  void add(double overlap, bool ball) {
    double& worst = ball ? max_ball : max_other;
    worst = std::max(worst, overlap);
    sum += std::max(overlap, 0.0);
    ++points;
    deep_points += overlap > deep;
  }
  double max() const { return std::max(max_ball, max_other); }
};

struct box2d_contacts {
  int manifolds = 0, points = 0;
  double max_skin_overlap = 0;  // Box2D units
  step_overlaps overlaps;       // m
};

bool is_ball(b2Body* body) {  // b2Body::GetUserData has no const overload  // user data: cdbcm index + 1, 0
                              // for the drum
  const auto tag = body->GetUserData().pointer;
  return tag >= 1 && tag <= static_cast<std::uintptr_t>(balls);
}

// Touching manifolds after the step, re-evaluated at the end-of-step transforms for the overlaps.
box2d_contacts count_contacts(b2World& world, double units) {
  box2d_contacts c;
  for (b2Contact* contact = world.GetContactList(); contact; contact = contact->GetNext()) {
    if (contact->IsTouching() && contact->IsEnabled()) {
      ++c.manifolds;
      c.points += contact->GetManifold()->pointCount;
    }
    b2Fixture* fa = contact->GetFixtureA();
    b2Fixture* fb = contact->GetFixtureB();
    const b2Transform& xa = fa->GetBody()->GetTransform();
    const b2Transform& xb = fb->GetBody()->GetTransform();
    b2Manifold m;
    contact->Evaluate(&m, xa, xb);
    if (m.pointCount == 0) continue;
    const float ra = fa->GetShape()->m_radius, rb = fb->GetShape()->m_radius;
    b2WorldManifold wm;
    wm.Initialize(&m, xa, ra, xb, rb);
    const bool ball = is_ball(fa->GetBody()) || is_ball(fb->GetBody());
    for (int i = 0; i < m.pointCount; ++i) {
      const double skin = -double(wm.separations[i]);
      c.max_skin_overlap = std::max(c.max_skin_overlap, skin);
      c.overlaps.add((skin - ra - rb) / units, ball);
    }
  }
  return c;
}

std::string box2d_label(const box2d_scene& s, int velocity_iterations, int position_iterations, double h) {
  return "Box2D " + std::string(s.units == 1000 ? "1 unit = 1 mm" : "1 unit = 1 cm") + ", " +
         std::to_string(velocity_iterations) + "/" + std::to_string(position_iterations) +
         " iterations, h = " + (h == rigid_h ? "1e-4 s" : "5e-5 s");
}

// --- the runs --------------------------------------------------------------------------------

struct tallies {
  double wall = 0, cpu = 0, solve = 0, detect = 0, steps = 0, contacts = 0, manifolds = 0, active = 0,
         iterations = 0, visits = 0, position_ms = 0, skin = 0, max_iterations = 0, converged = 0,
         contact_work = 0, wall_work = 0, broken = 0, locked = 0, unlocks = 0;
  double max_ball = 0, max_other = 0, first_max = -1, last_max = 0, last_deep = 0, sum_overlap = 0,
         points_for_mean = 0;
  void record(const step_overlaps& o) {
    max_ball = std::max(max_ball, o.max_ball);
    max_other = std::max(max_other, o.max_other);
    if (first_max < 0) first_max = o.max();
    last_max = o.max();
    last_deep = o.deep_points;
    sum_overlap += o.sum;
    points_for_mean += o.points;
  }
};

void set_common(benchmark::State& state, const tallies& t, double h, double e0, double e1,
                double kinetic_mean) {
  state.counters["ms_per_step"] = 1e3 * t.wall / t.steps;
  state.counters["s_per_simulated_s"] = t.wall / t.steps / h;
  state.counters["contacts"] = t.contacts / t.steps;
  state.counters["solver_iterations"] = t.iterations / t.steps;
  state.counters["solve_ms"] = 1e3 * t.solve / t.steps;
  state.counters["ns_per_contact_iteration"] = 1e9 * t.solve / std::max(1.0, t.visits);
  state.counters["ns_per_contact_iteration_step"] = 1e9 * t.wall / std::max(1.0, t.visits);
  state.counters["cpu_ms_per_step"] = 1e3 * t.cpu / t.steps;
  // Solver phase per contact-iteration, its wall time scaled by the step's CPU/wall ratio.
  state.counters["cpu_ns_per_contact_iteration"] = 1e9 * t.solve / std::max(1.0, t.visits) * t.cpu / t.wall;
  state.counters["cpu_s_per_simulated_s"] = t.cpu / t.steps / h;
  state.counters["cpu_ns_per_contact_iteration_step"] = 1e9 * t.cpu / std::max(1.0, t.visits);
  state.counters["max_overlap_um"] = 1e6 * std::max(t.max_ball, t.max_other);
  state.counters["max_overlap_balls_um"] = 1e6 * t.max_ball;
  state.counters["max_overlap_others_um"] = 1e6 * t.max_other;
  state.counters["first_step_max_overlap_um"] = 1e6 * t.first_max;
  state.counters["last_step_max_overlap_um"] = 1e6 * t.last_max;
  state.counters["last_step_points_over_50um"] = t.last_deep;
  state.counters["mean_overlap_um"] = 1e6 * t.sum_overlap / std::max(1.0, t.points_for_mean);
  state.counters["energy_start_J_per_m"] = e0;
  state.counters["energy_change_J_per_m"] = e1 - e0;
  state.counters["kinetic_mean_J_per_m"] = kinetic_mean;
  state.counters["steps"] = t.steps;
  state.counters["time_step_s"] = h;
}

template <class Sim>
void cdbcm_step(benchmark::State& state, Sim& sim, tallies& t, double& kinetic_sum) {
  const double c0 = thread_cpu_seconds();
  const auto t0 = steady::now();
  const auto r = sim.step();
  const double wall = seconds_since(t0);
  t.cpu += thread_cpu_seconds() - c0;
  state.SetIterationTime(wall);
  t.wall += wall;
  t.solve += r.solve_seconds;
  t.detect += r.detection_seconds;
  t.steps += 1;
  t.contacts += r.contacts;
  t.active += r.solve.active_points;
  t.iterations += r.solve.iterations;
  t.max_iterations = std::max(t.max_iterations, double(r.solve.iterations));
  t.converged += r.solve.converged;
  t.visits += double(r.solve.active_points) * r.solve.iterations;
  t.contact_work += r.contact_work;
  t.wall_work += r.wall_work;
  t.broken += r.broken_points;
  t.locked += r.fragments.locked;
  t.unlocks += r.fragments.unlocks;
  const auto rows = sim.contacts();
  const auto infos = sim.contact_infos();
  step_overlaps o;
  for (std::size_t a = 0; a < rows.size(); ++a) {
    if (infos[a].source == cdbcm::contact_source::bond) continue;  // measured by the glued vertices
    o.add(-rows[a].gap, rows[a].i < balls || rows[a].j < balls);
  }
  t.record(o);
  kinetic_sum += sim.kinetic_energy();
}

// The energy budget of the theta = 1/2 scheme: energy_change = contact work (minus the
// dissipation) + work of the driven drum, up to the residual.
void set_cdbcm_counters(benchmark::State& state, const tallies& t) {
  state.counters["dissipated_J_per_m"] = -t.contact_work;
  state.counters["drum_work_J_per_m"] = t.wall_work;
  state.counters["budget_residual_J_per_m"] =
      state.counters["energy_change_J_per_m"] - (t.contact_work + t.wall_work);
  state.counters["active_points"] = t.active / t.steps;
  state.counters["frictional_points"] = t.points_for_mean / t.steps;  // contact points, bonds left out
  state.counters["max_solver_iterations"] = t.max_iterations;
  state.counters["converged_fraction"] = t.converged / t.steps;
  state.counters["detect_ms"] = 1e3 * t.detect / t.steps;
}

void box2d_step(benchmark::State& state, box2d_scene& s, double h, int vi, int pi, tallies& t,
                double& kinetic_sum) {
  // A velocity iteration visits every touching manifold point and every weld joint once.
  const double c0 = thread_cpu_seconds();
  const auto t0 = steady::now();
  s.world->Step(static_cast<float>(h), vi, pi);
  const double wall = seconds_since(t0);
  t.cpu += thread_cpu_seconds() - c0;
  state.SetIterationTime(wall);
  const b2Profile& p = s.world->GetProfile();
  const box2d_contacts c = count_contacts(*s.world, s.units);
  t.wall += wall;
  t.solve += 1e-3 * p.solveVelocity;
  t.detect += 1e-3 * (p.collide + p.broadphase);
  t.position_ms += p.solvePosition;
  t.steps += 1;
  t.contacts += c.points;
  t.manifolds += c.manifolds;
  t.iterations += vi;
  t.visits += double(c.points + s.joints) * vi;
  t.skin = std::max(t.skin, c.max_skin_overlap / s.units);
  t.record(c.overlaps);
  double kinetic = 0;
  box2d_energy(s, &kinetic);
  kinetic_sum += kinetic;
}

void set_box2d_counters(benchmark::State& state, const box2d_scene& s, const tallies& t, int pi) {
  state.counters["manifolds"] = t.manifolds / t.steps;
  state.counters["position_iterations_cap"] = pi;
  state.counters["solve_position_ms"] = t.position_ms / t.steps;
  state.counters["detect_ms"] = 1e3 * t.detect / t.steps;
  state.counters["skin_overlap_max_um"] = 1e6 * t.skin;
  state.counters["units_per_metre"] = s.units;
  state.counters["split_bodies"] = s.split_bodies;
  state.counters["fixtures"] = s.fixtures;
  state.counters["welded_vertices"] = s.welded_vertices;
}

// Rigid drum, cdbcm: warm-up steps, then one measured step per iteration.
template <class Config = cdbcm::default_config>
void run_cdbcm_rigid(benchmark::State& state, const rigid_simulation& start, double omega,
                     int max_sweeps = 1000, const std::string& order = "shuffled") {
  auto sim = cdbcm_rigid_copy<Config>(start, omega, max_sweeps);
  for (int k = 0; k < rigid_warm_up; ++k) sim->step();
  tallies t;
  double kinetic = 0;
  const double e0 = sim->kinetic_energy() + sim->potential_energy();
  for (auto _ : state) cdbcm_step(state, *sim, t, kinetic);
  const double e1 = sim->kinetic_energy() + sim->potential_energy();
  set_common(state, t, rigid_h, e0, e1, kinetic / t.steps);
  set_cdbcm_counters(state, t);
  state.SetLabel("cdbcm h = 1e-4 s, tol 1e-4, cap " + std::to_string(max_sweeps) + ", " + order + " sweeps");
}

void run_box2d_rigid(benchmark::State& state, const rigid_simulation& start, double omega, double units,
                     int vi, int pi) {
  const auto copy = cdbcm_rigid_copy(start, omega);  // the same bodies (angle 0, centroid frames)
  box2d_scene s = make_box2d(copy->bodies(), omega, units);
  for (int k = 0; k < rigid_warm_up; ++k) s.world->Step(static_cast<float>(rigid_h), vi, pi);
  tallies t;
  double kinetic = 0;
  const double e0 = box2d_energy(s);
  for (auto _ : state) box2d_step(state, s, rigid_h, vi, pi, t, kinetic);
  const double e1 = box2d_energy(s);
  set_common(state, t, rigid_h, e0, e1, kinetic / t.steps);
  set_box2d_counters(state, s, t, pi);
  state.SetLabel(box2d_label(s, vi, pi, rigid_h));
}

void set_cell_counters(benchmark::State& state, const cell_packing& pk, double max_gap,
                       std::pair<double, int> last) {
  state.counters["cells"] = static_cast<double>(pk.sim.bodies().size() - balls);
  state.counters["bonds"] = static_cast<double>(pk.bonds.size());
  state.counters["glued_vertex_pairs"] = static_cast<double>(pk.glued.size());
  state.counters["max_gap_um"] = 1e6 * max_gap;
  state.counters["last_step_max_gap_um"] = 1e6 * last.first;
  state.counters["open_pairs_1um"] = last.second;
}

void run_cdbcm_cells(benchmark::State& state, cdbcm::solver::fragment_mode mode) {
  auto pk = make_cell_packing(mode);
  auto& sim = pk->sim;
  auto warm = sim.parameters().solver;
  warm.max_iterations = 100;
  sim.set_solver_parameters(warm);
  for (int k = 0; k < cells_warm_up; ++k) sim.step();
  sim.set_solver_parameters(cells_parameters(mode).solver);
  const auto pose = [&](cdbcm::body::body_index b) {
    return std::pair{sim.bodies().position(b), sim.bodies().angle(b)};
  };
  tallies t;
  double kinetic = 0, max_gap = 0;
  const double e0 = sim.kinetic_energy() + sim.potential_energy();
  for (auto _ : state) {
    cdbcm_step(state, sim, t, kinetic);
    max_gap = std::max(max_gap, glue_gap(pk->glued, pose, 1e-6).first);
  }
  const double e1 = sim.kinetic_energy() + sim.potential_energy();
  set_common(state, t, cells_h, e0, e1, kinetic / t.steps);
  set_cdbcm_counters(state, t);
  set_cell_counters(state, *pk, max_gap, glue_gap(pk->glued, pose, 1e-6));
  state.counters["broken_points"] = t.broken;
  state.counters["locked_fragments"] = t.locked / t.steps;
  state.counters["unlocks"] = t.unlocks;
  state.SetLabel(mode == cdbcm::solver::fragment_mode::rigid
                     ? "cdbcm rigid fragments, h = 5e-5 s, tol 1e-4, cap 1000"
                     : "cdbcm bonded cells, h = 5e-5 s, tol 1e-4, cap 200");
}

void run_box2d_cells(benchmark::State& state, double units, int vi, int pi) {
  auto pk = make_cell_packing();
  box2d_scene s = make_box2d(pk->sim.bodies(), 0.0, units, pk->groups);
  add_welds(s, *pk);
  for (int k = 0; k < cells_warm_up; ++k) s.world->Step(static_cast<float>(cells_h), vi, pi);
  const auto pose = [&](cdbcm::body::body_index b) {
    const b2Body* body = s.bodies[b];
    return std::pair{vec2(body->GetPosition().x / units, body->GetPosition().y / units),
                     double(body->GetAngle())};
  };
  tallies t;
  double kinetic = 0, max_gap = 0;
  const double e0 = box2d_energy(s);
  for (auto _ : state) {
    box2d_step(state, s, cells_h, vi, pi, t, kinetic);
    max_gap = std::max(max_gap, glue_gap(pk->glued, pose, 1e-6).first);
  }
  const double e1 = box2d_energy(s);
  set_common(state, t, cells_h, e0, e1, kinetic / t.steps);
  set_box2d_counters(state, s, t, pi);
  set_cell_counters(state, *pk, max_gap, glue_gap(pk->glued, pose, 1e-6));
  state.counters["joints"] = s.joints;
  state.SetLabel(box2d_label(s, vi, pi, cells_h) + ", weld joints");
}

const bool registered = [] {
  using benchmark::RegisterBenchmark;
  const auto ms = benchmark::kMillisecond;
  RegisterBenchmark("BM_compare_drum_50rpm/cdbcm",
                    [](benchmark::State& s) { run_cdbcm_rigid(s, flowing_bed(), drum_omega_50rpm); })
      ->Iterations(rigid_steps)
      ->UseManualTime()
      ->Unit(ms);
  for (const auto& [units, vi, pi, name] :
       {std::tuple{1000.0, 8, 3, "mm_8_3"}, std::tuple{100.0, 8, 3, "cm_8_3"},
        std::tuple{1000.0, 100, 10, "mm_100_10"}})
    RegisterBenchmark(("BM_compare_drum_50rpm/box2d_" + std::string(name)).c_str(),
                      [units, vi, pi](benchmark::State& s) {
                        run_box2d_rigid(s, flowing_bed(), drum_omega_50rpm, units, vi, pi);
                      })
        ->Iterations(rigid_steps)
        ->UseManualTime()
        ->Unit(ms);
  RegisterBenchmark("BM_compare_drum_50rpm/cdbcm_forward",
                    [](benchmark::State& s) {
                      run_cdbcm_rigid<forward_config>(s, flowing_bed(), drum_omega_50rpm, 1000, "forward");
                    })
      ->Iterations(rigid_steps)
      ->UseManualTime()
      ->Unit(ms);
  RegisterBenchmark("BM_compare_drum_50rpm/cdbcm_cap_8",
                    [](benchmark::State& s) { run_cdbcm_rigid(s, flowing_bed(), drum_omega_50rpm, 8); })
      ->Iterations(rigid_steps)
      ->UseManualTime()
      ->Unit(ms);
  RegisterBenchmark("BM_compare_drum_at_rest/cdbcm",
                    [](benchmark::State& s) { run_cdbcm_rigid(s, settled_bed(), 0); })
      ->Iterations(rigid_steps)
      ->UseManualTime()
      ->Unit(ms);
  RegisterBenchmark("BM_compare_drum_at_rest/box2d_mm_8_3",
                    [](benchmark::State& s) { run_box2d_rigid(s, settled_bed(), 0, 1000, 8, 3); })
      ->Iterations(rigid_steps)
      ->UseManualTime()
      ->Unit(ms);
  RegisterBenchmark("BM_compare_cells_at_rest/cdbcm_bonded",
                    [](benchmark::State& s) { run_cdbcm_cells(s, cdbcm::solver::fragment_mode::cells); })
      ->Iterations(cells_steps)
      ->UseManualTime()
      ->Unit(ms);
  RegisterBenchmark("BM_compare_cells_at_rest/cdbcm_rigid_fragments",
                    [](benchmark::State& s) { run_cdbcm_cells(s, cdbcm::solver::fragment_mode::rigid); })
      ->Iterations(cells_steps)
      ->UseManualTime()
      ->Unit(ms);
  RegisterBenchmark("BM_compare_cells_at_rest_long/cdbcm_rigid_fragments",
                    [](benchmark::State& s) { run_cdbcm_cells(s, cdbcm::solver::fragment_mode::rigid); })
      ->Iterations(cells_long_steps)
      ->UseManualTime()
      ->Unit(ms);
  RegisterBenchmark("BM_compare_cells_at_rest/box2d_welded_mm_8_3",
                    [](benchmark::State& s) { run_box2d_cells(s, 1000, 8, 3); })
      ->Iterations(cells_steps)
      ->UseManualTime()
      ->Unit(ms);
  RegisterBenchmark("BM_compare_cells_at_rest_long/box2d_welded_mm_8_3",
                    [](benchmark::State& s) { run_box2d_cells(s, 1000, 8, 3); })
      ->Iterations(cells_long_steps)
      ->UseManualTime()
      ->Unit(ms);
  return true;
}();

}  // namespace
