// HDF5 and XDMF output (src/output/): every dataset read back with the HDF5 C API and
// compared bit for bit with what the writer was given (the writer only copies, averages two
// faces and subtracts from 1, so exact equality is the right tolerance), the XDMF index
// checked to be well-formed XML whose every HDF5 reference exists with the stated shape and
// type, and the errors checked to name the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "src/output/hdf5_output.hpp"
#include "src/output/xdmf.hpp"
#include "tests/io_test_support.hpp"

namespace pollen::output {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
namespace fs = std::filesystem;
using test::error_of;

// ---------------------------------------------------------------------------------------------
// Reading back with the HDF5 C API.

fs::path fresh_dir(const std::string& name) {
  return test::fresh_dir("pollen_output_test", name);
}

struct H5File {
  explicit H5File(const fs::path& p) : id(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {
    if (id < 0) throw std::runtime_error("cannot open " + p.string());
  }
  ~H5File() { H5Fclose(id); }
  hid_t id;
};

template <class T>
struct Array {
  std::vector<hsize_t> dims;
  std::vector<T> data;
};

template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, float>) return H5T_NATIVE_FLOAT;
  if constexpr (std::is_same_v<T, std::uint32_t>) return H5T_NATIVE_UINT32;
  if constexpr (std::is_same_v<T, std::uint64_t>) return H5T_NATIVE_UINT64;
  if constexpr (std::is_same_v<T, int>) return H5T_NATIVE_INT;
}

// Reads dataset `path` as T; fails the test if the stored type is not T's class and size
// (so a float written where a double was promised is caught, not silently converted).
template <class T>
Array<T> read(const H5File& f, const std::string& path) {
  Array<T> out;
  const hid_t set = H5Dopen2(f.id, path.c_str(), H5P_DEFAULT);
  if (set < 0) {
    ADD_FAILURE() << "no dataset " << path;
    return out;
  }
  const hid_t type = H5Dget_type(set);
  EXPECT_EQ(H5Tget_class(type), H5Tget_class(native_type<T>())) << path;
  EXPECT_EQ(H5Tget_size(type), sizeof(T)) << path;
  H5Tclose(type);
  const hid_t space = H5Dget_space(set);
  out.dims.resize(H5Sget_simple_extent_ndims(space));
  H5Sget_simple_extent_dims(space, out.dims.data(), nullptr);
  out.data.resize(H5Sget_simple_extent_npoints(space));
  if (!out.data.empty()) {
    EXPECT_GE(H5Dread(set, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data.data()), 0);
  }
  H5Sclose(space);
  H5Dclose(set);
  return out;
}

std::string string_attribute(const H5File& f, const std::string& obj, const std::string& name) {
  const hid_t attr = H5Aopen_by_name(f.id, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0) {
    ADD_FAILURE() << "no attribute " << obj << " @" << name;
    return "";
  }
  const hid_t type = H5Aget_type(attr);
  EXPECT_EQ(H5Tget_class(type), H5T_STRING);
  std::string out(H5Tget_size(type), '\0');
  EXPECT_GE(H5Aread(attr, type, out.data()), 0);
  H5Tclose(type);
  H5Aclose(attr);
  return out.substr(0, out.find('\0'));
}

template <class T>
std::vector<T> numeric_attribute(const H5File& f, const std::string& obj, const std::string& name) {
  const hid_t attr = H5Aopen_by_name(f.id, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0) {
    ADD_FAILURE() << "no attribute " << obj << " @" << name;
    return {};
  }
  const hid_t space = H5Aget_space(attr);
  std::vector<T> out(H5Sget_simple_extent_npoints(space));
  EXPECT_GE(H5Aread(attr, native_type<T>(), out.data()), 0);
  H5Sclose(space);
  H5Aclose(attr);
  return out;
}

bool exists(const H5File& f, const std::string& path) {
  return H5Lexists(f.id, path.c_str(), H5P_DEFAULT) > 0;
}

