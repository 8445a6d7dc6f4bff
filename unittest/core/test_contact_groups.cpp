// Contact points solved in groups (the points between the same two bodies or blocks): the
// coupling a group iterates on is the bodies' true response, and a grouped solve of a stack of
// glued grains reaches the point-by-point solution, carrying the weight, in fewer sweeps.
#include "core/body_blocks.h"
#include "core/contact_groups.h"
#include "core/delassus.h"
#include "core/nlgs_solver.h"

#include "solver_bodies.h"

#include <gtest/gtest.h>

using namespace bcm;
using bcm_test::box;
using bcm_test::point;

namespace {

// the four corners of a w x w square in the plane z = z0 between a and b (centres ca, cb),
// centred between them in x: Coulomb contacts
void face(std::vector<SolverContact> &pts, int a, int b, const Vec3 &ca, const Vec3 &cb, double w, double z0)
{
  for (double x : {-0.5 * w, 0.5 * w})
    for (double y : {-0.5 * w, 0.5 * w}) {
      const Vec3 p(x + 0.5 * (ca.x() + cb.x()), y, z0);
      pts.push_back(point(a, b, p - ca, p - cb, Vec3::UnitZ()));
    }
}

// two grains of two unit cubes glued side by side (cells 1-2 and 3-4, stiffness k per unit area),
// grain 2 on grain 1 offset by half a cube, grain 1 on the ground (body 0); the upper grain is
// pushed sideways
std::vector<SolverContact> stack(std::vector<SolverBody> &bodies, double g, double h, double push)
{
  const double k = 1e9;
  bodies = {SolverBody(), box(1, 1, 1, 1), box(1, 1, 1, 1), box(2, 1, 1, 1), box(2, 1, 1, 1)};
  const Vec3 c1(-0.5, 0, 0.5), c2(0.5, 0, 0.5), c3(0, 0, 1.5), c4(1, 0, 1.5);
  std::vector<SolverContact> pts;
  for (const Vec3 &q : {Vec3(0.5, -0.5, -0.5), Vec3(0.5, 0.5, -0.5), Vec3(0.5, -0.5, 0.5), Vec3(0.5, 0.5, 0.5)}) {
    for (int pair = 0; pair < 2; pair++) {
      const Vec3 ca = pair ? c3 : c1, cb = pair ? c4 : c2;
      SolverContact c = point(pair ? 3 : 1, pair ? 4 : 2, q, q - (cb - ca), Vec3::UnitX());
      c.law = SolverContact::ELASTIC;
      c.compliance = Vec3::Constant(1.0 / (k * 0.25 * h * h));
      pts.push_back(c);
    }
  }
  face(pts, 0, 1, Vec3(-0.5, 0, 0), c1, 1, 0);    // the ground under cell 1
  face(pts, 0, 2, Vec3(0.5, 0, 0), c2, 1, 0);     // and under cell 2
  face(pts, 2, 3, c2, c3, 0.5, 1.0);              // cell 3 on cell 2 (their overlap is 1/2 x 1)
  face(pts, 2, 4, c2, c4, 0.5, 1.0);              // cell 4 on cell 2
  for (int b = 1; b <= 4; b++) bodies[b].v = Vec3(b >= 3 ? push : 0.0, 0, -g * h);
  return pts;
}

}    // namespace

TEST(ContactGroups, CouplingIsTheVelocityResponseToAnImpulse)
{
  std::vector<SolverBody> bodies;
  auto pts = stack(bodies, 9.81, 1e-3, 0.0);
  BodyBlocks blocks;
  blocks.build(pts, bodies);
  ASSERT_EQ(blocks.nblocks(), 2);
  std::vector<int> contacts;
  for (int k = 0; k < int(pts.size()); k++)
    if (!blocks.solves(pts[k])) contacts.push_back(k);
  for (int i : contacts)
    for (int j : contacts)
      for (int axis = 0; axis < 3; axis++) {
        std::vector<SolverBody> moved = bodies;
        const Vec3 before = relative_velocity(pts[i], moved);
        blocks.apply_impulse(pts[j], Vec3::Unit(axis), moved);
        const Vec3 response = relative_velocity(pts[i], moved) - before;
        const Mat3 W = blocks.coupling(pts[i], pts[j], bodies);
        EXPECT_LT((W.col(axis) - response).norm(), 1e-9 * (1.0 + response.norm())) << i << " " << j;
      }
  // the coupling of a point with itself is its Delassus block
  EXPECT_LT((blocks.coupling(pts[contacts[0]], pts[contacts[0]], bodies) - blocks.delassus(pts[contacts[0]], bodies)).norm(),
            1e-12 * blocks.delassus(pts[contacts[0]], bodies).norm());
}

