#include "granular/io/xdmf_sidecar.h"

#include <charconv>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "granular/io/internal/hdf5_layout.h"

namespace granular {
namespace {

// Escapes the characters XML gives meaning to (file names may hold '&' and quotes).
std::string XmlEscape(absl::string_view text) {
  std::string out;
  out.reserve(text.size());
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

// One HDF DataItem: `columns` == 0 for a 1-D dataset. `number_type` and `precision` [bytes]
// are XDMF 2's names for the stored type.
std::string DataItem(const std::string& source, int64_t rows, int columns,
                     absl::string_view number_type, int precision, absl::string_view indent) {
  const std::string dimensions =
      columns == 0 ? absl::StrCat(rows) : absl::StrCat(rows, " ", columns);
  return absl::StrCat(indent, "<DataItem Dimensions=\"", dimensions, "\" NumberType=\"",
                      number_type, "\" Precision=\"", precision, "\" Format=\"HDF\">", source,
                      "</DataItem>\n");
}

struct PointAttribute {
  const char* name;     // shown in ParaView
  const char* dataset;  // under /frames/<index>/particles
  int columns;          // 0 = scalar, 3 = vector
  const char* number_type;
  int precision;  // [bytes]
};

constexpr PointAttribute kPointAttributes[] = {
    {"radius", "radii", 0, "Float", 8},
    {"velocity", "velocities", 3, "Float", 8},
    {"angular_velocity", "angular_velocities", 3, "Float", 8},
    {"mass", "masses", 0, "Float", 8},
    {"id", "ids", 0, "Int", 8},
    {"material_id", "material_ids", 0, "Int", 4},
    {"shape_id", "shape_ids", 0, "Int", 4},
    {"is_fixed", "is_fixed", 0, "UChar", 1},
};

// The shortest decimal text that reads back as exactly `value` (std::to_chars' guarantee), so
// ParaView sees the stored time and the text depends only on the value.
std::string ShortestRoundTrip(double value) {
  char buffer[32];  // longest double: 24 characters ("-2.2250738585072014e-308")
  const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return result.ec == std::errc() ? std::string(buffer, result.ptr) : "nan";
}

}  // namespace

std::string XdmfForParticleFrames(const std::string& h5_file_name,
                                  const std::vector<XdmfFrame>& frames) {
  const std::string file = XmlEscape(h5_file_name);
  std::string xml =
      "<?xml version=\"1.0\" ?>\n"
      "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<Xdmf Version=\"2.0\">\n"
      "  <Domain>\n"
      "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const XdmfFrame& frame : frames) {
    if (frame.particle_count <= 0) continue;
    const int64_t n = frame.particle_count;
    const std::string particles = absl::StrCat(file, ":", io_internal::FramePath(frame.index), "/",
                                               io_internal::kParticlesGroup, "/");
    absl::StrAppend(&xml, "      <Grid Name=\"frame_", io_internal::FrameName(frame.index),
                    "\" GridType=\"Uniform\">\n");
    absl::StrAppend(&xml, "        <Time Value=\"", ShortestRoundTrip(frame.time), "\"/>\n");
    absl::StrAppend(&xml, "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"", n,
                    "\" NodesPerElement=\"1\"/>\n");
    absl::StrAppend(&xml, "        <Geometry GeometryType=\"XYZ\">\n");
    absl::StrAppend(&xml, DataItem(particles + "positions", n, 3, "Float", 8, "          "));
    absl::StrAppend(&xml, "        </Geometry>\n");
    for (const PointAttribute& attribute : kPointAttributes) {
      absl::StrAppend(&xml, "        <Attribute Name=\"", attribute.name, "\" AttributeType=\"",
                      attribute.columns == 0 ? "Scalar" : "Vector", "\" Center=\"Node\">\n");
      absl::StrAppend(&xml, DataItem(particles + attribute.dataset, n, attribute.columns,
                                     attribute.number_type, attribute.precision, "          "));
      absl::StrAppend(&xml, "        </Attribute>\n");
    }
    absl::StrAppend(&xml, "      </Grid>\n");
  }
  absl::StrAppend(&xml,
                  "    </Grid>\n"
                  "  </Domain>\n"
                  "</Xdmf>\n");
  return xml;
}

std::optional<std::string> RunFileStem(const std::string& h5_path) {
  constexpr absl::string_view kH5Suffix = ".h5";
  if (h5_path.size() <= kH5Suffix.size() || !absl::EndsWith(h5_path, kH5Suffix)) {
    return std::nullopt;
  }
  return h5_path.substr(0, h5_path.size() - kH5Suffix.size());
}

std::string XdmfPathForRunFile(const std::string& h5_path) {
  return absl::StrCat(RunFileStem(h5_path).value_or(h5_path), ".xdmf");
}

}  // namespace granular