template <class T>
void expect_bitwise(const std::vector<T>& got, const std::vector<T>& want,
                    const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t n = 0; n < got.size(); ++n)
    if (std::memcmp(&got[n], &want[n], sizeof(T)) != 0) {
      ADD_FAILURE() << what << "[" << n << "]: got " << got[n] << ", want " << want[n];
      return;
    }
}

// ---------------------------------------------------------------------------------------------
// A 4 x 3 x 2 grid of unequal spacings with analytic fields. Everything outside the entries a
// writer may read (interior cells; for u, v, w the faces of interior cells) holds kJunk, so a
// ghost value that leaks into the output shows up as 1e30.

constexpr double kJunk = 1e30;

gas::Grid small_grid() {
  gas::Grid g;
  g.cells = {4, 3, 2};
  g.size = {0.4, 0.6, 1.0};  // dx 0.1, dy 0.2, dz 0.5
  return g;
}

struct GasCase {
  gas::Grid g = small_grid();
  gas::GasFields f{g};
  gas::Field pressure = gas::make_field(g, kJunk);
  std::array<double, 3> centre(int i, int j, int k) const {
    return {(i - 0.5) * g.dx(), (j - 0.5) * g.dy(), (k - 0.5) * g.dz()};
  }
  explicit GasCase(double phase = 0.0) {
    for (gas::Field* field : {&f.u, &f.v, &f.w, &f.k, &f.epsilon, &f.void_fraction})
      field->assign(g.padded_size(), kJunk);
    for (int k = 0; k <= g.nz(); ++k)
      for (int j = 0; j <= g.ny(); ++j)
        for (int i = 0; i <= g.nx(); ++i) {
          const auto [x, y, z] = centre(i, j, k);
          const std::size_t c = g.index(i, j, k);
          // Linear along its own axis (face at i dx), so the face average is the centre value.
          if (j >= 1 && k >= 1) f.u[c] = 1.0 + 2.0 * (i * g.dx()) + 3.0 * y * y - z + phase;
          if (i >= 1 && k >= 1) f.v[c] = -0.5 + 4.0 * (j * g.dy()) + x * z;
          if (i >= 1 && j >= 1) f.w[c] = 0.25 - 3.0 * (k * g.dz()) + std::sin(x + y);
          if (i >= 1 && j >= 1 && k >= 1) {
            pressure[c] = 1.0e5 + 3.0 * x - 7.0 * y + 11.0 * z * z + phase;
            f.k[c] = 0.1 + x * y;
            f.epsilon[c] = std::exp(x - z);
            f.void_fraction[c] = 0.6 + 0.1 * std::cos(7.0 * x + 5.0 * y + 3.0 * z);
          }
        }
  }
  // The values the file must hold, in [k][j][i] order, computed the writer's way.
  std::vector<double> cells(const gas::Field& field, bool complement = false) const {
    std::vector<double> out;
    for (int k = 1; k <= g.nz(); ++k)
      for (int j = 1; j <= g.ny(); ++j)
        for (int i = 1; i <= g.nx(); ++i) {
          const double v = field[g.index(i, j, k)];
          out.push_back(complement ? 1.0 - v : v);
        }
    return out;
  }
  std::vector<double> velocity() const {
    std::vector<double> out;
    for (int k = 1; k <= g.nz(); ++k)
      for (int j = 1; j <= g.ny(); ++j)
        for (int i = 1; i <= g.nx(); ++i) {
          const std::size_t c = g.index(i, j, k);
          out.push_back(0.5 * (f.u[g.index(i - 1, j, k)] + f.u[c]));
          out.push_back(0.5 * (f.v[g.index(i, j - 1, k)] + f.v[c]));
          out.push_back(0.5 * (f.w[g.index(i, j, k - 1)] + f.w[c]));
        }
    return out;
  }
};

// Ten particles stored out of id order; every value is a distinct function of the id.
ParticleStore scrambled_particles() {
  ParticleStore p;
  for (std::uint32_t id : {7u, 3u, 9u, 0u, 5u, 1u, 8u, 2u, 6u, 4u}) {
    const std::size_t i =
        p.add(0.01 * id, 0.5 + 0.001 * id, 0.2 - 0.002 * id, 35e-6 + 1e-6 * id, 1e-9, id);
    p.vx[i] = 1.0 + id, p.vy[i] = -2.0 * id, p.vz[i] = 0.125 * id;
    p.wx[i] = 10.0 * id, p.wy[i] = -id / 3.0, p.wz[i] = std::sqrt(double(id));
  }
  return p;
}

