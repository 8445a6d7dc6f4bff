// Cells joined by elastic bond points, solved as blocks: a glued pair under a stiff bond
// responds as one rigid body, faces share a load in proportion to their areas, a glued stack
// settles to its static bond force, and the impulses balance the momentum; K^-1 read in float
// gives the bonds the velocities of the exact one once a step is refined, above a size only.
#include "core/body_blocks.h"
#include "core/delassus.h"
#include "core/nlgs_solver.h"

#include "solver_bodies.h"

#include <gtest/gtest.h>

using namespace bcm;
using bcm_test::box;
using bcm_test::point;

namespace {

// the four corners of a w x d rectangle in the plane z = z0 of a and b (centres ca, cb),
// glued with stiffness k per unit area over a step h
void glue(std::vector<SolverContact> &pts, int a, int b, const Vec3 &ca, const Vec3 &cb, double w, double d, double z0,
          double k, double h)
{
  for (double x : {-0.5 * w, 0.5 * w})
    for (double y : {-0.5 * d, 0.5 * d}) {
      const Vec3 p(x, y, z0);
      SolverContact c = point(a, b, p - ca, p - cb, Vec3::UnitZ());
      c.law = SolverContact::ELASTIC;
      c.compliance = Vec3::Constant(1.0 / (k * 0.25 * w * d * h * h));
      pts.push_back(c);
    }
}

std::vector<int> identity_order(std::size_t n)
{
  std::vector<int> o(n);
  for (std::size_t k = 0; k < n; k++) o[k] = int(k);
  return o;
}

// one step's solve, serially: the blocks of the elastic points (or none), the warm start, the sweeps
NlgsResult solve(std::vector<SolverContact> &pts, std::vector<SolverBody> &bodies, bool with_blocks, double tol,
                 int max_sweeps = 1000)
{
  BodyBlocks blocks;
  if (with_blocks) blocks.build(pts, bodies);
  const BodyBlocks *b = with_blocks ? &blocks : nullptr;
  prepare_points(pts, bodies, b);
  RankExchange serial;
  NlgsOptions opt;
  opt.tol = tol;
  opt.check_every = 1;
  opt.max_sweeps = max_sweeps;
  apply_warm_start(pts, bodies, serial, b);
  return nlgs_solve(pts, identity_order(pts.size()), bodies, opt, serial, long(pts.size()), b);
}

Vec3 face_force(const std::vector<SolverContact> &pts, int first, int count)
{
  Vec3 f = Vec3::Zero();
  for (int k = first; k < first + count; k++) f += pts[k].frame.transpose() * pts[k].r;
  return f;
}

}    // namespace

TEST(BodyBlocks, StiffPairRespondsAsOneRigidBody)
{
  // two unit cubes glued on their shared face z = 0; a contact point at a corner of the top cube
  std::vector<SolverBody> bodies = {box(1, 1, 1, 1), box(1, 1, 1, 1), SolverBody()};
  const Vec3 ca(0, 0, -0.5), cb(0, 0, 0.5);
  std::vector<SolverContact> pts;
  glue(pts, 0, 1, ca, cb, 1, 1, 0, 1e14, 1e-3);
  const Vec3 corner(0.5, 0.5, 1.0);
  pts.push_back(point(2, 1, Vec3::Zero(), corner - cb, Vec3(1, 1, 1).normalized()));
  BodyBlocks blocks;
  blocks.build(pts, bodies);
  ASSERT_EQ(blocks.nblocks(), 1);
  EXPECT_TRUE(blocks.solves(pts[0]));
  EXPECT_FALSE(blocks.solves(pts.back()));
  const Mat3 W = blocks.delassus(pts.back(), bodies);
  // the rigid 1 x 1 x 2 box of mass 2 centred at the origin
  const SolverBody rigid = box(2, 1, 1, 2);
  const Mat3 expect = delassus(pts.back().frame, body_response(rigid.inv_mass, rigid.inv_inertia, corner),
                               body_response(Mat3::Zero(), Mat3::Zero(), Vec3::Zero()));
  EXPECT_LT((W - expect).norm(), 1e-6 * expect.norm());
}

