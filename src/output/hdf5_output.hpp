#pragma once
// The run's output: HDF5 with an XDMF index `<run>.xmf` beside it so that ParaView can open
// it. The layout (groups, datasets, shapes, units) is documented in docs/output.md; a reader
// should need nothing else.
//
// Nothing written is lost on a crash (docs/output.md, "How the file survives a crash"): each
// snapshot goes into a file of its own, `<run>_NNNNN.h5`, written as `.tmp` and renamed once
// closed, and `<run>.h5` itself is a small file rewritten whole (again `.tmp` and a rename) at
// every flush(): the root attributes, the time series, and an external link per snapshot
// group (/gas/00003 -> run_00003.h5:/gas/00003), which HDF5 readers (h5py, h5dump, ParaView)
// follow by themselves. So a kill at any moment leaves every published file whole (HDF5 1.10
// cannot promise that of a file killed while its metadata is written), and a reader holding
// the file open never blocks or sees a half-written one: each file is complete before its name
// appears, and nothing is rewritten in place.
//
// This class owns the XDMF index: after every published snapshot it rewrites the .xmf
// (xdmf.hpp), so the index only ever names data that are on disk.
//
// HDF5 types stay in the .cpp: callers (and pollen_core's users) need no HDF5 headers.
// A failed write throws OutputError naming the file, the group or dataset and the reason;
// misuse (an index written twice, a grid or field of the wrong size) std::runtime_error.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "src/gas/fields.hpp"
#include "src/gas/grid.hpp"
#include "src/output/particle_selection.hpp"
#include "src/particles/particle_store.hpp"

namespace pollen::output {

/// Bumped whenever the layout changes in a way a reader would notice.
inline constexpr int kFormatVersion = 2;  // 2: snapshots in files of their own, linked

/// One row of the time series (one value per column of /series).
struct SeriesRow {
  double t = 0.0;                    // [s]
  double r_out = 0.0;                // fraction of the particles that left [%]
  std::vector<std::uint64_t> n_out;  // particles out per outlet, in the constructor's order
  std::uint64_t n_inside = 0;        // particles still in the box
  double kinetic_energy = 0.0;       // of the particles [J]
  double max_overlap_over_d = 0.0;   // largest contact overlap / diameter [1]
  std::uint64_t contacts = 0;        // particle-particle contacts
};

/// Where a continued run's output starts from (`pollen run --restart`): the file of the run
/// being continued and how much of it its checkpoint had seen.
struct Hdf5Resume {
  std::filesystem::path from;     // that run's run.h5 (may be the path written)
  int snapshots = 0;              // snapshots 0 .. snapshots - 1 are kept
  std::uint64_t series_rows = 0;  // the first series_rows rows of /series are kept
};

class Hdf5Output {
 public:
  /// Creates (truncating) `path` and its index path.replace_extension(".xmf"), and removes
  /// snapshot files of an earlier run there. `case_toml` is stored as the root attribute
  /// `case_toml` (use CaseFile::resolved_toml()); `outlet_names` name the series columns
  /// N_out_<name> (non-empty, unique, no '/').
  Hdf5Output(const std::filesystem::path& path, const std::string& case_toml,
             const std::vector<std::string>& outlet_names);
  /// The same, holding from the start what `resume` keeps of an earlier file: its series rows
  /// and its snapshot files (copied when `resume.from` lies in another folder; later ones
  /// removed). Throws std::runtime_error naming the file if that file holds less.
  Hdf5Output(const std::filesystem::path& path, const std::string& case_toml,
             const std::vector<std::string>& outlet_names, const Hdf5Resume& resume);
  /// Closes everything; never throws. A snapshot not yet published by flush() is discarded.
  ~Hdf5Output();
  Hdf5Output(Hdf5Output&&) noexcept;
  Hdf5Output& operator=(Hdf5Output&&) noexcept;
  Hdf5Output(const Hdf5Output&) = delete;
  Hdf5Output& operator=(const Hdf5Output&) = delete;

  /// Writes /gas/NNNNN (index zero-padded to 5 digits) with attribute `time` [s]: the interior
  /// cells' velocity (faces averaged to centres), `pressure` (pass the real pressure,
  /// GasSolver::static_pressure()), k, epsilon, void and solid fraction, and /gas/grid (a
  /// graded grid's with its node coordinates x, y, z; the first snapshot's is linked; later
  /// grids must match it, coordinates included). Into snapshot `index`'s file:
  /// a call with another index than the open snapshot's publishes that one first.
  void write_gas(int index, double t, const gas::Grid& grid, const gas::GasFields& fields,
                 const gas::Field& pressure);

  /// Writes /particles/NNNNN with attribute `time` [s]: the selected particles in id order.
  void write_particles(int index, double t, const ParticleStore& particles,
                       const ParticleSelection& selection = {});

  /// Writes the dataset `group`/`name` of doubles, shape `dims` (C order, last index fastest),
  /// with attribute `units`; `group` (an absolute path such as "/planes/00003/xz") and any
  /// missing parents are created, every new group below the top level with attribute `time`
  /// [s]. For the derived outputs (planes, synthetic measurements) whose layout docs/output.md
  /// lists; `group` must be /<kind>/NNNNN[/...], and goes into snapshot NNNNN's file.
  void write_array(const std::string& group, const std::string& name,
                   const std::vector<std::size_t>& dims, const std::vector<double>& data,
                   const std::string& units, double time);

  /// Writes an attribute of the root group "/" (a file's own description, such as the failure
  /// failed_state.h5 records: failed_state.hpp).
  void write_root_attribute(const std::string& name, const std::string& value);
  void write_root_attribute(const std::string& name, double value);
  void write_root_attribute(const std::string& name, std::uint64_t value);

  /// Appends one row to every /series dataset (n_out must have one entry per outlet); on
  /// disk with the next flush().
  void append_series(const SeriesRow& row);

  /// Publishes everything written so far: closes, syncs and renames the open snapshot's file,
  /// then rewrites the run file (series and links) and, after a new snapshot, the index.
  void flush();

  const std::filesystem::path& path() const;
  const std::filesystem::path& xdmf_path() const;
  /// The file of snapshot `index`: <run>_NNNNN.h5 beside the run file.
  std::filesystem::path snapshot_path(int index) const;
  /// Rows of /series appended so far.
  std::uint64_t series_rows() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace pollen::output
