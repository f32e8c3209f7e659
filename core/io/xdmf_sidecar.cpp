// SPDX-License-Identifier: Apache-2.0
// XDMF 2 rather than 3: Debian's ParaView 5.11 Xdmf3 readers skip hyperslab
// data items, and a snapshot is one hyperslab of /snapshots/<field>.
#include "io/xdmf_sidecar.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include "common/atomic_file.hpp"
#include "io/hdf5_access.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;
using hdf5::Handle;

struct GridFacts {
  double origin[3] = {0, 0, 0};             // m
  double cell_size = 0;                     // m
  unsigned long long cells[3] = {0, 0, 0};  // nx, ny, nz
  std::vector<double> times;                // s, of the snapshots
  unsigned long long bars = 0;              // rows of /damage; 0 without damage
};

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

/// "a b c" of z, y, x extents: XDMF lists dimensions slowest first.
std::string zyx(const unsigned long long n[3], unsigned long long add) {
  return std::to_string(n[2] + add) + " " + std::to_string(n[1] + add) + " " +
         std::to_string(n[0] + add);
}

Result<GridFacts> read_facts(hid_t file) {
  GridFacts g;
  Result<Handle> lattice = hdf5::open_group(file, "lattice");
  if (!lattice.ok()) {
    return lattice.status();
  }
  Result<std::vector<double>> origin = hdf5::read_numbers_attribute(lattice->get(), "origin");
  Result<double> cell_size = hdf5::read_number_attribute(lattice->get(), "cell_size");
  Result<std::vector<double>> cells = hdf5::read_numbers_attribute(lattice->get(), "cells");
  if (!origin.ok() || !cell_size.ok() || !cells.ok() || origin->size() != 3 || cells->size() != 3) {
    return Status(StatusCode::kDataLoss, "/lattice lacks origin, cell_size or cells");
  }
  for (int a = 0; a < 3; ++a) {
    g.origin[a] = origin.value()[a];
    g.cells[a] = static_cast<unsigned long long>(cells.value()[a]);
  }
  g.cell_size = cell_size.value();
  Result<std::vector<double>> times = hdf5::read_doubles(file, "snapshots/time");
  if (!times.ok()) {
    return times.status();
  }
  g.times = std::move(times).value();
  if (hdf5::exists(file, "damage/midpoint")) {
    std::vector<hsize_t> dims;
    if (!hdf5::read_doubles(file, "damage/midpoint", &dims).ok() || dims.size() != 2) {
      return Status(StatusCode::kDataLoss, "/damage/midpoint is not (bars, 3)");
    }
    g.bars = dims[0];
  }
  return g;
}

std::string geometry(const GridFacts& g, double shift) {
  const double h = g.cell_size;
  return "      <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
         "        <DataItem Format=\"XML\" Dimensions=\"3\">" +
         number(g.origin[2] + shift) + " " + number(g.origin[1] + shift) + " " +
         number(g.origin[0] + shift) +
         "</DataItem>\n"
         "        <DataItem Format=\"XML\" Dimensions=\"3\">" +
         number(h) + " " + number(h) + " " + number(h) +
         "</DataItem>\n"
         "      </Geometry>\n";
}

std::string material(const GridFacts& g, const std::string& h5) {
  return "      <Attribute Name=\"material\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
         "        <DataItem Dimensions=\"" +
         zyx(g.cells, 0) + "\" NumberType=\"UInt\" Precision=\"2\" Format=\"HDF\">" + h5 +
         ":/lattice/cell_material</DataItem>\n"
         "      </Attribute>\n";
}

/// Snapshot `index` of /snapshots/<dataset> as a node vector.
std::string snapshot_field(const GridFacts& g, const std::string& h5, const char* name,
                           const std::string& dataset, bool corner, std::size_t index) {
  const std::string dims = zyx(g.cells, corner ? 1 : 0) + " 3";
  return "      <Attribute Name=\"" + std::string(name) +
         "\" AttributeType=\"Vector\" Center=\"Node\">\n"
         "        <DataItem ItemType=\"HyperSlab\" Dimensions=\"" +
         dims +
         "\" Type=\"HyperSlab\">\n"
         "          <DataItem Dimensions=\"3 5\" Format=\"XML\">" +
         std::to_string(index) + " 0 0 0 0  1 1 1 1 1  1 " + dims +
         "</DataItem>\n"
         "          <DataItem Dimensions=\"" +
         std::to_string(g.times.size()) + " " + dims +
         "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + h5 + ":/snapshots/" + dataset +
         "</DataItem>\n"
         "        </DataItem>\n"
         "      </Attribute>\n";
}