// The datasets a particle snapshot of `ids` (in this order) must hold.
void expect_particles(const H5File& f, const std::string& group, const ParticleStore& p,
                      const std::vector<std::uint32_t>& ids) {
  std::vector<double> pos, vel, ang;
  std::vector<float> diameter;
  for (std::uint32_t id : ids) {
    std::size_t i = 0;
    while (p.id[i] != id) ++i;
    pos.insert(pos.end(), {p.x[i], p.y[i], p.z[i]});
    vel.insert(vel.end(), {p.vx[i], p.vy[i], p.vz[i]});
    ang.insert(ang.end(), {p.wx[i], p.wy[i], p.wz[i]});
    diameter.push_back(2.0f * p.radius[i]);
  }
  const hsize_t n = ids.size();
  const auto id = read<std::uint32_t>(f, group + "/id");
  EXPECT_EQ(id.dims, std::vector<hsize_t>{n}) << group;
  EXPECT_EQ(id.data, ids) << group;
  for (const auto& [name, want, units] :
       {std::tuple{"position", &pos, "m"}, std::tuple{"velocity", &vel, "m/s"},
        std::tuple{"angular_velocity", &ang, "rad/s"}}) {
    const std::string path = group + "/" + name;
    const auto got = read<double>(f, path);
    EXPECT_EQ(got.dims, (std::vector<hsize_t>{n, 3})) << path;
    expect_bitwise(got.data, *want, path);
    EXPECT_EQ(string_attribute(f, path, "units"), units);
  }
  const auto d = read<float>(f, group + "/diameter");
  EXPECT_EQ(d.dims, std::vector<hsize_t>{n});
  expect_bitwise(d.data, diameter, group + "/diameter");
  EXPECT_EQ(string_attribute(f, group + "/diameter", "units"), "m");
  EXPECT_EQ(string_attribute(f, group + "/id", "units"), "1");
}

const char* kCaseToml = "[box]\nhi = [0.2, 0.08, 0.06]\n[time]\ndt = 3.7e-6\n";

// ---------------------------------------------------------------------------------------------