TEST(ContactGroups, GroupedSolveCarriesTheWeightInFewerSweeps)
{
  const double g = 9.81, h = 1e-3, push = 0.002;
  auto run = [&](int inner, double tol) {
    std::vector<SolverBody> bodies;
    auto pts = stack(bodies, g, h, push);
    BodyBlocks blocks;
    blocks.build(pts, bodies);
    prepare_points(pts, bodies, &blocks);
    RankExchange serial;
    NlgsOptions opt;
    opt.tol = tol;
    opt.check_every = 1;
    opt.max_sweeps = 200000;
    opt.group_inner = inner;
    std::vector<int> order(pts.size());
    for (int k = 0; k < int(pts.size()); k++) order[k] = k;
    apply_warm_start(pts, bodies, serial, &blocks);
    const NlgsResult res = nlgs_solve(pts, order, bodies, opt, serial, long(pts.size()), &blocks);
    EXPECT_TRUE(res.converged) << "inner " << inner;
    ContactGroups groups;
    std::vector<int> swept;
    for (int k = 0; k < int(pts.size()); k++)
      if (!blocks.solves(pts[k])) swept.push_back(k);
    groups.build(pts, swept, bodies, &blocks);
    EXPECT_EQ(groups.ngroups(), 2);    // grain 1 on the ground, grain 2 on grain 1
    Vec3 ground = Vec3::Zero(), upper = Vec3::Zero();
    for (int k = 8; k < 16; k++) ground += pts[k].frame.transpose() * pts[k].r;
    for (int k = 16; k < 24; k++) upper += pts[k].frame.transpose() * pts[k].r;
    return std::make_tuple(ground, upper, res.sweeps, bodies[3].v.x());
  };
  const auto [ground0, upper0, sweeps0, slide0] = run(0, 1e-6);
  const auto sweeps1 = std::get<2>(run(20, 1e-6));
  // the physics on a tighter solve: the stopping test bounds a sweep's change, not the distance
  // to the solution, which at tol 1e-6 is a few times 1e-6 when the sweeps slow down (the
  // resultants below then depend on the last bits of K^-1); it falls with the tolerance
  const auto [ground1, upper1, tight_sweeps, slide1] = run(20, 1e-8);
  (void)tight_sweeps;
  // momentum: the ground stops both grains' fall (mass 6), the lower grain the upper one's (4)
  EXPECT_NEAR(ground1.z(), 6.0 * g * h, 1e-6 * 6.0 * g * h);
  EXPECT_NEAR(upper1.z(), 4.0 * g * h, 1e-6 * 4.0 * g * h);
  // the push is below mu g h: friction stops the upper grain within the step (its cells move
  // apart by the bond's elastic strain only)
  EXPECT_LT(std::fabs(slide1), 1e-2 * push);
  EXPECT_NEAR(-upper1.x(), 4.0 * push, 1e-2 * 4.0 * push);
  // the same resultants as point by point, to ten times the tolerance
  EXPECT_LT((ground1 - ground0).norm(), 1e-5 * ground0.norm());
  EXPECT_LT((upper1 - upper0).norm(), 1e-5 * upper0.norm());
  // the load shared by each grain's eight points is set by its elasticity: point by point this
  // takes tens of thousands of sweeps, in groups several times fewer
  EXPECT_LT(3 * sweeps1, sweeps0);
  std::printf("sweeps to tol 1e-6: point by point %d, grouped %d\n", sweeps0, sweeps1);
}
