// Bad input ends in a clear LAMMPS error on 1 and on 2 MPI ranks, never in a hang, a crash or a
// silent run. Each case runs `lmp` as a subprocess (mpirun -np 1 and -np 2) under a timeout, so
// that an error raised on one rank only (Error::one) and a hang are seen as what they are.
#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mpi.h>
#include <regex>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

struct Outcome {
  int status = 0;           // exit status of the run
  bool timed_out = false;
  std::string output;
};

std::string slurp(const std::string &file)
{
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const std::string &file, const std::string &text)
{
  std::ofstream(file) << text;
}

// lmp on `nprocs` ranks on input `name`.in in the working folder, killed after `timeout` s; a
// clean environment, so that the test's own MPI does not leak into the child mpirun
Outcome run_lmp(const std::string &name, const std::string &input, int nprocs, int timeout = 60)
{
  const std::string in = name + "_np" + std::to_string(nprocs) + ".in", out = in + ".out";
  spit(in, input);
  const char *path = std::getenv("PATH");
  // the sanitizers' settings of a sanitizer build go through
  std::string keep;
  for (const char *var : {"ASAN_OPTIONS", "UBSAN_OPTIONS"})
    if (const char *v = std::getenv(var)) keep += std::string(var) + "='" + v + "' ";
  const std::string cmd = std::string("env -i PATH='") + (path ? path : "/usr/bin:/bin") + "' " + keep +
      "HOME=/tmp OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
      "timeout -k 5 " + std::to_string(timeout) + " " BCM_MPIEXEC " -np " + std::to_string(nprocs) +
      " --oversubscribe " BCM_LMP_BINARY " -in " + in + " -log none -echo screen > " + out + " 2>&1";
  Outcome o;
  const int rc = std::system(cmd.c_str());
  o.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
  o.timed_out = o.status == 124 || o.status == 137;
  o.output = slurp(out);
  return o;
}

const std::string header = "units si\n"
                           "atom_style hybrid body bcm/cell bond\n"
                           "atom_modify map array\n"
                           "comm_modify vel yes\n"
                           "newton on\n"
                           "special_bonds lj 1 1 1 coul 1 1 1\n";

// two grains of 4 cells side by side along x (one per rank on 2 ranks), bonds breakable
const std::string make_sample =
    header + "boundary f f f\n"
             "region box block -0.0012 0.0012 -0.0006 0.0006 -0.0006 0.0006\n"
             "create_box 1 box bond/types 1 extra/bond/per/atom 24 extra/special/per/atom 60\n"
             "mass 1 1.0\n"
             "create_grains 2 box 7 cells 4 disorder 0.25 vertices 12 diameter 0.001 density 2650 spacing 0.0012\n"
             "bond_style bcm\n"
             "bond_coeff 1 1e6 1e6\n"
             "write_data base.data\n";

// read a data file and take one step
std::string run_data(const std::string &data, const std::string &fix = "fix nscd all bcm/nscd",
                     const std::string &boundary = "f f f", const std::string &before = "",
                     const std::string &dt = "1e-6")
{
  return header + "boundary " + boundary + "\nbond_style bcm\nread_data " + data +
      " extra/bond/per/atom 24 extra/special/per/atom 60\n" + before + fix +
      "\ntimestep " + dt + "\nrun 1\n";
}

// the data file with `from` replaced by `to` (the first occurrence after `after`)
std::string edit(const std::string &text, const std::string &after, const std::string &from, const std::string &to)
{
  const std::size_t start = text.find(after);
  const std::size_t at = text.find(from, start == std::string::npos ? 0 : start);
  EXPECT_NE(at, std::string::npos) << "no '" << from << "' after '" << after << "' in the data file";
  if (at == std::string::npos) return text;
  return text.substr(0, at) + to + text.substr(at + from.size());
}

// the line of `text` that starts with `prefix`
std::string line_of(const std::string &text, const std::string &prefix)
{
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) return line;
  ADD_FAILURE() << "no line starting with '" << prefix << "'";
  return "";
}

