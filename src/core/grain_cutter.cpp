/* BCM core: a grain cut into n_cl cells with disorder lambda. */
#include "core/grain_cutter.h"

#include "core/grain_shape.h"
#include "core/mass_properties.h"

#include <cmath>
#include <cstdio>

namespace bcm {
namespace {

template <typename... Args> std::string format(const char *f, Args... args)
{
  char buf[256];
  std::snprintf(buf, sizeof(buf), f, args...);
  return buf;
}

// Lloyd's iterations from random seeds: each seed moves to its cell's centroid
bool lloyd(const Polyhedron &grain, int n, double ell, const CutOptions &o, Rng &rng, std::vector<Vec3> &seeds,
           Tessellation &t, int &iterations)
{
  seeds.clear();
  while (int(seeds.size()) < n) {
    const Vec3 x = random_point_inside(grain, rng);
    bool ok = true;
    for (const Vec3 &s : seeds) ok = ok && (x - s).norm() > o.min_seed_distance * ell;
    if (ok) seeds.push_back(x);
  }
  for (iterations = 1; iterations <= o.lloyd_max_iterations; ++iterations) {
    t = voronoi_cells(grain, seeds);
    if (!t.error.empty()) return false;
    double move = 0.0;
    for (int k = 0; k < n; ++k) {
      const Vec3 c = mass_properties(t.cells[k].shape).centroid;
      move = std::max(move, (c - seeds[k]).norm());
      seeds[k] = c;
    }
    if (move < o.lloyd_tolerance * ell) break;
  }
  iterations = std::min(iterations, o.lloyd_max_iterations);
  t = voronoi_cells(grain, seeds);
  return t.error.empty();
}

}    // namespace

std::string sliver(const Tessellation &t, double grain_volume, const CutOptions &o)
{
  const double ell = std::cbrt(grain_volume / double(t.cells.size()));
  for (std::size_t k = 0; k < t.cells.size(); ++k) {
    const Polyhedron &p = t.cells[k].shape;
    const double v = mass_properties(p).volume;
    if (v < o.min_cell_volume * grain_volume)
      return format("cell %d has volume %.3g of the grain's (less than %.3g)", int(k + 1), v / grain_volume,
                         o.min_cell_volume);
    for (int f = 0; f < int(p.faces.size()); ++f)
      if (face_area(p, f) < o.min_face_area * ell * ell)
        return format("cell %d has a face of area %.3g l^2 (less than %.3g)", int(k + 1),
                           face_area(p, f) / (ell * ell), o.min_face_area);
  }
  return "";
}

CutGrain cut_grain(const Polyhedron &grain, const CutOptions &o, Rng &rng)
{
  CutGrain out;
  const int n = o.cells;
  const double vgrain = mass_properties(grain).volume;
  const double ell = std::cbrt(vgrain / n);
  std::vector<Vec3> cvt;
  Tessellation cvt_cells;
  std::string last;
  for (int attempt = 0; attempt < o.max_attempts; ++attempt) {
    // a fresh CVT now and then, so that a CVT which only gives slivers is not kept for ever
    if (attempt % 10 == 0 || o.disorder == 0.0) {
      if (!lloyd(grain, n, ell, o, rng, cvt, cvt_cells, out.lloyd_iterations)) {
        ++out.attempts;
        last = cvt_cells.error;
        continue;
      }
    }
    std::vector<Vec3> seeds;
    for (int k = 0; k < n; ++k) {
      for (int draw = 0;; ++draw) {
        const Vec3 y = random_point_inside(cvt_cells.cells[k].shape, rng);
        const Vec3 x = cvt[k] + o.disorder * (y - cvt[k]);
        bool ok = true;
        for (const Vec3 &s : seeds) ok = ok && (x - s).norm() > o.min_seed_distance * ell;
        if (ok || draw > 1000) {
          seeds.push_back(x);
          break;
        }
      }
    }
    Tessellation t = voronoi_cells(grain, seeds);
    last = t.error.empty() ? sliver(t, vgrain, o) : t.error;
    if (last.empty()) {
      out.cells = std::move(t);
      out.seeds = std::move(seeds);
      return out;
    }
    ++out.attempts;
  }
  out.cells = Tessellation();
  out.cells.error = format("no acceptable tessellation in %d attempts (last: %s)", o.max_attempts, last.c_str());
  return out;
}

}    // namespace bcm
