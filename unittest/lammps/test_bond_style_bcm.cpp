// bond_style bcm with fix bcm/nscd: bonded cubes break at C_t S in tension and C_s S in shear,
// for any strength scale; broken bonds never come back, are counted and logged, and restarts
// keep them; a 10-cell grain crushed between plates breaks at a force proportional to C_t.
#include "atom.h"
#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "neighbor.h"
#include "variable.h"

#include "core/primitives.h"

#include "bcm_testing.h"
#include "testing/core.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <mpi.h>
#include <sstream>
#include <utility>

using namespace LAMMPS_NS;
using bcm_testing::run_lines;

extern bool verbose;    // main.cpp

namespace {

// unit cubes (mass 1) centred at (x_k, 0, 0), x_k = k - (n-1)/2, neighbours bonded through
// their shared x faces; one grain
void write_row(const std::string &file, int n)
{
  const bcm::Polyhedron c = bcm::make_box(1, 1, 1);    // faces: -z +z -y +y -x +x
  std::ofstream out(file);
  out << "bonded cubes\n\n"
      << n << " atoms\n1 atom types\n" << n << " bodies\n" << n - 1 << " bonds\n1 bond types\n\n"
      << "-10 10 xlo xhi\n-10 10 ylo yhi\n-10 10 zlo zhi\n\nMasses\n\n1 1.0\n\nAtoms # hybrid\n\n";
  for (int k = 0; k < n; ++k) out << fmt::format("{} 1 {} 0 0 1 1.0 1\n", k + 1, k - 0.5 * (n - 1));
  out << "\nBonds\n\n";
  for (int k = 1; k < n; ++k) out << k << " 1 " << k << " " << k + 1 << "\n";
  out << "\nBodies\n\n";
  int nint = 2 + 2 * int(c.faces.size());
  for (const auto &f : c.faces) nint += int(f.size());
  for (int k = 0; k < n; ++k) {
    out << k + 1 << " " << nint << " 24\n8 6 4 4 4 4 4 4\n";
    for (const auto &f : c.faces)
      for (int v : f) out << v + 1 << " ";
    const int left = k > 0 ? k : 0, right = k + 1 < n ? k + 2 : 0;
    out << "\n0 0 0 0 " << left << " " << right << "\n";
    for (const auto &v : c.vertices) out << fmt::format("{} {} {}\n", v.x(), v.y(), v.z());
  }
}

// elastic bonds stiff on the scale of a step (k s h^2 / m = 10 C_t for h = 0.01): the cubes move
// together until a face fails, and a face's force follows the load within the step
std::string stiff(double ct, double cs)
{
  return fmt::format(" stiffness {} {}", 1e5 * ct, 1e5 * cs);
}

const std::string style = "units lj\n"
                          "atom_style hybrid body bcm/cell bond\n"
                          "atom_modify map array\n"
                          "boundary f f f\n"
                          "comm_modify vel yes\n"
                          "special_bonds lj 1 1 1 coul 1 1 1\n"
                          "bond_style bcm\n";

}    // namespace

class BondBCMTest : public bcm_testing::Test {
 protected:
  const char *name() const override { return "bond_bcm"; }
  double eq(const std::string &expr) { return lmp->input->variable->compute_equal(expr); }
  void row(int n, const std::string &coeff)
  {
    const std::string file = prefix + "row.data";
    if (me == 0) write_row(file, n);
    MPI_Barrier(MPI_COMM_WORLD);
    run(style + "read_data " + file + "\nbond_coeff " + coeff + "\ncompute cb all bcm/bonds");
  }
  // ramp the forces until the first bond breaks; returns the force scale F at that step
  double ramp_until_break(int maxsteps)
  {
    for (int k = 0; k < maxsteps; ++k) {
      run("run 1 post no");
      if (eq("c_cb[3]") + eq("c_cb[4]") > 0) return eq("v_F");
    }
    return -1.0;
  }
};

