// compute bcm/fragments: intact grains are one fragment each and B_r is 0; a grain whose bonds
// are all removed is n_cl fragments; the counts, volumes and B_r are the same on 1 and 2 ranks
// and B_r is the breakage index of the cells' own volumes.
#include "atom.h"
#include "body_bcm_cell.h"
#include "compute.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "variable.h"

#include "core/breakage.h"

#include "bcm_testing.h"
#include "testing/core.h"
#include "gtest/gtest.h"

#include <fstream>
#include <map>
#include <set>

using namespace LAMMPS_NS;

extern bool verbose;    // main.cpp

namespace {

const std::string setup = "units lj\n"
                          "atom_style hybrid body bcm/cell bond\n"
                          "atom_modify map array\n"
                          "special_bonds lj 1 1 1 coul 1 1 1\n"
                          "region box block 0 6 0 6 0 6\n"
                          "create_box 1 box bond/types 1 extra/bond/per/atom 30 extra/special/per/atom 60\n"
                          "mass 1 1.0\n"
                          "bond_style bcm\n"
                          "bond_coeff 1 1.0 1.0\n"
                          "create_grains 12 box 4321 cells 10 disorder 0.25 diameter 0.9 1.1 density 2.0\n"
                          "compute frag all bcm/fragments\n"
                          "compute cells all reduce sum c_frag[4] inputs local\n"
                          "compute pieces all reduce sum c_frag[2] inputs local\n"
                          "thermo_style custom step c_frag[1] c_frag[3] c_cells c_pieces\n";

}    // namespace

class ComputeBCMFragmentsTest : public bcm_testing::Test {
 protected:
  const char *name() const override { return "bcm_fragments"; }
  double eq(const std::string &expr) { return lmp->input->variable->compute_equal(expr); }
  // (grain, volume) of every cell, on every rank
  std::vector<std::pair<tagint, double>> cells()
  {
    BodyBCMCell *bcm = BodyBCMCell::of(lmp->atom);
    std::vector<double> mine;
    for (int i = 0; i < lmp->atom->nlocal; i++)
      mine.insert(mine.end(), {double(lmp->atom->molecule[i]), bcm->volume(lmp->atom->body[i])});
    const std::vector<double> all = bcm_testing::allgather(mine, MPI_COMM_WORLD);
    std::vector<std::pair<tagint, double>> out;
    for (std::size_t k = 0; k < all.size(); k += 2) out.emplace_back(tagint(all[k]), all[k + 1]);
    return out;
  }
  // the distinct fragment IDs of the owned cells, over all ranks
  std::set<double> fragment_ids()
  {
    Compute *frag = lmp->modify->get_compute_by_id("frag");
    frag->compute_peratom();
    std::vector<double> mine(frag->vector_atom, frag->vector_atom + lmp->atom->nlocal);
    const std::vector<double> all = bcm_testing::allgather(mine, MPI_COMM_WORLD);
    return std::set<double>(all.begin(), all.end());
  }
};

TEST_F(ComputeBCMFragmentsTest, IntactGrainsAreOneFragmentEach)
{
  run(setup + "run 0 post no");
  EXPECT_EQ(eq("c_frag[1]"), 12.0);
  EXPECT_EQ(eq("c_frag[2]"), 12.0);
  EXPECT_EQ(eq("c_frag[3]"), 0.0);    // B_r of the intact sample
  EXPECT_EQ(eq("c_cells"), 120.0);    // the local rows hold every cell once
  double solid = 0.0, smallest = 1e300;
  for (const auto &c : cells()) solid += c.second, smallest = std::min(smallest, c.second);
  EXPECT_NEAR(eq("c_frag[4]"), solid, 1e-12 * solid);
  EXPECT_NEAR(eq("c_pieces"), solid, 1e-12 * solid);
  EXPECT_NEAR(eq("c_frag[4]"), eq("mass(all)") / 2.0, 1e-12 * solid);    // density 2
  EXPECT_NEAR(eq("c_frag[5]"), bcm::equivalent_diameter(smallest), 1e-12);
  EXPECT_EQ(fragment_ids().size(), 12u);
}

