// create_grains: grains cut into bonded Voronoi cells. The sample tiles each grain exactly,
// neighbours share identical faces and are bonded, the sample is the same on any number of
// ranks, survives write_data/read_data, and bad input ends in a clear error.
#include "atom.h"
#include "atom_vec_body.h"
#include "body_bcm_cell.h"
#include "input.h"
#include "lammps.h"

#include "core/convex_hull.h"
#include "core/mass_properties.h"
#include "core/polyhedron_check.h"

#include "bcm_testing.h"
#include "testing/core.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mpi.h>
#include <set>
#include <sstream>

using namespace LAMMPS_NS;

extern bool verbose;    // main.cpp

namespace {

constexpr double D = 1.0;    // grain diameter (lj units); sizes below are relative to it

struct CellState {
  bcm::Vec3 x;
  tagint mol;
  double rmass;
  bcm::Polyhedron lab;
  std::vector<int> neighbor;
  std::set<tagint> partners;
};

// every cell of every rank of `comm`, on all of them
std::map<tagint, CellState> gather(LAMMPS *lmp, MPI_Comm comm)
{
  Atom *atom = lmp->atom;
  BodyBCMCell *cells = BodyBCMCell::of(lmp->atom);
  std::vector<double> buf;
  for (int i = 0; i < atom->nlocal; ++i) {
    const bcm::Polyhedron p = cells->lab_shape(atom->body[i]);
    const std::vector<int> nbr = cells->face_neighbors(atom->body[i]);
    buf.push_back(atom->tag[i]);
    for (int d = 0; d < 3; ++d) buf.push_back(atom->x[i][d]);
    buf.push_back(atom->molecule[i]);
    buf.push_back(atom->rmass[i]);
    buf.push_back(p.vertices.size());
    for (const auto &v : p.vertices)
      for (int d = 0; d < 3; ++d) buf.push_back(v[d]);
    buf.push_back(p.faces.size());
    for (std::size_t f = 0; f < p.faces.size(); ++f) {
      buf.push_back(p.faces[f].size());
      for (int v : p.faces[f]) buf.push_back(v);
      buf.push_back(nbr[f]);
    }
    buf.push_back(atom->num_bond[i]);
    for (int k = 0; k < atom->num_bond[i]; ++k) buf.push_back(atom->bond_atom[i][k]);
  }
  const std::vector<double> all = bcm_testing::allgather(buf, comm);
  std::map<tagint, CellState> out;
  for (std::size_t m = 0; m < all.size();) {
    const tagint tag = tagint(all[m++]);
    CellState &c = out[tag];
    for (int d = 0; d < 3; ++d) c.x[d] = all[m++];
    c.mol = tagint(all[m++]);
    c.rmass = all[m++];
    c.lab.vertices.resize(std::size_t(all[m++]));
    for (auto &v : c.lab.vertices)
      for (int d = 0; d < 3; ++d) v[d] = all[m++];
    c.lab.faces.resize(std::size_t(all[m++]));
    for (auto &f : c.lab.faces) {
      f.resize(std::size_t(all[m++]));
      for (int &v : f) v = int(all[m++]);
      c.neighbor.push_back(int(all[m++]));
    }
    const int nb = int(all[m++]);
    for (int k = 0; k < nb; ++k) c.partners.insert(tagint(all[m++]));
  }
  return out;
}

// bonds are stored once (newton_bond on) or on both ends: compare as unordered pairs
std::set<std::pair<tagint, tagint>> bond_pairs(const std::map<tagint, CellState> &cells)
{
  std::set<std::pair<tagint, tagint>> out;
  for (const auto &[tag, c] : cells)
    for (tagint p : c.partners) out.insert({std::min(tag, p), std::max(tag, p)});
  return out;
}

const std::string setup = "units lj\n"
                          "atom_style hybrid body bcm/cell bond\n"
                          "atom_modify map array\n"
                          "region box block 0 6 0 6 0 6\n"
                          "create_box 1 box bond/types 1 extra/bond/per/atom 30 extra/special/per/atom 60\n"
                          "mass 1 1.0\n"
                          "bond_style zero\n"
                          "bond_coeff *\n";

}    // namespace

class CreateGrainsTest : public bcm_testing::Test {
 protected:
  const char *name() const override { return "create_grains"; }
  std::map<tagint, CellState> sample() { return gather(lmp, MPI_COMM_WORLD); }
};

