#pragma once
// The one reader and the one writer of STL files (issue 12: URDF collision meshes); the
// reader takes binary and ASCII, the writer writes ASCII (diffable, exact to the digit).
//
// Written here rather than through a mesh library: assimp, Debian's, costs about 7 M
// instructions of dynamic loading (libassimp with libdraco and libminizip) at the start of
// every process that links it, against a 30 ms budget for a plan process to start planning
// (issue 11), and an STL file is a list of triangles (a binary header and records, or a few
// keywords around numbers): there is nothing else in the format to get right.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace safeplan {

/// The triangles of STL file `path`, three corners each, in the file's units (URDF meshes
/// are in metres, before the URDF's scale). Binary when the size is exactly 84 + 50 n bytes
/// for the n triangles its header announces, else ASCII (`solid` ... `endsolid`); a file of
/// neither size nor text (a control byte other than whitespace: a binary file whose count is
/// wrong, though its header begins with "solid") is neither form.
/// Throws InputError naming the file (and the line, for ASCII) when it cannot be read, is
/// neither form, holds no triangle, or has a coordinate that is not a finite number.
std::vector<Eigen::Vector3d> readStlFile(const std::string& path);

/// The text of an ASCII STL solid named `name` with `triangles` (corner indices into
/// `vertices`, counter-clockwise seen from outside; the facet normals are computed from
/// them), coordinates with 17 significant digits so that reading it back gives the same
/// doubles. Precondition: every index is within `vertices` and no triangle is degenerate.
std::string stlText(const std::string& name, const std::vector<Eigen::Vector3d>& vertices,
                    const std::vector<std::array<int, 3>>& triangles);

}  // namespace safeplan
