// fix bcm/nscd: contact dynamics of rigid cells checked against analytic answers (free fall,
// rest, sliding on an incline, a stack, a plastic impact), a poured pile (rest, containment,
// interpenetration, a stress-controlled lid, the same packing on 1, 2 and 4 ranks) and restarts.
#include "atom.h"
#include "comm.h"
#include "atom_vec_body.h"
#include "body_bcm_cell.h"
#include "input.h"
#include "neighbor.h"
#include "lammps.h"
#include "modify.h"
#include "fix.h"
#include "compute.h"
#include "variable.h"

#include "core/primitives.h"

#include "bcm_testing.h"
#include "testing/core.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mpi.h>
#include <sstream>

using namespace LAMMPS_NS;

extern bool verbose;    // main.cpp

namespace {

struct Box {
  double x, y, z;    // centre
  int grain = 0;     // molecule ID; 0: one grain per cube
};

// axis-aligned unit cubes (edge 1, density 1: mass 1) at the given centres
void write_cubes(const std::string &file, const std::vector<Box> &cubes, double L, double H)
{
  std::ofstream out(file);
  out << "cubes\n\n" << cubes.size() << " atoms\n1 atom types\n" << cubes.size() << " bodies\n0 bonds\n1 bond types\n\n"
      << -L << " " << L << " xlo xhi\n" << -L << " " << L << " ylo yhi\n" << -1.0 << " " << H << " zlo zhi\n\n"
      << "Masses\n\n1 1.0\n\nAtoms # hybrid\n\n";
  for (std::size_t i = 0; i < cubes.size(); ++i)
    out << fmt::format("{} 1 {:.17g} {:.17g} {:.17g} 1 1.0 {}\n", i + 1, cubes[i].x, cubes[i].y, cubes[i].z,
                       cubes[i].grain > 0 ? cubes[i].grain : int(i + 1));
  out << "\nBodies\n\n";
  const bcm::Polyhedron c = bcm::make_box(1, 1, 1);
  int nint = 2 + int(c.faces.size());
  for (const auto &f : c.faces) nint += int(f.size());
  for (std::size_t i = 0; i < cubes.size(); ++i) {
    out << i + 1 << " " << nint << " " << 3 * c.vertices.size() << "\n" << c.vertices.size() << " " << c.faces.size();
    for (const auto &f : c.faces) out << " " << f.size();
    out << "\n";
    for (const auto &f : c.faces)
      for (int v : f) out << v + 1 << " ";
    out << "\n";
    for (const auto &v : c.vertices) out << fmt::format("{:.17g} {:.17g} {:.17g}\n", v.x(), v.y(), v.z());
  }
}

const std::string style = "units lj\n"
                          "atom_style hybrid body bcm/cell bond\n"
                          "atom_modify map array\n"
                          "boundary f f f\n"
                          "comm_modify vel yes\n";

struct CellState {
  double x[3], v[3];
};

std::map<tagint, CellState> gather(LAMMPS *lmp, MPI_Comm comm)
{
  Atom *atom = lmp->atom;
  std::vector<double> buf;
  for (int i = 0; i < atom->nlocal; ++i) {
    buf.push_back(atom->tag[i]);
    for (int d = 0; d < 3; ++d) buf.push_back(atom->x[i][d]);
    for (int d = 0; d < 3; ++d) buf.push_back(atom->v[i][d]);
  }
  const std::vector<double> all = bcm_testing::allgather(buf, comm);
  std::map<tagint, CellState> out;
  for (std::size_t m = 0; m < all.size(); m += 7) {
    CellState &c = out[tagint(all[m])];
    for (int d = 0; d < 3; ++d) c.x[d] = all[m + 1 + d], c.v[d] = all[m + 4 + d];
  }
  return out;
}

double fix_vector(LAMMPS *lmp, const char *id, int k)
{
  return lmp->modify->get_fix_by_id(id)->compute_vector(k);
}

// the poured pile: 200 random convex cells (hulls of 20 points on a sphere, d in [0.8, 1.2])
// on a lattice, poured into an 8 x 8 box; walls on the floor and the four sides
std::string pile_input(const std::string &extra_fix = "", int steps = 1000)
{
  return style +
      "region box block 0 8 0 8 0 12\n"
      "create_box 1 box bond/types 1 extra/bond/per/atom 4\n"
      "mass 1 1.0\n"
      "neighbor 0.2 bin\n"
      "neigh_modify every 1 delay 0 check yes\n"
      "create_grains 200 box 11 cells 1 vertices 20 diameter 0.8 1.2 spacing 1.2\n"
      "fix g all gravity 1.0 vector 0 0 -1\n"
      "fix nscd all bcm/nscd mu 0.4 tol 1e-3 alert 0.1 wall zlo fixed 0.0 wmu 0.4 wall xlo fixed 0.0 wall xhi fixed 8.0 "
      "wall ylo fixed 0.0 wall yhi fixed 8.0 " +
      extra_fix +
      "\n"
      "timestep 0.01\n"
      "thermo 100\n"
      "run " +
      std::to_string(steps) + " post no\n";
}

// 30 cells poured into a 4 x 4 box under a lid moving down: the sample of the restart and
// fix_modify tests, with `keys` added to fix bcm/nscd's keywords
std::string lid_pile_setup()
{
  return style +
      "region box block 0 4 0 4 0 12\n"
      "create_box 1 box bond/types 1 extra/bond/per/atom 4\n"
      "mass 1 1.0\n"
      "create_grains 30 box 3 cells 1 vertices 20 diameter 0.8 1.2 spacing 1.2\n";
}

std::string lid_pile_fixes(const std::string &keys = "")
{
  return "neighbor 0.2 bin\nneigh_modify every 1 delay 0 check yes\n"
         "fix g all gravity 1.0 vector 0 0 -1\n"
         "fix nscd all bcm/nscd mu 0.4 tol 1e-4 alert 0.05 wall zlo fixed 0.0 wall xlo fixed 0.0 "
         "wall xhi fixed 4.0 wall ylo fixed 0.0 wall yhi fixed 4.0 wall zhi velocity 11.0 -0.5" +
      (keys.empty() ? "" : " " + keys) + "\ntimestep 0.005\n";
}

// 8 glued grains of 10 cells (the paper's parameters, breakable bonds) falling into a 2.5 mm box
// for `steps`: `setup` after the atom style's settings, `keys` among fix bcm/nscd's keywords
std::string glued_grains_input(const std::string &setup, const std::string &keys, int steps)
{
  return "clear\nunits si\natom_style hybrid body bcm/cell bond\natom_modify map array\nboundary f f f\n"
         "comm_modify vel yes\nnewton on\nspecial_bonds lj 1 1 1 coul 1 1 1\n" +
      setup +
      "\nregion box block 0 0.0025 0 0.0025 0 0.005\n"
      "create_box 1 box bond/types 1 extra/bond/per/atom 24 extra/special/per/atom 60\nmass 1 1.0\n"
      "region top block 0 0.0025 0 0.0025 0.0008 0.005\n"
      "create_grains 8 top 2017 cells 10 disorder 0.25 vertices 30 diameter 0.0008 0.0012 density 2650 "
      "spacing 0.00125\nbond_style bcm\nbond_coeff 1 1e6 1e6\n"
      "neighbor 0.0001 bin\nneigh_modify every 1 delay 0 check no\n"
      "fix g all gravity 9.81 vector 0 0 -1\n"
      "fix nscd all bcm/nscd mu 0.4 " +
      keys +
      " wall zlo fixed 0 wall xlo fixed 0 wall xhi fixed 0.0025 wall ylo fixed 0 wall yhi fixed 0.0025\n"
      "timestep 2e-5\nrun " +
      std::to_string(steps) + " post no";
}

// the largest difference of a cell's position between two states
double max_dx(const std::map<tagint, CellState> &a, const std::map<tagint, CellState> &b)
{
  double dx = 0.0;
  for (const auto &[tag, c] : a)
    for (int d = 0; d < 3; ++d) dx = std::max(dx, std::fabs(c.x[d] - b.at(tag).x[d]));
  return dx;
}

}    // namespace