TEST_F(ComputeBCMFragmentsTest, AGrainWithoutBondsIsItsCells)
{
  run(setup + "group one molecule 3\ndelete_bonds one multi remove special\nrun 0 post no");
  EXPECT_EQ(eq("c_frag[1]"), 11.0 + 10.0);
  EXPECT_EQ(eq("c_frag[2]"), 12.0);
  EXPECT_EQ(eq("c_cells"), 120.0);
  EXPECT_EQ(fragment_ids().size(), 21u);
  // B_r from the cells' own volumes: grain 3 in its ten cells, the others whole
  std::map<tagint, double> grain;
  std::vector<std::pair<double, double>> fragments, grains;
  double smallest = 1e300;
  for (const auto &c : cells()) {
    grain[c.first] += c.second;
    smallest = std::min(smallest, c.second);
    if (c.first == 3) fragments.emplace_back(bcm::equivalent_diameter(c.second), c.second);
  }
  double d_max = 0.0;
  for (const auto &g : grain) {
    grains.emplace_back(bcm::equivalent_diameter(g.second), g.second);
    if (g.first != 3) fragments.push_back(grains.back());
    d_max = std::max(d_max, grains.back().first);
  }
  const double expect = bcm::breakage_index(fragments, grains, bcm::equivalent_diameter(smallest), d_max, 2.6);
  EXPECT_GT(expect, 0.0);
  EXPECT_NEAR(eq("c_frag[3]"), expect, 1e-12);
  EXPECT_NEAR(eq("c_frag[6]"), d_max, 1e-12);
}

TEST_F(ComputeBCMFragmentsTest, VtkFileMarksBrokenFacesAndFragments)
{
  const std::string file = prefix + "pieces.vtk";
  run(setup + "compute cb all bcm/bonds\nrun 0 post no");
  const double intact = eq("c_cb[2]");
  run("group one molecule 3\ndelete_bonds one multi remove special\nrun 0 post no\n"
      "write_dump all bcm/vtk " + file + " fragment c_frag");
  const double lost = intact - eq("c_cb[2]");
  ASSERT_GT(lost, 0.0);
  if (me != 0) return;
  // the per-polygon fields after CELL_DATA: SCALARS name int 1 / LOOKUP_TABLE default / values
  std::ifstream in(file);
  std::string word, current;
  std::map<std::string, std::vector<long>> field;
  while (in >> word) {
    if (word == "SCALARS") {
      std::string type, lookup, table;
      int ncomp;
      in >> current >> type >> ncomp >> lookup >> table;
    } else if (!current.empty()) {
      field[current].push_back(std::stol(word));
    }
  }
  ASSERT_EQ(field["broken"].size(), field["id"].size());
  ASSERT_EQ(field["fragment"].size(), field["id"].size());
  long broken = 0;
  for (std::size_t p = 0; p < field["id"].size(); p++) {
    broken += field["broken"][p];
    if (field["broken"][p]) EXPECT_EQ(field["grain"][p], 3);    // only grain 3 lost bonds
  }
  EXPECT_EQ(broken, long(2 * lost));    // each lost bond: its face on both cells
  EXPECT_EQ(std::set<long>(field["fragment"].begin(), field["fragment"].end()).size(), 21u);
}

TEST_F(ComputeBCMFragmentsTest, BadInput)
{
  if (nprocs > 1) GTEST_SKIP() << "error tests run on one rank";
  run(setup);
  TEST_FAILURE(".*Unknown compute bcm/fragments keyword colour.*", command("compute f2 all bcm/fragments colour 1"););
  TEST_FAILURE(".*alpha must be below 3, got 3.*", command("compute f2 all bcm/fragments alpha 3"););
  TEST_FAILURE(".*Illegal compute bcm/fragments alpha command: missing argument.*",
               command("compute f2 all bcm/fragments alpha"););
  TEST_FAILURE(".*Unknown dump bcm/vtk keyword colour.*", command("dump d all bcm/vtk 1 x.vtk colour c_frag"););
  TEST_FAILURE(".*Dump bcm/vtk fragment needs c_ID, got frag.*", command("dump d all bcm/vtk 1 x.vtk fragment frag"););
  TEST_FAILURE(".*Dump bcm/vtk fragment: no compute bcm/fragments with ID cb.*", {
    command("compute cb all bcm/bonds");
    command("write_dump all bcm/vtk x.vtk fragment c_cb");
  });
}