TEST(BodyBlocks, FacesShareALoadInProportionToTheirAreas)
{
  // a large face and a sliver a hundred times smaller between the same two cells, both centred
  // on the line of the pull
  const double h = 1e-4, k = 1e12, pull = 2.0;
  std::vector<SolverBody> bodies = {box(1, 1, 1, 1), box(1, 1, 1, 1)};
  bodies[0].v = Vec3(0, 0, -pull), bodies[1].v = Vec3(0, 0, pull);
  const Vec3 ca(0, 0, -0.5), cb(0, 0, 0.5);
  std::vector<SolverContact> pts;
  glue(pts, 0, 1, ca, cb, 0.8, 0.8, 0, k, h);      // area 0.64
  glue(pts, 0, 1, ca, cb, 0.9, 0.0064, 0, k, h);   // area 0.00576, a sliver
  EXPECT_TRUE(solve(pts, bodies, true, 1e-10).converged);
  const double large = -face_force(pts, 0, 4).z(), sliver = -face_force(pts, 4, 4).z();
  ASSERT_GT(large, 0.0);
  EXPECT_NEAR(sliver / large, 0.00576 / 0.64, 0.05 * 0.00576 / 0.64);
  // the bonds stop the pull within the step: momentum of each cell balances the bond impulses
  EXPECT_NEAR(large + sliver, pull - bodies[1].v.z(), 1e-7 * pull);
  EXPECT_LT(std::fabs(bodies[1].v.z() - bodies[0].v.z()), 1e-3 * pull);
}

TEST(BodyBlocks, GluedStackSettlesToItsStaticBondForce)
{
  // cube b glued on top of cube a, a resting on the ground (rigid contacts): step after step the
  // bond carries b's weight and the ground both weights
  const double g = 9.81, h = 1e-3, k = 1e9, ma = 1.0, mb = 3.0;
  std::vector<SolverBody> bodies = {SolverBody(), box(ma, 1, 1, 1), box(mb, 1, 1, 1)};
  Vec3 xa(0, 0, 0.5), xb(0, 0, 1.5);
  Vec3 va = Vec3::Zero(), vb = Vec3::Zero();
  double bond = 0.0, ground = 0.0;
  int sweeps = 0;
  Vec3 warm[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};    // the ground points' last impulses
  for (int step = 0; step < 300; step++) {
    std::vector<SolverContact> pts;
    for (double x : {-0.5, 0.5})
      for (double y : {-0.5, 0.5}) {
        SolverContact c = point(0, 1, Vec3(x, y, 0), Vec3(x, y, 0) - xa, Vec3::UnitZ());
        c.shift = std::max(0.0, xa.z() - 0.5) / h;
        c.r = warm[pts.size()];
        pts.push_back(c);
      }
    glue(pts, 1, 2, xa, xb, 1, 1, 1.0, k, h);
    // the spring's opening: the faces coincide at xb - xa = 1
    for (int p = 4; p < 8; p++) pts[p].bias = pts[p].frame * Vec3(0, 0, (xb - xa).z() - 1.0) / h;
    bodies[1].v = va + Vec3(0, 0, -g * h), bodies[2].v = vb + Vec3(0, 0, -g * h);
    bodies[1].w.setZero(), bodies[2].w.setZero();
    const NlgsResult res = solve(pts, bodies, true, 1e-10);
    ASSERT_TRUE(res.converged) << "step " << step;
    if (step >= 10) sweeps = std::max(sweeps, res.sweeps);
    for (int p = 0; p < 4; p++) warm[p] = pts[p].r;
    va = bodies[1].v, vb = bodies[2].v;
    xa += h * va, xb += h * vb;
    bond = face_force(pts, 4, 4).z() / h, ground = face_force(pts, 0, 4).z() / h;
  }
  EXPECT_NEAR(bond, mb * g, 1e-6 * mb * g);    // the bond holds b up
  EXPECT_NEAR(ground, (ma + mb) * g, 1e-6 * (ma + mb) * g);
  // the spring's static compression, m_b g / k S
  EXPECT_NEAR((xb - xa).z() - 1.0, -mb * g / k, 1e-3 * mb * g / k);
  EXPECT_LE(sweeps, 2);    // settled and warm started: the block needs no iteration
}

