// Hdf5Output on the HDF5 C API (1.10) through hdf5_objects.hpp: the snapshot being written
// in its own file, the run file rewritten from what is kept in memory (the series, the links
// to the published snapshots), each published by a rename once closed and synced.
#include "src/output/hdf5_output.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <set>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "src/output/hdf5_objects.hpp"
#include "src/output/xdmf.hpp"
#include "src/util/output_file.hpp"

namespace pollen::output {

namespace {

// One column of /series, kept whole in memory: the run file is rewritten at every flush.
struct SeriesColumn {
  std::string name;
  const char* units;
  bool count;                  // uint64 values, else doubles
  std::vector<double> values;  // doubles
  std::vector<std::uint64_t> counts;
};

// An external link of the run file: /gas/00003 -> run_00003.h5:/gas/00003.
struct Link {
  std::string path;  // in the run file, and the linked object's in `file`
  std::string file;  // the snapshot file's name, beside the run file
};

// A snapshot index as written: five digits or more (zero-padded).
bool is_index(const std::string& s) {
  return s.size() >= 5 && std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(c); });
}

// "/planes/00003/xz" -> 3; -1 unless the second component is a snapshot index.
int snapshot_of(const std::string& group) {
  if (group.empty() || group[0] != '/') return -1;
  const auto a = group.find('/', 1);
  if (a == std::string::npos) return -1;
  const std::string index = group.substr(a + 1, group.find('/', a + 1) - a - 1);
  return is_index(index) ? std::stoi(index) : -1;
}

// The index of "<stem>_NNNNN.h5" or "<stem>_NNNNN.h5.tmp", else -1.
int snapshot_file_index(const std::string& name, const std::string& stem) {
  const std::string head = stem + "_";
  if (!name.starts_with(head)) return -1;
  std::string index = name.substr(head.size());
  for (const char* tail : {".h5.tmp", ".h5"})
    if (index.ends_with(tail)) {
      index.resize(index.size() - std::strlen(tail));
      return is_index(index) ? std::stoi(index) : -1;
    }
  return -1;
}

constexpr const char* kGrid = "/gas/grid";
// The datasets of a graded grid's node (face) coordinates in kGrid, per axis.
constexpr const char* kNodeNames[3] = {"x", "y", "z"};

// Per axis the face coordinates 0 .. size of a graded grid (a uniform axis of it too: the
// XDMF RectMesh needs all three); none for a uniform grid, whose spacing says it all.
std::array<std::vector<double>, 3> node_coordinates(const gas::Grid& g) {
  std::array<std::vector<double>, 3> nodes;
  if (g.uniform()) return nodes;
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i <= g.cells[a]; ++i) nodes[a].push_back(g.face(a, i));
  return nodes;
}

}  // namespace

struct Hdf5Output::Impl {
  std::filesystem::path path, xmf;
  std::string case_toml;
  std::vector<std::string> outlets;
  std::vector<SeriesColumn> series;
  std::uint64_t rows = 0;
  std::vector<Link> links;
  // Root attributes beyond the case and format (write_root_attribute), in the order given.
  std::vector<std::pair<std::string, std::string>> text_attributes;
  std::vector<std::pair<std::string, double>> double_attributes;
  std::vector<std::pair<std::string, std::uint64_t>> count_attributes;
  std::set<int> published;
  bool dirty = true;          // the run file on disk lags what is held here
  bool index_changed = true;  // so does the .xmf
  // The first grid written or linked (later ones must match it).
  bool has_grid = false;
  std::array<int, 3> grid_cells{};
  std::array<double, 3> grid_spacing{};
  std::array<std::vector<double>, 3> grid_nodes;  // node_coordinates(); empty: uniform
  XdmfIndex index;
  // The snapshot being written (-1: none), its file open as <file>.tmp.
  int open = -1;
  Handle snapshot;
  // Gather buffers, reused between snapshots: fresh 1e6-particle buffers cost page faults
  // comparable to the writes themselves.
  std::vector<double> buffer;
  std::vector<std::uint32_t> ids;
  std::vector<float> diameter;
  SelectionScratch selection;

