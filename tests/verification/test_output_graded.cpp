// Field output on graded gas grids (docs/output.md): /gas/grid holds each axis's node (face)
// coordinates, equal bit for bit to Grid::face; the XDMF index makes a graded grid a
// 3DRectMesh with VXVYVZ geometry naming those datasets and keeps a uniform grid's
// 3DCoRectMesh text unchanged; a continued file takes its coordinates back and refuses
// another grid; and the plane maps bin by the graded cells, conserving the solid volume.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "kernels/geometry/sphere.hpp"
#include "src/gas/graded_axis.hpp"
#include "src/output/hdf5_output.hpp"
#include "src/output/planes.hpp"
#include "src/output/xdmf.hpp"
#include "tests/io_test_support.hpp"

namespace pollen::output {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;
using test::error_of;
using test::read_text;

fs::path fresh_dir(const std::string& name) {
  return test::fresh_dir("pollen_output_graded_test", name);
}

// A whole double dataset and its shape, or nothing if it does not exist.
struct Dataset {
  bool exists = false;
  std::vector<hsize_t> dims;
  std::vector<double> data;
  std::string units;
};

Dataset read_doubles(const fs::path& file, const std::string& path) {
  Dataset d;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  if (f < 0) return d;
  d.exists = H5Lexists(f, path.c_str(), H5P_DEFAULT) > 0;
  if (d.exists) {
    const hid_t set = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(set);
    d.dims.resize(H5Sget_simple_extent_ndims(space));
    H5Sget_simple_extent_dims(space, d.dims.data(), nullptr);
    d.data.resize(H5Sget_simple_extent_npoints(space));
    EXPECT_GE(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.data.data()), 0);
    const hid_t attr = H5Aopen(set, "units", H5P_DEFAULT);
    const hid_t type = H5Aget_type(attr);
    d.units.assign(H5Tget_size(type), '\0');
    H5Aread(attr, type, d.units.data());
    d.units = d.units.substr(0, d.units.find('\0'));
    H5Tclose(type);
    H5Aclose(attr);
    H5Sclose(space);
    H5Dclose(set);
  }
  H5Fclose(f);
  return d;
}

// A 5 x 4 x nz box 0.05 x 0.04 x 0.06 m: z graded towards both walls from a 0.4 mm cell (the
// 6 uniform cells of 10 mm become more); x and y uniform.
gas::Grid graded_grid() {
  gas::Grid g;
  g.cells = {5, 4, 6};
  g.size = {0.05, 0.04, 0.06};
  g.faces[2] = gas::graded_faces(g.size[2], g.cells[2], {4e-4, 1.3, true, true});
  g.cells[2] = int(g.faces[2].size()) - 1;
  return g;
}

gas::Grid uniform_grid() {
  gas::Grid g;
  g.cells = {4, 3, 2};
  g.size = {0.4, 0.6, 1.0};
  return g;
}

struct Gas {
  gas::Grid g;
  gas::GasFields f;
  gas::Field pressure;
  explicit Gas(gas::Grid grid) : g(std::move(grid)), f(g), pressure(gas::make_field(g, 1e5)) {}
};

void write_snapshot(Hdf5Output& out, int i, const Gas& gas) {
  out.write_gas(i, 0.1 * i, gas.g, gas.f, gas.pressure);
  out.flush();
}

// The lines of `text` that hold `needle`.
std::vector<std::string> lines_with(const std::string& text, const std::string& needle) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.find(needle) != std::string::npos) out.push_back(line);
  return out;
}

// ---------------------------------------------------------------------------------------------