class BadInput : public ::testing::Test {
 protected:
  std::string base;
  void SetUp() override
  {
    int nprocs;
    MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
    if (nprocs > 1) GTEST_SKIP() << "the cases start their own 1- and 2-rank runs";
    const Outcome o = run_lmp("make", make_sample, 1);
    ASSERT_EQ(o.status, 0) << o.output;
    base = slurp("base.data");
  }
  // the input fails on 1 and on 2 ranks within the timeout, with a message matching `pattern`
  void expect_error(const std::string &name, const std::string &input, const std::string &pattern,
                    std::vector<int> ranks = {1, 2})
  {
    for (int np : ranks) {
      const Outcome o = run_lmp(name, input, np);
      EXPECT_FALSE(o.timed_out) << name << " on " << np << " ranks hangs";
      EXPECT_NE(o.status, 0) << name << " on " << np << " ranks ran without an error";
      EXPECT_TRUE(std::regex_search(o.output, std::regex("ERROR.*" + pattern)))
          << name << " on " << np << " ranks: expected an error matching '" << pattern << "', got:\n"
          << o.output.substr(o.output.size() > 3000 ? o.output.size() - 3000 : 0);
    }
  }
  void expect_error_with_data(const std::string &name, const std::string &data, const std::string &pattern,
                              const std::string &fix = "fix nscd all bcm/nscd")
  {
    spit(name + ".data", data);
    expect_error(name, run_data(name + ".data", fix), pattern);
  }
};

}    // namespace

TEST_F(BadInput, TheUnmodifiedSampleRuns)
{
  spit("good.data", base);
  for (int np : {1, 2}) {
    const Outcome o = run_lmp("good", run_data("good.data"), np);
    EXPECT_EQ(o.status, 0) << o.output;
  }
}

// cells data: face neighbour IDs that name no atom, the cell itself, or a cell that does not
// name it back; a bond whose faces do not coincide, that joins cells sharing no face, or that
// is listed twice
TEST_F(BadInput, FaceNeighboursAndBondsThatDoNotMatchTheCells)
{
  // cell 1's last three faces name cells 4, 3, 2
  const std::string ints1 = line_of(base, "17 14 "), ints2 = line_of(base, "18 15 ");
  ASSERT_EQ(ints1.substr(ints1.size() - 6), " 4 3 2");
  ASSERT_EQ(ints2.substr(ints2.size() - 6), " 3 4 1");
  expect_error_with_data("noatom", edit(base, "Bodies", ints1, ints1.substr(0, ints1.size() - 6) + " 4 3 99"),
                         "Cell 1: face 14 names neighbour 99, which is no atom");
  expect_error_with_data("itself", edit(base, "Bodies", ints1, ints1.substr(0, ints1.size() - 6) + " 4 3 1"),
                         "Cell 1: face 14 names the cell itself");
  expect_error_with_data("oneway", edit(base, "Bodies", ints2, ints2.substr(0, ints2.size() - 6) + " 3 4 0"),
                         "Cell 1: face 14 names cell 2 as its neighbour, but no face of cell 2 names cell 1");
  // cell 1 moved by 0.1 mm: its bonded faces no longer touch those of cells 2, 3, 4
  const std::string atom1 = line_of(base, "1 1 ");
  std::istringstream fields(atom1);
  std::string id, type, x, y, z;
  fields >> id >> type >> x >> y >> z;
  expect_error_with_data("apart", edit(base, "Atoms", " " + z + " ", " " + std::to_string(std::stod(z) + 1e-4) + " "),
                         "Bond 1-[234]: face .* do not coincide");
  // bond 1-4 made 1-7 (another grain); bond 2 (1-3) made a second 1-4
  expect_error_with_data("noface", edit(base, "Bonds", "\n1 1 1 4\n", "\n1 1 1 7\n"),
                         "(Bond 1-7: the cells share no face|Bond atoms 1 7 missing|atom 7 is missing)");
  expect_error_with_data("twice", edit(base, "Bonds", "\n2 1 1 3\n", "\n2 1 4 1\n"), "Bond 1-4 is listed twice");
}

