#include "safeplan/model/configuration.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "safeplan/base/error.hpp"

namespace safeplan {
namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}
}  // namespace

std::vector<std::pair<std::string, double>> parseJointAssignments(const std::string& text, const std::string& source,
                                                                  const std::string& field) {
  std::vector<std::pair<std::string, double>> out;
  if (trim(text).empty()) return out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      throw InputError(source, 0, field, "expected NAME=VALUE, found '" + item + "'");
    }
    const std::string name = trim(item.substr(0, eq));
    const std::string value_text = trim(item.substr(eq + 1));
    if (name.empty()) throw InputError(source, 0, field, "missing joint name in '" + item + "'");
    double value = 0.0;
    const auto* first = value_text.data();
    const auto* last = value_text.data() + value_text.size();
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (value_text.empty() || ec != std::errc() || ptr != last || !std::isfinite(value)) {
      throw InputError(source, 0, field, "joint '" + name + "': expected a number, found '" + value_text + "'");
    }
    for (const auto& [n, v] : out) {
      if (n == name) throw InputError(source, 0, field, "joint '" + name + "' given twice");
    }
    out.emplace_back(name, value);
  }
  return out;
}

Eigen::VectorXd modelConfiguration(const RobotModel& model, const std::vector<std::pair<std::string, double>>& assignments,
                                   const std::string& field) {
  Eigen::VectorXd values = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joints().size()));
  for (const auto& [name, value] : assignments) {
    const int j = model.jointIndex(name);
    if (j < 0) {
      const std::string& joint = name;  // clang 14 (the fuzz build) captures no structured binding
      const bool fixed = std::any_of(model.links().begin(), model.links().end(),
                                     [&](const Link& l) { return l.joint_name == joint; });
      throw InputError(model.source(), 0, field,
                       fixed ? "joint '" + name + "' is fixed and takes no value" : "unknown joint '" + name + "'");
    }
    const JointLimits& lim = model.joints()[static_cast<std::size_t>(j)].limits;
    if (value < lim.lower || value > lim.upper) {
      std::ostringstream msg;
      msg << "joint '" << name << "' value " << value << " is outside its limits [" << lim.lower << ", " << lim.upper
          << "]";
      throw InputError(model.source(), 0, field, msg.str());
    }
    values[j] = value;
  }
  return values;
}

Eigen::VectorXd groupConfiguration(const JointGroup& group, const Eigen::VectorXd& model_values) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(group.dof()));
  for (std::size_t i = 0; i < group.dof(); ++i) q[static_cast<Eigen::Index>(i)] = model_values[group.modelJointIndices()[i]];
  return q;
}

}  // namespace safeplan