TEST(BodyBlocks, ElasticPointsSweptOneByOneReachTheSameSolution)
{
  // without blocks the elastic points are swept like any other: same converged impulses
  const double h = 1e-4, k = 1e8;
  auto run = [&](bool with_blocks) {
    std::vector<SolverBody> bodies = {box(1, 1, 1, 1), box(2, 1, 1, 1)};
    bodies[0].v = Vec3(0.1, 0, -1), bodies[1].v = Vec3(0, 0.3, 1);
    bodies[1].w = Vec3(0.5, 0, 0);
    std::vector<SolverContact> pts;
    glue(pts, 0, 1, Vec3(0, 0, -0.5), Vec3(0, 0, 0.5), 1, 0.5, 0, k, h);
    const NlgsResult res = solve(pts, bodies, with_blocks, 1e-12, 100000);
    EXPECT_TRUE(res.converged);
    std::vector<Vec3> r;
    for (const auto &c : pts) r.push_back(c.r);
    return std::make_pair(r, res.sweeps);
  };
  const auto [rb, nb] = run(true);
  const auto [rp, np] = run(false);
  for (std::size_t k = 0; k < rb.size(); k++) EXPECT_LT((rb[k] - rp[k]).norm(), 1e-6 * rb[k].norm());
  EXPECT_LE(nb, 2);    // a block alone is solved exactly
  EXPECT_GT(np, nb);
}

namespace {

// a column of three unit cubes of masses 1, 2 and 3 glued on their shared faces with bonds of
// stiffness k, and a contact point at a corner of the top cube
struct GluedColumn {
  std::vector<SolverBody> bodies = {box(1, 1, 1, 1), box(2, 1, 1, 1), box(3, 1, 1, 1), SolverBody()};
  std::vector<SolverContact> pts;
  explicit GluedColumn(double k, double h)
  {
    const Vec3 c[3] = {Vec3(0, 0, 0.5), Vec3(0, 0, 1.5), Vec3(0, 0, 2.5)};
    glue(pts, 0, 1, c[0], c[1], 1, 1, 1.0, k, h);
    glue(pts, 1, 2, c[1], c[2], 1, 1, 2.0, k, h);
    const Vec3 corner(0.5, -0.5, 3.0);
    pts.push_back(point(3, 2, Vec3::Zero(), corner - c[2], Vec3(1, 2, 3).normalized()));
  }
};

// the cells' velocities after impulse dr at the column's contact point, K^-1 stored as `how`,
// before and after the refinement that ends a step's sweeps
std::pair<std::vector<SolverBody>, std::vector<SolverBody>> kicked(GluedColumn col, BodyBlocks::Storage how,
                                                                   const Vec3 &dr)
{
  BodyBlocks blocks;
  blocks.build(col.pts, col.bodies, how);
  blocks.settle(col.pts, col.bodies);    // at rest, nothing to settle: the step's start
  blocks.apply_impulse(col.pts.back(), dr, col.bodies);
  const std::vector<SolverBody> swept = col.bodies;
  blocks.refine(col.bodies);
  return {swept, col.bodies};
}

// the largest relative velocity at the column's bond points, and the largest difference
// between the two sets of velocities there
std::pair<double, double> bond_velocities(const GluedColumn &col, const std::vector<SolverBody> &ref,
                                          const std::vector<SolverBody> &other)
{
  double largest = 0.0, diff = 0.0;
  for (std::size_t p = 0; p + 1 < col.pts.size(); p++) {
    const Vec3 u = relative_velocity(col.pts[p], ref);
    largest = std::max(largest, u.norm());
    diff = std::max(diff, (relative_velocity(col.pts[p], other) - u).norm());
  }
  return {largest, diff};
}

}    // namespace