class FixNSCDTest : public bcm_testing::Test {
 protected:
  const char *name() const override { return "nscd"; }
  // cubes read from a data file, then `forces` (fixes adding forces come first), then the fix
  void cubes(const std::vector<Box> &list, const std::string &fix, const std::string &forces = "")
  {
    const std::string file = prefix + "cubes.data";
    if (me == 0) write_cubes(file, list, 4.0, 12.0);
    MPI_Barrier(MPI_COMM_WORLD);
    run(style + "read_data " + file + "\n" + forces + "\nfix nscd all bcm/nscd " + fix);
  }
  double vec(int k) { return fix_vector(lmp, "nscd", k); }
  std::map<tagint, CellState> state() { return gather(lmp, MPI_COMM_WORLD); }
};

TEST_F(FixNSCDTest, FreeFallIsExactForTheThetaScheme)
{
  for (double theta : {0.5, 0.75, 1.0}) {
    run("clear");
    const std::string file = prefix + "one.data";
    if (me == 0) write_cubes(file, {{0.0, 0.0, 5.0}}, 4.0, 12.0);
    MPI_Barrier(MPI_COMM_WORLD);
    run(style + "read_data " + file + "\nvelocity all set 0.1 0 0.3\nfix g all gravity 2.0 vector 0 0 -1\n" +
        "fix nscd all bcm/nscd theta " + std::to_string(theta) + "\ntimestep 0.01\nrun 100 post no");
    const auto s = state();
    const double h = 0.01, g = 2.0, n = 100;
    // x_{k+1} = x_k + h v_k + theta h^2 (-g): z_n = z0 + n h vz0 - g h^2 (n(n-1)/2 + n theta)
    EXPECT_NEAR(s.at(1).v[2], 0.3 - g * n * h, 1e-13);
    EXPECT_NEAR(s.at(1).x[2], 5.0 + n * h * 0.3 - g * h * h * (n * (n - 1) / 2 + n * theta), 1e-12) << theta;
    EXPECT_NEAR(s.at(1).x[0], 0.1 * n * h, 1e-13);
    EXPECT_EQ(vec(2), 0.0);    // no contact
  }
}

