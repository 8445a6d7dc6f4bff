// atom_style hybrid body bcm/cell bond: data files, restarts and MPI migration of rigid
// polyhedral cells with bonds. Runs on any number of ranks (ctest runs it on 1 and 2); the
// error tests run on one rank only (LAMMPS prints errors on rank 0, see lammps.md §7.3).
#include "atom.h"
#include "atom_vec_body.h"
#include "body_bcm_cell.h"
#include "comm.h"
#include "domain.h"
#include "lammps.h"

#include "core/convex_hull.h"
#include "core/mass_properties.h"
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
#include <random>

using namespace LAMMPS_NS;

extern bool verbose;    // main.cpp

namespace {

struct Cell {
  bcm::Polyhedron rel;    // lab-frame displacements from the centroid
  bcm::Vec3 x;
  double mass;
  int mol;
};

constexpr double BOX = 6.0;
constexpr int NCELL = 40;

// 40 cells of four kinds, randomly rotated, on a lattice; cells 4k..4k+3 form grain k+1 and
// are chained by 3 bonds
std::vector<Cell> make_cells()
{
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Cell> cells;
  for (int i = 0; i < NCELL; ++i) {
    bcm::Polyhedron p;
    switch (i % 4) {
      case 0: p = bcm::make_box(0.3, 0.4, 0.5); break;
      case 1: p = bcm::make_regular_tetrahedron(0.6); break;
      case 2: p = bcm::make_octahedron(0.3); break;
      default: {
        std::vector<bcm::Vec3> pts;
        for (int k = 0; k < 14; ++k) pts.push_back(0.3 * bcm::Vec3(u(rng), u(rng), u(rng)).normalized());
        p = bcm::convex_hull(pts);
      }
    }
    const bcm::Quat q = bcm::Quat(u(rng), u(rng), u(rng), u(rng)).normalized();
    p = bcm::transformed(p, q, bcm::Vec3::Zero());
    const bcm::Vec3 c = bcm::mass_properties(p).centroid;
    for (auto &v : p.vertices) v -= c;
    const int lx = i % 5, ly = (i / 5) % 4, lz = i / 20;
    cells.push_back({p, bcm::Vec3(0.6 + 1.2 * lx, 0.75 + 1.5 * ly, 1.5 + 3.0 * lz), 1.0 + 0.1 * i, 1 + i / 4});
  }
  return cells;
}

std::string shape_ints(const bcm::Polyhedron &p)
{
  std::string s = fmt::format("{} {}", p.vertices.size(), p.faces.size());
  for (const auto &f : p.faces) s += fmt::format(" {}", f.size());
  s += "\n";
  // read_data takes at most 32 lines per body: 8 faces per line
  for (std::size_t f = 0; f < p.faces.size(); ++f) {
    for (int v : p.faces[f]) s += fmt::format("{} ", v + 1);
    if (f % 8 == 7 || f + 1 == p.faces.size()) s += "\n";
  }
  return s;
}

int count_ints(const bcm::Polyhedron &p)
{
  int n = 2 + int(p.faces.size());
  for (const auto &f : p.faces) n += int(f.size());
  return n;
}

void write_data(const std::string &file, const std::vector<Cell> &cells, bool with_bodies = true)
{
  std::ofstream out(file);
  int nbond = 0;
  for (std::size_t i = 1; i < cells.size(); ++i) nbond += cells[i].mol == cells[i - 1].mol;
  out << "BCM test cells\n\n"
      << cells.size() << " atoms\n1 atom types\n" << nbond << " bonds\n1 bond types\n" << cells.size()
      << " bodies\n\n0 " << BOX << " xlo xhi\n0 " << BOX << " ylo yhi\n0 " << BOX << " zlo zhi\n\n"
      // hybrid body + bond defines per-type masses too: LAMMPS wants them set, uses per-atom ones
      << "Masses\n\n1 1.0\n\nAtoms # hybrid\n\n";
  for (std::size_t i = 0; i < cells.size(); ++i)
    out << fmt::format("{} 1 {:.17g} {:.17g} {:.17g} 1 {:.17g} {}\n", i + 1, cells[i].x.x(), cells[i].x.y(),
                       cells[i].x.z(), cells[i].mass, cells[i].mol);
  if (nbond) out << "\nBonds\n\n";
  int b = 0;
  for (std::size_t i = 1; i < cells.size(); ++i)
    if (cells[i].mol == cells[i - 1].mol) out << ++b << " 1 " << i << " " << i + 1 << "\n";
  if (with_bodies) {
    out << "\nBodies\n\n";
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const auto &p = cells[i].rel;
      out << i + 1 << " " << count_ints(p) << " " << 3 * p.vertices.size() << "\n" << shape_ints(p);
      for (std::size_t v = 0; v < p.vertices.size(); ++v)
        out << fmt::format("{:.17g} {:.17g} {:.17g}{}", p.vertices[v].x(), p.vertices[v].y(), p.vertices[v].z(),
                           (v % 3 == 2 || v + 1 == p.vertices.size()) ? "\n" : " ");
    }
  }
}