TEST_F(BondBCMTest, PairBreaksInTensionAtCtS)
{
  for (double ct : {0.1, 1.0, 10.0}) {
    run("clear");
    row(2, fmt::format("1 {} {}", ct, 2 * ct) + stiff(ct, 2 * ct));
    // equal and opposite pulls through the centres, F = rate * time
    const double rate = 0.001 * ct;
    run(fmt::format("variable F equal {}*step\nvariable mF equal -v_F\n"
                    "group one id 1\ngroup two id 2\n"
                    "fix p1 one addforce v_mF 0 0\nfix p2 two addforce v_F 0 0\n"
                    "fix nscd all bcm/nscd tol 1e-6\ntimestep 0.01",
                    rate));
    const double fbreak = ramp_until_break(2000);
    ASSERT_GT(fbreak, 0.0);
    // S = 1: breaks in the first step whose force reaches C_t S
    EXPECT_GE(fbreak / ct, 1.0 - 1e-6) << ct;
    EXPECT_LE(fbreak / ct, 1.0 + 2 * rate / ct) << ct;
    EXPECT_EQ(eq("c_cb[3]"), 1.0);    // tension
    EXPECT_EQ(eq("c_cb[4]"), 0.0);
    EXPECT_EQ(eq("c_cb[1]"), 1.0);    // N_b0
    EXPECT_EQ(eq("c_cb[2]"), 0.0);    // none left
    // never again: the cubes are pulled apart, the bond stays lost
    run("run 30 post no");
    EXPECT_EQ(eq("c_cb[3]") + eq("c_cb[4]"), 1.0);
    EXPECT_EQ(eq("c_cb[2]"), 0.0);
    EXPECT_GT(eq("vx[2]-vx[1]"), 0.0);
  }
}

TEST_F(BondBCMTest, RowBreaksInShearAtCsS)
{
  // three cubes: the middle one pushed +y by F, the outer ones -y by F/2: each face carries a
  // shear F/2 (moments cancel by symmetry); C_t = 2 C_s so that the points' tension stays below
  // its cap
  for (double cs : {0.1, 1.0, 10.0}) {
    run("clear");
    row(3, fmt::format("1 {} {}", 2 * cs, cs) + stiff(2 * cs, cs));
    const double rate = 0.002 * cs;
    run(fmt::format("variable F equal {}*step\nvariable hF equal -0.5*v_F\n"
                    "group outer id 1 3\ngroup mid id 2\n"
                    "fix p1 outer addforce 0 v_hF 0\nfix p2 mid addforce 0 v_F 0\n"
                    "fix nscd all bcm/nscd tol 1e-6\ntimestep 0.01",
                    rate));
    const double fbreak = ramp_until_break(2000);
    ASSERT_GT(fbreak, 0.0);
    EXPECT_GE(0.5 * fbreak / cs, 1.0 - 1e-6) << cs;
    EXPECT_LE(0.5 * fbreak / cs, 1.0 + 2 * rate / cs) << cs;
    EXPECT_EQ(eq("c_cb[4]"), 2.0);    // both faces, in shear
    EXPECT_EQ(eq("c_cb[3]"), 0.0);
  }
}

TEST_F(BondBCMTest, BrokenFaceSlidesWithCoulombFriction)
{
  // after a shear break the faces are frictional contacts: pressed by P, the middle cube slides
  // when the shear passes 2 mu P and accelerates at (F - 2 mu P) / m. Bonded pairs kept in the
  // neighbor list (special_bonds 1), the broken faces are contacts at the next step without
  // a new list; kept out of it (0), the break has the list rebuilt at the next step; the same
  // motion both ways, within the tolerance (on 2 ranks the rebuild exchanges the cells anew)
  const double mu = 0.4, P = 3.0;
  double dv[2];
  for (int kept = 1; kept >= 0; kept--) {
    run("clear");
    row(3, "1 2.0 1.0" + stiff(2.0, 1.0));
    run(fmt::format("special_bonds lj {0} {0} {0} coul {0} {0} {0}\n"
                    "variable F equal 4.0\nvariable hF equal -0.5*v_F\n"
                    "group outer id 1 3\ngroup mid id 2\ngroup left id 1\ngroup right id 3\n"
                    "fix p1 outer addforce 0 v_hF 0\nfix p2 mid addforce 0 v_F 0\n"
                    "fix pl left addforce {1} 0 0\nfix pr right addforce {2} 0 0\n"
                    "fix nscd all bcm/nscd mu {3} tol 1e-8\ntimestep 0.01\nrun 2 post no",
                    kept, P, -P, mu));
    EXPECT_EQ(eq("c_cb[4]"), 2.0);    // F/2 = 2 > C_s S = 1: both broke in shear at once
    EXPECT_EQ(lmp->neighbor->lastcall, kept ? 0 : 2) << "special_bonds " << kept;
    run("run 20 post no");
    const double v1 = eq("vy[2]-vy[1]");
    run("run 20 post no");
    const double v2 = eq("vy[2]-vy[1]");
    // relative acceleration (while the faces still overlap): middle (F - 2 mu P)/1, outer
    // (-F/2 + mu P)/1
    const double expect = (4.0 - 2 * mu * P) - (-2.0 + mu * P);
    EXPECT_NEAR((v2 - v1) / 0.2 / expect, 1.0, 0.01) << "special_bonds " << kept;
    dv[kept] = v2;
  }
  EXPECT_NEAR(dv[0], dv[1], 1e-6 * std::fabs(dv[1]));
}