TEST_F(FixNSCDTest, CubeAtRestCarriesItsWeightWithoutDrift)
{
  cubes({{0.3, -0.2, 0.5}}, "wall zlo fixed 0.0", "fix g all gravity 1.5 vector 0 0 -1");
  run("timestep 0.01\nrun 10000 post no");
  const auto s = state();
  // documented bound: the resting contact drifts by the NLGS tolerance only, < 1e-9 d per 1e4 steps
  EXPECT_NEAR(s.at(1).x[2], 0.5, 1e-9);
  EXPECT_NEAR(s.at(1).x[0], 0.3, 1e-12);
  EXPECT_LT(std::fabs(s.at(1).v[2]), 1e-12);
  EXPECT_NEAR(vec(10), 1.5, 1e-10);    // floor force = m g, m = 1
  EXPECT_EQ(vec(3), 4.0);              // four points: the bottom face's corners
  EXPECT_EQ(vec(4), 0.0);              // every step converged
}

TEST_F(FixNSCDTest, BlockOnAnInclineSticksOrSlidesAtTheCoulombRate)
{
  const double mu = 0.3, g = 1.0, h = 0.01;
  for (double deg : {10.0, 25.0}) {
    run("clear");
    const double a = deg * M_PI / 180.0;
    // tilting the floor = tilting gravity: g (sin a, 0, -cos a)
    cubes({{0.0, 0.0, 0.5}}, fmt::format("mu {} tol 1e-8 wall zlo fixed 0.0 wmu {}", mu, mu),
          fmt::format("fix g all gravity {} vector {:.17g} 0 {:.17g}", g, std::sin(a), -std::cos(a)));
    run(fmt::format("timestep {}\nrun 100 post no", h));
    const double v1 = state().at(1).v[0];
    run("run 100 post no");
    const double v2 = state().at(1).v[0];
    const double accel = (v2 - v1) / (100 * h);
    if (std::tan(a) < mu) {
      EXPECT_LT(std::fabs(v2), 1e-10) << deg;
    } else {
      const double expect = g * (std::sin(a) - mu * std::cos(a));
      EXPECT_NEAR(accel / expect, 1.0, 0.01) << deg;
    }
    EXPECT_NEAR(state().at(1).x[2], 0.5, 1e-9);
  }
}

TEST_F(FixNSCDTest, StackOfFiveCubesStaysAtRest)
{
  std::vector<Box> stack;
  for (int k = 0; k < 5; ++k) stack.push_back({0.0, 0.0, 0.5 + k});
  cubes(stack, "wall zlo fixed 0.0 tol 1e-6 sweeps 5000", "fix g all gravity 1.0 vector 0 0 -1");
  run("timestep 0.01\nrun 1000 post no");
  const auto s = state();
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(s.at(k + 1).x[2], 0.5 + k, 2e-8) << "cube " << k + 1;    // NLGS tolerance 1e-6
    EXPECT_LT(std::fabs(s.at(k + 1).v[2]), 1e-9);
  }
  EXPECT_NEAR(vec(10), 5.0, 1e-4);    // floor carries all five
  EXPECT_EQ(vec(4), 0.0);
}