// an intact bond's faces may have opened on one side in a loaded run (points at their caps), by
// more than the alert distance: a data or restart file written there goes on; a tenth of the
// cell radius is still caught (the 0.1 mm move above)
TEST_F(BadInput, BondedFacesOpenedByMoreThanTheAlertDistanceRun)
{
  const std::string atom1 = line_of(base, "1 1 ");
  std::istringstream fields(atom1);
  std::string id, type, x, y, z;
  fields >> id >> type >> x >> y >> z;
  // 10 um: ten times the alert distance, under 10% of any cell radius of 1 mm grains of 4 cells
  spit("opened.data", edit(base, "Atoms", " " + z + " ", " " + std::to_string(std::stod(z) + 1e-5) + " "));
  for (int np : {1, 2}) {
    const Outcome o = run_lmp("opened", run_data("opened.data", "fix nscd all bcm/nscd alert 1e-6"), np);
    EXPECT_EQ(o.status, 0) << o.output.substr(o.output.size() > 3000 ? o.output.size() - 3000 : 0);
  }
}

// cell shapes that are not polyhedra a solver can use: a zero-length edge, a coordinate out of
// the range the checks handle
TEST_F(BadInput, CellShapesWithAZeroLengthEdgeOrOutOfRange)
{
  // cell 1's first face runs 1 12 13 2: vertex 2 moved onto vertex 1
  const std::size_t body1 = base.find("\n1 88 51\n");
  ASSERT_NE(body1, std::string::npos);
  const std::size_t dline = base.find('\n', base.find('\n', body1 + 1) + 1) + 1;
  std::istringstream d(base.substr(dline, 400));
  std::string v[6];
  for (auto &s : v) d >> s;
  std::string dup = base.substr(0, dline) + v[0] + " " + v[1] + " " + v[2] + " " + v[0] + " " + v[1] + " " + v[2] +
      base.substr(dline + v[0].size() + v[1].size() + v[2].size() + v[3].size() + v[4].size() + v[5].size() + 5);
  expect_error_with_data("zeroedge", dup, "Cell shape of atom 1 is invalid: edge .* has zero length");
  expect_error_with_data("huge", base.substr(0, dline) + "1e120" + base.substr(dline + v[0].size()),
                         "Cell shape of atom 1 is invalid: its coordinates reach 1e\\+120");
}

// a number that does not parse in the Bodies section: LAMMPS's read_data stops with its own
// error on the owning rank (Atom::data_bodies); see doc/atom_style_bcm_cell.rst for 2 ranks
TEST_F(BadInput, UnparsableNumberInTheBodiesSectionOnOneRank)
{
  const std::size_t body1 = base.find("\n1 88 51\n");
  const std::size_t dline = base.find('\n', base.find('\n', body1 + 1) + 1) + 1;
  const std::size_t end = base.find(' ', dline);
  spit("nan.data", base.substr(0, dline) + "nan" + base.substr(end));
  expect_error("nan", run_data("nan.data"), "Expected floating point parameter instead of 'nan'", {1});
}

