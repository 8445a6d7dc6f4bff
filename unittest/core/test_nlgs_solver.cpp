// The Gauss-Seidel solver of one time step, serially: a cube resting on the ground carries its
// weight, a glued pair holds below its caps and opens at them, the sweep budget, the relaxation
// of a stalled step and the order options behave as documented.
#include "core/delassus.h"
#include "core/nlgs_solver.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace bcm;

namespace {

// bodies: 0 = a fixed body (the ground: zero inverse mass), 1.. = unit cubes of mass 1
SolverBody cube()
{
  SolverBody b;
  b.inv_mass = Mat3::Identity();
  b.inv_inertia = Mat3::Identity() * 6.0;    // unit cube: I = m/6 per axis
  return b;
}

SolverContact point(const std::vector<SolverBody> &bodies, int a, int b, const Vec3 &ra, const Vec3 &rb, const Vec3 &n)
{
  SolverContact c;
  c.a = a, c.b = b, c.ra = ra, c.rb = rb, c.frame = contact_frame(n), c.mu = 0.5, c.shift = 0.0;
  c.W = delassus(c.frame, body_response(bodies[a].inv_mass, bodies[a].inv_inertia, ra),
                 body_response(bodies[b].inv_mass, bodies[b].inv_inertia, rb));
  c.Winv = c.W.inverse();
  return c;
}

// the four bottom corners of cube 1 (centre at the origin) on the ground body 0
std::vector<SolverContact> cube_on_ground(const std::vector<SolverBody> &bodies)
{
  std::vector<SolverContact> c;
  for (double x : {-0.5, 0.5})
    for (double y : {-0.5, 0.5}) c.push_back(point(bodies, 0, 1, Vec3(x, y, -0.5), Vec3(x, y, -0.5), Vec3::UnitZ()));
  return c;
}

std::vector<int> identity_order(std::size_t n)
{
  std::vector<int> o(n);
  for (std::size_t k = 0; k < n; k++) o[k] = int(k);
  return o;
}

Vec3 total_impulse(const std::vector<SolverContact> &contacts)
{
  Vec3 p = Vec3::Zero();
  for (const auto &c : contacts) p += c.frame.transpose() * c.r;
  return p;
}

// three unit cubes stacked on the ground body 0, each falling at dv: four points per face
void stack_of_three(double dv, std::vector<SolverBody> &bodies, std::vector<SolverContact> &contacts)
{
  bodies = {SolverBody(), cube(), cube(), cube()};
  contacts.clear();
  for (int k = 0; k < 3; k++) {
    bodies[k + 1].v = Vec3(0.0, 0.0, -dv);
    for (double x : {-0.5, 0.5})
      for (double y : {-0.5, 0.5})
        contacts.push_back(point(bodies, k, k + 1, Vec3(x, y, k == 0 ? -0.5 : 0.5), Vec3(x, y, -0.5), Vec3::UnitZ()));
  }
}

// converged far below any test's margin
NlgsOptions tight_options()
{
  NlgsOptions opt;
  opt.tol = 1e-10;
  opt.check_every = 1;
  opt.max_sweeps = 100000;
  return opt;
}

// counts the calls of the solver to the exchange
struct CountingExchange : RankExchange {
  int begins = 0, ends = 0, sums = 0;
  void begin_sweep(std::vector<SolverBody> &) override { begins++; }
  void end_sweep(std::vector<SolverBody> &) override { ends++; }
  void sum(double *, int) override { sums++; }
};

}    // namespace

TEST(NlgsSolver, CubeOnTheGroundCarriesItsWeight)
{
  const double g = 9.81, h = 1e-3;
  std::vector<SolverBody> bodies = {SolverBody(), cube()};
  bodies[1].v = Vec3(0, 0, -g * h);    // free velocity after one step of gravity
  auto contacts = cube_on_ground(bodies);
  NlgsOptions opt;
  opt.tol = 1e-8;
  opt.check_every = 1;
  RankExchange serial;
  const NlgsResult res = nlgs_solve(contacts, identity_order(contacts.size()), bodies, opt, serial, 4);
  EXPECT_TRUE(res.converged);
  EXPECT_LT(res.sweeps, opt.max_sweeps);
  EXPECT_LT(res.residual, opt.tol);
  // the ground gives the impulse m g h, straight up, and the cube stops without turning
  EXPECT_NEAR(total_impulse(contacts).z(), g * h, 1e-8 * g * h);
  EXPECT_NEAR(total_impulse(contacts).head<2>().norm(), 0.0, 1e-8 * g * h);
  EXPECT_LT(bodies[1].v.norm(), 1e-8 * g * h);
  EXPECT_LT(bodies[1].w.norm(), 1e-8 * g * h);
  // the energy scale of the stopping test (MeanDVoR's denominator): checked every sweep, it is
  // sum W R . R at the final impulses
  double wrr = 0.0;
  for (const auto &c : contacts) wrr += (c.W * c.r).dot(c.r);
  EXPECT_GT(wrr, 0.0);
  EXPECT_NEAR(res.energy_scale, wrr, 1e-12 * wrr);
}