TEST(Hdf5Output, GasSnapshotRoundTripsBitForBit) {
  const fs::path file = fresh_dir("gas") / "run.h5";
  const GasCase gc;
  {
    Hdf5Output out(file, kCaseToml, {});
    out.write_gas(3, 0.125, gc.g, gc.f, gc.pressure);
    out.flush();
  }
  const H5File f(file);
  EXPECT_EQ(string_attribute(f, "/", "case_toml"), kCaseToml);
  EXPECT_EQ(numeric_attribute<int>(f, "/", "format_version"), std::vector<int>{kFormatVersion});

  ASSERT_TRUE(exists(f, "/gas/00003"));
  EXPECT_EQ(numeric_attribute<double>(f, "/gas/00003", "time"), std::vector<double>{0.125});
  const std::vector<hsize_t> shape{2, 3, 4};  // nz ny nx
  const auto vel = read<double>(f, "/gas/00003/velocity");
  EXPECT_EQ(vel.dims, (std::vector<hsize_t>{2, 3, 4, 3}));
  expect_bitwise(vel.data, gc.velocity(), "velocity");
  EXPECT_EQ(string_attribute(f, "/gas/00003/velocity", "units"), "m/s");
  // The face average of a field linear along its axis is its value at the centre.
  std::size_t n = 0;
  for (int k = 1; k <= 2; ++k)
    for (int j = 1; j <= 3; ++j)
      for (int i = 1; i <= 4; ++i, ++n) {
        const auto [x, y, z] = gc.centre(i, j, k);
        EXPECT_NEAR(vel.data[3 * n], 1.0 + 2.0 * x + 3.0 * y * y - z, 1e-14);
        EXPECT_NEAR(vel.data[3 * n + 1], -0.5 + 4.0 * y + x * z, 1e-14);
        EXPECT_NEAR(vel.data[3 * n + 2], 0.25 - 3.0 * z + std::sin(x + y), 1e-14);
      }

  for (const auto& [name, want, units] :
       {std::tuple{"pressure", gc.cells(gc.pressure), "Pa"},
        std::tuple{"k", gc.cells(gc.f.k), "m^2/s^2"},
        std::tuple{"epsilon", gc.cells(gc.f.epsilon), "m^2/s^3"},
        std::tuple{"void_fraction", gc.cells(gc.f.void_fraction), "1"},
        std::tuple{"solid_fraction", gc.cells(gc.f.void_fraction, true), "1"}}) {
    const std::string path = std::string("/gas/00003/") + name;
    const auto got = read<double>(f, path);
    EXPECT_EQ(got.dims, shape) << path;
    expect_bitwise(got.data, want, path);
    EXPECT_EQ(string_attribute(f, path, "units"), units) << path;
  }
  // C order, x fastest: element [k=1][j=2][i=3] of pressure is cell (4, 3, 2).
  EXPECT_EQ(read<double>(f, "/gas/00003/pressure").data[1 * 12 + 2 * 4 + 3],
            gc.pressure[gc.g.index(4, 3, 2)]);

  EXPECT_EQ(read<int>(f, "/gas/grid/cells").data, (std::vector<int>{4, 3, 2}));
  expect_bitwise(read<double>(f, "/gas/grid/spacing").data,
                 std::vector<double>{gc.g.dx(), gc.g.dy(), gc.g.dz()}, "spacing");
  expect_bitwise(read<double>(f, "/gas/grid/origin").data, std::vector<double>{0, 0, 0}, "origin");
  EXPECT_EQ(string_attribute(f, "/gas/grid/spacing", "units"), "m");
}