  std::filesystem::path folder() const {
    return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  }
  std::filesystem::path snapshot_path(int i) const {
    return folder() / fmt::format("{}_{:05d}.h5", path.stem().string(), i);
  }
  Hdf5Place place(const std::filesystem::path& file, bool reading = false) const {
    return {fmt::format("HDF5 output {} ({}): ", path.string(), file.filename().string()), reading};
  }
  [[noreturn]] void fail_plain(const std::string& what) const {
    throw std::runtime_error(fmt::format("HDF5 output {}: {}", path.string(), what));
  }

  void start(const std::filesystem::path& p, const std::string& toml,
             const std::vector<std::string>& outlet_names) {
    path = p;
    xmf = std::filesystem::path(p).replace_extension(".xmf");
    index.h5_name = p.filename().string();
    case_toml = toml;
    for (const auto& name : outlet_names) {
      if (name.empty() || name.find('/') != std::string::npos)
        fail_plain(fmt::format("outlet name '{}' is empty or holds '/'", name));
      for (const auto& other : outlets)
        if (other == name) fail_plain(fmt::format("outlet name '{}' given twice", name));
      outlets.push_back(name);
    }
    series.push_back({"t", "s", false, {}, {}});
    series.push_back({"R_out", "%", false, {}, {}});
    for (const auto& name : outlets) series.push_back({"N_out_" + name, "1", true, {}, {}});
    series.push_back({"N_inside", "1", true, {}, {}});
    series.push_back({"kinetic_energy", "J", false, {}, {}});
    series.push_back({"max_overlap_over_d", "1", false, {}, {}});
    series.push_back({"contacts", "1", true, {}, {}});
  }

