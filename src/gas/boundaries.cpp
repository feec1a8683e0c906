#include "src/gas/boundaries.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace pollen::gas {

double inlet_k(const Patch& p) {
  return inlet_k(p.speed, p.turbulence_intensity);
}

double inlet_epsilon(const Patch& p, double c_mu) {
  return inlet_epsilon(inlet_k(p), p.length_scale, c_mu);
}

namespace {

// Round-off allowance for a patch edge on the rim of its face, relative to the box size: a
// rectangle written as centre +- size/2 in decimal metres misses the rim by a few ulp.
constexpr double kRimTolerance = 1e-9;
// Two patches may share an edge; centre +- size/2 then overlaps by an ulp or so. An overlap
// area below this fraction of one face cell is that round-off, not a second opening; it is
// also what the fraction check below (sum <= 1 + 1e-12) allows, so the two agree.
constexpr double kOverlapTolerance = 1e-12;

// Cell edge `i` along `axis`. The same edge serves as the upper edge of cell i - 1 and the
// lower edge of cell i, so the covered widths of neighbouring cells telescope: each width is
// an exact floating-point difference (the operands lie within a factor 2 of each other,
// Sterbenz's lemma), and the widths of a patch sum to hi - lo without a rounding error.
double edge(const Grid& g, int axis, int i) {
  return g.face(axis, i);
}

void check_patch(const Grid& g, const Patch& p) {
  const int f = static_cast<int>(p.face);
  if (f < 0 || f > 5) throw PatchError(p.name, fmt::format("invalid face index {}", f));
  const auto axes = tangential_axes(p.face);
  for (int t = 0; t < 2; ++t) {
    const int ax = axes[t];
    const char axis_name = "xyz"[ax];
    if (!std::isfinite(p.lo[t]) || !std::isfinite(p.hi[t]) || !(p.lo[t] < p.hi[t]))
      throw PatchError(p.name, fmt::format("needs lo < hi along {} (lo {}, hi {})", axis_name,
                                           p.lo[t], p.hi[t]));
    const double tol = kRimTolerance * g.size[ax];
    if (p.lo[t] < -tol || p.hi[t] > g.size[ax] + tol)
      throw PatchError(p.name,
                       fmt::format("extends outside face {} along {}: [{}, {}] not in [0, {}]",
                                   face_name(p.face), axis_name, p.lo[t], p.hi[t], g.size[ax]));
  }
  if (p.kind == PatchKind::inlet) {
    if (!(p.speed > 0.0) || !std::isfinite(p.speed))
      throw PatchError(p.name, fmt::format("inlet speed must be > 0, is {}", p.speed));
    if (!(p.length_scale > 0.0) || !std::isfinite(p.length_scale))
      throw PatchError(p.name,
                       fmt::format("inlet length_scale must be > 0, is {}", p.length_scale));
    if (!(p.turbulence_intensity >= 0.0) || !std::isfinite(p.turbulence_intensity))
      throw PatchError(p.name, fmt::format("inlet turbulence_intensity must be >= 0, is {}",
                                           p.turbulence_intensity));
  } else if (!std::isfinite(p.pressure)) {
    throw PatchError(p.name, "outlet pressure must be finite");
  }
}

// Every face gets its (zero) arrays, so the solver indexes any face without checks.
std::array<FaceOpenings, 6> empty_openings(const Grid& grid) {
  std::array<FaceOpenings, 6> openings;
  for (int f = 0; f < 6; ++f) {
    const auto axes = tangential_axes(static_cast<Face>(f));
    FaceOpenings& o = openings[f];
    o.n_a = grid.cells[axes[0]];
    o.n_b = grid.cells[axes[1]];
    const std::size_t n = std::size_t(o.n_a) * std::size_t(o.n_b);
    for (auto* v : {&o.inlet_fraction, &o.inflow_velocity, &o.inlet_k, &o.inlet_epsilon,
                    &o.outlet_fraction, &o.outlet_pressure})
      v->assign(n, 0.0);
  }
  return openings;
}

// Unique names and valid patches (check_patch); within the rim tolerance each rectangle is
// clamped onto its face, so the stored rectangle (which particles test for leaving) is the one
// whose area the openings carry.
void check_and_clamp_patches(const Grid& grid, std::vector<Patch>& patches) {
  std::set<std::string> names;
  for (auto& p : patches) {
    if (!names.insert(p.name).second) throw PatchError(p.name, "two patches share this name");
    check_patch(grid, p);
    const auto axes = tangential_axes(p.face);
    for (int t = 0; t < 2; ++t) {
      p.lo[t] = std::max(p.lo[t], 0.0);
      p.hi[t] = std::min(p.hi[t], grid.size[axes[t]]);
    }
  }
}

// No two patches on one face overlap by more than round-off (kOverlapTolerance).
void check_no_overlap(const Grid& grid, const std::vector<Patch>& patches) {
  for (std::size_t i = 0; i < patches.size(); ++i) {
    for (std::size_t j = i + 1; j < patches.size(); ++j) {
      const Patch& p = patches[i];
      const Patch& q = patches[j];
      if (p.face != q.face) continue;
      const auto axes = tangential_axes(p.face);
      const double wa = std::min(p.hi[0], q.hi[0]) - std::max(p.lo[0], q.lo[0]);
      const double wb = std::min(p.hi[1], q.hi[1]) - std::max(p.lo[1], q.lo[1]);
      const double cell_area = grid.smallest_spacing(axes[0]) * grid.smallest_spacing(axes[1]);
      if (wa > 0.0 && wb > 0.0 && wa * wb > kOverlapTolerance * cell_area)
        throw PatchError(p.name, fmt::format("overlaps patch '{}' on face {} ({:.6g} m^2)", q.name,
                                             face_name(p.face), wa * wb));
    }
  }
}

// The boundary faces a patch covers, with the exact covered fraction of each, added to the
// openings of its face (inlets: fraction, inflow, k and epsilon; outlets: fraction, pressure).
PatchFaces cover_faces(const Grid& grid, const Patch& p, FaceOpenings& o) {
  PatchFaces pf;
  const auto axes = tangential_axes(p.face);
  // Candidate cell range; the overlap widths below decide exactly, the range only bounds the
  // loop (widened by one cell against rounding in the division of a uniform axis).
  auto first_cell = [&](int axis, double x, int n) {
    if (!grid.graded(axis))
      return std::max(0, static_cast<int>(std::floor(x / grid.spacing(axis))) - 1);
    const auto& f = grid.faces[axis];
    const int c = static_cast<int>(std::upper_bound(f.begin(), f.end(), x) - f.begin()) - 1;
    return std::clamp(c - 1, 0, n - 1);
  };
  auto last_cell = [&](int axis, double x, int n) {
    if (!grid.graded(axis))
      return std::min(n - 1, static_cast<int>(std::floor(x / grid.spacing(axis))) + 1);
    const auto& f = grid.faces[axis];
    const int c = static_cast<int>(std::lower_bound(f.begin(), f.end(), x) - f.begin());
    return std::clamp(c, 0, n - 1);
  };
  const int a0 = first_cell(axes[0], p.lo[0], o.n_a), a1 = last_cell(axes[0], p.hi[0], o.n_a);
  const int b0 = first_cell(axes[1], p.lo[1], o.n_b), b1 = last_cell(axes[1], p.hi[1], o.n_b);
  const double k_in = p.kind == PatchKind::inlet ? inlet_k(p) : 0.0;
  const double eps_in = p.kind == PatchKind::inlet ? inlet_epsilon(p) : 0.0;
  for (int ib = b0; ib <= b1; ++ib) {
    const double lo_b = edge(grid, axes[1], ib), hi_b = edge(grid, axes[1], ib + 1);
    const double db = grid.width(axes[1], ib + 1);
    const double wb = std::min(p.hi[1], hi_b) - std::max(p.lo[1], lo_b);
    if (!(wb > 0.0)) continue;
    for (int ia = a0; ia <= a1; ++ia) {
      const double lo_a = edge(grid, axes[0], ia), hi_a = edge(grid, axes[0], ia + 1);
      const double da = grid.width(axes[0], ia + 1);
      const double wa = std::min(p.hi[0], hi_a) - std::max(p.lo[0], lo_a);
      if (!(wa > 0.0)) continue;
      // Over the face-cell area da x db the solver's fluxes use (on a graded axis the
      // difference of its face coordinates, on a uniform one the nominal spacing): then
      // sum(fraction x da x db) is the patch area and the inflow rate is exact. (A fully
      // covered cell may read 1 +- a few 1e-15, as its float edges are not exactly da apart.)
      const double frac = (wa / da) * (wb / db);
      const std::size_t at = o.at(ia, ib);
      if (p.kind == PatchKind::inlet) {
        o.inlet_fraction[at] += frac;
        o.inflow_velocity[at] += frac * p.speed;
        o.inlet_k[at] += frac * k_in;
        o.inlet_epsilon[at] += frac * eps_in;
      } else {
        o.outlet_fraction[at] += frac;
        o.outlet_pressure[at] += frac * p.pressure;
      }
      pf.a.push_back(ia);
      pf.b.push_back(ib);
      pf.fraction.push_back(frac);
    }
  }
  if (pf.fraction.empty()) throw PatchError(p.name, "covers no boundary face");
  return pf;
}

// Openings of one face cell never exceed its area; check_no_overlap makes this hold up to
// round-off, so a failure here names the patches that meet in the cell.
void check_coverage(const Boundaries& b, const std::vector<Patch>& patches) {
  for (int f = 0; f < 6; ++f) {
    const FaceOpenings& o = b.openings[f];
    for (std::size_t at = 0; at < o.inlet_fraction.size(); ++at) {
      if (o.inlet_fraction[at] + o.outlet_fraction[at] <= 1.0 + 1e-12) continue;
      const int ia = static_cast<int>(at % std::size_t(o.n_a));
      const int ib = static_cast<int>(at / std::size_t(o.n_a));
      std::vector<std::string> who;
      for (std::size_t pi = 0; pi < patches.size(); ++pi) {
        if (static_cast<int>(patches[pi].face) != f) continue;
        const PatchFaces& pf = b.patch_faces[pi];
        for (std::size_t c = 0; c < pf.a.size(); ++c) {
          if (pf.a[c] == ia && pf.b[c] == ib) who.push_back(patches[pi].name);
        }
      }
      std::string others;
      for (std::size_t w = 1; w < who.size(); ++w) others += (w > 1 ? "', '" : "") + who[w];
      throw PatchError(who.front(),
                       fmt::format("together with '{}' covers {} of face cell ({}, {}) on face {}",
                                   others, o.inlet_fraction[at] + o.outlet_fraction[at], ia, ib,
                                   face_name(static_cast<Face>(f))));
    }
  }
}

}  // namespace

Boundaries build_boundaries(const Grid& grid, const std::array<WallCondition, 6>& walls,
                            std::vector<Patch> patches) {
  Boundaries b;
  b.walls = walls;
  b.openings = empty_openings(grid);
  check_and_clamp_patches(grid, patches);
  check_no_overlap(grid, patches);
  b.patch_faces.reserve(patches.size());
  for (const Patch& p : patches)
    b.patch_faces.push_back(cover_faces(grid, p, b.openings[static_cast<int>(p.face)]));
  check_coverage(b, patches);
  b.patches = std::move(patches);
  return b;
}

}  // namespace pollen::gas