TEST(Hdf5OutputGraded, GridHoldsTheFaceCoordinatesOfEveryAxis) {
  const Gas gas(graded_grid());
  ASSERT_GT(gas.g.nz(), 6);  // the grading added cells
  const fs::path dir = fresh_dir("coordinates");
  {
    Hdf5Output out(dir / "run.h5", "[case]\n", {});
    write_snapshot(out, 0, gas);
  }
  const char* names[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const std::string path = std::string("/gas/grid/") + names[a];
    const Dataset d = read_doubles(dir / "run.h5", path);  // through run.h5's link
    ASSERT_TRUE(d.exists) << path;
    EXPECT_EQ(d.dims, std::vector<hsize_t>{hsize_t(gas.g.cells[a]) + 1}) << path;
    ASSERT_EQ(d.data.size(), std::size_t(gas.g.cells[a]) + 1) << path;
    for (int i = 0; i <= gas.g.cells[a]; ++i) {
      const double want = gas.g.face(a, i);
      EXPECT_EQ(std::memcmp(&d.data[i], &want, sizeof(double)), 0)
          << path << "[" << i << "]: " << d.data[i] << " vs " << want;
    }
    EXPECT_EQ(d.data.front(), 0.0) << path;
    EXPECT_EQ(d.data.back(), gas.g.size[a]) << path;
    EXPECT_EQ(d.units, "m") << path;
  }
  // The thin wall cells are there: the first z cell is the grading's 0.4 mm.
  EXPECT_NEAR(read_doubles(dir / "run.h5", "/gas/grid/z").data[1], 4e-4, 1e-15);
}

TEST(Hdf5OutputGraded, UniformGridWritesNoCoordinates) {
  const Gas gas(uniform_grid());
  const fs::path dir = fresh_dir("uniform");
  {
    Hdf5Output out(dir / "run.h5", "[case]\n", {});
    write_snapshot(out, 0, gas);
  }
  for (const char* name : {"/gas/grid/x", "/gas/grid/y", "/gas/grid/z"})
    EXPECT_FALSE(read_doubles(dir / "run.h5", name).exists) << name;
  EXPECT_TRUE(read_doubles(dir / "run.h5", "/gas/grid/spacing").exists);
}

TEST(XdmfGraded, GradedGridIsARectMeshOfTheNodeCoordinates) {
  const Gas gas(graded_grid());
  const int nx = gas.g.nx(), ny = gas.g.ny(), nz = gas.g.nz();
  const fs::path dir = fresh_dir("xdmf");
  {
    Hdf5Output out(dir / "run.h5", "[case]\n", {});
    write_snapshot(out, 0, gas);
    write_snapshot(out, 1, gas);
  }
  const std::string xmf = read_text(dir / "run.xmf");
  // Topology dimensions count nodes, slowest (z) first.
  const auto topo = lines_with(xmf, "<Topology");
  ASSERT_EQ(topo.size(), 2u);
  for (const auto& line : topo)
    EXPECT_THAT(line, HasSubstr(fmt::format("TopologyType=\"3DRectMesh\" Dimensions=\"{} {} {}\"",
                                            nz + 1, ny + 1, nx + 1)));
  EXPECT_EQ(lines_with(xmf, "GeometryType=\"VXVYVZ\"").size(), 2u);
  EXPECT_THAT(xmf, Not(HasSubstr("CoRectMesh")));
  EXPECT_THAT(xmf, Not(HasSubstr("ORIGIN_DXDYDZ")));
  // Per snapshot the three node arrays, x then y then z, each an existing dataset of n + 1.
  const auto items = lines_with(xmf, "run.h5:/gas/grid/");
  ASSERT_EQ(items.size(), 6u);
  const char* names[] = {"x", "y", "z"};
  for (std::size_t n = 0; n < items.size(); ++n) {
    const int a = int(n % 3);
    EXPECT_THAT(items[n], HasSubstr(fmt::format("Dimensions=\"{}\"", gas.g.cells[a] + 1)));
    EXPECT_THAT(items[n], HasSubstr("NumberType=\"Float\" Precision=\"8\" Format=\"HDF\""));
    EXPECT_THAT(items[n], HasSubstr(std::string("run.h5:/gas/grid/") + names[a] + "</DataItem>"));
    EXPECT_EQ(read_doubles(dir / "run.h5", std::string("/gas/grid/") + names[a]).data.size(),
              std::size_t(gas.g.cells[a]) + 1);
  }
  // The cell-centred attributes keep their cell dimensions.
  EXPECT_THAT(xmf, HasSubstr(fmt::format("Dimensions=\"{} {} {} 3\"", nz, ny, nx)));
}