// the pairs that can touch before the neighbour list is rebuilt are all kept: a cube falls onto
// another from beyond their bounding spheres' reach, under a skin so large that the list is not
// rebuilt before they touch (a drop of 1.1 against half the skin, 1.5)
TEST_F(FixNSCDTest, ACubeFallingOntoAnotherWithinTheSkinIsCaught)
{
  cubes({{0.0, 0.0, 0.5}, {0.0, 0.0, 2.6}}, "wall zlo fixed 0.0 tol 1e-8",
        "neighbor 3.0 bin\nneigh_modify every 1 delay 0 check yes\nfix g all gravity 1.0 vector 0 0 -1");
  run("timestep 0.01\nrun 400 post no");
  EXPECT_EQ(lmp->neighbor->lastcall, 0);    // built once, at the setup
  const auto s = state();
  EXPECT_NEAR(s.at(2).x[2], 1.5, 1e-6);
  EXPECT_LT(std::fabs(s.at(2).v[2]), 1e-6);
  EXPECT_NEAR(s.at(1).x[2], 0.5, 1e-6);
}

TEST_F(FixNSCDTest, PlasticImpactDoesNotBounce)
{
  cubes({{0.0, 0.0, 1.0}}, "wall zlo fixed 0.0 alert 0.2 tol 1e-8", "fix g all gravity 1.0 vector 0 0 -1");
  run("timestep 0.01");
  // falls 0.5: impact speed ~1; after it the cube never moves up
  double vmax_after = -1.0;
  bool landed = false;
  for (int k = 0; k < 200; ++k) {
    run("run 1 post no");
    const auto s = state();
    if (vec(3) > 0) landed = true;
    if (landed) vmax_after = std::max(vmax_after, s.at(1).v[2]);
  }
  EXPECT_TRUE(landed);
  EXPECT_LE(vmax_after, 1e-8);    // of an impact speed of 1
  EXPECT_NEAR(state().at(1).x[2], 0.5, 1e-6);
  EXPECT_LT(std::fabs(state().at(1).v[2]), 1e-6);
}

// The energy account (outputs after the walls: kinetic, work of external forces, of moving
// walls, dissipated, balance residual): a cube dropped by 0.5 onto the floor dissipates exactly
// the work of gravity, m g 0.5; in a poured pile the balance closes at every step and the
// dissipation never decreases beyond the solver's tolerance
TEST_F(FixNSCDTest, EnergyAccountClosesAndDissipationNeverDecreases)
{
  cubes({{0.0, 0.0, 1.0}}, "wall zlo fixed 0.0 alert 0.2 tol 1e-8", "fix g all gravity 1.0 vector 0 0 -1");
  run("timestep 0.01");
  const int E = 8 + 3;    // one wall
  for (int k = 0; k < 200; ++k) {
    const double before = vec(E + 3);
    run("run 1 post no");
    EXPECT_LT(std::fabs(vec(E + 4)), 1e-12) << "step " << k;
    EXPECT_GE(vec(E + 3) - before, -1e-12) << "step " << k;
  }
  EXPECT_NEAR(vec(E + 1), 0.5, 1e-6);    // m g dz, theta = 0.5
  EXPECT_NEAR(vec(E + 3), 0.5, 1e-6);    // all of it dissipated: the cube is at rest
  EXPECT_LT(vec(E + 0), 1e-12);
  EXPECT_EQ(vec(E + 2), 0.0);            // a fixed wall does no work

  run("clear");
  run(pile_input("", 0));
  const int P = 8 + 3 * 5;
  double worst_residual = 0.0, worst_drop = 0.0, work = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double before = vec(P + 3);
    run("run 1 post no");
    work = std::max(work, vec(P + 1));
    worst_residual = std::max(worst_residual, std::fabs(vec(P + 4)));
    worst_drop = std::max(worst_drop, before - vec(P + 3));
  }
  ASSERT_GT(work, 0.0);
  EXPECT_LT(worst_residual, 1e-12 * work);
  // the solver's tolerance (1e-3 here) of the work done in the run
  EXPECT_LT(worst_drop, 1e-3 * work) << "dissipation fell by " << worst_drop << " of a work " << work;
  EXPECT_GT(vec(P + 3), 0.0);
}

