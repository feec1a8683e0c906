#pragma once
// The gas grid: a uniform Cartesian box [0, size] divided into nx x ny x nz cells, with the
// velocity components staggered to the cell faces (Harlow & Welch 1965, the MAC grid).
//
// Every field, cell-centred or staggered, is stored in one padded layout of
// (nx + 2) x (ny + 2) x (nz + 2) values, i fastest (rows along x, the SIMD direction):
//   cell (i, j, k), i in [1, nx], has its centre at ((i - 1/2) dx, (j - 1/2) dy, (k - 1/2) dz);
//   layer 0 and layer n + 1 of a cell-centred field are ghost cells outside the box;
//   u(i, j, k) sits on the x-face between cells i and i + 1, at x = i dx, i in [0, nx]
//   (u(0, ...) and u(nx, ...) lie on the walls x = 0 and x = size_x); v and w likewise.
// One layout for all fields keeps index arithmetic identical in every kernel; a staggered
// component leaves one layer of its padding unused.
#include <array>
#include <cstddef>
#include <vector>

namespace pollen::gas {

struct Grid {
  std::array<int, 3> cells{1, 1, 1};          // nx, ny, nz
  std::array<double, 3> size{1.0, 1.0, 1.0};  // box edge lengths [m]

  int nx() const { return cells[0]; }
  int ny() const { return cells[1]; }
  int nz() const { return cells[2]; }
  double spacing(int axis) const { return size[axis] / cells[axis]; }
  double dx() const { return spacing(0); }
  double dy() const { return spacing(1); }
  double dz() const { return spacing(2); }
  double cell_volume() const { return dx() * dy() * dz(); }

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
  std::size_t interior_cells() const {
    return std::size_t(cells[0]) * std::size_t(cells[1]) * std::size_t(cells[2]);
  }
};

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