// The text a uniform grid's snapshot has always had: 3DCoRectMesh with ORIGIN_DXDYDZ.
TEST(XdmfGraded, UniformGridKeepsItsCoRectMeshText) {
  XdmfIndex index;
  index.h5_name = "run.h5";
  index.cells = {4, 3, 2};
  index.spacing = {0.1, 0.2, 0.5};
  index.gas.push_back({"/gas/00000", 0.25, 0});
  const std::string want =
      "      <Grid Name=\"gas_00000\" GridType=\"Uniform\">\n"
      "        <Time Value=\"0.25\"/>\n"
      "        <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"3 4 5\"/>\n"
      "        <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
      "          <DataItem Name=\"Origin\" Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"XML\">0 0 0</DataItem>\n"
      "          <DataItem Name=\"Spacing\" Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"XML\">0.5 0.2 0.1</DataItem>\n"
      "        </Geometry>\n"
      "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Cell\">\n"
      "          <DataItem Dimensions=\"2 3 4 3\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"HDF\">run.h5:/gas/00000/velocity</DataItem>\n"
      "        </Attribute>\n";
  EXPECT_THAT(xdmf_text(index), HasSubstr(want));
  // The same index with node coordinates switches to the rectilinear mesh.
  index.node_group = "/gas/grid";
  const std::string graded = xdmf_text(index);
  EXPECT_THAT(graded, HasSubstr("<Topology TopologyType=\"3DRectMesh\" Dimensions=\"3 4 5\"/>"));
  EXPECT_THAT(graded, HasSubstr("<DataItem Dimensions=\"5\" NumberType=\"Float\" Precision=\"8\" "
                                "Format=\"HDF\">run.h5:/gas/grid/x</DataItem>"));
  EXPECT_THAT(graded, HasSubstr("<DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
                                "Format=\"HDF\">run.h5:/gas/grid/z</DataItem>"));
}

TEST(Hdf5OutputGraded, ContinuedFileKeepsTheCoordinatesAndRefusesAnotherGrid) {
  const Gas gas(graded_grid());
  const fs::path dir = fresh_dir("resume");
  {
    Hdf5Output out(dir / "run.h5", "[case]\n", {});
    write_snapshot(out, 0, gas);
  }
  // Another grading of the same cells and largest spacing: only the coordinates tell.
  gas::Grid moved = gas.g;
  moved.faces[2][1] *= 1.01;
  ASSERT_EQ(moved.cells, gas.g.cells);
  ASSERT_EQ(moved.dz(), gas.g.dz());
  const Gas other(moved), flat(uniform_grid());
  gas::Grid same_cells_uniform;
  same_cells_uniform.cells = gas.g.cells;
  same_cells_uniform.size = gas.g.size;
  const Gas plain(same_cells_uniform);
  {
    Hdf5Output out(dir / "run.h5", "[case]\n", {}, Hdf5Resume{dir / "run.h5", 1, 0});
    EXPECT_THAT(error_of([&] { out.write_gas(1, 0.1, other.g, other.f, other.pressure); }),
                HasSubstr("the grid differs from /gas/grid"));
    EXPECT_THAT(error_of([&] { out.write_gas(1, 0.1, plain.g, plain.f, plain.pressure); }),
                HasSubstr("the grid differs from /gas/grid"));
    EXPECT_NO_THROW(write_snapshot(out, 1, gas));
  }
  const std::string xmf = read_text(dir / "run.xmf");
  EXPECT_EQ(lines_with(xmf, "TopologyType=\"3DRectMesh\"").size(), 2u);
  EXPECT_EQ(lines_with(xmf, "run.h5:/gas/grid/").size(), 6u);
  // A uniform file (as all files before graded grids were) continues as a uniform one.
  const fs::path old = fresh_dir("resume_uniform");
  {
    Hdf5Output out(old / "run.h5", "[case]\n", {});
    write_snapshot(out, 0, flat);
  }
  {
    Hdf5Output out(old / "run.h5", "[case]\n", {}, Hdf5Resume{old / "run.h5", 1, 0});
    EXPECT_THAT(error_of([&] { out.write_gas(1, 0.1, gas.g, gas.f, gas.pressure); }),
                HasSubstr("the grid differs from /gas/grid"));
    EXPECT_NO_THROW(write_snapshot(out, 1, flat));
  }
  EXPECT_EQ(lines_with(read_text(old / "run.xmf"), "TopologyType=\"3DCoRectMesh\"").size(), 2u);
}