TEST_F(FixNSCDTest, PouredPileComesToRestAndALidReachesItsStress)
{
  // 15 time units: the pour is chaotic, and at 10 an avalanche can still be under way on some
  // trajectories (up to 8e-4 M g d seen on 2 ranks); at 15 the pile is at rest
  run(pile_input("", 1500));
  // at rest: kinetic energy a tiny fraction of the potential energy released
  run("variable ke equal ke*atoms\nvariable m equal mass(all)");
  const double ke = lmp->input->variable->compute_equal("v_ke");
  const double mass = lmp->input->variable->compute_equal("v_m");
  EXPECT_LT(ke, 5e-4 * mass * 1.0 * 1.0);    // of M g d, g = d = 1
  const auto s = state();
  ASSERT_EQ(s.size(), 200u);
  for (const auto &[tag, c] : s) {
    EXPECT_GT(c.x[2], 0.0);
    for (int d = 0; d < 2; ++d) EXPECT_TRUE(c.x[d] > 0.0 && c.x[d] < 8.0) << "cell " << tag;
  }
  const double gap = vec(7);
  if (me == 0)
    std::fprintf(stderr, "[ pile ] deepest interpenetration %.3g d, %g contact points, %g sweeps\n", -gap, vec(3),
                 vec(0));
  // what remains of the impacts of the pouring at tol 1e-3: 0.3% to 2.5% of the grain size over
  // trajectories that differ by rounding (the pouring is chaotic), not growing
  EXPECT_GT(gap, -0.05);

  // a stress-controlled lid just above the pile: its force reaches sigma A
  run("variable ztop equal bound(all,zmax)+0.8\n"
      "unfix nscd\n"
      "fix nscd all bcm/nscd mu 0.4 tol 1e-3 alert 0.1 wall zlo fixed 0.0 wmu 0.4 wall xlo fixed 0.0 wall xhi fixed 8.0 "
      "wall ylo fixed 0.0 wall yhi fixed 8.0 wall zhi stress ${ztop} 1.0 mass 5\n"
      "run 400 post no");
  if (me == 0)
    std::fprintf(stderr, "[ pile ] lid at %.4f, velocity %.3g, force %.5g (target %g)\n", vec(8 + 15), vec(9 + 15),
                 vec(10 + 15), 64.0);
  EXPECT_NEAR(vec(8 + 5 * 3 + 2) / (1.0 * 64.0), 1.0, 0.01);    // zhi is the 6th wall
  // the lid still creeps as the pile compacts under it, slowly: |v| << sqrt(g d) = 1
  EXPECT_LT(std::fabs(vec(8 + 5 * 3 + 1)), 0.02);
}

TEST_F(FixNSCDTest, StressWallWithASpeedLimitApproachesAtItAndThenCarriesItsStress)
{
  // a lid of mass 1 at stress 1 over the 8 x 8 box would accelerate at 64; capped at vmax 0.1 it
  // moves at 0.1 from the first step (64 h > 0.1), then rests on the cube with force sigma A
  const double h = 0.01, vmax = 0.1, z0 = 1.05;
  cubes({{0.0, 0.0, 0.5}}, "wall zlo fixed 0.0 wall zhi stress 1.05 1.0 mass 1 vmax 0.1 tol 1e-10",
        "fix g all gravity 1.0 vector 0 0 -1");
  run("timestep 0.01\nrun 10 post no");
  const int lid = 8 + 3;    // the second wall: position, velocity, force
  EXPECT_NEAR(vec(lid + 1), -vmax, 1e-15);
  // theta = 0.5: the first step moves by h vmax / 2, the others by h vmax
  EXPECT_NEAR(vec(lid), z0 - 9.5 * h * vmax, 1e-13);
  EXPECT_EQ(vec(lid + 2), 0.0);    // not yet on the cube
  const int E = 8 + 3 * 2;
  double worst_residual = 0.0;
  for (int k = 0; k < 300; ++k) {
    run("run 1 post no");
    worst_residual = std::max(worst_residual, std::fabs(vec(E + 4)));
  }
  // the brake's work is in the account: the balance closes as for the other walls
  EXPECT_LT(worst_residual, 1e-10);
  EXPECT_NEAR(vec(lid), 1.0, 1e-6);                // on the cube's top face
  EXPECT_NEAR(vec(lid + 2), 64.0, 1e-6);           // sigma A
  EXPECT_NEAR(vec(8 + 2), 65.0, 1e-6);             // the floor: sigma A and the cube's weight
  EXPECT_LT(std::fabs(vec(lid + 1)), 1e-9);
  // without the limit the lid hits the cube within the first step instead
  run("clear");
  cubes({{0.0, 0.0, 0.5}}, "wall zlo fixed 0.0 wall zhi stress 1.05 1.0 mass 1 tol 1e-10",
        "fix g all gravity 1.0 vector 0 0 -1");
  run("timestep 0.01\nrun 10 post no");
  EXPECT_GT(vec(lid + 2), 0.0);
}