TEST_F(CreateGrainsTest, CellsTileGrainsAndShareIdenticalBondedFaces)
{
  run(setup + "create_grains 12 box 4321 cells 10 disorder 0.25 diameter 0.9 1.1 density 2.0");
  const auto cells = sample();
  ASSERT_EQ(cells.size(), 120u);
  EXPECT_EQ(lmp->atom->natoms, 120);
  EXPECT_EQ(lmp->atom->nbodies, 120);

  std::map<tagint, std::vector<tagint>> grains;
  for (const auto &[tag, c] : cells) grains[c.mol].push_back(tag);
  ASSERT_EQ(grains.size(), 12u);
  for (const auto &[mol, members] : grains) {
    EXPECT_EQ(members.size(), 10u) << "grain " << mol;
    // the grain is convex, so the hull of its cells' vertices is the grain itself
    std::vector<bcm::Vec3> pts;
    double vsum = 0.0;
    for (tagint t : members) {
      const CellState &c = cells.at(t);
      pts.insert(pts.end(), c.lab.vertices.begin(), c.lab.vertices.end());
      const bcm::MassProperties mp = bcm::mass_properties(c.lab);
      vsum += mp.volume;
      EXPECT_EQ(bcm::check_polyhedron(c.lab, 1e-9), "");
      EXPECT_NEAR(c.rmass, 2.0 * mp.volume, 1e-14 * c.rmass);
      EXPECT_LT((mp.centroid - c.x).norm(), 1e-14 * D);
      const double r = bcm::bounding_radius(c.lab, c.x);
      EXPECT_LT(r, 0.55 * D);
    }
    const double vgrain = bcm::mass_properties(bcm::convex_hull(pts)).volume;
    EXPECT_NEAR(vsum / vgrain, 1.0, 1e-12) << "grain " << mol;
  }

  // every shared face: the cell across it names us back, same polygon, opposite normal, bonded
  std::set<std::pair<tagint, tagint>> faces;
  for (const auto &[tag, c] : cells)
    for (std::size_t f = 0; f < c.lab.faces.size(); ++f) {
      const tagint t = c.neighbor[f];
      if (t == 0) continue;
      ASSERT_TRUE(cells.count(t));
      const CellState &o = cells.at(t);
      EXPECT_EQ(o.mol, c.mol);
      const auto it = std::find(o.neighbor.begin(), o.neighbor.end(), int(tag));
      ASSERT_NE(it, o.neighbor.end());
      const int g = int(it - o.neighbor.begin());
      const auto &fa = c.lab.faces[f], &fb = o.lab.faces[g];
      ASSERT_EQ(fa.size(), fb.size());
      for (int va : fa) {
        double best = 1e300;
        for (int vb : fb) best = std::min(best, (c.lab.vertices[va] - o.lab.vertices[vb]).norm());
        EXPECT_LT(best, 1e-12 * D);
      }
      const bcm::Vec3 na = bcm::face_area_vector(c.lab, int(f)), nb = bcm::face_area_vector(o.lab, g);
      EXPECT_LT((na + nb).norm(), 1e-12 * na.norm());
      faces.insert({std::min(tag, t), std::max(tag, t)});
    }
  EXPECT_EQ(bond_pairs(cells), faces);
  EXPECT_EQ(lmp->atom->nbonds, bigint(faces.size()));
}