TEST(NlgsSolver, GluedPairHoldsBelowItsCapAndOpensAtIt)
{
  // cube 2 above cube 1, glued by the four corners of their shared face; cube 2 pulled up
  for (const double pull : {0.5, 2.0}) {
    std::vector<SolverBody> bodies = {SolverBody(), cube(), cube()};
    bodies[1].inv_mass.setZero(), bodies[1].inv_inertia.setZero();    // the lower cube is held
    bodies[2].v = Vec3(0, 0, pull);
    std::vector<SolverContact> contacts;
    for (double x : {-0.5, 0.5})
      for (double y : {-0.5, 0.5}) {
        SolverContact c = point(bodies, 1, 2, Vec3(x, y, 0.5), Vec3(x, y, -0.5), Vec3::UnitZ());
        c.law = SolverContact::TRESCA;
        c.cap_n = 0.25, c.cap_t = 0.25;    // the face holds an impulse of 1 in tension
        contacts.push_back(c);
      }
    NlgsOptions opt;
    opt.tol = 1e-10;
    opt.check_every = 1;
    RankExchange serial;
    const NlgsResult res = nlgs_solve(contacts, identity_order(contacts.size()), bodies, opt, serial, 4);
    EXPECT_TRUE(res.converged);
    if (pull < 1.0) {
      EXPECT_NEAR(total_impulse(contacts).z(), -pull, 1e-9);    // holds: the cube stops
      EXPECT_LT(bodies[2].v.norm(), 1e-9);
      for (const auto &c : contacts) EXPECT_FALSE(c.capped);
    } else {
      EXPECT_NEAR(total_impulse(contacts).z(), -1.0, 1e-9);    // opens at its cap
      EXPECT_NEAR(bodies[2].v.z(), pull - 1.0, 1e-9);
      for (const auto &c : contacts) EXPECT_TRUE(c.capped);
    }
  }
}

TEST(NlgsSolver, StopsAtTheSweepBudgetAndCallsTheExchangeAroundEverySweep)
{
  std::vector<SolverBody> bodies = {SolverBody(), cube()};
  bodies[1].v = Vec3(0.3, 0.1, -1.0);
  auto contacts = cube_on_ground(bodies);
  NlgsOptions opt;
  opt.tol = 1e-300;    // cannot be met in rounding
  opt.max_sweeps = 37;
  opt.check_every = 10;
  CountingExchange ex;
  const NlgsResult res = nlgs_solve(contacts, identity_order(contacts.size()), bodies, opt, ex, 4);
  EXPECT_FALSE(res.converged);
  EXPECT_EQ(res.sweeps, 37);
  EXPECT_EQ(ex.begins, 37);
  EXPECT_EQ(ex.ends, 37);
  EXPECT_EQ(ex.sums, 4);    // at sweeps 10, 20, 30 and the last
  apply_warm_start(contacts, bodies, ex);
  EXPECT_EQ(ex.begins, 38);
}