// grain shape files with numbers that are not finite; sizes that cannot be built
TEST_F(BadInput, CreateGrainsShapeFilesAndSizes)
{
  const std::string cube = "vertices 8\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                           "faces 6\n4 1 4 3 2\n4 5 6 7 8\n4 1 2 6 5\n4 2 3 7 6\n4 3 4 8 7\n4 4 1 5 8\n";
  const std::string box = header + "boundary f f f\nregion box block 0 10 0 10 0 10\n"
                                   "create_box 1 box bond/types 1 extra/bond/per/atom 24 extra/special/per/atom 60\n"
                                   "mass 1 1.0\n";
  for (const std::string bad : {"nan", "inf", "-inf"}) {
    spit("bad_" + bad + ".bcmshape", edit(cube, "vertices", "1 1 0\n", "1 " + bad + " 0\n"));
    expect_error("shape_" + bad, box + "create_grains 1 box 1 shape bad_" + bad + ".bcmshape diameter 1\n",
                 "shape file bad_" + bad + ".bcmshape line 4: " + bad + " is not a finite number");
  }
  expect_error("huge_count", box + "create_grains 750000000000 box 1 diameter 1\n",
               "750000000000 grains of 10 cells are more cells than 32-bit atom IDs");
  // a region that matches nothing and has no bounding box, tiny grains: gives up, does not hang
  expect_error("nowhere", box + "region up plane 0 0 20 0 0 1\ncreate_grains 5 up 1 diameter 1e-6\n",
               "0 of the 5 grains found a place in region up after 100000000 lattice sites");
  // tiny grains in a large box: only the grains asked for are placed, at once
  for (int np : {1, 2}) {
    const Outcome o = run_lmp("tiny", box + "create_grains 3 box 1 diameter 1e-7\n", np, 60);
    EXPECT_EQ(o.status, 0) << o.output;
  }
}

// walls on a periodic axis, outside the box, crossed, with cells behind them; values that are
// not finite; a time step that is not positive
TEST_F(BadInput, WallsAndTimeStep)
{
  spit("walls.data", base);
  const std::string nanvar = "variable bad equal (1e308*10)-(1e308*10)\n";
  struct Case {
    std::string name, fix, boundary, before, pattern, dt = "1e-6";
  } cases[] = {
      {"periodic", "fix nscd all bcm/nscd wall xlo fixed -0.0012", "p f f", "",
       "wall xlo is on a periodic axis"},
      {"outside", "fix nscd all bcm/nscd wall zlo fixed -1.0", "f f f", "", "wall zlo at -1 is outside the box"},
      {"crossed", "fix nscd all bcm/nscd wall zlo fixed 0.0005 wall zhi fixed -0.0005", "f f f", "",
       "walls zlo at 0.0005 and zhi at -0.0005 are crossed"},
      {"behind", "fix nscd all bcm/nscd wall zlo fixed 0.0", "f f f", "", "wall zlo at 0: cell [0-9]+ starts on the wrong side"},
      {"nanvel", "fix nscd all bcm/nscd wall zhi velocity 0.0006 v_bad", "f f f", nanvar,
       "wall zhi velocity -?nan is not a finite number"},
      {"nanstress", "fix nscd all bcm/nscd wall zhi stress 0.0006 v_bad", "f f f", nanvar,
       "wall zhi stress -?nan is not a finite number"},
      // cells thrown at a wall 1e4 times faster than the detection can follow
      {"through", "fix nscd all bcm/nscd wall zlo fixed -0.0006", "f f f", "velocity all set 0 0 -1e3\n",
       "wall zlo at -0.0006: the centre of cell [0-9]+ passed through it at step 1"},
      {"dt0", "fix nscd all bcm/nscd", "f f f", "", "needs a positive time step, got timestep 0", "0"},
      {"dtneg", "fix nscd all bcm/nscd", "f f f", "", "needs a positive time step, got timestep -1e-06", "-1e-6"},
      {"groups", "fix nscd all bcm/nscd groups -1", "f f f", "", "groups must be 0 \\(off\\) or a number of iterations, got -1"},
      {"modorder", "fix nscd all bcm/nscd\nfix_modify nscd order sideways", "f f f", "",
       "order must be forward, alternate, random, random/cell or random/tile, got sideways"},
      {"inverse", "fix nscd all bcm/nscd inverse half", "f f f", "", "inverse must be auto, float or double, got half"},
      {"tile", "fix nscd all bcm/nscd order random/tile tile 0", "f f f", "", "tile must be a positive distance, got 0"},
  };
  for (const auto &c : cases)
    expect_error(c.name, run_data("walls.data", c.fix, c.boundary, c.before, c.dt), c.pattern);
}
