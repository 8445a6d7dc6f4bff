/* BCM core: blocks of cells joined by elastic bond points. */
#include "core/body_blocks.h"

#include "core/delassus.h"
#include "core/prefetch.h"
#include "core/spd_inverse.h"
#include "core/union_find.h"

#include <cmath>
#include <numeric>

namespace bcm {
namespace {

using Mat63 = Eigen::Matrix<double, 6, 3>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
// the velocities of one block's cells, with no allocation
using BlockVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6 * BodyBlocks::MAX_CELLS, 1>;

// the generalized force (force, torque) on one body of point c per unit local impulse on b
Mat63 side_map(const SolverContact &c, bool b_side)
{
  const Mat3 pt = c.frame.transpose();
  const double sign = b_side ? 1.0 : -1.0;
  Mat63 h;
  h.topRows<3>() = sign * pt;
  h.bottomRows<3>() = sign * cross_matrix(b_side ? c.rb : c.ra) * pt;
  return h;
}

// a body's own inverse mass matrix (6 x 6)
Eigen::Matrix<double, 6, 6> inverse_mass(const SolverBody &b)
{
  Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Zero();
  m.topLeftCorner<3, 3>() = b.inv_mass;
  m.bottomRightCorner<3, 3>() = b.inv_inertia;
  return m;
}

// add a block's velocity change dv (6 per cell) to its cells; a Ref, so that a vector on the stack
// is read in place
void add_to_cells(const std::vector<int> &cells, const Eigen::Ref<const Eigen::VectorXd> &dv,
                  std::vector<SolverBody> &bodies)
{
  for (int k = 0; k < int(cells.size()); k++) {
    SolverBody &m = bodies[cells[k]];
    m.v += dv.segment<3>(6 * k);
    m.w += dv.segment<3>(6 * k + 3);
  }
}

// dv = sum_j K_j g_j over the six contiguous columns K_j (length n) of a body's share of K^-1 (or
// of its float copy): the inner loop of a sweep that touches a block. GCC also compiles it for
// AVX2 and picks that at run time (glibc's ifunc); without contracted multiply-adds both give the
// same bits.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__GLIBC__)
#define BCM_BLOCK_RESPONSE_CLONES \
  __attribute__((target_clones("arch=x86-64-v3", "default"), optimize("fp-contract=off")))
#else
#define BCM_BLOCK_RESPONSE_CLONES
#endif
BCM_BLOCK_RESPONSE_CLONES void block_response(const double *K, int n, const double *g, double *dv)
{
  for (int i = 0; i < n; i++)
    dv[i] = K[i] * g[0] + K[n + i] * g[1] + K[2 * n + i] * g[2] + K[3 * n + i] * g[3] + K[4 * n + i] * g[4] +
        K[5 * n + i] * g[5];
}

BCM_BLOCK_RESPONSE_CLONES void block_response(const float *K, int n, const double *g, double *dv)
{
  for (int i = 0; i < n; i++)
    dv[i] = double(K[i]) * g[0] + double(K[n + i]) * g[1] + double(K[2 * n + i]) * g[2] +
        double(K[3 * n + i]) * g[3] + double(K[4 * n + i]) * g[4] + double(K[5 * n + i]) * g[5];
}

}    // namespace

void BodyBlocks::build(const std::vector<SolverContact> &points, const std::vector<SolverBody> &bodies, Storage storage)
{
  const int nb = int(bodies.size());
  std::vector<int> parent(nb), count(nb, 1);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto &c : points) {
    if (c.law != SolverContact::ELASTIC) continue;
    const int x = find_root(parent, c.a), y = find_root(parent, c.b);
    if (x == y) continue;
    parent[y] = x;
    count[x] += count[y];
  }
  block.assign(nb, -1);
  slot.assign(nb, -1);
  blocks.clear();
  std::vector<int> root_block(nb, -1);
  for (const auto &c : points) {
    if (c.law != SolverContact::ELASTIC) continue;
    const int r = find_root(parent, c.a);
    if (count[r] > MAX_CELLS) continue;
    if (root_block[r] < 0) root_block[r] = int(blocks.size()), blocks.emplace_back();
    for (int body : {c.a, c.b})
      if (block[body] < 0) {
        Block &bl = blocks[root_block[r]];
        block[body] = root_block[r];
        slot[body] = int(bl.cells.size());
        bl.cells.push_back(body);
      }
  }
  for (int k = 0; k < int(points.size()); k++)
    if (points[k].law == SolverContact::ELASTIC && block[points[k].b] >= 0) blocks[block[points[k].b]].elastic.push_back(k);