TEST(NlgsSolver, AStalledStepIsRelaxedAndStillSolvesItsProblem)
{
  const double g = 9.81, h = 1e-3;
  // the cube falling onto the ground for one step, solved to tol with the given stall
  auto solve = [&](double tol, int stall) {
    std::vector<SolverBody> bodies = {SolverBody(), cube()};
    bodies[1].v = Vec3(0.0, 0.0, -g * h);
    auto contacts = cube_on_ground(bodies);
    NlgsOptions opt;
    opt.tol = tol;
    opt.max_sweeps = 1000;
    opt.check_every = 10;
    opt.stall_sweeps = stall;
    RankExchange serial;
    const NlgsResult res = nlgs_solve(contacts, identity_order(contacts.size()), bodies, opt, serial, 4);
    // relaxed or not, the sweeps solve the same problem: the ground carries the weight, the cube stops
    const double err = std::max(tol, 1e-12) * g * h;
    EXPECT_NEAR(total_impulse(contacts).z(), g * h, err);
    EXPECT_LT(bodies[1].v.norm(), err);
    return res;
  };
  // a tolerance rounding cannot meet: the residual stops halving once the impulses are exact
  const NlgsResult off = solve(1e-300, 0), on = solve(1e-300, 300);
  EXPECT_FALSE(off.converged);
  EXPECT_EQ(off.relaxed_at, 0);
  EXPECT_FALSE(on.converged);
  EXPECT_GE(on.relaxed_at, 300);
  EXPECT_LT(on.relaxed_at, 1000);
  // a step that converges is never relaxed, however short the stall
  const NlgsResult converged = solve(1e-8, 10);
  EXPECT_TRUE(converged.converged);
  EXPECT_EQ(converged.relaxed_at, 0);
}

TEST(NlgsSolver, NothingToSolveIsConverged)
{
  std::vector<SolverBody> bodies = {cube()};
  std::vector<SolverContact> contacts;
  RankExchange serial;
  const NlgsResult res = nlgs_solve(contacts, {}, bodies, NlgsOptions(), serial, 0);
  EXPECT_TRUE(res.converged);
  EXPECT_EQ(res.sweeps, 0);
  EXPECT_EQ(res.energy_scale, 0.0);
}

TEST(NlgsSolver, EveryOrderReachesTheSameImpulseAndRandomIsReproducible)
{
  const double g = 9.81, h = 1e-3;
  Vec3 p[4], vrand[2];
  const SweepOrder orders[4] = {SweepOrder::forward, SweepOrder::alternate, SweepOrder::random,
                                SweepOrder::random_cells};
  for (int run = 0; run < 5; run++) {
    std::vector<SolverBody> bodies = {SolverBody(), cube()};
    // slow enough for friction to stop it within the step: the total impulse is determined
    bodies[1].v = Vec3(0.001, -0.0005, -g * h);
    bodies[1].w = Vec3(0.0, 0.0, 0.001);
    auto contacts = cube_on_ground(bodies);
    NlgsOptions opt;
    opt.tol = 1e-9;
    opt.check_every = 1;
    opt.order = orders[run < 4 ? run : 2];
    opt.seed = 7;
    RankExchange serial;
    EXPECT_TRUE(nlgs_solve(contacts, identity_order(contacts.size()), bodies, opt, serial, 4).converged);
    if (run < 4) p[run] = total_impulse(contacts);
    if (run == 2 || run == 4) vrand[run / 2 - 1] = bodies[1].v;
  }
  // the cube stops: the impulse is minus its momentum, whatever the order
  for (int k = 0; k < 4; k++) EXPECT_NEAR((p[k] - Vec3(-0.001, 0.0005, g * h)).norm(), 0.0, 1e-7 * g * h);
  for (int k = 1; k < 4; k++) EXPECT_NEAR((p[k] - p[0]).norm(), 0.0, 1e-7 * g * h);
  EXPECT_EQ(vrand[0], vrand[1]);    // the same seed and stream: the same sweeps, bit for bit
}

// random_cells sweeps the points of each first body together, in a random order of the bodies:
// a stack of three cubes on the ground carries 3, 2 and 1 weights through its four faces, as in
// the forward order
TEST(NlgsSolver, RandomOrderOfCellsCarriesAStack)
{
  const double g = 9.81, h = 1e-3;
  double forward[3] = {0, 0, 0};
  for (SweepOrder order : {SweepOrder::forward, SweepOrder::random_cells}) {
    std::vector<SolverBody> bodies;
    std::vector<SolverContact> contacts;
    stack_of_three(g * h, bodies, contacts);
    NlgsOptions opt = tight_options();
    opt.order = order;
    opt.seed = 3;
    RankExchange serial;
    const NlgsResult res = nlgs_solve(contacts, identity_order(contacts.size()), bodies, opt, serial, 12);
    EXPECT_TRUE(res.converged);
    for (int k = 0; k < 3; k++) {
      double carried = 0.0;
      for (int j = 0; j < 4; j++) carried += (contacts[4 * k + j].frame.transpose() * contacts[4 * k + j].r).z();
      EXPECT_NEAR(carried, (3 - k) * g * h, 1e-7 * g * h) << "face " << k;
      if (order == SweepOrder::forward) forward[k] = carried;
      else EXPECT_NEAR(carried, forward[k], 1e-7 * g * h);
    }
    for (int k = 1; k < 4; k++) EXPECT_LT(bodies[k].v.norm(), 1e-7 * g * h);
  }
}

