#include "safeplan/sim/plan_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "safeplan/error.hpp"

namespace safeplan::sim {

using nlohmann::json;

namespace {
// "name[i]", built by appending: GCC 12 -O3 reports a false -Wrestrict on "literal" + string.
std::string indexed(std::string name, std::size_t i) {
  name += '[';
  name += std::to_string(i);
  name += ']';
  return name;
}
}  // namespace

Plan readPlanFile(const std::string& path, const JointGroup& group) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the plan file");
  std::ostringstream text;
  text << in.rdbuf();
  return parsePlan(text.str(), path, group);
}

Plan parsePlan(const std::string& text, const std::string& source, const JointGroup& group) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(source, 0, "", std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(source, 0, "", "expected an object with \"joint_names\" and \"path\"");
  for (const char* key : {"joint_names", "path"}) {
    if (!j.contains(key)) throw InputError(source, 0, key, "missing required field");
  }
  const json& names = j["joint_names"];
  if (!names.is_array()) throw InputError(source, 0, "joint_names", "expected a list of joint names");
  // column_of[g]: the column of group joint g in the file's rows.
  std::vector<int> column_of(group.dof(), -1);
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string field = indexed("joint_names", c);
    if (!names[c].is_string()) throw InputError(source, 0, field, "expected a joint name (string)");
    const std::string name = names[c].get<std::string>();
    const int g = group.indexOf(name);
    if (g < 0) throw InputError(source, 0, field, "unknown joint '" + name + "' (not in the robot's joint group)");
    if (column_of[static_cast<std::size_t>(g)] >= 0) throw InputError(source, 0, field, "joint '" + name + "' given twice");
    column_of[static_cast<std::size_t>(g)] = static_cast<int>(c);
  }
  for (std::size_t g = 0; g < group.dof(); ++g) {
    if (column_of[g] < 0) {
      throw InputError(source, 0, "joint_names", "missing the group joint '" + group.jointNames()[g] + "'");
    }
  }
  const json& rows = j["path"];
  if (!rows.is_array() || rows.empty()) throw InputError(source, 0, "path", "expected a non-empty list of waypoints");
  Plan plan;
  plan.source = source;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string field = indexed("path", r);
    if (!rows[r].is_array() || rows[r].size() != names.size()) {
      throw InputError(source, 0, field,
                       "expected a list of " + std::to_string(names.size()) + " joint values, one per joint_names entry");
    }
    Eigen::VectorXd q(static_cast<Eigen::Index>(group.dof()));
    for (std::size_t g = 0; g < group.dof(); ++g) {
      const auto c = static_cast<std::size_t>(column_of[g]);
      const json& v = rows[r][c];
      const std::string vf = indexed(field, c);
      if (!v.is_number()) throw InputError(source, 0, vf, "expected a number (radians)");
      const double x = v.get<double>();
      const auto e = static_cast<Eigen::Index>(g);
      if (!std::isfinite(x) || x < group.lowerLimits()[e] || x > group.upperLimits()[e]) {
        throw InputError(source, 0, vf,
                         "joint '" + group.jointNames()[g] + "' value " + std::to_string(x) + " is outside its limits [" +
                             std::to_string(group.lowerLimits()[e]) + ", " + std::to_string(group.upperLimits()[e]) + "]");
      }
      q[e] = x;
    }
    plan.path.push_back(std::move(q));
  }
  return plan;
}

}  // namespace safeplan::sim