TEST(BodyBlocks, FloatInverseGivesTheBondsTheExactVelocitiesOnceRefined)
{
  // bonds ~2,500 times stiffer than the cells' masses over h^2: as the sweeps see K^-1 (in
  // float) the bonds' opening velocities are off by 1e-7 of the cells' motion, i.e. by ~2,500
  // times more of themselves; refined, they are the exact K^-1's to the rounding of double
  const double k = 1e10, h = 1e-3;
  GluedColumn col(k, h);
  const Vec3 dr(0.3, -0.2, 1.0);
  const auto exact = kicked(col, BodyBlocks::Storage::in_double, dr).second;
  const auto [swept, refined] = kicked(col, BodyBlocks::Storage::in_float, dr);
  const auto [opening, before] = bond_velocities(col, exact, swept);
  const double after = bond_velocities(col, exact, refined).second;
  // the bonds do open a little: the test is not comparing zeros
  EXPECT_GT(opening, 1e-6 * exact[2].v.norm());
  EXPECT_LT(opening, 1e-2 * exact[2].v.norm());
  EXPECT_GT(before, 1e-6 * opening) << before / opening;
  EXPECT_LT(after, 1e-10 * opening) << after / opening;
  // the sweeps see the contact point's Delassus block as the exact K^-1 gives it, to float's rounding
  BodyBlocks be, bs;
  be.build(col.pts, col.bodies, BodyBlocks::Storage::in_double);
  bs.build(col.pts, col.bodies, BodyBlocks::Storage::in_float);
  const Mat3 We = be.delassus(col.pts.back(), col.bodies), Ws = bs.delassus(col.pts.back(), col.bodies);
  EXPECT_LT((Ws - We).norm(), 1e-6 * We.norm());
}

TEST(BodyBlocks, FloatInverseConservesMomentumOnceRefined)
{
  // an impulse on a block changes its momentum by the impulse and its angular momentum about
  // the contact point by nothing
  for (double k : {1e6, 1e10}) {
    GluedColumn col(k, 1e-3);
    const Vec3 dr(0.3, -0.2, 1.0);
    const auto after = kicked(col, BodyBlocks::Storage::in_float, dr).second;
    const double mass[3] = {1, 2, 3};
    const Vec3 centre[3] = {Vec3(0, 0, 0.5), Vec3(0, 0, 1.5), Vec3(0, 0, 2.5)};
    const Vec3 corner(0.5, -0.5, 3.0);
    Vec3 momentum = Vec3::Zero(), angular = Vec3::Zero();
    for (int i = 0; i < 3; i++) {
      momentum += mass[i] * after[i].v;
      angular += (centre[i] - corner).cross(mass[i] * after[i].v) +
          after[i].w.cwiseQuotient(after[i].inv_inertia.diagonal());
    }
    const Vec3 p = col.pts.back().frame.transpose() * dr;
    EXPECT_LT((momentum - p).norm(), 1e-12 * p.norm()) << "k " << k;
    EXPECT_LT(angular.norm(), 1e-12 * p.norm()) << "k " << k;
  }
}

TEST(BodyBlocks, InverseReadInFloatOnlyWhereItWouldNotFitTheCaches)
{
  // grains of 10 cells glued in a chain: 60 x 60 doubles (28.8 kB) of K^-1 each; by_size reads
  // them as in_float beyond FLOAT_BYTES of them, as in_double below
  auto sample = [](int ngrains) {
    std::vector<SolverBody> bodies(std::size_t(ngrains) * 10, box(1, 1, 1, 1));
    std::vector<SolverContact> pts;
    for (int g = 0; g < ngrains; g++)
      for (int i = 0; i + 1 < 10; i++) {
        SolverContact c = point(10 * g + i, 10 * g + i + 1, Vec3(0, 0, 0.5), Vec3(0, 0, -0.5), Vec3::UnitZ());
        c.law = SolverContact::ELASTIC;
        c.compliance = Vec3::Constant(1e-3);
        pts.push_back(c);
      }
    return std::make_pair(bodies, pts);
  };
  const int beyond = int(BodyBlocks::FLOAT_BYTES / (60.0 * 60.0 * sizeof(double))) + 1;
  for (int ngrains : {beyond - 2, beyond}) {
    const auto [bodies, pts] = sample(ngrains);
    double bytes[3];
    const BodyBlocks::Storage kinds[3] = {BodyBlocks::Storage::by_size, BodyBlocks::Storage::in_float,
                                          BodyBlocks::Storage::in_double};
    for (int k = 0; k < 3; k++) {
      BodyBlocks blocks;
      blocks.build(pts, bodies, kinds[k]);
      ASSERT_EQ(blocks.nblocks(), ngrains);
      bytes[k] = blocks.memory_bytes();
    }
    EXPECT_NE(bytes[1], bytes[2]);
    EXPECT_EQ(bytes[0], ngrains == beyond ? bytes[1] : bytes[2]) << ngrains << " grains";
  }
}
