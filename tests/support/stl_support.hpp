#pragma once
// STL files for the mesh tests: a box's triangles, written binary or ASCII.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace safeplan::test {

/// The 12 triangles of an axis-aligned box from lo to hi, outward.
inline std::vector<Eigen::Vector3d> boxTriangles(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  auto c = [&](int i) {
    return Eigen::Vector3d(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  };
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<Eigen::Vector3d> out;
  for (const auto& q : quads) {
    for (const int i : {q[0], q[1], q[2], q[0], q[2], q[3]}) out.push_back(c(i));
  }
  return out;
}

/// A binary STL file of `corners` (three per triangle) behind an 80-byte `header` (padded with
/// spaces).
inline std::string binaryStl(const std::vector<Eigen::Vector3d>& corners, const std::string& header = "") {
  std::string bytes = header.substr(0, 80);
  bytes.resize(80, ' ');
  const auto count = static_cast<std::uint32_t>(corners.size() / 3);
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (std::size_t t = 0; t < count; ++t) {
    float record[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      for (int i = 0; i < 3; ++i) record[3 + 3 * k + i] = static_cast<float>(corners[3 * t + k][i]);
    }
    bytes.append(reinterpret_cast<const char*>(record), sizeof record);
    bytes.append(2, '\0');
  }
  return bytes;
}

/// `stl` (a binary STL file) with its triangle count set to `count`, its size unchanged.
inline std::string withTriangleCount(std::string stl, std::uint32_t count) {
  stl.replace(80, 4, reinterpret_cast<const char*>(&count), 4);
  return stl;
}

inline std::string asciiStl(const std::vector<Eigen::Vector3d>& corners) {
  std::string text = "solid box\n";
  for (std::size_t t = 0; t < corners.size(); t += 3) {
    text += "  facet normal 0 0 0\n    outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& c = corners[t + k];
      text += "      vertex " + std::to_string(c.x()) + " " + std::to_string(c.y()) + " " + std::to_string(c.z()) + "\n";
    }
    text += "    endloop\n  endfacet\n";
  }
  return text + "endsolid box\n";
}

/// The first bytes of a PNG image (signature and IHDR chunk of a 1x1 picture).
inline std::string pngHeader() {
  return std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\0\x01\0\0\0\x01\x08\x02\0\0\0\x90\x77\x53\xde", 33);
}

}  // namespace safeplan::test
