// The one-contact Signorini-Coulomb solver: on random Delassus blocks of real contacts the
// answer satisfies the law exactly (complementarity, cone, sliding opposite to the velocity).
#include "core/delassus.h"
#include "core/cohesive_law.h"
#include "core/local_solver.h"
#include "core/random.h"

#include <gtest/gtest.h>

using namespace bcm;

namespace {
// the Delassus block of a random point contact between two random rigid bodies
Mat3 random_delassus(Rng &rng)
{
  Mat3 resp = Mat3::Zero();
  for (int body = 0; body < 2; ++body) {
    const double m = uniform(rng, 0.5, 2.0);
    const Quat q = random_rotation(rng);
    const Vec3 moments(uniform(rng, 0.05, 0.3), uniform(rng, 0.05, 0.3), uniform(rng, 0.05, 0.3));
    const Mat3 R = q.toRotationMatrix();
    const Mat3 iI = R * moments.cwiseInverse().asDiagonal() * R.transpose();
    const Vec3 r = 0.8 * unit_vector(rng);
    resp += body_response(Mat3::Identity() / m, iI, r);
  }
  return delassus(contact_frame(unit_vector(rng)), resp, Mat3::Zero());
}
}    // namespace

TEST(LocalSolver, SatisfiesSignoriniCoulombExactly)
{
  Rng rng(5);
  int counts[3] = {0, 0, 0};
  for (int trial = 0; trial < 20000; ++trial) {
    const Mat3 W = random_delassus(rng);
    const Vec3 b(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    const double mu = trial % 10 == 0 ? 0.0 : uniform(rng, 0.05, 1.0);
    Vec3 r;
    const ContactStatus st = signorini_coulomb(W, b, mu, r);
    counts[int(st)]++;
    const Vec3 u = b + W * r;
    const double scale = b.norm() + 1e-300;
    const double rt = std::hypot(r.x(), r.y()), ut = std::hypot(u.x(), u.y());
    EXPECT_GE(r.z(), 0.0);
    EXPECT_GE(u.z(), -1e-10 * scale);
    EXPECT_LE(std::fabs(r.z() * u.z()), 1e-10 * scale * (r.norm() + 1e-300));
    EXPECT_LE(rt, mu * r.z() * (1 + 1e-10) + 1e-300);
    if (st == ContactStatus::stick) EXPECT_LT(ut, 1e-10 * scale);
    if (st == ContactStatus::slide && mu > 0.0) {
      EXPECT_NEAR(rt, mu * r.z(), 1e-10 * r.norm());
      // U_t = -lambda r_t, lambda >= 0
      const double cross = u.x() * r.y() - u.y() * r.x(), dot = u.x() * r.x() + u.y() * r.y();
      EXPECT_LE(std::fabs(cross), 1e-8 * scale * r.norm()) << "trial " << trial;
      EXPECT_LE(dot, 1e-10 * scale * r.norm());
    }
  }
  // all three regimes were exercised
  EXPECT_GT(counts[0], 1000);
  EXPECT_GT(counts[1], 500);
  EXPECT_GT(counts[2], 1000);
}

TEST(LocalSolver, BlockOnFloorFrictionThreshold)
{
  // isotropic W (a point mass): stick while the tangential push is below mu times the normal
  const Mat3 W = Mat3::Identity();
  Vec3 r;
  EXPECT_EQ(signorini_coulomb(W, Vec3(0.3, 0.0, -1.0), 0.4, r), ContactStatus::stick);
  EXPECT_NEAR(r.x(), -0.3, 1e-15);
  EXPECT_NEAR(r.z(), 1.0, 1e-15);
  EXPECT_EQ(signorini_coulomb(W, Vec3(0.5, 0.0, -1.0), 0.4, r), ContactStatus::slide);
  EXPECT_NEAR(r.x(), -0.4, 1e-12);
  EXPECT_NEAR(r.z(), 1.0, 1e-12);
  EXPECT_EQ(signorini_coulomb(W, Vec3(0.5, 0.0, 0.2), 0.4, r), ContactStatus::open);
  EXPECT_EQ(r.norm(), 0.0);
}

TEST(CohesiveLaw, TrescaSatisfiesItsKKTConditions)
{
  Rng rng(12);
  int counts[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < 20000; ++trial) {
    const Mat3 W = random_delassus(rng);
    const Vec3 b(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    const double a = uniform(rng, 0.01, 0.5), c = uniform(rng, 0.01, 0.5);
    Vec3 r;
    const BondStatus st = cohesive_tresca(W, W.inverse(), b, a, c, r);
    counts[int(st)]++;
    const Vec3 u = b + W * r;
    const double tol = 1e-9 * (b.norm() + 1.0);
    const double rt = std::hypot(r.x(), r.y());
    EXPECT_GE(r.z(), -a - 1e-12);
    EXPECT_LE(rt, c + 1e-12);
    switch (st) {
      case BondStatus::glued: EXPECT_LT(u.norm(), tol); break;
      case BondStatus::tension_capped:
        EXPECT_NEAR(r.z(), -a, 1e-12);
        EXPECT_LT(std::hypot(u.x(), u.y()), tol);
        EXPECT_GE(u.z(), -tol);
        break;
      case BondStatus::shear_capped:
      case BondStatus::both_capped: {
        EXPECT_NEAR(rt, c, 1e-9);
        // the tangential velocity opposes the tangential impulse
        EXPECT_LE(std::fabs(u.x() * r.y() - u.y() * r.x()), 1e-7 * (u.norm() + 1e-12) * c);
        EXPECT_LE(u.x() * r.x() + u.y() * r.y(), tol);
        if (st == BondStatus::shear_capped) EXPECT_LT(std::fabs(u.z()), tol);
        else {
          EXPECT_NEAR(r.z(), -a, 1e-12);
          EXPECT_GE(u.z(), -tol);
        }
        break;
      }
    }
  }
  for (int k = 0; k < 4; ++k) EXPECT_GT(counts[k], 200) << k;
}

TEST(CohesiveLaw, MohrCoulombIsSignoriniCoulombShiftedByTheCohesion)
{
  // a point mass glued with cohesion a: holds a pull below a, and friction (c/a)(R_n + a)
  const Mat3 W = Mat3::Identity();
  Vec3 r;
  EXPECT_TRUE(cohesive_mohr_coulomb(W, W, Vec3(0.0, 0.0, 0.5), 1.0, 1.0, r));    // pulled by 0.5 < 1
  EXPECT_NEAR(r.z(), -0.5, 1e-15);
  EXPECT_FALSE(cohesive_mohr_coulomb(W, W, Vec3(0.0, 0.0, 1.5), 1.0, 1.0, r));   // pulled by 1.5 > 1
  EXPECT_NEAR(r.z(), -1.0, 1e-15);
  EXPECT_FALSE(cohesive_mohr_coulomb(W, W, Vec3(1.2, 0.0, 0.0), 1.0, 1.0, r));   // sheared past c
  EXPECT_NEAR(r.x(), -1.0, 1e-12);
}