// what a rank knows of its own cells, by tag
struct CellState {
  double x[3], rmass, quat[4], inertia[3];
  std::vector<double> dvalue;
  std::vector<int> ivalue;
  std::vector<tagint> partners;
};

}    // namespace

class BCMCellTest : public bcm_testing::Test {
 protected:
  const char *name() const override { return "bcm_cell"; }

  void setup_style()
  {
    command("atom_style hybrid body bcm/cell bond");
    command("atom_modify map array");
  }

  void read(const std::string &file)
  {
    HIDE_OUTPUT([&] {
    setup_style();
    command("read_data " + file);
    command("bond_style zero");
    command("bond_coeff *");
    });
  }

  AtomVecBody *avec() { return dynamic_cast<AtomVecBody *>(lmp->atom->style_match("body")); }
  BodyBCMCell *body() { return dynamic_cast<BodyBCMCell *>(avec()->bptr); }

  // every cell of every rank, gathered on all ranks (small systems only)
  std::map<tagint, CellState> gather()
  {
    Atom *atom = lmp->atom;
    std::vector<double> buf;
    for (int i = 0; i < atom->nlocal; ++i) {
      const auto &bonus = avec()->bonus[atom->body[i]];
      buf.push_back(atom->tag[i]);
      for (int d = 0; d < 3; ++d) buf.push_back(atom->x[i][d]);
      buf.push_back(atom->rmass[i]);
      for (int d = 0; d < 4; ++d) buf.push_back(bonus.quat[d]);
      for (int d = 0; d < 3; ++d) buf.push_back(bonus.inertia[d]);
      buf.push_back(bonus.ndouble);
      for (int k = 0; k < bonus.ndouble; ++k) buf.push_back(bonus.dvalue[k]);
      buf.push_back(bonus.ninteger);
      for (int k = 0; k < bonus.ninteger; ++k) buf.push_back(bonus.ivalue[k]);
      buf.push_back(atom->num_bond[i]);
      for (int k = 0; k < atom->num_bond[i]; ++k) buf.push_back(atom->bond_atom[i][k]);
    }
    const std::vector<double> all = bcm_testing::allgather(buf, MPI_COMM_WORLD);
    std::map<tagint, CellState> out;
    for (std::size_t m = 0; m < all.size();) {
      const tagint tag = tagint(all[m++]);
      EXPECT_EQ(out.count(tag), 0u) << "cell " << tag << " owned twice";
      CellState &c = out[tag];
      for (double &v : c.x) v = all[m++];
      c.rmass = all[m++];
      for (double &v : c.quat) v = all[m++];
      for (double &v : c.inertia) v = all[m++];
      c.dvalue.resize(int(all[m++]));
      for (double &v : c.dvalue) v = all[m++];
      c.ivalue.resize(int(all[m++]));
      for (int &v : c.ivalue) v = int(all[m++]);
      c.partners.resize(int(all[m++]));
      for (tagint &v : c.partners) v = tagint(all[m++]);
    }
    return out;
  }

  // lab-frame vertices of cell `tag` as seen from its stored state
  static std::vector<bcm::Vec3> lab_vertices(const CellState &c)
  {
    const bcm::Quat q(c.quat[0], c.quat[1], c.quat[2], c.quat[3]);
    std::vector<bcm::Vec3> out;
    for (int v = 0; v < c.ivalue[0]; ++v)
      out.push_back(q * bcm::Vec3(c.dvalue[3 * v], c.dvalue[3 * v + 1], c.dvalue[3 * v + 2]));
    return out;
  }

