#include "safeplan/geometry/stl_file.hpp"
#include "safeplan/base/input_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>
#include <system_error>

#include <Eigen/Geometry>

#include "safeplan/base/error.hpp"

namespace safeplan {
namespace {

constexpr std::size_t kHeader = 80, kRecord = 50;

std::vector<Eigen::Vector3d> readBinary(const std::string& bytes, std::uint32_t count, const std::string& path) {
  std::vector<Eigen::Vector3d> corners;
  corners.reserve(3 * static_cast<std::size_t>(count));
  for (std::uint32_t t = 0; t < count; ++t) {
    // A record: the normal (ignored: faces are oriented from the solid), three corners, and a
    // 2-byte attribute; little-endian IEEE floats.
    const char* record = bytes.data() + kHeader + 4 + kRecord * t;
    for (int k = 1; k <= 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, record + 12 * k, sizeof xyz);
      const Eigen::Vector3d c(xyz[0], xyz[1], xyz[2]);
      if (!c.allFinite()) {
        throw InputError(path, 0, "", "triangle " + std::to_string(t + 1) + " has a coordinate that is not a finite number");
      }
      corners.push_back(c);
    }
  }
  return corners;
}

// Why a file of `size` bytes whose header counts `count` triangles is not a binary STL file,
// for the message that it is neither kind.
std::string notBinary(std::size_t size, std::uint32_t count) {
  if (size < kHeader + 4) return "binary (" + std::to_string(size) + " bytes, shorter than its header)";
  return "binary (" + std::to_string(size) + " bytes, where its count of " + std::to_string(count) + " triangles needs " +
         std::to_string(kHeader + 4 + kRecord * static_cast<std::size_t>(count)) + ")";
}

// A byte that no text holds: a control character other than whitespace.
bool isBinaryByte(char b) {
  const auto c = static_cast<unsigned char>(b);
  return (c < 0x20 && c != '\t' && c != '\n' && c != '\v' && c != '\f' && c != '\r') || c == 0x7f;
}

std::vector<Eigen::Vector3d> readAscii(const std::string& text, const std::string& path, const std::string& not_binary) {
  std::vector<Eigen::Vector3d> corners;
  std::istringstream in(text);
  std::string line;
  int line_no = 0, in_facet = -1;  // corners of the open facet, -1 outside one
  bool solid = false, ended = false;
  while (std::getline(in, line)) {
    ++line_no;
    std::string_view rest(line);
    auto word = [&rest]() {
      const std::size_t b = rest.find_first_not_of(" \t\r");
      if (b == std::string_view::npos) return std::string_view();
      rest.remove_prefix(b);
      const std::size_t e = std::min(rest.find_first_of(" \t\r"), rest.size());
      const std::string_view w = rest.substr(0, e);
      rest.remove_prefix(e);
      return w;
    };
    const std::string_view key = word();
    if (key.empty()) continue;
    const auto fail = [&](const std::string& what) { throw InputError(path, line_no, "", what); };
    if (!solid) {
      if (key != "solid") fail("not an STL file: neither " + not_binary + " nor ASCII (no 'solid')");
      solid = true;
    } else if (ended) {
      fail("text after 'endsolid'");
    } else if (key == "facet") {
      if (in_facet >= 0) fail("'facet' inside a facet");
      in_facet = 0;
    } else if (key == "vertex") {
      if (in_facet < 0 || in_facet >= 3) fail("expected 3 'vertex' lines inside each facet");
      double xyz[3];
      for (double& x : xyz) {
        const std::string_view w = word();
        const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
        if (w.empty() || ec != std::errc() || end != w.data() + w.size() || !std::isfinite(x)) {
          fail("'vertex' expects three finite numbers, got '" + std::string(w) + "'");
        }
      }
      corners.emplace_back(xyz[0], xyz[1], xyz[2]);
      ++in_facet;
    } else if (key == "endfacet") {
      if (in_facet != 3) fail("a facet needs exactly 3 vertices");
      in_facet = -1;
    } else if (key == "endsolid") {
      if (in_facet >= 0) fail("'endsolid' inside a facet");
      ended = true;
    } else if (key != "outer" && key != "endloop") {
      fail("unexpected '" + std::string(key) + "' in an ASCII STL file");
    }
  }
  if (!solid) throw InputError(path, 0, "", "the file is empty");
  if (!ended) throw InputError(path, line_no, "", "the ASCII STL file ends without 'endsolid'");
  return corners;
}

}  // namespace

std::vector<Eigen::Vector3d> readStlFile(const std::string& path) {
  const std::string bytes = readInputFile(path, "the mesh file");
  std::vector<Eigen::Vector3d> corners;
  std::uint32_t count = 0;
  if (bytes.size() >= kHeader + 4) std::memcpy(&count, bytes.data() + kHeader, 4);
  // The size decides: an ASCII file is never exactly that long by chance in practice, while
  // binary files often begin with "solid" too.
  if (bytes.size() >= kHeader + 4 && bytes.size() == kHeader + 4 + kRecord * static_cast<std::size_t>(count)) {
    corners = readBinary(bytes, count, path);
  } else {
    // Binary files often begin with "solid" too: one whose count is wrong would otherwise be
    // read as text, and its bytes quoted in the message.
    const auto binary = std::find_if(bytes.begin(), bytes.end(), isBinaryByte);
    if (binary != bytes.end()) {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02x", static_cast<unsigned char>(*binary));
      throw InputError(path, 1 + static_cast<int>(std::count(bytes.begin(), binary, '\n')), "",
                       "not an STL file: neither " + notBinary(bytes.size(), count) + " nor ASCII (byte " + code + " at offset " +
                           std::to_string(binary - bytes.begin()) + " is not text)");
    }
    corners = readAscii(bytes, path, notBinary(bytes.size(), count));
  }
  if (corners.empty()) throw InputError(path, 0, "", "the mesh holds no triangle");
  return corners;
}

std::string stlText(const std::string& name, const std::vector<Eigen::Vector3d>& vertices,
                    const std::vector<std::array<int, 3>>& triangles) {
  std::ostringstream out;
  out.precision(17);
  out << "solid " << name << "\n";
  for (const auto& t : triangles) {
    const Eigen::Vector3d& a = vertices.at(static_cast<std::size_t>(t[0]));
    const Eigen::Vector3d& b = vertices.at(static_cast<std::size_t>(t[1]));
    const Eigen::Vector3d& c = vertices.at(static_cast<std::size_t>(t[2]));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    out << "  facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n    outer loop\n";
    for (const Eigen::Vector3d* v : {&a, &b, &c}) out << "      vertex " << v->x() << ' ' << v->y() << ' ' << v->z() << "\n";
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid " << name << "\n";
  return out.str();
}

}  // namespace safeplan