  if (storage == Storage::by_size) {
    double bytes = 0.0;
    for (const Block &bl : blocks) bytes += std::pow(6.0 * double(bl.cells.size()), 2) * sizeof(double);
    storage = bytes > FLOAT_BYTES ? Storage::in_float : Storage::in_double;
  }
  kinv_bytes = 0.0;
  for (Block &bl : blocks) {
    const int ncells = int(bl.cells.size()), n = 6 * ncells;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
    for (int k = 0; k < ncells; k++) {
      const SolverBody &b = bodies[bl.cells[k]];
      K.block<3, 3>(6 * k, 6 * k) = b.inv_mass.inverse();
      K.block<3, 3>(6 * k + 3, 6 * k + 3) = b.inv_inertia.inverse();
    }
    for (int p : bl.elastic) {
      const SolverContact &c = points[p];
      const Mat3 stiff = c.compliance.cwiseInverse().asDiagonal();
      const Mat63 h[2] = {side_map(c, false), side_map(c, true)};
      const int row[2] = {6 * slot[c.a], 6 * slot[c.b]};
      for (int s = 0; s < 2; s++)
        for (int t = 0; t < 2; t++) K.block<6, 6>(row[s], row[t]) += h[s] * stiff * h[t].transpose();
    }
    // K = M + a sum of positive semidefinite terms, M > 0: positive definite, and a block whose
    // rounding says otherwise is kept in double
    const Eigen::LLT<Eigen::MatrixXd> llt(K);
    bl.in_float = storage == Storage::in_float && llt.info() == Eigen::Success;
    Eigen::MatrixXd kinv;
    if (llt.info() == Eigen::Success) spd_inverse(llt, kinv);
    else kinv = K.inverse();
    if (!bl.in_float) {
      bl.kinv = std::move(kinv);
      kinv_bytes += double(n) * double(n) * sizeof(double);
      continue;
    }
    bl.kinv_float = kinv.cast<float>();
    bl.factor.assign(llt);
    bl.applied = Eigen::VectorXd::Zero(n);
    kinv_bytes += double(n) * double(n) * sizeof(float);
  }
}

BodyBlocks::Mat6 BodyBlocks::response_block(const Block &bl, int x, int y) const
{
  if (!bl.in_float) return bl.kinv.block<6, 6>(6 * x, 6 * y);
  return bl.kinv_float.block<6, 6>(6 * x, 6 * y).cast<double>();
}

void BodyBlocks::response(const Block &bl, int k, const double *g, double *dv) const
{
  const int n = 6 * int(bl.cells.size());
  if (bl.in_float) block_response(bl.kinv_float.data() + std::size_t(6 * k) * n, n, g, dv);
  else block_response(bl.kinv.data() + std::size_t(6 * k) * n, n, g, dv);
}

Mat3 BodyBlocks::coupling(const SolverContact &ci, const SolverContact &cj, const std::vector<SolverBody> &bodies) const
{
  Mat3 W = Mat3::Zero();
  for (int s = 0; s < 2; s++)
    for (int t = 0; t < 2; t++) {
      const int x = s ? ci.b : ci.a, y = t ? cj.b : cj.a;
      const int bx = block_of(x);
      Eigen::Matrix<double, 6, 6> response;
      if (bx >= 0 && bx == block_of(y)) response = response_block(blocks[bx], slot[x], slot[y]);
      else if (bx < 0 && x == y) response = inverse_mass(bodies[x]);
      else continue;
      W += side_map(ci, s == 1).transpose() * response * side_map(cj, t == 1);
    }
  return W;
}

void BodyBlocks::apply_impulse(const SolverContact &c, const Vec3 &dr, std::vector<SolverBody> &bodies) const
{
  const Vec3 p = c.frame.transpose() * dr;    // world impulse on b, -p on a
  for (int s = 0; s < 2; s++) {
    const int body = s ? c.b : c.a;
    Vec6 g;
    g.head<3>() = s ? p : Vec3(-p);
    g.tail<3>() = (s ? c.rb : c.ra).cross(g.head<3>());
    SolverBody &self = bodies[body];
    self.dp += g.head<3>();
    self.dl += g.tail<3>();
    const int bl = block_of(body);
    if (bl < 0) {
      self.v += self.inv_mass * g.head<3>();
      self.w += self.inv_inertia * g.tail<3>();
      continue;
    }
    // the block's response K^-1 H dr: the six columns of the body are contiguous in K^-1, one
    // pass over them into a vector on the stack, then shared out to the cells
    const Block &blk = blocks[bl];
    BlockVector dv(6 * blk.cells.size());
    response(blk, slot[body], g.data(), dv.data());
    add_to_cells(blk.cells, dv, bodies);
    if (blk.in_float) blk.applied.segment<6>(6 * slot[body]) += g;
  }
}

