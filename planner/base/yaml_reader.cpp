#include "safeplan/base/yaml_reader.hpp"
#include "safeplan/base/input_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace safeplan::yaml {
namespace {
const char* typeName(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Undefined: return "nothing";
  }
  return "unknown";
}
}  // namespace

int Field::line() const {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

InputLocation Field::location() const { return {source, line(), path.empty() ? std::string("(document)") : path}; }

void Field::fail(const std::string& message) const { location().fail(message); }

bool Field::has(const std::string& key) const { return node.IsMap() && node[key]; }

Field Field::at(const std::string& key) const {
  const std::string child_path = path.empty() ? key : path + "." + key;
  if (!node.IsMap()) fail("expected a map, found " + std::string(typeName(node)));
  const YAML::Node child = node[key];
  if (!child) throw InputError(source, line(), child_path, "missing required field");
  return Field{child, source, child_path};
}

Field Field::at(std::size_t index) const {
  // A map (or a scalar) indexed by position would give yaml-cpp's invalid node, whose every
  // use throws YAML::InvalidNode (found by fuzz_moveit: a goal_constraints map).
  if (!node.IsSequence()) fail("expected a list, found " + std::string(typeName(node)));
  if (index >= node.size()) fail("expected at least " + std::to_string(index + 1) + " entries, found " + std::to_string(node.size()));
  return Field{node[index], source, path + "[" + std::to_string(index) + "]"};
}

std::size_t Field::size() const { return node.size(); }

std::vector<std::string> Field::keys() const {
  if (!node.IsMap()) fail("expected a map, found " + std::string(typeName(node)));
  std::vector<std::string> names;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) {
      const int l = kv.first.Mark().line >= 0 ? kv.first.Mark().line + 1 : line();
      throw InputError(source, l, path.empty() ? std::string("(document)") : path,
                       "expected a text key, found " + std::string(typeName(kv.first)) + " as a key");
    }
    names.push_back(kv.first.Scalar());
  }
  return names;
}

void Field::requireMap(std::initializer_list<const char*> allowed) const {
  keys();  // every key is text
  for (const auto& kv : node) {
    const std::string& key = kv.first.Scalar();
    const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; });
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      const int l = kv.first.Mark().line >= 0 ? kv.first.Mark().line + 1 : line();
      throw InputError(source, l, path.empty() ? key : path + "." + key, "unknown key (expected one of: " + list + ")");
    }
  }
}

void Field::requireSequence() const {
  if (!node.IsSequence()) fail("expected a list, found " + std::string(typeName(node)));
}

std::string Field::asString() const {
  if (!node.IsScalar()) fail("expected a string, found " + std::string(typeName(node)));
  return node.Scalar();
}

double Field::asDouble() const {
  if (!node.IsScalar()) fail("expected a number, found " + std::string(typeName(node)));
  double value = 0.0;
  if (!YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    fail("expected a finite number, found '" + node.Scalar() + "'");
  }
  return value;
}

long long Field::asInteger() const {
  if (!node.IsScalar()) fail("expected a whole number, found " + std::string(typeName(node)));
  long long value = 0;
  if (!YAML::convert<long long>::decode(node, value)) fail("expected a whole number, found '" + node.Scalar() + "'");
  return value;
}

bool Field::asBool() const {
  if (!node.IsScalar()) fail("expected true or false, found " + std::string(typeName(node)));
  bool value = false;
  if (!YAML::convert<bool>::decode(node, value)) fail("expected true or false, found '" + node.Scalar() + "'");
  return value;
}

std::vector<double> Field::asDoubles(std::size_t expected_size) const {
  requireSequence();
  if (expected_size != 0 && node.size() != expected_size) {
    fail("expected a list of " + std::to_string(expected_size) + " numbers, found " + std::to_string(node.size()));
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < node.size(); ++i) values.push_back(at(i).asDouble());
  return values;
}

Eigen::Vector3d Field::asVector3() const {
  const auto v = asDoubles(3);
  return {v[0], v[1], v[2]};
}

std::vector<std::string> Field::asStrings() const {
  requireSequence();
  std::vector<std::string> values;
  for (std::size_t i = 0; i < node.size(); ++i) values.push_back(at(i).asString());
  return values;
}

Field loadFile(const std::string& path) {
  const std::string text = readInputFile(path, "a YAML file");
  try {
    return Field{YAML::Load(text), path, ""};
  } catch (const YAML::ParserException& e) {
    throw InputError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "malformed YAML: " + e.msg);
  }
}

Field loadText(const std::string& text, const std::string& source) {
  try {
    return Field{YAML::Load(text), source, ""};
  } catch (const YAML::ParserException& e) {
    throw InputError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "malformed YAML: " + e.msg);
  }
}

}  // namespace safeplan::yaml
