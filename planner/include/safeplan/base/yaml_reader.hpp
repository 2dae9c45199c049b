#pragma once
// Strict YAML reading for the project's input files: every error is an InputError that
// names the file, the 1-based line and the dotted field path (e.g. "obstacles[2].size").
// Internal header (not installed).
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safeplan/base/error.hpp"

namespace safeplan::yaml {

/// A node together with where it came from.
struct Field {
  YAML::Node node;
  std::string source;  ///< file path
  std::string path;    ///< dotted field path, "" for the document root

  int line() const;
  InputLocation location() const;
  [[noreturn]] void fail(const std::string& message) const;

  bool has(const std::string& key) const;
  /// Child of a map; fails when the key is missing.
  Field at(const std::string& key) const;
  /// Element `index` of a sequence; InputError naming this field when it is no sequence or
  /// is shorter.
  Field at(std::size_t index) const;
  std::size_t size() const;

  /// The keys of a map, in order; fails unless this is a map whose keys are all text (YAML
  /// allows a list or a map as a key, `? [a, b] : 1`; no input of the project has one).
  std::vector<std::string> keys() const;
  /// Fails unless this is a map whose keys are all in `allowed`.
  void requireMap(std::initializer_list<const char*> allowed) const;
  void requireSequence() const;

  std::string asString() const;
  double asDouble() const;  ///< finite numbers only
  long long asInteger() const;  ///< whole numbers only
  bool asBool() const;
  std::vector<double> asDoubles(std::size_t expected_size) const;  ///< 0: any size
  Eigen::Vector3d asVector3() const;
  std::vector<std::string> asStrings() const;
};

/// Parses a YAML file; malformed YAML fails with the parser's line.
Field loadFile(const std::string& path);
/// Parses YAML text; `source` names it in errors (and is the Field's source).
Field loadText(const std::string& text, const std::string& source);

}  // namespace safeplan::yaml