// the Quad sums are only summed on the sweeps the convergence test reads: a sweep that is not
// measured moves exactly the same impulses and returns no sums, and the solver still stops on
// a checked sweep with the residual of that sweep
TEST(NlgsSolver, OnlyTheCheckedSweepsAreMeasured)
{
  auto sliding_cube = [] {
    std::vector<SolverBody> bodies = {SolverBody(), cube()};
    bodies[1].v = Vec3(0.3, 0.1, -0.2);
    return bodies;
  };
  std::vector<SolverBody> measured = sliding_cube(), plain = sliding_cube();
  std::vector<SolverContact> cm = cube_on_ground(measured), cp = cube_on_ground(plain);
  const std::vector<int> order = identity_order(cm.size());
  for (int s = 0; s < 5; s++) {
    const QuadSums qm = sweep(cm, order, measured, 1.0, nullptr, true);
    const QuadSums qp = sweep(cp, order, plain, 1.0, nullptr, false);
    EXPECT_GT(qm.n, 0.0);
    EXPECT_GT(qm.wr2, 0.0);
    EXPECT_EQ(qp.n, 0.0);
    EXPECT_EQ(qp.wr2, 0.0);
    for (std::size_t k = 0; k < cm.size(); k++) EXPECT_EQ((cm[k].r - cp[k].r).norm(), 0.0) << "sweep " << s;
    EXPECT_EQ((measured[1].v - plain[1].v).norm(), 0.0);
  }
  for (int check : {1, 7}) {
    std::vector<SolverBody> bodies = sliding_cube();
    std::vector<SolverContact> contacts = cube_on_ground(bodies);
    NlgsOptions opt;
    opt.tol = 1e-8;
    opt.check_every = check;
    opt.order = SweepOrder::forward;
    RankExchange serial;
    const NlgsResult res = nlgs_solve(contacts, order, bodies, opt, serial, 4);
    EXPECT_TRUE(res.converged);
    EXPECT_EQ(res.sweeps % check, 0);
    EXPECT_GT(res.residual, 0.0);
    EXPECT_LT(res.residual, opt.tol);
  }
}

// the phases of a sweep between ranks: every point once, in the sweep's order; the shared ones
// in the rank's own phase only, which takes that many fewer of the others
TEST(NlgsSolver, SplitPhasesPutsTheSharedPointsInTheRanksOwnPhase)
{
  const std::vector<int> order = {9, 8, 7, 6, 5, 4, 3, 2, 1, 0};
  std::vector<char> shared(10, 0);
  for (int k : {2, 5, 7}) shared[k] = 1;
  std::vector<std::vector<int>> phases;
  split_phases(order, shared, 3, 1, phases);
  ASSERT_EQ(phases.size(), 3u);
  // 10 points, a third each: own has its 3 shared and none of the 7 others, which go 4 and 3
  EXPECT_EQ(phases[0], (std::vector<int>{9, 8, 6, 4}));
  EXPECT_EQ(phases[1], (std::vector<int>{7, 5, 2}));
  EXPECT_EQ(phases[2], (std::vector<int>{3, 1, 0}));
  // few shared points: own takes some of the others too
  std::vector<char> one(10, 0);
  one[0] = 1;
  split_phases(order, one, 2, 0, phases);
  EXPECT_EQ(phases[0], (std::vector<int>{9, 8, 7, 6, 0}));
  EXPECT_EQ(phases[1], (std::vector<int>{5, 4, 3, 2, 1}));
  // one phase: the sweep whole
  split_phases(order, shared, 1, 0, phases);
  EXPECT_EQ(phases[0], order);
}