TEST_F(CreateGrainsTest, SameSampleOnOneRankAndOnAll)
{
  const std::string make = setup + "create_grains 20 box 99 cells 10 disorder 0.25 diameter 0.9 1.1";
  run(make);
  const auto here = sample();
  ASSERT_EQ(here.size(), 200u);

  // the same input on rank 0 alone
  int ok = 1;
  if (me == 0) {
    auto *solo = bcm_testing::solo_lammps();
    bcm_testing::run_lines(solo, make);
    const auto there = gather(solo, MPI_COMM_SELF);
    ok = there.size() == here.size();
    for (const auto &[tag, c] : here) {
      if (!ok) break;
      const CellState &o = there.at(tag);
      ok = (c.x == o.x) && (c.mol == o.mol) && (c.lab.faces == o.lab.faces) && (c.neighbor == o.neighbor);
      for (std::size_t v = 0; ok && v < c.lab.vertices.size(); ++v)
        ok = (c.lab.vertices[v] - o.lab.vertices[v]).norm() < 1e-15 * D;
      EXPECT_TRUE(ok) << "cell " << tag << " differs";
    }
    EXPECT_EQ(bond_pairs(here), bond_pairs(there));
    delete solo;
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  EXPECT_TRUE(ok);

  // another seed, another sample
  run("delete_atoms group all bond yes\ncreate_grains 20 box 100 cells 10 disorder 0.25 diameter 0.9 1.1");
  const auto other = sample();
  ASSERT_EQ(other.size(), 200u);
  bool same = true;
  for (const auto &[tag, c] : other) same = same && here.count(tag) && c.x == here.at(tag).x;
  EXPECT_FALSE(same);
}

TEST_F(CreateGrainsTest, WriteDataReadDataGivesTheSameSample)
{
  const std::string file = prefix + "grains.data";
  run(setup + "create_grains 8 box 5 cells 10 disorder 0.5 diameter 1.0 density 3.0\nwrite_data " + file);
  const auto before = sample();
  run("clear\natom_style hybrid body bcm/cell bond\natom_modify map array\nbond_style zero\nread_data " + file);
  const auto after = sample();
  ASSERT_EQ(before.size(), after.size());
  for (const auto &[tag, c] : before) {
    const CellState &o = after.at(tag);
    EXPECT_LT((c.x - o.x).norm(), 1e-15 * D);
    EXPECT_EQ(c.mol, o.mol);
    EXPECT_NEAR(c.rmass, o.rmass, 1e-15 * c.rmass);
    EXPECT_EQ(c.lab.faces, o.lab.faces);
    EXPECT_EQ(c.neighbor, o.neighbor);
    for (std::size_t v = 0; v < c.lab.vertices.size(); ++v)
      EXPECT_LT((c.lab.vertices[v] - o.lab.vertices[v]).norm(), 1e-14 * D);
  }
  EXPECT_EQ(bond_pairs(before), bond_pairs(after));
}

TEST_F(CreateGrainsTest, ShapeFileAndVTKDump)
{
  // a cube scaled to bounding diameter 1: side 1/sqrt(3)
  const std::string vtk = prefix + "cells.vtk";
  run(setup + "create_grains 5 box 17 cells 6 disorder 0.0 shape " BCM_POTENTIALS_DIR
              "/cube.bcmshape diameter 1.0\n"
              "dump v all bcm/vtk 1 " +
      vtk + "\nrun 0 post no");
  const auto cells = sample();
  ASSERT_EQ(cells.size(), 30u);
  std::map<tagint, double> vol;
  for (const auto &[tag, c] : cells) vol[c.mol] += bcm::mass_properties(c.lab).volume;
  for (const auto &[mol, v] : vol) EXPECT_NEAR(v, std::pow(1.0 / std::sqrt(3.0), 3), 1e-14);

  if (me == 0) {
    std::ifstream in(vtk);
    ASSERT_TRUE(in.good());
    std::string word;
    std::size_t points = 0, polys = 0;
    while (in >> word) {
      if (word == "POINTS") in >> points;
      if (word == "POLYGONS") in >> polys;
    }
    std::size_t nv = 0, nf = 0;
    for (const auto &[tag, c] : cells) nv += c.lab.vertices.size(), nf += c.lab.faces.size();
    EXPECT_EQ(points, nv);
    EXPECT_EQ(polys, nf);
  }
}

// ---- bad input ------------------------------------------------------------------------------

TEST_F(CreateGrainsTest, Errors)
{
  if (nprocs > 1) GTEST_SKIP() << "error tests run on one rank";
  run(setup);
  TEST_FAILURE(".*cells must be at least 1.*", command("create_grains 1 box 1 cells 0 diameter 1"););
  TEST_FAILURE(".*disorder must be in \\[0, 1\\].*", command("create_grains 1 box 1 disorder 1.5 diameter 1"););
  TEST_FAILURE(".*disorder must be in \\[0, 1\\].*", command("create_grains 1 box 1 disorder -0.1 diameter 1"););
  TEST_FAILURE(".*only 125 grains of diameter 1 fit in region box.*", command("create_grains 126 box 1 diameter 1"););
  TEST_FAILURE(".*needs the keyword diameter.*", command("create_grains 1 box 1"););
  TEST_FAILURE(".*Unknown create_grains keyword colour.*", command("create_grains 1 box 1 colour red"););
  TEST_FAILURE(".*vertices must be at least 4.*", command("create_grains 1 box 1 vertices 3 diameter 1"););
  TEST_FAILURE(".*region nowhere does not exist.*", command("create_grains 1 nowhere 1 diameter 1"););
  TEST_FAILURE(".*bond/type 2 is not in 1..1.*", command("create_grains 1 box 1 diameter 1 bond/type 2"););
  TEST_FAILURE(".*more than the 2 bonds per atom.*", {
    command("clear");
    command("atom_style hybrid body bcm/cell bond");
    command("region box block 0 6 0 6 0 6");
    command("create_box 1 box bond/types 1 extra/bond/per/atom 2");
    command("create_grains 1 box 1 cells 10 diameter 1");
  });

  // a non-convex shape: a cube with one corner pushed in
  {
    std::ofstream out(prefix + "dent.bcmshape");
    out << "vertices 8\n-1 -1 -1\n1 -1 -1\n1 1 -1\n-1 1 -1\n-1 -1 1\n1 -1 1\n0.2 0.2 0.2\n-1 1 1\n"
           "faces 6\n4 1 4 3 2\n4 5 6 7 8\n4 1 2 6 5\n4 2 3 7 6\n4 3 4 8 7\n4 4 1 5 8\n";
  }
  run("clear\n" + setup);
  TEST_FAILURE(".*shape file .*dent.bcmshape is not a convex polyhedron.*",
               command("create_grains 1 box 1 shape " + prefix + "dent.bcmshape diameter 1"););
  TEST_FAILURE(".*Cannot open create_grains shape file.*",
               command("create_grains 1 box 1 shape no-such-file diameter 1"););
}