void BodyBlocks::prefetch(const SolverContact &c, const std::vector<SolverBody> &bodies, bool response) const
{
  for (int body : {c.a, c.b}) {
    prefetch_bytes(&bodies[body], sizeof(SolverBody), true);
    const int bl = block_of(body);
    if (bl < 0 || !response) continue;
    const Block &blk = blocks[bl];
    const std::size_t n = 6 * blk.cells.size(), first = 6 * std::size_t(slot[body]) * n;
    if (!blk.in_float) prefetch_bytes(blk.kinv.data() + first, 6 * n * sizeof(double));
    else {
      prefetch_bytes(blk.kinv_float.data() + first, 6 * n * sizeof(float));
      prefetch_bytes(blk.applied.data() + 6 * slot[body], 6 * sizeof(double), true);
    }
    // add_to_cells writes v and w, the first members of each of the block's cells
    for (int cell : blk.cells) prefetch_bytes(&bodies[cell], 2 * sizeof(Vec3), true);
  }
}

void BodyBlocks::settle(const std::vector<SolverContact> &points, std::vector<SolverBody> &bodies) const
{
  for (const Block &blk : blocks) {
    // K dv = -sum_b H_b C_b^-1 (U_b + bias_b)
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(6 * int(blk.cells.size()));
    for (int p : blk.elastic) {
      const SolverContact &c = points[p];
      const Vec3 f = -(relative_velocity(c, bodies) + c.bias).cwiseQuotient(c.compliance);
      rhs.segment<6>(6 * slot[c.a]) += side_map(c, false) * f;
      rhs.segment<6>(6 * slot[c.b]) += side_map(c, true) * f;
    }
    if (!blk.in_float) {
      add_to_cells(blk.cells, blk.kinv * rhs, bodies);
      continue;
    }
    // exactly, with K's factor: the bonds' impulses are read from these velocities
    blk.factor.solve(rhs.data());
    add_to_cells(blk.cells, rhs, bodies);
    blk.applied.setZero();
  }
}

void BodyBlocks::refine(std::vector<SolverBody> &bodies) const
{
  for (const Block &blk : blocks) {
    if (!blk.in_float) continue;
    // the exact K^-1 applied minus what the sweeps applied with its float copy
    const int n = 6 * int(blk.cells.size());
    BlockVector dv(n), part(n);
    dv = blk.applied;
    blk.factor.solve(dv.data());
    for (int k = 0; k < int(blk.cells.size()); k++) {
      response(blk, k, blk.applied.data() + 6 * k, part.data());
      dv -= part;
    }
    add_to_cells(blk.cells, dv, bodies);
  }
}

void BodyBlocks::update_elastic(std::vector<SolverContact> &points, const std::vector<SolverBody> &bodies) const
{
  for (const Block &blk : blocks)
    for (int p : blk.elastic) {
      SolverContact &c = points[p];
      c.r = -(relative_velocity(c, bodies) + c.bias).cwiseQuotient(c.compliance);
    }
}

void prepare_points(std::vector<SolverContact> &points, const std::vector<SolverBody> &bodies,
                    const BodyBlocks *blocks, double regularize)
{
  for (auto &c : points) {
    if (blocks && blocks->solves(c)) {    // solved with its block: neither swept nor measured
      c.W.setZero(), c.Winv.setZero();
      continue;
    }
    const SolverBody &a = bodies[c.a], &b = bodies[c.b];
    const Mat3 own = delassus(c.frame, body_response(a.inv_mass, a.inv_inertia, c.ra),
                              body_response(b.inv_mass, b.inv_inertia, c.rb));
    if (c.law == SolverContact::ELASTIC) {
      c.W = own;    // the rigid measure of its updates
      c.Winv = (own + Mat3(c.compliance.asDiagonal())).inverse();
      continue;
    }
    c.W = blocks && blocks->touches(c) ? blocks->delassus(c, bodies) : own;
    if (c.law != SolverContact::COULOMB) c.W += regularize * (c.W.trace() / 3.0) * Mat3::Identity();
    c.Winv = c.W.inverse();
  }
}

double BodyBlocks::memory_bytes() const
{
  double bytes = double((block.capacity() + slot.capacity()) * sizeof(int) + blocks.capacity() * sizeof(Block));
  for (const Block &b : blocks)
    bytes += double((b.cells.capacity() + b.elastic.capacity()) * sizeof(int) +
                    (b.kinv.size() + b.applied.size()) * sizeof(double) + b.kinv_float.size() * sizeof(float)) +
        b.factor.memory_bytes();
  return bytes;
}

}    // namespace bcm