  // Snapshot files of this run's name with an index from `first` on, and unfinished ones.
  void remove_snapshot_files(int first) const {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(folder(), ec)) {
      const std::string name = entry.path().filename().string();
      const int i = snapshot_file_index(name, path.stem().string());
      if (i >= first || (i >= 0 && name.ends_with(".tmp"))) remove_quietly(entry.path());
    }
  }

  // Keeps the first `keep` rows of `from`'s series.
  void read_series(const std::filesystem::path& from, std::uint64_t keep) {
    const Hdf5Place at = place(from, true);
    Handle f = open_file_read_only(from, at);
    for (auto& c : series) {
      const std::string name = "/series/" + c.name;
      c.count ? read_dataset(f.get(), name, H5T_NATIVE_UINT64, c.counts, at)
              : read_dataset(f.get(), name, H5T_NATIVE_DOUBLE, c.values, at);
      const std::size_t held = c.count ? c.counts.size() : c.values.size();
      if (held < keep)
        throw std::runtime_error(fmt::format("{}{} holds {} rows, the checkpoint counts {}",
                                             at.prefix, name, held, keep));
      c.counts.resize(c.count ? keep : 0);
      c.values.resize(c.count ? 0 : keep);
    }
    rows = keep;
  }

  // Adds a published snapshot file: a link per group in it, its entries of the index. Read
  // back from the file, so that a fresh run and a continued one build the same run file.
  void add_snapshot_file(int i) {
    const auto file = snapshot_path(i);
    const Hdf5Place at = place(file, true);
    Handle f = open_file_read_only(file, at);
    const std::string name = file.filename().string();
    for (const auto& kind : link_names(f.get(), "/", at)) {
      for (const auto& member : link_names(f.get(), "/" + kind, at)) {
        const std::string obj = "/" + kind + "/" + member;
        if (obj == kGrid) {
          if (has_grid_link()) continue;  // the first snapshot's grid stands for all
          read_grid(f.get(), at);
        } else if (kind == "gas") {
          index.gas.push_back({obj, read_double_attribute(f.get(), obj, "time", at), 0});
        } else if (kind == "particles") {
          index.particles.push_back({obj, read_double_attribute(f.get(), obj, "time", at),
                                     dataset_size(f.get(), obj + "/id", at)});
        }
        links.push_back({obj, name});
      }
    }
    published.insert(i);
    dirty = index_changed = true;
  }
  bool has_grid_link() const {
    return std::any_of(links.begin(), links.end(), [](const Link& l) { return l.path == kGrid; });
  }
  void read_grid(hid_t f, const Hdf5Place& at) {
    std::vector<int> cells;
    std::vector<double> spacing, origin;
    read_dataset(f, std::string(kGrid) + "/cells", H5T_NATIVE_INT, cells, at);
    read_dataset(f, std::string(kGrid) + "/spacing", H5T_NATIVE_DOUBLE, spacing, at);
    read_dataset(f, std::string(kGrid) + "/origin", H5T_NATIVE_DOUBLE, origin, at);
    if (cells.size() != 3 || spacing.size() != 3 || origin.size() != 3)
      throw std::runtime_error(at.prefix + "/gas/grid is not three values per axis");
    for (int a = 0; a < 3; ++a) {
      index.cells[a] = cells[a];
      index.spacing[a] = spacing[a];
      index.origin[a] = origin[a];
    }
    const auto nodes = read_nodes(f, at);
    index.node_group = nodes[0].empty() ? "" : kGrid;
    if (!has_grid) {
      has_grid = true;
      grid_cells = index.cells;
      grid_spacing = index.spacing;
      grid_nodes = nodes;
    }
  }
  // The node coordinates of a graded grid; none from a uniform grid's file (and from files
  // written before graded grids, which were all uniform).
  std::array<std::vector<double>, 3> read_nodes(hid_t f, const Hdf5Place& at) const {
    std::array<std::vector<double>, 3> nodes;
    int present = 0;
    for (const char* name : kNodeNames)
      present += H5Lexists(f, (std::string(kGrid) + "/" + name).c_str(), H5P_DEFAULT) > 0;
    if (present == 0) return nodes;
    if (present != 3)
      throw std::runtime_error(at.prefix + "/gas/grid holds node coordinates for some axes only");
    for (int a = 0; a < 3; ++a) {
      const std::string path = std::string(kGrid) + "/" + kNodeNames[a];
      read_dataset(f, path, H5T_NATIVE_DOUBLE, nodes[a], at);
      if (nodes[a].size() != std::size_t(index.cells[a]) + 1)
        throw std::runtime_error(fmt::format("{}{} holds {} values, the grid has {} cells",
                                             at.prefix, path, nodes[a].size(), index.cells[a]));
    }
    return nodes;
  }

  // The file of snapshot `i`, open for writing (publishing the one open before).
  hid_t snapshot_file(int i) {
    if (open == i) return snapshot.get();
    if (i < 0) fail_plain(fmt::format("snapshot index {} is negative", i));
    if (open >= 0) publish_snapshot();
    if (published.count(i)) fail_plain(fmt::format("snapshot {:05d} is already written", i));
    const auto tmp = temporary_path(snapshot_path(i));
    try {
      snapshot = create_file(tmp, place(tmp));
    } catch (...) {
      remove_quietly(tmp);
      throw;
    }
    open = i;
    return snapshot.get();
  }

  // Runs body(file, place) on snapshot i's file; a failure discards the snapshot.
  template <class Body>
  void write_into(int i, const Body& body) {
    const hid_t file = snapshot_file(i);
    try {
      body(file, place(temporary_path(snapshot_path(i))));
    } catch (...) {
      discard_snapshot();
      throw;
    }
  }

  void discard_snapshot() noexcept {
    if (open < 0) return;
    snapshot = Handle();  // abandon_file
    remove_quietly(temporary_path(snapshot_path(std::exchange(open, -1))));
  }

  void publish_snapshot() {
    const auto file = snapshot_path(open), tmp = temporary_path(file);
    try {
      close_file(snapshot, place(tmp));
      sync_file(tmp);
      rename_over(tmp, file);
    } catch (...) {
      discard_snapshot();
      throw;
    }
    add_snapshot_file(std::exchange(open, -1));
  }

  // Creates the groups of `group` that the snapshot file lacks, each below the top level
  // with the attribute `time`.
  void make_groups(hid_t file, const std::string& group, double time, const Hdf5Place& at) {
    for (std::size_t end = 1; end <= group.size(); ++end) {
      if (end < group.size() && group[end] != '/') continue;
      const std::string level = group.substr(0, end);
      if (H5Lexists(file, level.c_str(), H5P_DEFAULT) > 0) continue;
      Handle created = create_group(file, level, at);
      if (level.find('/', 1) != std::string::npos)
        numeric_attribute(created.get(), "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &time, level,
                          at);
    }
  }

  void write_grid(hid_t file, const gas::Grid& g, const Hdf5Place& at) {
    make_groups(file, "/gas", 0.0, at);
    Handle grp = create_group(file, kGrid, at);
    const std::vector<hsize_t> three{3};
    const std::array<int, 3> cells = g.cells;
    // On a graded axis `spacing` is its largest cell (Grid::spacing); its geometry is in the
    // node coordinates written below.
    const std::array<double, 3> spacing{g.dx(), g.dy(), g.dz()}, origin{0.0, 0.0, 0.0};
    write_dataset(grp.get(), kGrid, "cells", H5T_STD_I32LE, H5T_NATIVE_INT, three, cells.data(),
                  "1", at);
    write_dataset(grp.get(), kGrid, "spacing", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, three,
                  spacing.data(), "m", at);
    write_dataset(grp.get(), kGrid, "origin", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, three,
                  origin.data(), "m", at);
    const auto nodes = node_coordinates(g);
    for (int a = 0; a < 3; ++a)
      if (!nodes[a].empty())
        write_dataset(grp.get(), kGrid, kNodeNames[a], H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                      {hsize_t(nodes[a].size())}, nodes[a].data(), "m", at);
  }

  // The run file, rewritten whole: root attributes, the links, the series.
  void write_run_file() {
    const auto tmp = temporary_path(path);
    const Hdf5Place at = place(tmp);
    try {
      Handle f = create_file(tmp, at);
      const hid_t root = f.get();
      string_attribute(root, "case_toml", case_toml, "/", at);
      const int version = kFormatVersion;
      numeric_attribute(root, "format_version", H5T_STD_I32LE, H5T_NATIVE_INT, &version, "/", at);
      for (const auto& [name, value] : text_attributes)
        string_attribute(root, name.c_str(), value, "/", at);
      for (const auto& [name, value] : double_attributes)
        numeric_attribute(root, name.c_str(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, "/", at);
      for (const auto& [name, value] : count_attributes)
        numeric_attribute(root, name.c_str(), H5T_STD_U64LE, H5T_NATIVE_UINT64, &value, "/", at);
      std::set<std::string> tops{"/gas", "/particles"};
      for (const auto& l : links) tops.insert(l.path.substr(0, l.path.find('/', 1)));
      for (const auto& top : tops) create_group(root, top, at);
      for (const auto& l : links)
        at.check(H5Lcreate_external(l.file.c_str(), l.path.c_str(), root, l.path.c_str(),
                                    H5P_DEFAULT, H5P_DEFAULT),
                 "cannot link " + l.path);
      {
        Handle grp = create_group(root, "/series", at);
        const std::vector<hsize_t> shape{rows};
        for (const auto& c : series)
          c.count ? write_dataset(grp.get(), "/series", c.name.c_str(), H5T_STD_U64LE,
                                  H5T_NATIVE_UINT64, shape, c.counts.data(), c.units, at)
                  : write_dataset(grp.get(), "/series", c.name.c_str(), H5T_IEEE_F64LE,
                                  H5T_NATIVE_DOUBLE, shape, c.values.data(), c.units, at);
      }
      close_file(f, at);
      sync_file(tmp);
      rename_over(tmp, path);
    } catch (...) {
      remove_quietly(tmp);
      throw;
    }
    dirty = false;
    // Data first, index second: the .xmf never names a dataset that is not on disk.
    if (index_changed) write_xdmf(xmf, index);
    index_changed = false;
  }
};