TEST_F(BondBCMTest, RestartKeepsBrokenBondsAndCounters)
{
  row(3, "1 1.0 1.0");
  const std::string file = prefix + "bonds.restart";
  run("variable F equal 0.002*step\nvariable mF equal -v_F\ngroup one id 1\ngroup three id 3\n"
      "fix p1 one addforce v_mF 0 0\nfix p3 three addforce v_F 0 0\n"
      "fix nscd all bcm/nscd tol 1e-6\ntimestep 0.01\nrun 700 post no");
  const double lost = eq("c_cb[3]") + eq("c_cb[4]");
  EXPECT_GE(lost, 1.0);
  run("write_restart " + file + "\nclear\nread_restart " + file +
      "\ncomm_modify vel yes\nspecial_bonds lj 1 1 1 coul 1 1 1\ncompute cb all bcm/bonds\nrun 0 post no");
  EXPECT_EQ(eq("c_cb[3]") + eq("c_cb[4]"), lost);
  EXPECT_EQ(eq("c_cb[1]"), 2.0);
  EXPECT_EQ(lmp->atom->nbonds, bigint(2 - lost));
}

TEST_F(BondBCMTest, GrainBetweenPlatesBreaksAtAForceProportionalToCt)
{
  // one grain of 10 cells, d = 1, between a fixed floor and a stress-controlled plate whose
  // stress grows with time; rigid cells have no other force scale than C_t, so with the time step
  // scaled as C_t^(-1/2) (the same inertial number) the run is similar and the peak plate force
  // over C_t is the same number
  double peak[2], lost[2];
  const double cts[2] = {1.0, 3.0};
  for (int k = 0; k < 2; ++k) {
    run("clear\n" + style +
        "region box block -2 2 -2 2 -2 3\n"
        "create_box 1 box bond/types 1 extra/bond/per/atom 24 extra/special/per/atom 60\n"
        "mass 1 1.0\n"
        "region mid block -0.6 0.6 -0.6 0.6 0.0 1.2\n"
        "create_grains 1 mid 21 cells 10 disorder 0.25 diameter 1.0 spacing 1.2\n" +
        fmt::format("bond_coeff 1 {} {}\n", cts[k], cts[k]) +
        "compute cb all bcm/bonds\n"
        // the plates touch the grain's highest and lowest vertices
        "compute vert all body/local id 1 2 3\n"
        "compute top all reduce max c_vert[4] inputs local\n"
        "compute bot all reduce min c_vert[4] inputs local\n"
        "thermo_style custom step c_top c_bot\nrun 0 post no\n"
        "variable ztop equal c_top+1e-6\nvariable zbot equal c_bot-1e-6\n" +
        fmt::format("variable sig equal {}*0.001*step\n", cts[k]) +
        "fix nscd all bcm/nscd mu 0.4 tol 1e-4 alert 0.05 wall zlo fixed ${zbot} wmu 0.4 wall zhi stress ${ztop} v_sig "
        "mass 1.0 wmu 0.4\n" +
        fmt::format("timestep {:.17g}\n", 0.002 / std::sqrt(cts[k])) + "variable f equal f_nscd[14]\n");
    const double mass0 = eq("mass(all)");
    double fmax = 0.0;
    for (int s = 0; s < 300; ++s) {
      run("run 1 post no");
      fmax = std::max(fmax, eq("v_f"));
    }
    peak[k] = fmax / cts[k];
    lost[k] = eq("c_cb[3]") + eq("c_cb[4]");
    if (me == 0)
      std::fprintf(stderr, "[ grain ] C_t = %g: peak plate force %.6g, %g of %g bonds lost (%g in shear)\n", cts[k],
                   fmax, lost[k], eq("c_cb[1]"), eq("c_cb[4]"));
    EXPECT_GT(lost[k], 0.5 * eq("c_cb[1]"));    // crushed
    EXPECT_NEAR(eq("mass(all)"), mass0, 1e-14 * mass0);    // rigid cells: the fragments keep the volume
  }
  EXPECT_NEAR(peak[1] / peak[0], 1.0, 0.05);
  EXPECT_EQ(lost[0], lost[1]);
}

