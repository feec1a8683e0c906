#pragma once
// The XDMF (version 3) index of an HDF5 output file: a small XML file that tells ParaView or
// VisIt how to read the HDF5 datasets as meshes and fields. It holds no data itself, only
// the list of snapshots written so far and, per dataset, its HDF5 path, type and shape.
//
// The writer needs no HDF5: Hdf5Output (hdf5_output.hpp) keeps an XdmfIndex up to date and
// calls write_xdmf after every snapshot, once the data are on disk. The whole file is
// rewritten each time, to a temporary file that is then renamed, so a reader (or a crash)
// never meets half an index.
#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace pollen::output {

/// One snapshot: its group in the HDF5 file (e.g. "/gas/00003") and its time [s].
struct XdmfSnapshot {
  std::string group;
  double time = 0.0;
  std::size_t particles = 0;  // particle snapshots only: rows of its datasets
};

/// Everything the .xmf needs to know about the HDF5 file.
struct XdmfIndex {
  std::string h5_name;  // the HDF5 file's name, relative to the .xmf (they sit side by side)
  // The gas grid (valid once a gas snapshot exists): cells, spacing [m], origin [m], x y z.
  std::array<int, 3> cells{0, 0, 0};
  std::array<double, 3> spacing{0.0, 0.0, 0.0};
  std::array<double, 3> origin{0.0, 0.0, 0.0};
  // A graded grid: the HDF5 group holding its node (face) coordinates, datasets x, y, z of
  // nx + 1, ny + 1, nz + 1 values, for a 3DRectMesh; empty for a uniform grid (3DCoRectMesh
  // from origin and spacing).
  std::string node_group;
  std::vector<XdmfSnapshot> gas;
  std::vector<XdmfSnapshot> particles;
};

/// The .xmf text for `index`: a temporal collection of the gas grids (3DCoRectMesh over the
/// cell nodes, or 3DRectMesh with VXVYVZ geometry on a graded grid; cell-centred attributes)
/// and one of the particle snapshots (Polyvertex).
std::string xdmf_text(const XdmfIndex& index);

/// Writes xdmf_text(index) to `path` through `path`.tmp and a rename.
void write_xdmf(const std::filesystem::path& path, const XdmfIndex& index);

}  // namespace pollen::output