TEST(Hdf5Output, ParticleSnapshotsAreInIdOrderAndSelected) {
  const fs::path file = fresh_dir("particles") / "run.h5";
  const ParticleStore p = scrambled_particles();
  // Inclusive bounds: x = 0.01 id exactly, so ids 3 and 6 sit on the box faces.
  const ParticleSelection::Box box{{0.01 * 3, 0.0, 0.0}, {0.01 * 6, 1.0, 1.0}};
  const ParticleSelection::Box none{{0.5, 0.5, 0.5}, {0.6, 0.6, 0.6}};
  {
    Hdf5Output out(file, kCaseToml, {});
    out.write_particles(0, 0.0, p);
    out.write_particles(1, 1e-3, p, {.stride = 3, .region = std::nullopt});
    out.write_particles(2, 2e-3, p, {.region = box});
    out.write_particles(3, 3e-3, p, {.stride = 2, .region = box});
    out.write_particles(4, 4e-3, p, {.region = none});
    out.flush();
  }
  const H5File f(file);
  expect_particles(f, "/particles/00000", p, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  expect_particles(f, "/particles/00001", p, {0, 3, 6, 9});
  expect_particles(f, "/particles/00002", p, {3, 4, 5, 6});
  expect_particles(f, "/particles/00003", p, {4, 6});
  expect_particles(f, "/particles/00004", p, {});
  EXPECT_EQ(numeric_attribute<double>(f, "/particles/00001", "time"), std::vector<double>{1e-3});
  EXPECT_EQ(numeric_attribute<std::uint64_t>(f, "/particles/00001", "stride"),
            std::vector<std::uint64_t>{3});
  EXPECT_EQ(numeric_attribute<std::uint64_t>(f, "/particles/00001", "particles_in_store"),
            std::vector<std::uint64_t>{10});
  expect_bitwise(numeric_attribute<double>(f, "/particles/00002", "region_hi"),
                 std::vector<double>{0.06, 1.0, 1.0}, "region_hi");
}

TEST(Hdf5Output, SeriesGrowsRowByRow) {
  const fs::path file = fresh_dir("series") / "run.h5";
  std::vector<SeriesRow> rows;
  for (int r = 0; r < 5; ++r)
    rows.push_back({.t = 1e-3 * r,
                    .r_out = 0.1 * r * r,
                    .n_out = {std::uint64_t(10 * r), std::uint64_t(r) << 40},
                    .n_inside = 1000000u - r,
                    .kinetic_energy = 1.0 / (r + 3),
                    .max_overlap_over_d = 1e-3 + r * 1e-5,
                    .contacts = std::uint64_t(r) * 12345u});
  {
    Hdf5Output out(file, kCaseToml, {"top", "side"});
    for (const auto& row : rows) out.append_series(row);
    out.flush();
  }
  const H5File f(file);
  const auto column = [&](auto member) {
    std::vector<std::decay_t<decltype(rows[0].*member)>> v;
    for (const auto& row : rows) v.push_back(row.*member);
    return v;
  };
  const auto doubles = [&](const char* name, std::vector<double> want, const char* units) {
    const std::string path = std::string("/series/") + name;
    const auto got = read<double>(f, path);
    EXPECT_EQ(got.dims, std::vector<hsize_t>{5}) << path;
    expect_bitwise(got.data, want, path);
    EXPECT_EQ(string_attribute(f, path, "units"), units) << path;
  };
  const auto counts = [&](const char* name, std::vector<std::uint64_t> want) {
    const std::string path = std::string("/series/") + name;
    const auto got = read<std::uint64_t>(f, path);
    EXPECT_EQ(got.dims, std::vector<hsize_t>{5}) << path;
    EXPECT_EQ(got.data, want) << path;
    EXPECT_EQ(string_attribute(f, path, "units"), "1") << path;
  };
  doubles("t", column(&SeriesRow::t), "s");
  doubles("R_out", column(&SeriesRow::r_out), "%");
  doubles("kinetic_energy", column(&SeriesRow::kinetic_energy), "J");
  doubles("max_overlap_over_d", column(&SeriesRow::max_overlap_over_d), "1");
  counts("N_inside", column(&SeriesRow::n_inside));
  counts("contacts", column(&SeriesRow::contacts));
  std::vector<std::uint64_t> top, side;
  for (const auto& row : rows) top.push_back(row.n_out[0]), side.push_back(row.n_out[1]);
  counts("N_out_top", top);
  counts("N_out_side", side);
}

TEST(Hdf5Output, LongCaseTextRoundTrips) {
  // Over HDF5's 64 KiB limit for attributes stored in the object header.
  std::string text;
  for (int n = 0; text.size() < 200000; ++n) text += "# line " + std::to_string(n) + "\n";
  const fs::path file = fresh_dir("long_case") / "run.h5";
  { Hdf5Output out(file, text, {}); }
  EXPECT_EQ(string_attribute(H5File(file), "/", "case_toml"), text);
}

// ---------------------------------------------------------------------------------------------
// Errors name the file and what failed.

TEST(Hdf5Output, UnwritableLocationThrowsNamingTheFile) {
  const fs::path dir = fresh_dir("unwritable");
  const fs::path missing = dir / "no_such_dir" / "run.h5";
  EXPECT_THAT(error_of([&] { Hdf5Output out(missing, kCaseToml, {}); }),
              HasSubstr(missing.string()));
  std::ofstream(dir / "plain_file") << "not a directory";
  const fs::path under_file = dir / "plain_file" / "run.h5";
  EXPECT_THAT(error_of([&] { Hdf5Output out(under_file, kCaseToml, {}); }),
              HasSubstr(under_file.string()));
}

TEST(Hdf5Output, MisuseThrowsNamingFileAndDataset) {
  const fs::path file = fresh_dir("misuse") / "run.h5";
  const GasCase gc;
  Hdf5Output out(file, kCaseToml, {"top"});
  out.write_gas(1, 0.0, gc.g, gc.f, gc.pressure);
  EXPECT_THAT(error_of([&] { out.write_gas(1, 0.0, gc.g, gc.f, gc.pressure); }),
              AllOf(HasSubstr(file.string()), HasSubstr("/gas/00001")));
  gas::Grid other = gc.g;
  other.size[0] = 0.5;
  EXPECT_THAT(error_of([&] { out.write_gas(2, 0.0, other, gc.f, gc.pressure); }),
              AllOf(HasSubstr(file.string()), HasSubstr("/gas/grid")));
  const gas::Field short_pressure(10, 0.0);
  EXPECT_THAT(error_of([&] { out.write_gas(3, 0.0, gc.g, gc.f, short_pressure); }),
              AllOf(HasSubstr("/gas/00003"), HasSubstr("pressure")));
  EXPECT_THAT(error_of([&] {
                out.append_series({.n_out = {1, 2}});
              }),
              AllOf(HasSubstr(file.string()), HasSubstr("/series")));
  EXPECT_THAT(error_of([&] {
                Hdf5Output bad(file.string() + "2", "", {"a", "a"});
              }),
              HasSubstr("'a'"));
}

// ---------------------------------------------------------------------------------------------
// A small strict XML parser (elements, attributes, text, comments, the prolog, the five
// predefined entities), enough to say that the .xmf is well-formed and to walk it.

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::vector<XmlElement> children;
};