  // the same cells physically: position, mass, principal moments, lab-frame shape, topology
  void expect_same_cells(const std::map<tagint, CellState> &a, const std::map<tagint, CellState> &b, double tol)
  {
    ASSERT_EQ(a.size(), b.size());
    for (const auto &kv : a) {
      const CellState &ca = kv.second, &cb = b.at(kv.first);
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(ca.x[d], cb.x[d], tol * BOX) << "cell " << kv.first;
      EXPECT_NEAR(ca.rmass, cb.rmass, tol * ca.rmass);
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(ca.inertia[d], cb.inertia[d], tol * ca.inertia[2]);
      EXPECT_EQ(ca.ivalue, cb.ivalue) << "cell " << kv.first;
      const auto la = lab_vertices(ca), lb = lab_vertices(cb);
      ASSERT_EQ(la.size(), lb.size());
      for (std::size_t v = 0; v < la.size(); ++v) EXPECT_NEAR((la[v] - lb[v]).norm(), 0.0, tol) << "cell " << kv.first;
      EXPECT_EQ(ca.partners, cb.partners) << "cell " << kv.first;
    }
  }

  // and the same stored representation, digit for digit (binary restart files)
  void expect_identical_cells(const std::map<tagint, CellState> &a, const std::map<tagint, CellState> &b)
  {
    expect_same_cells(a, b, 0.0);
    for (const auto &kv : a) {
      const CellState &ca = kv.second, &cb = b.at(kv.first);
      for (int d = 0; d < 4; ++d) EXPECT_EQ(ca.quat[d], cb.quat[d]) << "cell " << kv.first;
      EXPECT_EQ(ca.dvalue, cb.dvalue) << "cell " << kv.first;
    }
  }
};

TEST_F(BCMCellTest, ReadDataGivesShapeMassAndInertia)
{
  const auto cells = make_cells();
  const std::string file = prefix + "read.data";
  if (me == 0) write_data(file, cells);
  MPI_Barrier(MPI_COMM_WORLD);
  read(file);
  ASSERT_EQ(lmp->atom->natoms, NCELL);
  ASSERT_EQ(lmp->atom->nbonds, 30);
  ASSERT_EQ(lmp->atom->nbodies, NCELL);

  const auto all = gather();
  ASSERT_EQ(int(all.size()), NCELL);
  for (const auto &kv : all) {
    const Cell &cell = cells[kv.first - 1];
    const CellState &c = kv.second;
    EXPECT_DOUBLE_EQ(c.rmass, cell.mass);
    // principal moments = density * moments of the shape (analytic for the exact kinds)
    const bcm::MassProperties mp = bcm::mass_properties(cell.rel);
    const double rho = cell.mass / mp.volume;
    const bcm::Vec3 m = bcm::principal_axes(rho * mp.inertia).moments;
    if ((kv.first - 1) % 4 == 0) {    // box 0.3 x 0.4 x 0.5: moments ascending, m (a^2 + b^2) / 12 first
      EXPECT_NEAR(c.inertia[0], cell.mass * (0.09 + 0.16) / 12.0, 1e-14);
      EXPECT_NEAR(c.inertia[1], cell.mass * (0.09 + 0.25) / 12.0, 1e-14);
      EXPECT_NEAR(c.inertia[2], cell.mass * (0.16 + 0.25) / 12.0, 1e-14);
    }
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(c.inertia[d], m[d], 1e-13 * m[2]);
    EXPECT_NEAR(c.dvalue[c.dvalue.size() - 2], mp.volume, 1e-14);
    // lab-frame vertices are the ones in the file, in the same order
    const auto lab = lab_vertices(c);
    ASSERT_EQ(lab.size(), cell.rel.vertices.size());
    for (std::size_t v = 0; v < lab.size(); ++v)
      EXPECT_NEAR((lab[v] - cell.rel.vertices[v]).norm(), 0.0, 1e-14) << "cell " << kv.first << " rank " << me;
  }
}