/// The damageable bars at the end of the run as points at their midpoints
/// (docs/results.md, /damage): ParaView shows them with Point Gaussian.
std::string damage_grid(const GridFacts& g, const std::string& h5) {
  const std::string n = std::to_string(g.bars);
  auto attribute = [&](const char* name, const char* type, int precision) {
    return "      <Attribute Name=\"" + std::string(name) +
           "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
           "        <DataItem Dimensions=\"" +
           n + "\" NumberType=\"" + type + "\" Precision=\"" + std::to_string(precision) +
           "\" Format=\"HDF\">" + h5 + ":/damage/" + name +
           "</DataItem>\n"
           "      </Attribute>\n";
  };
  return "    <Grid Name=\"bars\" GridType=\"Uniform\">\n"
         "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" +
         n +
         "\" NodesPerElement=\"1\"/>\n"
         "      <Geometry GeometryType=\"XYZ\">\n"
         "        <DataItem Dimensions=\"" +
         n + " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + h5 +
         ":/damage/midpoint</DataItem>\n"
         "      </Geometry>\n" +
         attribute("stiffness_ratio", "Float", 8) + attribute("broken", "UChar", 1) +
         attribute("family", "UChar", 1) + attribute("break_time", "Float", 8) + "    </Grid>\n";
}

std::string grid_open(const std::string& name, const GridFacts& g, bool corner) {
  return "    <Grid Name=\"" + name +
         "\" GridType=\"Uniform\">\n"
         "      <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" +
         zyx(g.cells, corner ? 1 : 0) + "\"/>\n" + geometry(g, corner ? 0 : g.cell_size / 2);
}

std::string temporal(const GridFacts& g, const std::string& h5, bool corner) {
  const std::string kind = corner ? "corner" : "centre";
  std::string out = "    <Grid Name=\"" + kind +
                    "_nodes\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t i = 0; i < g.times.size(); ++i) {
    std::string step = grid_open(kind + "_" + std::to_string(i), g, corner);
    step += "      <Time Value=\"" + number(g.times[i]) + "\"/>\n";
    step += snapshot_field(g, h5, "displacement", kind + "_displacement", corner, i);
    step += snapshot_field(g, h5, "velocity", kind + "_velocity", corner, i);
    if (corner) {
      step += material(g, h5);
    }
    step += "    </Grid>\n";
    // Indent the step one level inside the collection.
    std::string indented;
    std::size_t start = 0;
    while (start < step.size()) {
      const std::size_t end = step.find('\n', start);
      indented += "  " + step.substr(start, end - start + 1);
      start = end + 1;
    }
    out += indented;
  }
  return out + "    </Grid>\n";
}

std::string document(const GridFacts& g, const std::string& h5) {
  std::string out =
      "<?xml version=\"1.0\" ?>\n"
      "<!-- Written by ldem: the lattice and snapshots of " +
      h5 +
      " (docs/derived.md). -->\n"
      "<Xdmf Version=\"2.0\">\n"
      "  <Domain>\n";
  if (g.times.empty()) {
    out += grid_open("corner_nodes", g, true) + material(g, h5) + "    </Grid>\n";
  } else {
    out += temporal(g, h5, true) + temporal(g, h5, false);
  }
  if (g.bars > 0) {
    out += damage_grid(g, h5);
  }
  return out + "  </Domain>\n</Xdmf>\n";
}

/// The file name as XML attribute and text content.
std::string xml_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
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
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

fs::path xdmf_sidecar_path(const fs::path& result_file) {
  fs::path p = result_file;
  return p.replace_extension(".xmf");
}

Status write_xdmf_sidecar(const fs::path& result_file) {
  auto about = [&result_file](const Status& s) {
    return Status(s.code(), "XDMF sidecar of " + result_file.string() + ": " + s.message());
  };
  Result<GridFacts> facts = [&]() -> Result<GridFacts> {
    Result<Handle> file = hdf5::open_result_read_only(result_file);
    if (!file.ok()) {
      return file.status();
    }
    return read_facts(file->get());
  }();
  if (!facts.ok()) {
    return about(facts.status());
  }
  const std::string text = document(facts.value(), xml_escaped(result_file.filename().string()));
  Status s = write_file_atomically(xdmf_sidecar_path(result_file), text);
  return s.ok() ? s : about(s);
}

}  // namespace ldem