Hdf5Output::Hdf5Output(const std::filesystem::path& path, const std::string& case_toml,
                       const std::vector<std::string>& outlet_names)
    : m_impl(std::make_unique<Impl>()) {
  skip_library_exit_cleanup();
  QuietErrors quiet;
  Impl& m = *m_impl;
  m.start(path, case_toml, outlet_names);
  // An empty index and no snapshot files now, so that those of an earlier run in the same
  // place never outlive it.
  m.remove_snapshot_files(0);
  m.write_run_file();
}

Hdf5Output::Hdf5Output(const std::filesystem::path& path, const std::string& case_toml,
                       const std::vector<std::string>& outlet_names, const Hdf5Resume& resume)
    : m_impl(std::make_unique<Impl>()) {
  skip_library_exit_cleanup();
  QuietErrors quiet;
  Impl& m = *m_impl;
  m.start(path, case_toml, outlet_names);
  m.read_series(resume.from, resume.series_rows);
  // Snapshots the checkpoint had not seen are written again by the continued run.
  m.remove_snapshot_files(resume.snapshots);
  const auto from_folder =
      resume.from.has_parent_path() ? resume.from.parent_path() : std::filesystem::path(".");
  for (int i = 0; i < resume.snapshots; ++i) {
    const auto mine = m.snapshot_path(i);
    const auto theirs = from_folder / fmt::format("{}_{:05d}.h5", resume.from.stem().string(), i);
    std::error_code ec;
    if (!std::filesystem::exists(theirs))
      throw std::runtime_error(
          fmt::format("HDF5 output {}: no {}: the checkpoint counts {} snapshots", path.string(),
                      theirs.string(), resume.snapshots));
    if (!std::filesystem::equivalent(theirs, mine, ec)) copy_atomically(theirs, mine);
    m.add_snapshot_file(i);
  }
  m.write_run_file();
}