TEST_F(BCMCellTest, WriteDataReadDataRoundTrip)
{
  const std::string file = prefix + "orig.data", copy = prefix + "copy.data";
  if (me == 0) write_data(file, make_cells());
  MPI_Barrier(MPI_COMM_WORLD);
  read(file);
  const auto before = gather();
  HIDE_OUTPUT([&] {
  command("write_data " + copy + " nocoeff");
  command("clear");
  });
  read(copy);
  EXPECT_EQ(lmp->atom->nbonds, 30);
  // lab-frame shapes agree to round-off; for cells with equal principal moments (tetrahedron,
  // octahedron) the body frame itself is arbitrary and may come back rotated
  expect_same_cells(before, gather(), 1e-14);
}

TEST_F(BCMCellTest, RestartRoundTrip)
{
  const std::string file = prefix + "rst.data", rst = prefix + "cells.restart";
  if (me == 0) write_data(file, make_cells());
  MPI_Barrier(MPI_COMM_WORLD);
  read(file);
  const auto before = gather();
  HIDE_OUTPUT([&] {
  command("write_restart " + rst);
  command("clear");
  command("read_restart " + rst);
  });
  EXPECT_EQ(lmp->atom->natoms, NCELL);
  EXPECT_EQ(lmp->atom->nbonds, 30);
  expect_identical_cells(before, gather());    // restart files are binary: bit-identical
}