// ---------------------------------------------------------------------------------------------
// Plane maps on a graded grid: x graded towards its low wall, y (the XZ plane's normal)
// towards both, z towards the floor.

gas::Grid plane_grid() {
  gas::Grid g;
  g.cells = {8, 6, 10};
  g.size = {0.08, 0.06, 0.1};
  for (const auto& [a, grading] : {std::pair{0, gas::AxisGrading{5e-4, 1.25, true, false}},
                                   std::pair{1, gas::AxisGrading{5e-4, 1.25, true, true}},
                                   std::pair{2, gas::AxisGrading{2e-4, 1.2, true, false}}}) {
    g.faces[a] = gas::graded_faces(g.size[a], g.cells[a], grading);
    g.cells[a] = int(g.faces[a].size()) - 1;
  }
  return g;
}

// Deterministic points in [0, 1) (a 64-bit LCG, Knuth's MMIX constants).
struct Lcg {
  std::uint64_t s = 12345;
  double next() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return double(s >> 11) * 0x1.0p-53;
  }
};

double solid_volume(const PlaneMap& m, const gas::Grid& g, double thickness) {
  const int first = m.normal == 1 ? 0 : 1;
  double v = 0.0;
  for (int c = 0; c < m.n_second; ++c)
    for (int a = 0; a < m.n_first; ++a)
      v += m.solid_fraction[std::size_t(c) * m.n_first + a] * thickness * g.width(first, a + 1) *
           g.width(2, c + 1);
  return v;
}

TEST(PlaneMapGraded, SolidVolumeIsConservedOverGradedBins) {
  const gas::Grid g = plane_grid();
  const gas::GasFields f(g);
  // The XZ plane through the middle of y's second (thin) cell: its slab is that cell.
  const double y0 = g.centre(1, 2), h = g.width(1, 2);
  ASSERT_LT(h, 0.5 * g.dy());
  ParticleStore p;
  Lcg r;
  double inside = 0.0;
  for (std::uint32_t id = 0; id < 400; ++id) {
    // Half in the slab, half just outside it (which a slab of the largest cell would hold).
    const double y = id % 2 ? y0 + (r.next() - 0.5) * 0.98 * h
                            : y0 + (id % 4 ? 1.0 : -1.0) * (0.5 + 0.5 * r.next()) * h;
    const double radius = 2e-5 + 3e-5 * r.next();
    const std::size_t i = p.add(g.size[0] * r.next(), y, g.size[2] * r.next(), radius, 1e-9, id);
    if (id % 2) inside += sphere_volume_from_radius(p.radius[i]);
  }
  const PlaneMap m = plane_map(g, f, p, 1, y0);
  double count = 0.0;
  for (double c : m.count) count += c;
  EXPECT_EQ(count, 200.0);
  EXPECT_NEAR(solid_volume(m, g, h), inside, 1e-12 * inside);
}

