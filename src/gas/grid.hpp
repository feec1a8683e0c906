#pragma once
// The gas grid: a Cartesian box [0, size] divided into nx x ny x nz cells, with the velocity
// components staggered to the cell faces (Harlow & Welch 1965, the MAC grid). Each axis is
// either uniform or graded (its own face coordinates: src/gas/graded_axis.hpp).
//
// Every field, cell-centred or staggered, is stored in one padded layout of
// (nx + 2) x (ny + 2) x (nz + 2) values, i fastest (rows along x, the SIMD direction):
//   cell (i, j, k), i in [1, nx], spans [face(0, i - 1), face(0, i)] along x, its centre midway;
//   layer 0 and layer n + 1 of a cell-centred field are ghost cells outside the box, the mirror
//   images of the cells inside (width(a, 0) = width(a, 1));
//   u(i, j, k) sits on the x-face between cells i and i + 1, at x = face(0, i), i in [0, nx]
//   (u(0, ...) and u(nx, ...) lie on the walls x = 0 and x = size_x); v and w likewise.
// A uniform axis stores h = size / n and face i at i h, so its geometry is the same arithmetic
// whether or not another axis is graded.
// One layout for all fields keeps index arithmetic identical in every kernel; a staggered
// component leaves one layer of its padding unused.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace pollen::gas {

struct Grid {
  std::array<int, 3> cells{1, 1, 1};          // nx, ny, nz
  std::array<double, 3> size{1.0, 1.0, 1.0};  // box edge lengths [m]
  /// Face coordinates of a graded axis, faces[a][i] for i in [0, cells[a]] (faces[a][0] = 0,
  /// the last = size[a]); empty for a uniform axis. Set through set_faces, which also builds
  /// the lookup of cell_index.
  std::array<std::vector<double>, 3> faces;
  /// The lookup of a graded axis: the axis cut into equal bins no wider than its smallest
  /// cell, bin_cell[a][b] a cell at or before the one holding bin b's start (so a point of the
  /// bin lies in it or the next cell); inv_bin[a] = bins / size.
  std::array<std::vector<int>, 3> bin_cell;
  std::array<double, 3> inv_bin{};

  /// Grades `axis`: its face coordinates 0 = f[0] < ... < f[n] = size[axis]; sets cells[axis]
  /// to n and builds the lookup of cell_index (src/gas/graded_axis.cpp).
  void set_faces(int axis, std::vector<double> f);

  int nx() const { return cells[0]; }
  int ny() const { return cells[1]; }
  int nz() const { return cells[2]; }
  bool graded(int axis) const { return !faces[axis].empty(); }
  bool uniform() const { return !graded(0) && !graded(1) && !graded(2); }

  /// The spacing of a uniform axis, size / n. On a graded axis: its largest cell (the
  /// spacing away from the walls), for the code that needs one length per axis.
  double spacing(int axis) const;
  double dx() const { return spacing(0); }
  double dy() const { return spacing(1); }
  double dz() const { return spacing(2); }
  /// The smallest cell along `axis` (equal to spacing on a uniform axis).
  double smallest_spacing(int axis) const;

  /// Coordinate of face i (i in [0, n]) and of the centre of cell i (i in [0, n + 1]: ghosts
  /// mirrored), the width of cell i (i in [0, n + 1]) and the distance between the centres of
  /// cells i and i + 1 (i in [0, n]) along `axis` [m].
  double face(int axis, int i) const {
    if (graded(axis)) return faces[axis][static_cast<std::size_t>(i)];
    return i == cells[axis] ? size[axis] : i * (size[axis] / cells[axis]);
  }
  double width(int axis, int i) const {
    if (!graded(axis)) return size[axis] / cells[axis];
    const int c = i < 1 ? 1 : i > cells[axis] ? cells[axis] : i;
    return faces[axis][static_cast<std::size_t>(c)] - faces[axis][static_cast<std::size_t>(c) - 1];
  }
  double centre(int axis, int i) const {
    if (!graded(axis)) return (i - 0.5) * (size[axis] / cells[axis]);
    if (i < 1) return -0.5 * width(axis, 1);
    if (i > cells[axis]) return size[axis] + 0.5 * width(axis, cells[axis]);
    return 0.5 * (face(axis, i - 1) + face(axis, i));
  }
  double gap(int axis, int i) const {
    if (!graded(axis)) return size[axis] / cells[axis];
    return 0.5 * (width(axis, i) + width(axis, i + 1));
  }
  /// The interior cell (1-based, clamped into [1, n]) holding coordinate x along `axis`: a
  /// point on or beyond a wall counts in the wall cell. Uniform: floor(x / h) + 1. Graded: no
  /// search, the bin of x and at most a step or two along the faces.
  int cell_index(int axis, double x) const {
    const int n = cells[axis];
    if (!graded(axis))
      return std::clamp(static_cast<int>(std::floor(x / (size[axis] / n))) + 1, 1, n);
    const std::vector<double>& f = faces[axis];
    const std::vector<int>& bins = bin_cell[axis];
    if (bins.empty())  // faces set without set_faces: search them
      return std::clamp(static_cast<int>(std::upper_bound(f.begin(), f.end(), x) - f.begin()), 1,
                        n);
    const double s = x * inv_bin[axis];  // NaN and below 0: bin 0
    const std::size_t last = bins.size() - 1;
    const std::size_t b = s > 0.0 ? (s < double(last) ? static_cast<std::size_t>(s) : last) : 0;
    int c = bins[b];
    while (c < n && x >= f[static_cast<std::size_t>(c)]) ++c;  // f[c]: cell c's upper face
    return c;
  }