// cells translate (odd grains) or orbit the box centre (even grains) across the periodic box
// and the sub-domain boundaries: no cell, bond or digit of shape may be lost on the way
TEST_F(BCMCellTest, MigrationKeepsCellsBondsAndShapes)
{
  const std::string file = prefix + "move.data";
  const auto cells = make_cells();
  if (me == 0) write_data(file, cells);
  MPI_Barrier(MPI_COMM_WORLD);
  read(file);
  const auto before = gather();
  std::map<tagint, int> owner0;
  for (int i = 0; i < lmp->atom->nlocal; ++i) owner0[lmp->atom->tag[i]] = me;

  const double vx = 1.0, vy = 0.8, vz = -0.9, period = 4.0, dt = 0.01;
  const int nsteps = 400;
  HIDE_OUTPUT([&] {
  command("comm_modify cutoff 3.0");
  command("variable odd atom (mol%2)==1");
  command("group odd variable odd");
  command("group even subtract all odd");
  command(fmt::format("fix lin odd move linear {} {} {}", vx, vy, vz));
  command(fmt::format("fix rot even move rotate 3 3 3 0 0 1 {}", period));
  command(fmt::format("timestep {}", dt));
  command("thermo 100");
  command(fmt::format("run {}", nsteps));
  });

  EXPECT_EQ(lmp->atom->natoms, NCELL);
  EXPECT_EQ(lmp->atom->nbonds, 30);
  const auto after = gather();
  ASSERT_EQ(after.size(), before.size());

  int moved_rank = 0;
  for (int i = 0; i < lmp->atom->nlocal; ++i)
    if (!owner0.count(lmp->atom->tag[i])) moved_rank++;
  int moved = 0;
  MPI_Allreduce(&moved_rank, &moved, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  if (nprocs > 1) EXPECT_GT(moved, 0) << "no cell changed rank: the test does not test migration";

  const double t = nsteps * dt, angle = 2.0 * M_PI * t / period;
  const bcm::Quat qrot(Eigen::AngleAxisd(angle, bcm::Vec3::UnitZ()));
  for (const auto &kv : before) {
    const CellState &a = kv.second, &b = after.at(kv.first);
    const bool odd = cells[kv.first - 1].mol % 2 == 1;
    bcm::Vec3 x0(a.x[0], a.x[1], a.x[2]), expect;
    if (odd)
      expect = x0 + t * bcm::Vec3(vx, vy, vz);
    else
      expect = qrot * (x0 - bcm::Vec3(3, 3, 3)) + bcm::Vec3(3, 3, 3);
    for (int d = 0; d < 3; ++d) {
      double dx = b.x[d] - expect[d];
      dx -= BOX * std::round(dx / BOX);    // periodic images
      EXPECT_NEAR(dx, 0.0, 1e-9) << "cell " << kv.first << " dim " << d;
    }
    // shapes are rigid: the body-frame description arrives digit for digit
    EXPECT_EQ(a.dvalue, b.dvalue) << "cell " << kv.first;
    EXPECT_EQ(a.ivalue, b.ivalue) << "cell " << kv.first;
    for (int d = 0; d < 3; ++d) EXPECT_EQ(a.inertia[d], b.inertia[d]);
    EXPECT_EQ(a.rmass, b.rmass);
    EXPECT_EQ(a.partners, b.partners) << "cell " << kv.first;
    // orientation: unchanged for translation, rotated by qrot for the orbit
    const bcm::Quat qa(a.quat[0], a.quat[1], a.quat[2], a.quat[3]), qb(b.quat[0], b.quat[1], b.quat[2], b.quat[3]);
    const bcm::Quat qe = odd ? qa : (qrot * qa);
    EXPECT_NEAR(std::abs(qe.dot(qb)), 1.0, 1e-10) << "cell " << kv.first;
  }
}

// ---- bad input: one data file per problem, each must end in a clear error ----------------

class BCMCellErrorTest : public BCMCellTest {
 protected:
  void expect_error(const bcm::Polyhedron &rel, const std::string &regex)
  {
    if (nprocs > 1) GTEST_SKIP() << "error tests run on one rank";
    std::vector<Cell> cells = {{rel, bcm::Vec3(3, 3, 3), 1.0, 1}};
    const std::string file = prefix + "bad.data";
    write_data(file, cells);
    HIDE_OUTPUT([&] {
    setup_style();
    });
    TEST_FAILURE(regex, command("read_data " + file););
  }
  static bcm::Polyhedron cube() { return bcm::make_box(1, 1, 1); }
};

TEST_F(BCMCellErrorTest, NonConvex)
{
  bcm::Polyhedron p = bcm::make_octahedron(1);
  p.vertices[4].z() = -0.5;
  const bcm::Vec3 c = bcm::mass_properties(p).centroid;
  for (auto &v : p.vertices) v -= c;
  expect_error(p, "Cell shape of atom 1 is invalid: it is not convex");
}

TEST_F(BCMCellErrorTest, NotClosed)
{
  bcm::Polyhedron p = bcm::make_octahedron(1);
  p.faces.back() = {0, 3, 2};    // one face replaced by a wrong one
  expect_error(p, "Cell shape of atom 1 is invalid: .*(not closed|consistently oriented)");
}

TEST_F(BCMCellErrorTest, FaceWithTwoVertices)
{
  bcm::Polyhedron p = cube();
  p.faces[0] = {0, 2};
  expect_error(p, "Cell shape of atom 1: face 1 has fewer than 3 vertices");
}

TEST_F(BCMCellErrorTest, NonPlanarFace)
{
  bcm::Polyhedron p = cube();
  p.vertices[7] *= 1.05;
  expect_error(p, "Cell shape of atom 1 is invalid: face .* is not planar");
}

TEST_F(BCMCellErrorTest, InwardNormals)
{
  bcm::Polyhedron p = cube();
  for (auto &f : p.faces) std::reverse(f.begin(), f.end());
  expect_error(p, "Cell shape of atom 1 is invalid: its face normals point inward");
}

TEST_F(BCMCellErrorTest, ZeroVolume)
{
  bcm::Polyhedron p = bcm::make_regular_tetrahedron(1);
  for (auto &v : p.vertices) v.z() = 0.0;
  expect_error(p, "Cell shape of atom 1 is invalid: (its volume is zero|face .* has zero area)");
}

TEST_F(BCMCellErrorTest, CentroidOffAtom)
{
  bcm::Polyhedron p = cube();
  for (auto &v : p.vertices) v.x() += 0.25;
  expect_error(p, "Cell shape of atom 1 is invalid: its centroid .* is not at the atom position");
}

TEST_F(BCMCellErrorTest, MissingBodiesSection)
{
  if (nprocs > 1) GTEST_SKIP() << "error tests run on one rank";
  const std::string file = prefix + "nobodies.data";
  write_data(file, {{cube(), bcm::Vec3(3, 3, 3), 1.0, 1}}, false);
  HIDE_OUTPUT([&] {
  setup_style();
  });
  TEST_FAILURE("Bodies section for 1 bodies not found", command("read_data " + file););
}

TEST_F(BCMCellErrorTest, BadStyleArgument)
{
  if (nprocs > 1) GTEST_SKIP() << "error tests run on one rank";
  TEST_FAILURE("Nvmax must be at least 4", command("atom_style hybrid body bcm/cell 3 bond"););
}