TEST(PlaneMapGraded, ParticleNextToAThinWallCellLandsInItsOwnBin) {
  const gas::Grid g = plane_grid();
  const gas::GasFields f(g);
  const double y0 = g.centre(1, g.ny() / 2), h = g.width(1, g.ny() / 2);
  const auto& fx = g.faces[0];
  const auto& fz = g.faces[2];
  ParticleStore p;
  // In the first (thinnest) cell at the floor and in the cell above it; the same in x.
  p.add(0.5 * fx[1], y0, 0.5 * fz[1], 1e-5, 1e-9, 0);
  p.add(0.5 * fx[1], y0, fz[1] + 0.1 * (fz[2] - fz[1]), 1e-5, 1e-9, 1);
  p.add(fx[1] + 0.1 * (fx[2] - fx[1]), y0, 0.5 * fz[1], 1e-5, 1e-9, 2);
  p.add(fx[2], y0, fz[3], 2e-5, 1e-9, 3);  // on faces: the cells above them
  const PlaneMap m = plane_map(g, f, p, 1, y0);
  const auto bin = [&](int a, int c) { return std::size_t(c) * m.n_first + a; };
  EXPECT_EQ(m.n_first, g.nx());
  EXPECT_EQ(m.n_second, g.nz());
  EXPECT_EQ(m.count[bin(0, 0)], 1.0);
  EXPECT_EQ(m.count[bin(0, 1)], 1.0);
  EXPECT_EQ(m.count[bin(1, 0)], 1.0);
  EXPECT_EQ(m.count[bin(2, 3)], 1.0);
  double total = 0.0;
  for (double c : m.count) total += c;
  EXPECT_EQ(total, 4.0);
  // The thin bin's volume is its own: slab x its two widths.
  const double v = sphere_volume_from_radius(p.radius[0]);
  EXPECT_NEAR(m.solid_fraction[bin(0, 0)], v / (h * (fx[1] - fx[0]) * (fz[1] - fz[0])),
              1e-12 * m.solid_fraction[bin(0, 0)]);
}

TEST(PlaneMapGraded, GasVelocityIsSampledAtTheGradedCellCentres) {
  const gas::Grid g = plane_grid();
  gas::GasFields f(g);
  // u linear in x, w linear in z on their faces: the sample at a bin is its centre's value.
  for (int k = 0; k <= g.nz() + 1; ++k)
    for (int j = 0; j <= g.ny() + 1; ++j)
      for (int i = 0; i <= g.nx() + 1; ++i) {
        f.u[g.index(i, j, k)] = 3.0 * g.face(0, std::min(i, g.nx()));
        f.w[g.index(i, j, k)] = -2.0 * g.face(2, std::min(k, g.nz()));
      }
  const PlaneMap m = plane_map(g, f, ParticleStore{}, 1, 0.5 * g.size[1]);
  for (int c = 0; c < m.n_second; ++c)
    for (int a = 0; a < m.n_first; ++a) {
      const std::size_t b = std::size_t(c) * m.n_first + a;
      EXPECT_NEAR(m.gas_velocity[3 * b + 0], 3.0 * g.centre(0, a + 1), 1e-14) << a << " " << c;
      EXPECT_NEAR(m.gas_velocity[3 * b + 2], -2.0 * g.centre(2, c + 1), 1e-14) << a << " " << c;
    }
}

TEST(PlaneMapGraded, UniformGridKeepsItsArithmetic) {
  gas::Grid g;
  g.cells = {4, 3, 5};
  g.size = {0.4, 0.3, 0.1};
  const gas::GasFields f(g);
  ParticleStore p;
  p.add(0.25, 0.17, 0.031, 3e-3, 1e-6, 0);  // bin (2, 1); slab [0.15, 0.25) in y
  p.add(0.25, 0.26, 0.031, 3e-3, 1e-6, 1);  // outside the slab
  const PlaneMap m = plane_map(g, f, p, 1, 0.2);
  const std::size_t b = 1 * 4 + 2;
  EXPECT_EQ(m.count[b], 1.0);
  double total = 0.0;
  for (double c : m.count) total += c;
  EXPECT_EQ(total, 1.0);
  // Bit for bit the uniform arithmetic: slab of one spacing, clipped to the box, times the
  // bin's two spacings, in this order.
  const double hx = 0.4 / 4, hy = 0.3 / 3, hz = 0.1 / 5;
  const double thickness = std::min(0.2 + 0.5 * hy, 0.3) - std::max(0.2 - 0.5 * hy, 0.0);
  const double bin_volume = thickness * hx * hz;
  EXPECT_EQ(m.solid_fraction[b], sphere_volume_from_radius(p.radius[0]) / bin_volume);
}

}  // namespace
}  // namespace pollen::output