  /// Volume of interior cell (i, j, k) and the area of its face normal to `axis`.
  double cell_volume(int i, int j, int k) const { return width(0, i) * width(1, j) * width(2, k); }
  /// Volume of the staggered control volume of the `axis` face between cells c and c + e_axis
  /// (c = (i, j, k), c[axis] in [0, n]): the centre gap along `axis` times the cell's widths
  /// across, in the order the momentum assembly multiplies them (gas_momentum.cpp).
  double face_volume(int axis, int i, int j, int k) const {
    const int c[3] = {i, j, k};
    double extent[3];
    for (int d = 0; d < 3; ++d) extent[d] = d == axis ? gap(axis, c[d]) : width(d, c[d]);
    return extent[0] * extent[1] * extent[2];
  }
  /// Area of boundary face (ia, ib) (0-based tangential indices) of a side normal to `axis`.
  double boundary_face_area(int axis, int ia, int ib) const {
    const int t0 = axis == 0 ? 1 : 0, t1 = axis == 2 ? 1 : 2;
    return width(t0, ia + 1) * width(t1, ib + 1);
  }
  double face_area(int axis, int i, int j, int k) const {
    const int c[3] = {i, j, k};
    const int t0 = axis == 0 ? 1 : 0, t1 = axis == 2 ? 1 : 2;
    return width(t0, c[t0]) * width(t1, c[t1]);
  }

  /// Padded extents and strides of the storage layout.
  std::size_t pitch_x() const { return static_cast<std::size_t>(cells[0]) + 2; }
  std::size_t pitch_y() const { return static_cast<std::size_t>(cells[1]) + 2; }
  std::size_t stride(int axis) const {
    return axis == 0 ? 1 : axis == 1 ? pitch_x() : pitch_x() * pitch_y();
  }
  std::size_t padded_size() const { return pitch_x() * pitch_y() * (std::size_t(cells[2]) + 2); }
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           pitch_x() * (static_cast<std::size_t>(j) + pitch_y() * static_cast<std::size_t>(k));
  }
  /// The volume of a cell of a uniform grid (every axis uniform).
  double uniform_cell_volume() const { return dx() * dy() * dz(); }
  std::size_t interior_cells() const {
    return std::size_t(cells[0]) * std::size_t(cells[1]) * std::size_t(cells[2]);
  }
};

inline double Grid::spacing(int axis) const {
  if (!graded(axis)) return size[axis] / cells[axis];
  double h = 0.0;
  for (int i = 1; i <= cells[axis]; ++i) h = std::max(h, width(axis, i));
  return h;
}

inline double Grid::smallest_spacing(int axis) const {
  if (!graded(axis)) return size[axis] / cells[axis];
  double h = size[axis];
  for (int i = 1; i <= cells[axis]; ++i) h = std::min(h, width(axis, i));
  return h;
}

/// A field in the padded layout of `Grid` (cell-centred or one staggered component).
using Field = std::vector<double>;

inline Field make_field(const Grid& g, double value = 0.0) {
  return Field(g.padded_size(), value);
}

/// The six faces of the box, in the order x_min, x_max, y_min, y_max, z_min, z_max.
enum class Face : int { x_min = 0, x_max = 1, y_min = 2, y_max = 3, z_min = 4, z_max = 5 };
inline constexpr int face_axis(Face f) {
  return static_cast<int>(f) / 2;
}
inline constexpr bool face_is_max(Face f) {
  return static_cast<int>(f) % 2 == 1;
}
inline constexpr const char* face_name(Face f) {
  constexpr const char* names[] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
  return names[static_cast<int>(f)];
}

}  // namespace pollen::gas