TEST_F(FixNSCDTest, PackingIsTheSameOnOneRankAndOnAll)
{
  if (nprocs == 1) GTEST_SKIP() << "compares a run on all ranks with one on rank 0 alone";
  const std::string input = pile_input() + "variable zbar equal xcm(all,z)\n";
  run(input);
  const double zbar = lmp->input->variable->compute_equal("v_zbar");
  double zsolo = 0.0;
  if (me == 0) {
    auto *solo = bcm_testing::solo_lammps();
    bcm_testing::run_lines(solo, input);
    zsolo = solo->input->variable->compute_equal("v_zbar");
    delete solo;
    // packing fraction = V_s / (A 2 zbar), as the mean heights
    std::fprintf(stderr, "[ pile ] mean height on %d ranks %.6f, on 1 rank %.6f\n", nprocs, zbar, zsolo);
  }
  MPI_Bcast(&zsolo, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  // the pouring is chaotic (trajectories that differ by rounding part by step 150): each rank
  // count pours another pile of the same statistics. Over builds and rank counts the mean height
  // has ranged over 0.987-1.026 (at most 3.9% apart); a lost coupling between ranks (ghost
  // contacts or impulses missed) would let the pile sink into itself far more
  EXPECT_NEAR(zbar / zsolo, 1.0, 0.05);
}

TEST_F(FixNSCDTest, RestartContinuesIdentically)
{
  const std::string setup = lid_pile_setup(), fixes = lid_pile_fixes();
  run(setup + fixes + "run 300 post no");
  const auto a = state();
  const double lid_a = vec(8 + 5 * 3), force_a = vec(8 + 5 * 3 + 2);
  const std::string file = prefix + "nscd.restart";
  run("clear\n" + setup + fixes + "run 150 post no\nwrite_restart " + file);
  run("clear\nread_restart " + file + "\ncomm_modify vel yes\n" + fixes + "run 150 post no");
  const auto b = state();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_LT(max_dx(a, b), 1e-12);
  EXPECT_DOUBLE_EQ(vec(8 + 5 * 3), lid_a);
  EXPECT_NEAR(vec(8 + 5 * 3 + 2), force_a, 1e-9 * std::fabs(force_a) + 1e-12);
}

// LAMMPS reorders the atoms (its spatial sort, migrations, restarts); the points are taken in
// the order of their cells' IDs, so glued grains (blocks of 10 cells, their K assembled from the
// points) settle into a box bit for bit the same whether the atoms are sorted or not, also in
// tiles of space (order random/tile)
TEST_F(FixNSCDTest, GluedGrainsMoveTheSameWhateverTheAtomOrder)
{
  for (const std::string order : {"order random", "order random/tile tile 0.001"}) {
    SCOPED_TRACE(order);
    auto settle = [&](const std::string &sort) {
      run(glued_grains_input(sort, "tol 1e-4 " + order, 300));
      return state();
    };
    // whether this rank's cells are stored in the order of their IDs
    auto in_id_order = [&] { return std::is_sorted(lmp->atom->tag, lmp->atom->tag + lmp->atom->nlocal); };
    const auto unsorted = settle("atom_modify sort 0 0.0");
    if (nprocs == 1) EXPECT_TRUE(in_id_order());    // as created (on several ranks, as migrated)
    // sorted into bins of a fifth of a cell at every step (the lists are rebuilt every step)
    const auto sorted = settle("atom_modify sort 1 0.00015");
    int reordered = !in_id_order(), any = 0;
    MPI_Allreduce(&reordered, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    EXPECT_EQ(any, 1);
    ASSERT_EQ(unsorted.size(), 80u);
    ASSERT_EQ(sorted.size(), 80u);
    double moved = 0.0;
    for (const auto &[tag, c] : sorted) moved = std::max(moved, std::fabs(c.v[2]));
    EXPECT_GT(moved, 1e-3);    // still falling or settling: the points are in play
    EXPECT_EQ(max_dx(unsorted, sorted), 0.0);
  }
}

// the sweeps may read each grain's K^-1 in float (inverse float, where a rank's K^-1 are large);
// the step's ends are exact (core/body_blocks.h), so glued grains settling into a box move as
// with K^-1 in double, to the solver's tolerance, on one rank and on several
TEST_F(FixNSCDTest, GluedGrainsMoveAlikeWithTheirInverseInFloatOrInDouble)
{
  auto settle = [&](const std::string &inverse) {
    run(glued_grains_input("", "tol 1e-6 order random inverse " + inverse, 1000));
    return state();
  };
  const auto in_double = settle("double"), in_float = settle("float");
  ASSERT_EQ(in_double.size(), 80u);
  const double dx = max_dx(in_double, in_float), grain = 0.001;
  std::fprintf(stderr, "[ inverse ] float against double: %.3g m\n", dx);
  // the grains have landed and pushed on each other through their blocks: the float copy was
  // read, and the paths part by less than a millionth of a grain
  EXPECT_GT(dx, 0.0);
  EXPECT_LT(dx, 1e-6 * grain);
}

// fix balance moves the ranks' cuts during a run; a restart puts them back, or the ranks would
// sweep other sets of points in their phases. The balance stops at step 150 (fix balance itself
// rebalances at the start of every run, which rounds the positions: see the fix's doc page)
TEST_F(FixNSCDTest, RestartPutsBackTheRanksCuts)
{
  const std::string setup = lid_pile_setup(), balance = "fix lb all balance 40 1.0 shift z 10 1.0\n";
  const std::string fixes = lid_pile_fixes("order random seed 3");
  run(setup + balance + fixes + "run 150 post no\nunfix lb\nrun 100 post no");
  const auto a = state();
  const double lid_a = vec(8 + 5 * 3);
  const std::string file = prefix + "balanced.restart";
  run("clear\n" + setup + balance + fixes + "run 150 post no\nwrite_restart " + file);
  run("clear\nread_restart " + file + "\ncomm_modify vel yes\n" + fixes + "run 100 post no");
  const auto b = state();
  // the balance had moved the cuts off the regular grid
  bool moved = false;
  const double *split[3] = {lmp->comm->xsplit, lmp->comm->ysplit, lmp->comm->zsplit};
  for (int d = 0; d < 3; d++)
    for (int k = 1; k < lmp->comm->procgrid[d]; k++)
      moved = moved || std::fabs(split[d][k] - double(k) / lmp->comm->procgrid[d]) > 1e-3;
  EXPECT_EQ(moved, nprocs > 1);
  ASSERT_EQ(a.size(), b.size());
  if (me == 0) std::fprintf(stderr, "[ balance ] largest difference after the restart %.3g\n", max_dx(a, b));
  EXPECT_LT(max_dx(a, b), 1e-12);
  EXPECT_DOUBLE_EQ(vec(8 + 5 * 3), lid_a);
}

// fix_modify changes the solver between runs as a restart with the new keywords would: the
// walls and the contact history carry over
TEST_F(FixNSCDTest, FixModifyChangesTheSolverBetweenRunsAsARestartWould)
{
  const std::string setup = lid_pile_setup(), keys = "order random seed 5 check 5";
  run(setup + lid_pile_fixes() + "run 300 post no");
  const auto plain = state();
  run("clear\n" + setup + lid_pile_fixes() + "run 150 post no\nfix_modify nscd " + keys + "\nrun 150 post no");
  const auto modified = state();
  const double lid = vec(8 + 5 * 3);
  const std::string file = prefix + "modify.restart";
  run("clear\n" + setup + lid_pile_fixes() + "run 150 post no\nwrite_restart " + file);
  run("clear\nread_restart " + file + "\ncomm_modify vel yes\n" + lid_pile_fixes(keys) + "run 150 post no");
  const auto restarted = state();
  ASSERT_EQ(modified.size(), restarted.size());
  const double same = max_dx(modified, restarted), changed = max_dx(modified, plain);
  if (me == 0)
    std::fprintf(stderr, "[ fix_modify ] against the restart %.3g, against the old order %.3g\n", same, changed);
  EXPECT_LT(same, 1e-12);
  EXPECT_DOUBLE_EQ(vec(8 + 5 * 3), lid);
  // the new order took effect: the cells end elsewhere than with the old one (by the solver's
  // tolerance, far above rounding)
  EXPECT_GT(changed, 1e-9);
}

// compute bcm/coordination: pairs of grains pressed together by contact points, each once. Grain
// 1 is two cubes side by side under grain 2, on two ranks split between them (both ranks see
// the pair 1-2); grain 4 stands on grain 3; grain 5 touches only the floor; a cube of grain 1
// pressing the other does not count
TEST_F(FixNSCDTest, CoordinationCountsEachPairOfGrainsInContactOnce)
{
  const std::string file = prefix + "grains.data";
  if (me == 0)
    write_cubes(file, {{-0.5, 0.0, 0.5, 1}, {0.5, 0.0, 0.5, 1}, {0.0, 0.0, 1.5, 2}, {3.0, 0.0, 0.5, 3},
                       {3.0, 0.0, 1.5, 4}, {-3.0, 0.0, 0.5, 5}}, 4.0, 12.0);
  MPI_Barrier(MPI_COMM_WORLD);
  run(style + "processors * 1 1\nread_data " + file +
      "\nfix g all gravity 1.0 vector 0 0 -1\nfix nscd all bcm/nscd wall zlo fixed 0.0 tol 1e-8\n"
      "compute z all bcm/coordination\ntimestep 0.01\nrun 50 post no");
  auto owned = [&](tagint id) { return lmp->atom->map(id) >= 0 && lmp->atom->map(id) < lmp->atom->nlocal; };
  if (nprocs == 2) EXPECT_NE(owned(1), owned(2));    // grain 1's cells on two ranks
  Compute *z = lmp->modify->get_compute_by_id("z");
  z->compute_vector();
  EXPECT_EQ(z->vector[0], 5.0);    // grains
  EXPECT_EQ(z->vector[1], 2.0);    // pairs in contact: 1-2 and 3-4
  EXPECT_DOUBLE_EQ(z->vector[2], 0.8);
  EXPECT_EQ(z->vector[3], 1.0);    // grain 5
}

// ---- bad input ------------------------------------------------------------------------------

TEST_F(FixNSCDTest, Errors)
{
  if (nprocs > 1) GTEST_SKIP() << "error tests run on one rank";
  cubes({{0.0, 0.0, 0.5}}, "wall zlo fixed 0.0");
  TEST_FAILURE(".*Unknown fix bcm/nscd keyword bogus.*", command("fix b all bcm/nscd bogus 1"););
  TEST_FAILURE(".*theta must be in \\[0.5, 1\\].*", command("fix b all bcm/nscd theta 0.2"););
  TEST_FAILURE(".*stress -1 is negative.*", command("fix b all bcm/nscd wall zhi stress 5.0 -1"););
  TEST_FAILURE(".*wall face must be.*", command("fix b all bcm/nscd wall top fixed 1.0"););
  TEST_FAILURE(".*wall zlo given twice.*", command("fix b all bcm/nscd wall zlo fixed 0 wall zlo fixed 1"););
  TEST_FAILURE(".*wall mass must be positive.*", command("fix b all bcm/nscd wall zhi stress 5.0 1.0 mass 0"););
  TEST_FAILURE(".*wall vmax must be a positive speed.*", command("fix b all bcm/nscd wall zhi stress 5.0 1.0 vmax 0"););
  TEST_FAILURE(".*wall vmax applies to stress walls only.*", command("fix b all bcm/nscd wall zhi fixed 5.0 vmax 1"););
  TEST_FAILURE(".*tol must be positive.*", command("fix b all bcm/nscd tol 0"););
  TEST_FAILURE(".*stall must be 0 \\(off\\) or a number of sweeps, got -1.*", command("fix b all bcm/nscd stall -1"););
  TEST_FAILURE(".*order must be forward, alternate, random, random/cell or random/tile, got sideways.*", command("fix_modify nscd order sideways"););
  TEST_FAILURE(".*inverse must be auto, float or double, got half.*", command("fix_modify nscd inverse half"););
  TEST_FAILURE(".*tile must be a positive distance, got -0.001.*", command("fix_modify nscd tile -0.001"););
  TEST_FAILURE(".*ranks must be gauss-seidel or jacobi, got together.*", command("fix b all bcm/nscd ranks together"););
  TEST_FAILURE(".*Fix nscd bcm/nscd does not support fix_modify mu command.*", command("fix_modify nscd mu 0.1"););
  TEST_FAILURE(".*fix_modify nscd tol.*", command("fix_modify nscd tol"););
  TEST_FAILURE(".*both integrate the same atoms.*", {
    command("fix n2 all nve/body");
    command("run 0 post no");
  });
  command("unfix n2");
  TEST_FAILURE(".*adds forces after fix bcm/nscd.*", {
    command("fix g all gravity 1.0 vector 0 0 -1");
    command("run 0 post no");
  });
  command("unfix g");
  command("comm_modify vel no");
  TEST_FAILURE(".*requires ghost velocities.*", command("run 0 post no"););
  command("comm_modify vel yes");
  TEST_FAILURE(".*Illegal compute bcm/coordination command.*", command("compute z all bcm/coordination 1"););
  command("unfix nscd");
  command("compute z all bcm/coordination");
  TEST_FAILURE(".*Compute bcm/coordination requires fix bcm/nscd.*", command("run 0 post no"););
}
