// The .xmf text. Conventions a reader of the output must know (also in docs/output.md):
//   - XDMF orders array dimensions slowest first, as HDF5 does: a gas field is "nz ny nx";
//   - 3DCoRectMesh counts nodes, so its Dimensions are those of the cell corners
//     (nz + 1, ny + 1, nx + 1), and the cell-centred fields attach with Center="Cell";
//   - ORIGIN_DXDYDZ lists origin and spacing in the same slowest-first order, z y x;
//   - a graded grid is a 3DRectMesh (same node Dimensions, z y x) whose VXVYVZ geometry lists
//     its three node-coordinate arrays in the opposite order, x then y then z.
#include "src/output/xdmf.hpp"

#include <fmt/format.h>

#include "src/util/write_text.hpp"

namespace pollen::output {

namespace {

// "/gas/00003" -> "00003": the grid's name in the reader's pipeline browser.
std::string leaf(const std::string& group) {
  return group.substr(group.rfind('/') + 1);
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// One HDF5-backed DataItem: `dims` slowest first, `type` and `precision` as XDMF spells them.
void hdf_item(std::string& out, const std::string& indent, const std::string& dims,
              const char* type, int precision, const std::string& h5_path) {
  out += fmt::format(
      "{}<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" "
      "Format=\"HDF\">{}</DataItem>\n",
      indent, dims, type, precision, xml_escape(h5_path));
}

void attribute(std::string& out, const std::string& name, const char* kind, const char* center,
               const std::string& dims, const char* type, int precision,
               const std::string& h5_path) {
  out += fmt::format("        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n", name,
                     kind, center);
  hdf_item(out, "          ", dims, type, precision, h5_path);
  out += "        </Attribute>\n";
}

// Topology and geometry of a uniform grid: nodes i h from the origin.
void co_rect_mesh(std::string& out, const XdmfIndex& idx) {
  const auto& n = idx.cells;
  out += fmt::format("        <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"{} {} {}\"/>\n",
                     n[2] + 1, n[1] + 1, n[0] + 1);
  out += "        <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n";
  out += fmt::format(
      "          <DataItem Name=\"Origin\" Dimensions=\"3\" NumberType=\"Float\" "
      "Precision=\"8\" Format=\"XML\">{} {} {}</DataItem>\n",
      idx.origin[2], idx.origin[1], idx.origin[0]);
  out += fmt::format(
      "          <DataItem Name=\"Spacing\" Dimensions=\"3\" NumberType=\"Float\" "
      "Precision=\"8\" Format=\"XML\">{} {} {}</DataItem>\n",
      idx.spacing[2], idx.spacing[1], idx.spacing[0]);
  out += "        </Geometry>\n";
}

// Topology and geometry of a graded grid: each axis its own node coordinates, read from the
// HDF5 file (one copy for all snapshots, where inline text would repeat them in each).
void rect_mesh(std::string& out, const XdmfIndex& idx) {
  const auto& n = idx.cells;
  out += fmt::format("        <Topology TopologyType=\"3DRectMesh\" Dimensions=\"{} {} {}\"/>\n",
                     n[2] + 1, n[1] + 1, n[0] + 1);
  out += "        <Geometry GeometryType=\"VXVYVZ\">\n";
  const std::string h5 = idx.h5_name + ":" + idx.node_group + "/";
  const char* names[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    hdf_item(out, "          ", fmt::format("{}", n[a] + 1), "Float", 8, h5 + names[a]);
  out += "        </Geometry>\n";
}

void gas_grid(std::string& out, const XdmfIndex& idx, const XdmfSnapshot& s) {
  const auto& n = idx.cells;
  const std::string cells = fmt::format("{} {} {}", n[2], n[1], n[0]);
  const std::string h5 = idx.h5_name + ":" + s.group + "/";
  out +=
      fmt::format("      <Grid Name=\"gas_{}\" GridType=\"Uniform\">\n", xml_escape(leaf(s.group)));
  out += fmt::format("        <Time Value=\"{}\"/>\n", s.time);
  if (idx.node_group.empty())
    co_rect_mesh(out, idx);
  else
    rect_mesh(out, idx);
  attribute(out, "velocity", "Vector", "Cell", cells + " 3", "Float", 8, h5 + "velocity");
  for (const char* f : {"pressure", "k", "epsilon", "void_fraction", "solid_fraction"})
    attribute(out, f, "Scalar", "Cell", cells, "Float", 8, h5 + f);
  out += "      </Grid>\n";
}

void particle_grid(std::string& out, const XdmfIndex& idx, const XdmfSnapshot& s) {
  const std::string n = fmt::format("{}", s.particles);
  const std::string h5 = idx.h5_name + ":" + s.group + "/";
  out += fmt::format("      <Grid Name=\"particles_{}\" GridType=\"Uniform\">\n",
                     xml_escape(leaf(s.group)));
  out += fmt::format("        <Time Value=\"{}\"/>\n", s.time);
  out += fmt::format(
      "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
      "NodesPerElement=\"1\"/>\n",
      n);
  out += "        <Geometry GeometryType=\"XYZ\">\n";
  hdf_item(out, "          ", n + " 3", "Float", 8, h5 + "position");
  out += "        </Geometry>\n";
  attribute(out, "velocity", "Vector", "Node", n + " 3", "Float", 8, h5 + "velocity");
  attribute(out, "angular_velocity", "Vector", "Node", n + " 3", "Float", 8,
            h5 + "angular_velocity");
  attribute(out, "diameter", "Scalar", "Node", n, "Float", 4, h5 + "diameter");
  attribute(out, "id", "Scalar", "Node", n, "UInt", 4, h5 + "id");
  out += "      </Grid>\n";
}

}  // namespace

std::string xdmf_text(const XdmfIndex& index) {
  std::string out;
  out += "<?xml version=\"1.0\" ?>\n";
  out += "<Xdmf Version=\"3.0\">\n";
  out += "  <Domain>\n";
  // Empty collections are left out: readers reject a temporal collection with no member.
  if (!index.gas.empty()) {
    out += "    <Grid Name=\"gas\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& s : index.gas) gas_grid(out, index, s);
    out += "    </Grid>\n";
  }
  if (!index.particles.empty()) {
    out += "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& s : index.particles) particle_grid(out, index, s);
    out += "    </Grid>\n";
  }
  out += "  </Domain>\n";
  out += "</Xdmf>\n";
  return out;
}

void write_xdmf(const std::filesystem::path& path, const XdmfIndex& index) {
  write_text(path, xdmf_text(index));
}

}  // namespace pollen::output