Hdf5Output::~Hdf5Output() {
  if (!m_impl) return;  // moved from
  QuietErrors quiet;
  m_impl->discard_snapshot();
  m_impl.reset();
}

Hdf5Output::Hdf5Output(Hdf5Output&&) noexcept = default;
Hdf5Output& Hdf5Output::operator=(Hdf5Output&&) noexcept = default;

void Hdf5Output::write_gas(int index, double t, const gas::Grid& g, const gas::GasFields& f,
                           const gas::Field& pressure) {
  QuietErrors quiet;
  Impl& m = *m_impl;
  if (index < 0) m.fail_plain(fmt::format("gas snapshot index {} is negative", index));
  const std::string name = fmt::format("/gas/{:05d}", index);
  const std::size_t padded = g.padded_size();
  const std::pair<const char*, const gas::Field*> inputs[] = {{"u", &f.u},
                                                              {"v", &f.v},
                                                              {"w", &f.w},
                                                              {"pressure", &pressure},
                                                              {"k", &f.k},
                                                              {"epsilon", &f.epsilon},
                                                              {"void_fraction", &f.void_fraction}};
  for (const auto& [field, values] : inputs)
    if (values->size() != padded)
      m.fail_plain(fmt::format("{}: field {} has {} values, the grid needs {}", name, field,
                               values->size(), padded));
  const std::array<double, 3> spacing{g.dx(), g.dy(), g.dz()};
  auto nodes = node_coordinates(g);
  if (!m.has_grid) {
    m.has_grid = true;
    m.grid_cells = g.cells;
    m.grid_spacing = spacing;
    m.grid_nodes = std::move(nodes);
  } else if (g.cells != m.grid_cells || spacing != m.grid_spacing || nodes != m.grid_nodes) {
    m.fail_plain(name + ": the grid differs from /gas/grid");
  }

  m.write_into(index, [&](hid_t file, const Hdf5Place& at) {
    if (H5Lexists(file, "/gas", H5P_DEFAULT) <= 0 || H5Lexists(file, kGrid, H5P_DEFAULT) <= 0)
      m.write_grid(file, g, at);
    Handle grp = create_group(file, name, at);
    numeric_attribute(grp.get(), "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &t, name, at);
    const int nx = g.nx(), ny = g.ny(), nz = g.nz();
    const std::size_t cells = g.interior_cells();
    const std::vector<hsize_t> shape{hsize_t(nz), hsize_t(ny), hsize_t(nx)};
    auto& buf = m.buffer;

    // Velocity: cell (i, j, k) lies between the faces i - 1 and i of u (likewise v, w).
    buf.resize(3 * cells);
    std::size_t n = 0;
    for (int k = 1; k <= nz; ++k)
      for (int j = 1; j <= ny; ++j)
        for (int i = 1; i <= nx; ++i, ++n) {
          const std::size_t c = g.index(i, j, k);
          buf[3 * n + 0] = 0.5 * (f.u[g.index(i - 1, j, k)] + f.u[c]);
          buf[3 * n + 1] = 0.5 * (f.v[g.index(i, j - 1, k)] + f.v[c]);
          buf[3 * n + 2] = 0.5 * (f.w[g.index(i, j, k - 1)] + f.w[c]);
        }
    write_dataset(grp.get(), name, "velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                  {shape[0], shape[1], shape[2], 3}, buf.data(), "m/s", at);

    // Cell-centred fields: the interior cells, ghosts dropped; `map` turns the stored value
    // into the one written (solid fraction = 1 - void fraction).
    const auto scalar = [&](const char* field, const gas::Field& values, const char* units,
                            auto map) {
      buf.resize(cells);
      std::size_t n = 0;
      for (int k = 1; k <= nz; ++k)
        for (int j = 1; j <= ny; ++j)
          for (int i = 1; i <= nx; ++i) buf[n++] = map(values[g.index(i, j, k)]);
      write_dataset(grp.get(), name, field, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, shape, buf.data(),
                    units, at);
    };
    const auto same = [](double x) { return x; };
    scalar("pressure", pressure, "Pa", same);
    scalar("k", f.k, "m^2/s^2", same);
    scalar("epsilon", f.epsilon, "m^2/s^3", same);
    scalar("void_fraction", f.void_fraction, "1", same);
    scalar("solid_fraction", f.void_fraction, "1", [](double eps_g) { return 1.0 - eps_g; });
  });
}

void Hdf5Output::write_particles(int index, double t, const ParticleStore& p,
                                 const ParticleSelection& selection) {
  QuietErrors quiet;
  Impl& m = *m_impl;
  if (index < 0) m.fail_plain(fmt::format("particle snapshot index {} is negative", index));
  const std::string name = fmt::format("/particles/{:05d}", index);
  const std::vector<std::uint32_t>& sel = select_particles(p, selection, m.selection);
  const hsize_t count = sel.size();

  m.write_into(index, [&](hid_t file, const Hdf5Place& at) {
    m.make_groups(file, "/particles", t, at);
    Handle grp = create_group(file, name, at);
    numeric_attribute(grp.get(), "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &t, name, at);
    // Provenance of the thinning, so a reader can scale counts back to the whole population.
    const std::uint64_t stride = std::max<std::size_t>(selection.stride, 1), total = p.size();
    numeric_attribute(grp.get(), "stride", H5T_STD_U64LE, H5T_NATIVE_UINT64, &stride, name, at);
    numeric_attribute(grp.get(), "particles_in_store", H5T_STD_U64LE, H5T_NATIVE_UINT64, &total,
                      name, at);
    if (selection.region) {  // [m], x y z
      numeric_attribute(grp.get(), "region_lo", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                        selection.region->lo.data(), name, at, 3);
      numeric_attribute(grp.get(), "region_hi", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                        selection.region->hi.data(), name, at, 3);
    }

    auto& ids = m.ids;
    ids.resize(sel.size());
    for (std::size_t n = 0; n < sel.size(); ++n) ids[n] = p.id[sel[n]];
    write_dataset(grp.get(), name, "id", H5T_STD_U32LE, H5T_NATIVE_UINT32, {count}, ids.data(), "1",
                  at);

    auto& buf = m.buffer;
    const auto vector = [&](const char* field, const Column<double>& a, const Column<double>& b,
                            const Column<double>& c, const char* units) {
      buf.resize(3 * sel.size());
      for (std::size_t n = 0; n < sel.size(); ++n) {
        buf[3 * n + 0] = a[sel[n]];
        buf[3 * n + 1] = b[sel[n]];
        buf[3 * n + 2] = c[sel[n]];
      }
      write_dataset(grp.get(), name, field, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {count, 3},
                    buf.data(), units, at);
    };
    vector("position", p.x, p.y, p.z, "m");
    vector("velocity", p.vx, p.vy, p.vz, "m/s");
    vector("angular_velocity", p.wx, p.wy, p.wz, "rad/s");

    // Float, as the store keeps the radius: 2 r is exact in float, so nothing is lost.
    auto& diameter = m.diameter;
    diameter.resize(sel.size());
    for (std::size_t n = 0; n < sel.size(); ++n) diameter[n] = 2.0f * p.radius[sel[n]];
    write_dataset(grp.get(), name, "diameter", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {count},
                  diameter.data(), "m", at);
  });
}

void Hdf5Output::write_array(const std::string& group, const std::string& name,
                             const std::vector<std::size_t>& dims, const std::vector<double>& data,
                             const std::string& units, double time) {
  QuietErrors quiet;
  Impl& m = *m_impl;
  std::size_t count = 1;
  for (auto d : dims) count *= d;
  const int index = snapshot_of(group);
  if (index < 0) m.fail_plain("group " + group + " must be /<kind>/NNNNN[/...]");
  if (count != data.size())
    m.fail_plain(
        fmt::format("{}/{}: {} values for a shape of {}", group, name, data.size(), count));
  m.write_into(index, [&](hid_t file, const Hdf5Place& at) {
    m.make_groups(file, group, time, at);
    Handle grp(at.check(H5Gopen2(file, group.c_str(), H5P_DEFAULT), "cannot open " + group),
               H5Gclose);
    const std::vector<hsize_t> shape(dims.begin(), dims.end());
    write_dataset(grp.get(), group, name.c_str(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, shape,
                  data.data(), units.c_str(), at);
  });
}

// Held and written with the run file at the next flush(), as everything in it is.
void Hdf5Output::write_root_attribute(const std::string& name, const std::string& value) {
  m_impl->text_attributes.emplace_back(name, value);
  m_impl->dirty = true;
}

void Hdf5Output::write_root_attribute(const std::string& name, double value) {
  m_impl->double_attributes.emplace_back(name, value);
  m_impl->dirty = true;
}

void Hdf5Output::write_root_attribute(const std::string& name, std::uint64_t value) {
  m_impl->count_attributes.emplace_back(name, value);
  m_impl->dirty = true;
}

void Hdf5Output::append_series(const SeriesRow& row) {
  Impl& m = *m_impl;
  if (row.n_out.size() != m.outlets.size())
    m.fail_plain(fmt::format("/series: row has {} outlet counts, the file has {} outlets",
                             row.n_out.size(), m.outlets.size()));
  // Columns in the order start() made them.
  std::size_t c = 0;
  m.series[c++].values.push_back(row.t);
  m.series[c++].values.push_back(row.r_out);
  for (const auto& n : row.n_out) m.series[c++].counts.push_back(n);
  m.series[c++].counts.push_back(row.n_inside);
  m.series[c++].values.push_back(row.kinetic_energy);
  m.series[c++].values.push_back(row.max_overlap_over_d);
  m.series[c++].counts.push_back(row.contacts);
  ++m.rows;
  m.dirty = true;
}

void Hdf5Output::flush() {
  QuietErrors quiet;
  Impl& m = *m_impl;
  if (m.open >= 0) m.publish_snapshot();
  if (m.dirty) m.write_run_file();
}

const std::filesystem::path& Hdf5Output::path() const {
  return m_impl->path;
}
const std::filesystem::path& Hdf5Output::xdmf_path() const {
  return m_impl->xmf;
}
std::filesystem::path Hdf5Output::snapshot_path(int index) const {
  return m_impl->snapshot_path(index);
}
std::uint64_t Hdf5Output::series_rows() const {
  return m_impl->rows;
}

}  // namespace pollen::output