namespace {
// a serial stand-in for ranks swept in turn: three phases, this rank's the second, the points
// on body `shared_body` shared
struct PhasedExchange : RankExchange {
  int shared_body = 2, end_phases = 0, sweeps = 0;
  int phases() const override { return 3; }
  int own_phase() const override { return 1; }
  bool shared(const SolverContact &c) const override { return c.a == shared_body || c.b == shared_body; }
  void end_phase(std::vector<SolverBody> &) override { end_phases++; }
  void end_sweep(std::vector<SolverBody> &) override { sweeps++; }
};
}    // namespace

// swept in phases, the stack of three cubes carries 3, 2 and 1 weights as one sweep carries
// them, with an exchange between every two phases of every sweep
TEST(NlgsSolver, PhasedSweepsCarryAStackAsWholeSweepsDo)
{
  const double g = 9.81, h = 1e-3;
  std::vector<SolverBody> bodies;
  std::vector<SolverContact> contacts;
  stack_of_three(g * h, bodies, contacts);
  NlgsOptions opt = tight_options();
  opt.order = SweepOrder::forward;
  PhasedExchange phased;
  const NlgsResult res = nlgs_solve(contacts, identity_order(contacts.size()), bodies, opt, phased, 12);
  EXPECT_TRUE(res.converged);
  EXPECT_EQ(phased.sweeps, res.sweeps);
  EXPECT_EQ(phased.end_phases, 2 * res.sweeps);
  for (int k = 0; k < 3; k++) {
    double carried = 0.0;
    for (int j = 0; j < 4; j++) carried += (contacts[4 * k + j].frame.transpose() * contacts[4 * k + j].r).z();
    EXPECT_NEAR(carried, (3 - k) * g * h, 1e-7 * g * h) << "face " << k;
  }
  for (int k = 1; k < 4; k++) EXPECT_LT(bodies[k].v.norm(), 1e-7 * g * h);
}

namespace {
// records in which of the three phases of each sweep the shared body moved: only the shared
// points, swept in this rank's own phase, move it
struct RecordingPhases : PhasedExchange {
  std::vector<int> moved_in;    // per sweep: the phase's place in the sweep, -1 if none
  Vec3 last = Vec3::Zero();
  int place = 0;
  void note(const std::vector<SolverBody> &bodies)
  {
    if (bodies[shared_body].v != last && moved_in.back() < 0) moved_in.back() = place;
    last = bodies[shared_body].v, place++;
  }
  void begin_sweep(std::vector<SolverBody> &bodies) override
  {
    moved_in.push_back(-1), last = bodies[shared_body].v, place = 0;
  }
  void end_phase(std::vector<SolverBody> &bodies) override { note(bodies), end_phases++; }
  void end_sweep(std::vector<SolverBody> &bodies) override { note(bodies), sweeps++; }
};

std::vector<int> shared_phase_places(SweepOrder order, std::uint64_t seed, std::uint64_t phase_seed)
{
  std::vector<SolverBody> bodies;
  std::vector<SolverContact> contacts;
  stack_of_three(9.81e-3, bodies, contacts);
  NlgsOptions opt = tight_options();
  opt.order = order, opt.seed = seed, opt.phase_seed = phase_seed, opt.max_sweeps = 24, opt.tol = 1e-30;
  RecordingPhases rec;
  nlgs_solve(contacts, identity_order(contacts.size()), bodies, opt, rec, 12);
  return rec.moved_in;
}
}    // namespace

// in a fixed order the phases come in their order, so the own phase is always second; in random
// order they come in an order drawn per sweep from phase_seed alone, so that ranks with their own
// seeds still sweep the same phase at the same time (one copy of a shared cell changes at once)
TEST(NlgsSolver, RandomOrderSweepsThePhasesInAnOrderEveryRankShares)
{
  const std::vector<int> fixed = shared_phase_places(SweepOrder::forward, 1, 7);
  ASSERT_EQ(fixed.size(), 24u);
  for (int p : fixed) EXPECT_EQ(p, 1);
  for (SweepOrder order : {SweepOrder::random, SweepOrder::random_cells}) {
    const std::vector<int> one = shared_phase_places(order, 1, 7), other = shared_phase_places(order, 2, 7);
    EXPECT_EQ(one, other) << "the ranks' own seeds must not change the phases' order";
    ASSERT_EQ(one.size(), 24u);
    for (int place = 0; place < 3; place++) EXPECT_GT(std::count(one.begin(), one.end(), place), 2) << place;
    EXPECT_NE(one, shared_phase_places(order, 1, 8)) << "another phase seed, another order";
  }
}