// 8 glued grains poured on one rank, then pressed by a lid for 60 steps on every rank count, the
// ranks meeting across the pile (processors * 1 1). Swept in turn (ranks gauss-seidel, every step
// on 2 ranks) and at once (ranks jacobi), the lid ends where it ends on one rank, within the
// tolerance, and the energy account closes: each rank holding a grain solves it whole, and its
// copies' terms count once
TEST_F(BondBCMTest, GluedPileUnderALidIsTheSameSweptInTurnOrAtOnce)
{
  const std::string file = prefix + "turns.restart", log = prefix + "turns.log";
  const std::string fixes = "bond_style bcm\nbond_coeff 1 1e6 1e6\ncompute cb all bcm/bonds\n"
                            "fix g all gravity 9.81 vector 0 0 -1\n"
                            "fix nscd all bcm/nscd mu 0.4 order forward groups 20 sweeps 4000 wall zlo fixed 0 "
                            "wall xlo fixed 0 wall xhi fixed 0.0025 wall ylo fixed 0 wall yhi fixed 0.0025";
  // the lid's fix has another ID: the poured pile's has one wall fewer
  std::string press = fixes;
  press.replace(press.find("fix nscd"), 8, "fix press");
  struct Result {
    double lid, travel, residual, work, lost;
    std::string summary;
  };
  auto pressed = [&](LAMMPS *l, const std::string &ranks, const std::string &logfile, const std::string &cut) {
    run_lines(l, "clear\nprocessors * 1 1\nread_restart " + file + "\ncomm_modify vel yes\n" + cut + "log " + logfile +
                     "\nvariable ztop equal $(bound(all,zmax)+1e-6)\n" + press +
                     " wall zhi stress ${ztop} 2000 mass 1e-4 ranks " + ranks + "\ntimestep 2e-5\nrun 0 post no");
    Fix *fix = l->modify->get_fix_by_id("press");
    const int E = 8 + 3 * 6;    // six walls: the lid is the last, then the energy account
    Result r{0.0, 0.0, 0.0, 0.0, 0.0, ""};
    const double z0 = fix->compute_vector(8 + 3 * 5);
    for (int k = 0; k < 60; ++k) {
      run_lines(l, "run 1 post no");
      r.residual = std::max(r.residual, std::fabs(fix->compute_vector(E + 4)));
      r.work = std::max(r.work, std::fabs(fix->compute_vector(E + 1)));
    }
    r.lid = fix->compute_vector(8 + 3 * 5);
    r.travel = z0 - r.lid;
    r.lost = l->input->variable->compute_equal("c_cb[3]+c_cb[4]");
    run_lines(l, "run 0 post no\nlog none");
    return r;
  };
  Result solo;
  if (me == 0) {
    auto *one = bcm_testing::solo_lammps();
    run_lines(one, "units si\natom_style hybrid body bcm/cell bond\natom_modify map array\nboundary f f f\n"
                   "comm_modify vel yes\nnewton on\nspecial_bonds lj 1 1 1 coul 1 1 1\n"
                   "region box block 0 0.0025 0 0.0025 0 0.005\n"
                   "create_box 1 box bond/types 1 extra/bond/per/atom 24 extra/special/per/atom 60\nmass 1 1.0\n"
                   "region top block 0 0.0025 0 0.0025 0.0008 0.005\n"
                   "create_grains 8 top 2017 cells 10 disorder 0.25 vertices 30 diameter 0.0008 0.0012 density 2650 "
                   "spacing 0.00125\n" +
                       fixes + "\ntimestep 2e-5\nrun 900 post no\nwrite_restart " + file);
    solo = pressed(one, "gauss-seidel", prefix + "turns_solo.log", "");
    delete one;
  }
  MPI_Bcast(&solo.lid, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  MPI_Bcast(&solo.travel, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  // the cuts from a quarter of the box, through the grains of the first column
  std::string cut;
  if (nprocs > 1) {
    cut = "balance 0.0 x";
    for (int p = 1; p < nprocs; ++p) cut += fmt::format(" {}", 0.25 + 0.5 * (p - 1) / (nprocs - 1));
    cut += "\n";
  }
  for (const std::string ranks : {"gauss-seidel", "jacobi"}) {
    SCOPED_TRACE(ranks);
    const Result r = pressed(lmp, ranks, log, cut);
    if (me != 0) continue;
    std::ifstream in(log);
    std::string line, summary;
    while (std::getline(in, line))
      if (line.rfind("Fix bcm/nscd press:", 0) == 0) summary = line;
    const std::size_t from = summary.find("not converged");
    std::fprintf(stderr, "[ turns, %s ] lid moved %.6g m on %d ranks, %.6g on 1 rank; energy residual %.3g of a work %.3g; %s\n",
                 ranks.c_str(), r.travel, nprocs, solo.travel, r.residual, r.work,
                 summary.substr(from == std::string::npos ? 0 : from, 160).c_str());
    ASSERT_GT(solo.travel, 0.0);
    EXPECT_NEAR(r.travel / solo.travel, 1.0, 0.02);
    EXPECT_EQ(r.lost, 0.0);
    EXPECT_LT(r.residual, 1e-12 * r.work);
    // the steps that were Gauss-Seidel between ranks: all of them in turn, none at once
    if (nprocs > 1) {
      EXPECT_NE(summary.find(ranks == "jacobi" ? " 0 Gauss-Seidel between ranks" : " 60 Gauss-Seidel between ranks"),
                std::string::npos)
          << summary;
      // grains that several ranks hold, on both sides of the cut
      EXPECT_EQ(summary.find(" 0.0% of the points on cells several ranks touch"), std::string::npos) << summary;
    }
  }
}

// A dense pile of 8 glued grains settling under gravity into a walled box: the loads (weights,
// slow impacts) stay below 1e-3 C_t S, so no bond may be lost; the energy account closes, the
// dissipation never falls by more than 1e-4 of the work, and the dissipation of the solve (less
// the time discretisation's remainder) never falls beyond rounding. Rigid bonds (law tresca)
// lose bonds here and feed energy in.
TEST_F(BondBCMTest, DensePileHoldsItsBondsAndClosesItsEnergy)
{
  // the points swept one by one (in random order, also in tiles of space), and solved in groups per
  // pair of grains
  for (const std::string solver : {"order random", "order random/tile tile 0.001", "order forward groups 20"}) {
    SCOPED_TRACE(solver);
    const std::string log = prefix + "pile_broken.txt", steps = prefix + "pile_steps.txt";
    run("clear\nunits si\natom_style hybrid body bcm/cell bond\natom_modify map array\nboundary f f f\n"
        "comm_modify vel yes\nnewton on\nspecial_bonds lj 1 1 1 coul 1 1 1\n"
        "region box block 0 0.0025 0 0.0025 0 0.005\n"
        "create_box 1 box bond/types 1 extra/bond/per/atom 24 extra/special/per/atom 60\nmass 1 1.0\n"
        "region top block 0 0.0025 0 0.0025 0.0008 0.005\n"
        "create_grains 8 top 2017 cells 10 disorder 0.25 vertices 30 diameter 0.0008 0.0012 density 2650 "
        "spacing 0.00125\n"
        "bond_style bcm log " + log + "\nbond_coeff 1 1e6 1e6\ncompute cb all bcm/bonds\n"
        "fix g all gravity 9.81 vector 0 0 -1\n"
        "fix nscd all bcm/nscd mu 0.4 tol 1e-4 " + solver + " wall zlo fixed 0 wall xlo fixed 0 wall xhi fixed 0.0025 "
        "wall ylo fixed 0 wall yhi fixed 0.0025\n"
        "timestep 2e-5\n"
        // five walls: the energy account starts at 8 + 15 + 1
        "variable unconverged equal f_nscd[5]\nvariable external equal f_nscd[25]\n"
        "variable dissipated equal f_nscd[27]\nvariable residual equal f_nscd[28]\n"
        "variable tolerance equal f_nscd[31]\nvariable remainder equal f_nscd[32]\n"
        "fix steps all print 1 \"$(step) ${unconverged} ${external} ${dissipated} ${residual} ${tolerance} "
        "${remainder}\" file " +
        steps +
        " screen no\n"
        "thermo 100\nrun 900 post no\nunfix steps");
    EXPECT_EQ(eq("c_cb[3]") + eq("c_cb[4]"), 0.0) << "bonds lost under loads below 1e-3 C_t";
    EXPECT_GT(eq("c_cb[2]"), 200.0);
    if (me != 0) continue;
    std::ifstream in(steps);
    std::string line;
    double prev_unconverged = 0.0, prev_dissipated = 0.0, work = 0.0, worst_residual = 0.0, worst_drop = 0.0;
    // the dissipation of the solve, D less the discretisation's remainder (doc/Howto_bcm.rst,
    // "Energy account"): >= 0 per step for an exact solve of elastic bonds
    double worst_solve_drop = 0.0, worst_over_tolerance = 0.0;
    int nsteps = 0, unconverged = 0;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      long step;
      double count, external, dissipated, residual, tolerance, remainder;
      std::istringstream(line) >> step >> count >> external >> dissipated >> residual >> tolerance >> remainder;
      nsteps++;
      const bool converged = !(count > prev_unconverged);
      if (!converged) unconverged++;
      work = std::max(work, std::fabs(external));
      worst_residual = std::max(worst_residual, std::fabs(residual));
      worst_drop = std::max(worst_drop, prev_dissipated - dissipated);
      if (converged && nsteps > 1) {
        const double solve_drop = prev_dissipated - (dissipated - remainder);
        worst_solve_drop = std::max(worst_solve_drop, solve_drop);
        if (tolerance > 0.0)
          worst_over_tolerance = std::max(worst_over_tolerance, (prev_dissipated - dissipated) / tolerance);
      }
      prev_unconverged = count, prev_dissipated = dissipated;
    }
    ASSERT_EQ(nsteps, 901);    // the setup step, then 900
    ASSERT_GT(work, 0.0);
    std::fprintf(stderr, "[ pile, %s ] %d of %d steps unconverged; energy residual %.3g, largest fall of the dissipation "
                 "%.3g (%.3g times the step's energy tolerance), of the solve's %.3g, of a work %.3g\n",
                 solver.c_str(), unconverged, nsteps, worst_residual, worst_drop, worst_over_tolerance, worst_solve_drop,
                 work);
    EXPECT_LE(unconverged, nsteps / 100);
    EXPECT_LT(worst_residual, 1e-9 * work);
    EXPECT_LT(worst_drop, 1e-4 * work);
    // rounding only (rigid bonds closing their opened faces lose 3e-12 J in a step here)
    EXPECT_LT(worst_solve_drop, 1e-12 * work);
    std::ifstream b(log);
    int breaks = 0;
    while (std::getline(b, line))
      if (!line.empty() && line[0] != '#') breaks++;
    EXPECT_EQ(breaks, 0);
  }
}

// The compaction protocol (examples/compaction) on 8 grains at eta = 1/16 and 16 MPa: rigid cells
// and bonds whose stiffness scales with C_t have no other stress scale, so with the time step as
// eta^(-1/2) and velocities as eta^(1/2) (and gravity as eta, to keep it out of the comparison)
// the runs are the same in sigma / eta. With eta 256 times apart every quantity scales by a power of 2, exactly in floating
// point, so the runs agree to rounding although a packing is chaotic (at 0.1 and 10 MPa, rounding
// alone makes e differ by 1% after 900 steps).
TEST_F(BondBCMTest, CompactionIsTheSameInSigmaOverEta)
{
  double e[2], eps[2], br[2], lost_t[2], lost_s[2];
  const double etas[2] = {1e6 / 16, 1e6 * 16};
  for (int k = 0; k < 2; ++k) {
    const double eta = etas[k], dt = 1e-5 * std::sqrt(1e6 / eta);
    run("clear\nunits si\natom_style hybrid body bcm/cell bond\natom_modify map array\nboundary f f f\n"
        "comm_modify vel yes\nnewton on\nspecial_bonds lj 1 1 1 coul 1 1 1\n"
        "region box block 0 0.0027 0 0.0027 0 0.0027\n"
        "create_box 1 box bond/types 1 extra/bond/per/atom 24 extra/special/per/atom 60\nmass 1 1.0\n"
        "create_grains 8 box 2017 cells 10 disorder 0.25 vertices 30 diameter 0.0008 0.0012 density 2650 "
        "spacing 0.00125\n"
        "bond_style bcm\n" + fmt::format("bond_coeff 1 {} {} unbreakable\n", eta, eta) +
        "compute cb all bcm/bonds\ncompute frag all bcm/fragments\n" +
        fmt::format("fix g all gravity {} vector 0 0 -1\ntimestep {:.17g}\n", 9.81 * eta / 1e6, dt) +
        fmt::format("fix nscd all bcm/nscd mu 0.4 tol 1e-4 order forward groups 20 wall xlo fixed 0 wall ylo fixed 0 "
                    "wall zlo fixed 0 wall xhi stress 0.0027 {0} wall yhi stress 0.0027 {0} wall zhi stress 0.0027 {0}\n",
                    0.01 * eta) +
        "run 400 post no\n" +
        fmt::format("bond_coeff 1 {} {}\n", eta, eta) +
        "variable X equal f_nscd[18]\nvariable Y equal f_nscd[21]\nvariable H0 equal f_nscd[24]\n"
        "variable X0 equal ${X}\nvariable Y0 equal ${Y}\nvariable Z0 equal ${H0}\nunfix nscd\n" +
        fmt::format("variable ramp equal {}*(0.01+1.99*elapsed/200)\n", eta) +
        "fix nscd all bcm/nscd mu 0.4 tol 1e-4 order random sweeps 3000 wall xlo fixed 0 wall ylo fixed 0 "
        "wall zlo fixed 0 wall xhi fixed ${X0} wall yhi fixed ${Y0} wall zhi stress ${Z0} v_ramp " +
        fmt::format("vmax {:.17g}\n", 0.01 * std::sqrt(eta / 1e6)) +
        "run 200 post no");
    e[k] = eq("v_X0*v_Y0*f_nscd[24]/c_frag[4]-1");
    eps[k] = eq("(v_Z0-f_nscd[24])/v_Z0");
    br[k] = eq("c_frag[3]");
    lost_t[k] = eq("c_cb[3]"), lost_s[k] = eq("c_cb[4]");
    if (me == 0)
      std::fprintf(stderr, "[ compaction ] eta = %g: e %.8g, eps_h %.8g, B_r %.8g, lost %g in tension, %g in shear\n",
                   eta, e[k], eps[k], br[k], lost_t[k], lost_s[k]);
  }
  EXPECT_GT(lost_t[0] + lost_s[0], 0.0);    // the ramp to 2 eta breaks bonds
  EXPECT_NEAR(e[1] / e[0], 1.0, 1e-12);
  EXPECT_NEAR(eps[1] / eps[0], 1.0, 1e-12);
  EXPECT_NEAR(br[1], br[0], 1e-12);
  EXPECT_EQ(lost_t[1], lost_t[0]);
  EXPECT_EQ(lost_s[1], lost_s[0]);
}

// examples/compaction/in.compaction itself, shrunk to 8 grains and a few steps: each column of
// the last line of compaction.csv is what the computes and the fix give at the end of the run,
// and the cells' volume is what it was when the grains were made
TEST_F(BondBCMTest, CompactionExampleWritesWhatItsComputesGive)
{
  const std::string out = prefix + "compaction";
  run("variable N index 8\nvariable assemble index 200\nvariable load index 40\nvariable every index 20\n"
      "variable out index " + out + "\ninclude " BCM_EXAMPLES_DIR "/compaction/in.compaction");
  std::ifstream csv(out + "/compaction.csv");
  std::string line, last, title;
  while (std::getline(csv, line))
    if (line.rfind("step,", 0) == 0 || line.rfind("# step,", 0) == 0) title = line;
    else if (!line.empty() && line[0] != '#') last = line;
  ASSERT_FALSE(last.empty());
  std::vector<double> row;
  std::stringstream ss(last);
  for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
  ASSERT_EQ(row.size(), 19u) << title;
  EXPECT_EQ(row[0], eq("step"));
  EXPECT_EQ(row[0], 40.0);    // stage 3 counts from 0
  const double rel = 1e-6;    // the CSV's %.6e
  auto near = [&](double value, double expected, const char *what) {
    EXPECT_NEAR(value, expected, rel * std::fabs(expected) + 1e-300) << what;
  };
  near(row[1], eq("time"), "time");
  near(row[2], eq("v_eps"), "eps_h");
  near(row[3], eq("f_nscd[26]/(v_X*v_Y)"), "sigma_h");
  near(row[4], eq("v_sigh/v_eta"), "sigma_h / eta");
  near(row[5], eq("v_X*v_Y*f_nscd[24]/c_frag[4]-1"), "void ratio");
  near(row[6], eq("c_frag[3]"), "B_r");
  near(row[7], eq("c_cb[5]"), "l_t / N_b0");
  near(row[8], eq("c_cb[6]"), "l_s / N_b0");
  EXPECT_EQ(row[9], eq("c_frag[1]"));
  near(row[10], eq("c_coord[3]"), "coordination");
  EXPECT_GT(row[10], 0.0);    // the walls press the 8 grains together
  near(row[11], eq("c_ke"), "kinetic");
  near(row[12], eq("f_nscd[32]"), "elastic");
  near(row[13], eq("f_nscd[30]"), "dissipated");
  near(row[14], eq("f_nscd[28]"), "work of the external forces");
  near(row[15], eq("f_nscd[29]"), "work of the walls");
  near(row[16], eq("f_nscd[33]"), "released by broken bonds");
  EXPECT_EQ(row[17], eq("f_nscd[1]"));
  EXPECT_GT(row[18], 0.0);
  // the cells' volume is conserved: V_s = mass / density, as made
  near(eq("c_frag[4]"), eq("mass(all)") / 2650.0, "V_s");
}

// examples/compaction/in.compaction shrunk as above, with restart files in stage 3: a run that
// goes on from the one at step 20 ends where the uninterrupted run ends, and so does stage 3 run
// again from the assembly's restart file (-var from). The run that goes on repeats the
// uninterrupted one on one rank always; on several here too, as the file holds the ranks' cuts
// and, in this small sample, no cell changes rank at the restart (see doc/fix_bcm_nscd.rst,
// "Restart")
TEST_F(BondBCMTest, CompactionExampleGoesOnFromItsRestartFileAsTheRunDid)
{
  const std::string out = prefix + "compaction_resume";
  const std::string vars = "variable N index 8\nvariable assemble index 200\nvariable load index 40\n"
                           "variable every index 10\nvariable restart index 20\nvariable out index " + out + "\n";
  run(vars + "include " BCM_EXAMPLES_DIR "/compaction/in.compaction");
  ASSERT_EQ(eq("step"), 40.0);
  const double lid = eq("f_nscd[24]"), force = eq("f_nscd[26]"), ke = eq("c_ke"), br = eq("c_frag[3]");
  const double lost_t = eq("c_cb[3]"), lost_s = eq("c_cb[4]"), dissipated = eq("f_nscd[30]");
  const double target = eq("v_ramp");    // the wall's stress: the ramp goes on where it was
  const double eps = eq("v_eps"), e = eq("v_e");    // from the walls of the start of stage 3
  // the end of the uninterrupted run, however stage 3 got there
  auto expect_its_end = [&](const std::string &how) {
    SCOPED_TRACE(how);
    EXPECT_EQ(eq("step"), 40.0);
    EXPECT_DOUBLE_EQ(eq("v_ramp"), target);
    EXPECT_NEAR(eq("v_eps"), eps, 1e-9 * eps);
    EXPECT_NEAR(eq("v_e"), e, 1e-12 * e);
    EXPECT_NEAR(eq("f_nscd[24]"), lid, 1e-12 * lid);
    EXPECT_NEAR(eq("f_nscd[26]"), force, 1e-9 * std::fabs(force) + 1e-15);
    EXPECT_NEAR(eq("c_ke"), ke, 1e-9 * ke + 1e-30);
    EXPECT_NEAR(eq("f_nscd[30]"), dissipated, 1e-9 * std::fabs(dissipated) + 1e-30);
    EXPECT_EQ(eq("c_frag[3]"), br);
    EXPECT_EQ(eq("c_cb[3]"), lost_t);
    EXPECT_EQ(eq("c_cb[4]"), lost_s);
  };
  // a CSV's header lines and rows
  auto count_lines = [](const std::string &file) {
    std::ifstream csv(file);
    std::pair<int, int> n{0, 0};
    for (std::string line; std::getline(csv, line);)
      if (line.rfind("step,", 0) == 0) n.first++;
      else if (!line.empty()) n.second++;
    return n;
  };
  // index variables outlive clear: the file to go on from replaces "none"
  run("clear\nvariable resume delete\nvariable resume index " + out + "/stage3.a.restart\n" + vars +
      "include " BCM_EXAMPLES_DIR "/compaction/in.compaction");
  expect_its_end("going on from step 20");
  // the CSV has the first run's rows to step 40, then the header and the rows from step 20 on
  EXPECT_EQ(count_lines(out + "/compaction.csv"), std::make_pair(2, 5 + 3));

  // stage 3 again from the first run's assembly, into another folder: the same 40 steps
  const std::string again = prefix + "compaction_from";
  run("clear\nvariable resume delete\nvariable resume index none\nvariable out delete\nvariable out index " + again +
      "\nvariable from delete\nvariable from index " + out + "\n" + vars + "include " BCM_EXAMPLES_DIR "/compaction/in.compaction");
  // on several ranks this run starts on LAMMPS's regular grid: the assembly's cuts are in the
  // data of its fix, which stage 3 does not take up, so the lid ends within the tolerance
  if (nprocs == 1) expect_its_end("from the assembly");
  else EXPECT_NEAR(eq("f_nscd[24]"), lid, 1e-6 * lid);
  EXPECT_EQ(count_lines(again + "/compaction.csv"), std::make_pair(1, 5));
  // its own restart files can be gone on from in its folder: the walls of stage 3 are there too
  auto text = [](const std::string &file) {
    std::ifstream in(file);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  EXPECT_FALSE(text(out + "/stage3.walls").empty());
  EXPECT_EQ(text(again + "/stage3.walls"), text(out + "/stage3.walls"));
}

TEST_F(BondBCMTest, Errors)
{
  if (nprocs > 1) GTEST_SKIP() << "error tests run on one rank";
  row(2, "1 1.0 1.0");
  TEST_FAILURE(".*Fix bcm/nscd works with bond_style bcm only.*", {
    command("uncompute cb");
    command("bond_style zero");
    command("bond_coeff *");
    command("fix nscd all bcm/nscd");
    command("run 0 post no");
  });
  command("unfix nscd");
  command("bond_style bcm");
  command("bond_coeff 1 1.0 1.0");
  TEST_FAILURE(".*strengths must be positive.*", command("bond_coeff 1 -1 1"););
  TEST_FAILURE(".*law must be elastic, tresca or mohr.*", command("bond_coeff 1 1 1 law weird"););
  TEST_FAILURE(".*stiffness must be positive, got k_n = -1.*", command("bond_coeff 1 1 1 stiffness -1 1"););
  TEST_FAILURE(".*(stiffness must be positive|Expected floating point).*", command("bond_coeff 1 1 1 stiffness 1 nan"););
  TEST_FAILURE(".*Illegal bond_coeff stiffness command: missing argument.*", command("bond_coeff 1 1 1 stiffness 1"););
  TEST_FAILURE(".*Unknown bond_style bcm coefficient keyword.*", command("bond_coeff 1 1 1 colour"););
  TEST_FAILURE(".*Incorrect args for bond_style bcm.*", command("bond_coeff 1 1"););
  command("clear");
  command("newton on off");
  run(style + "read_data " + prefix + "row.data\nbond_coeff 1 1 1\nfix nscd all bcm/nscd");
  TEST_FAILURE(".*requires newton_bond on.*", command("run 0 post no"););
}