class XmlParser {
 public:
  explicit XmlParser(std::string_view s) : m_s(s) {}

  XmlElement document() {
    skip_misc();
    XmlElement root = element();
    skip_misc();
    if (m_pos != m_s.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("XML error at offset " + std::to_string(m_pos) + ": " + why);
  }
  bool starts(std::string_view t) const { return m_s.substr(m_pos, t.size()) == t; }
  void expect(std::string_view t) {
    if (!starts(t)) fail("expected '" + std::string(t) + "'");
    m_pos += t.size();
  }
  void skip_space() {
    while (m_pos < m_s.size() && std::isspace(static_cast<unsigned char>(m_s[m_pos]))) ++m_pos;
  }
  void skip_until(std::string_view end) {
    const std::size_t at = m_s.find(end, m_pos);
    if (at == std::string_view::npos) fail("unterminated, expected '" + std::string(end) + "'");
    m_pos = at + end.size();
  }
  // Whitespace, comments and processing instructions (the <?xml ?> prolog) between elements.
  void skip_misc() {
    for (;;) {
      skip_space();
      if (starts("<!--"))
        skip_until("-->");
      else if (starts("<?"))
        skip_until("?>");
      else
        return;
    }
  }
  std::string name() {
    const std::size_t begin = m_pos;
    while (m_pos < m_s.size() && (std::isalnum(static_cast<unsigned char>(m_s[m_pos])) ||
                                  std::strchr("_:-.", m_s[m_pos])))
      ++m_pos;
    if (m_pos == begin) fail("expected a name");
    return std::string(m_s.substr(begin, m_pos - begin));
  }
  std::string decode(std::string_view raw) {
    std::string out;
    for (std::size_t n = 0; n < raw.size(); ++n) {
      if (raw[n] == '<') fail("'<' in text or attribute");
      if (raw[n] != '&') {
        out += raw[n];
        continue;
      }
      const std::size_t semi = raw.find(';', n);
      if (semi == std::string_view::npos) fail("unterminated entity");
      static const std::map<std::string_view, char> entities{
          {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
      const auto e = entities.find(raw.substr(n + 1, semi - n - 1));
      if (e == entities.end()) fail("unknown entity");
      out += e->second;
      n = semi;
    }
    return out;
  }
  XmlElement element() {
    expect("<");
    XmlElement e;
    e.name = name();
    for (;;) {
      const std::size_t before = m_pos;
      skip_space();
      if (starts("/>")) {
        m_pos += 2;
        return e;
      }
      if (starts(">")) {
        ++m_pos;
        break;
      }
      if (m_pos == before) fail("expected space before an attribute");
      const std::string key = name();
      skip_space();
      expect("=");
      skip_space();
      if (m_pos >= m_s.size() || (m_s[m_pos] != '"' && m_s[m_pos] != '\'')) fail("unquoted value");
      const char quote = m_s[m_pos++];
      const std::size_t end = m_s.find(quote, m_pos);
      if (end == std::string_view::npos) fail("unterminated attribute value");
      if (!e.attributes.emplace(key, decode(m_s.substr(m_pos, end - m_pos))).second)
        fail("duplicate attribute " + key);
      m_pos = end + 1;
    }
    for (;;) {  // content up to the matching end tag
      if (m_pos >= m_s.size()) fail("element <" + e.name + "> is not closed");
      if (starts("</")) {
        m_pos += 2;
        if (name() != e.name) fail("end tag does not match <" + e.name + ">");
        skip_space();
        expect(">");
        return e;
      }
      if (starts("<!--")) {
        skip_until("-->");
      } else if (starts("<")) {
        e.children.push_back(element());
      } else {
        const std::size_t end = std::min(m_s.find('<', m_pos), m_s.size());
        e.text += decode(m_s.substr(m_pos, end - m_pos));
        m_pos = end;
      }
    }
  }

  std::string_view m_s;
  std::size_t m_pos = 0;
};

XmlElement parse_xml(const std::string& text) {
  return XmlParser(text).document();
}

TEST(Xdmf, ChecksParserRejectsMalformedXml) {
  EXPECT_EQ(parse_xml("<?xml version=\"1.0\"?>\n<a x='1'><b y=\"&lt;\"/> t &amp; </a>\n")
                .children.at(0)
                .attributes.at("y"),
            "<");
  for (const char* bad : {"<a><b></a>", "<a>", "<a></a><b/>", "<a x=1/>", "<a x=\"1\" x=\"2\"/>",
                          "<a>&nope;</a>", "<a x=\"1\"y=\"2\"/>", "<a><!-- open </a>", ""})
    EXPECT_THROW(parse_xml(bad), std::runtime_error) << bad;
}

void collect(const XmlElement& e, const std::string& name, std::vector<const XmlElement*>& out) {
  if (e.name == name) out.push_back(&e);
  for (const auto& c : e.children) collect(c, name, out);
}

std::vector<hsize_t> numbers(const std::string& s) {
  std::vector<hsize_t> out;
  std::istringstream in(s);
  for (hsize_t v; in >> v;) out.push_back(v);
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \n\t"), e = s.find_last_not_of(" \n\t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The temporal collection `name` of the parsed .xmf (null if absent).
const XmlElement* collection(const XmlElement& xdmf, const std::string& name) {
  std::vector<const XmlElement*> grids;
  collect(xdmf, "Grid", grids);
  for (const auto* g : grids)
    if (g->attributes.count("Name") && g->attributes.at("Name") == name &&
        g->attributes.at("CollectionType") == "Temporal")
      return g;
  return nullptr;
}

TEST(Xdmf, IndexIsWellFormedAndNamesExistingDatasetsWithTheirShapes) {
  const fs::path dir = fresh_dir("xdmf");
  const fs::path file = dir / "run.h5";
  const GasCase a, b(1.0);
  const ParticleStore p = scrambled_particles();
  {
    Hdf5Output out(file, kCaseToml, {"top"});
    EXPECT_EQ(out.xdmf_path(), dir / "run.xmf");
    ASSERT_NO_THROW(parse_xml(read_text(dir / "run.xmf")));  // empty index from the start
    out.write_gas(0, 0.0, a.g, a.f, a.pressure);
    out.write_particles(0, 0.0, p);
    // Rewritten after each published snapshot: nothing before the flush, one of each after.
    EXPECT_EQ(collection(parse_xml(read_text(dir / "run.xmf")), "gas"), nullptr);
    out.flush();
    const XmlElement first = parse_xml(read_text(dir / "run.xmf"));
    ASSERT_NE(collection(first, "gas"), nullptr);
    EXPECT_EQ(collection(first, "gas")->children.size(), 1u);
    ASSERT_NE(collection(first, "particles"), nullptr);
    EXPECT_EQ(collection(first, "particles")->children.size(), 1u);
    out.write_gas(1, 0.5, b.g, b.f, b.pressure);
    out.write_particles(1, 0.5, p, {.stride = 4, .region = std::nullopt});
    out.flush();
  }
  EXPECT_FALSE(fs::exists(dir / "run.xmf.tmp"));
  const XmlElement xdmf = parse_xml(read_text(dir / "run.xmf"));
  EXPECT_EQ(xdmf.name, "Xdmf");

  const XmlElement* gas = collection(xdmf, "gas");
  const XmlElement* particles = collection(xdmf, "particles");
  ASSERT_NE(gas, nullptr);
  ASSERT_NE(particles, nullptr);
  ASSERT_EQ(gas->children.size(), 2u);
  ASSERT_EQ(particles->children.size(), 2u);
  const double times[] = {0.0, 0.5};
  for (int s = 0; s < 2; ++s) {
    for (const XmlElement* c : {gas, particles}) {
      std::vector<const XmlElement*> time;
      collect(c->children[s], "Time", time);
      ASSERT_EQ(time.size(), 1u);
      EXPECT_EQ(std::stod(time[0]->attributes.at("Value")), times[s]);
    }
    std::vector<const XmlElement*> topo;
    collect(gas->children[s], "Topology", topo);
    ASSERT_EQ(topo.size(), 1u);
    EXPECT_EQ(topo[0]->attributes.at("TopologyType"), "3DCoRectMesh");
    EXPECT_EQ(numbers(topo[0]->attributes.at("Dimensions")), (std::vector<hsize_t>{3, 4, 5}));
    std::vector<const XmlElement*> attrs;
    collect(gas->children[s], "Attribute", attrs);
    EXPECT_EQ(attrs.size(), 6u);  // velocity, pressure, k, epsilon, void and solid fraction
    for (const auto* at : attrs) EXPECT_EQ(at->attributes.at("Center"), "Cell");
  }
  std::vector<const XmlElement*> ptopo;
  collect(particles->children[1], "Topology", ptopo);
  ASSERT_EQ(ptopo.size(), 1u);
  EXPECT_EQ(ptopo[0]->attributes.at("NumberOfElements"), "3");  // ids 0, 4, 8

  // Every HDF5 reference: the file beside the .xmf, an existing dataset, the stated shape,
  // and the stated number type and precision.
  std::vector<const XmlElement*> items;
  collect(xdmf, "DataItem", items);
  const H5File f(file);
  int hdf_items = 0;
  for (const auto* item : items) {
    if (item->attributes.at("Format") != "HDF") continue;
    ++hdf_items;
    const std::string ref = trim(item->text);
    const std::size_t colon = ref.find(':');
    ASSERT_NE(colon, std::string::npos) << ref;
    EXPECT_EQ(ref.substr(0, colon), "run.h5");
    const std::string path = ref.substr(colon + 1);
    ASSERT_TRUE(exists(f, path)) << ref;
    const hid_t set = H5Dopen2(f.id, path.c_str(), H5P_DEFAULT);
    ASSERT_GE(set, 0) << ref;
    const hid_t space = H5Dget_space(set), type = H5Dget_type(set);
    std::vector<hsize_t> dims(H5Sget_simple_extent_ndims(space));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    EXPECT_EQ(numbers(item->attributes.at("Dimensions")), dims) << ref;
    const std::string kind = item->attributes.at("NumberType");
    if (kind == "Float") {
      EXPECT_EQ(H5Tget_class(type), H5T_FLOAT) << ref;
    } else {
      EXPECT_EQ(kind, "UInt") << ref;
      EXPECT_EQ(H5Tget_class(type), H5T_INTEGER) << ref;
      EXPECT_EQ(H5Tget_sign(type), H5T_SGN_NONE) << ref;
    }
    EXPECT_EQ(std::to_string(H5Tget_size(type)), item->attributes.at("Precision")) << ref;
    H5Tclose(type);
    H5Sclose(space);
    H5Dclose(set);
  }
  EXPECT_EQ(hdf_items, 2 * 6 + 2 * 5);  // per gas grid 6 attributes; per particle grid 5 items
}

}  // namespace
}  // namespace pollen::output
