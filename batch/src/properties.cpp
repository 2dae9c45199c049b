#include "safeplan/batch/properties.hpp"

#include <algorithm>
#include <cstdint>

#include <ompl/base/PlannerStatus.h>

#include "safeplan/ompl/birrt_star.hpp"

namespace safeplan::batch {
namespace {

// The planner's counters, by their PLAN.json names (forEachCounter is their one list),
// except those the fixed properties already hold under OMPL's names.
std::vector<std::string> counterNames() {
  std::vector<std::string> names;
  omplx::BiRRTStarCounters c;
  omplx::forEachCounter([&](const char* name, std::uint64_t&) { names.emplace_back(name); }, c);
  return names;
}

}  // namespace

const std::vector<Property>& runProperties() {
  static const std::vector<Property> list = [] {
    std::vector<Property> p = {
        {"time", "REAL"},
        {"solved", "BOOLEAN"},
        {"status", "ENUM"},
        {"approximate solution", "BOOLEAN"},
        {"solution length", "REAL"},
        {"memory", "REAL"},
        {"run", "INTEGER"},
        {"sample", "INTEGER"},
        {"seed", "INTEGER"},
        {"scenario", "INTEGER"},
        {"first solution time", "REAL"},
        {"cpu time", "REAL"},
        {"wall time", "REAL"},
        {"plan wall time", "REAL"},
        {"sim wall time", "REAL"},
        {"clearance", "REAL"},
        {"clearance weight", "REAL"},
        {"weighted clearance", "REAL"},
        {"awareness", "REAL"},
        {"weighted clearance layer2", "REAL"},
        {"awareness layer2", "REAL"},
        {"goal side weighted clearance layer2", "REAL"},
        {"goal side awareness layer2", "REAL"},
        {"g score", "REAL"},
        // Issue 14: the planner's own path before the shortening, and what it took.
        {"raw solution length", "REAL"},
        {"raw weighted clearance", "REAL"},
        {"raw awareness", "REAL"},
        {"shortening time", "REAL"},
    };
    for (const std::string& c : counterNames()) p.push_back({counterProperty(c), "INTEGER"});
    const std::vector<Property> sim = {
        {"sim goal reached", "BOOLEAN"},
        {"sim execution time", "REAL"},
        {"sim min clearance object", "REAL"},
        {"sim min clearance limb", "REAL"},
        {"sim min clearance torso", "REAL"},
        {"sim min clearance head", "REAL"},
        {"sim min weighted clearance", "REAL"},
        {"sim max awareness", "REAL"},
        {"sim time near humans", "REAL"},
        {"sim contacts", "INTEGER"},
        {"sim contact impulse", "REAL"},
        {"sim self contacts", "INTEGER"},
        {"sim max balloon displacement", "REAL"},
        {"sim tracking rms", "REAL"},
        {"sim tracking max", "REAL"},
        // The plan's weighted clearance, the bound on the commanded curve's and the simulated
        // arm's in the planned scene (the planner's model), and the waypoints passed without
        // stopping (issue 14).
        {"sim plan weighted clearance", "REAL"},
        {"sim trajectory weighted clearance", "REAL"},
        {"sim executed weighted clearance", "REAL"},
        {"sim blends", "INTEGER"},
    };
    p.insert(p.end(), sim.begin(), sim.end());
    return p;
  }();
  return list;
}

const std::vector<Property>& progressProperties() {
  static const std::vector<Property> list = [] {
    std::vector<Property> p = {
        {"time", "REAL"},
        {"solved", "BOOLEAN"},
        {"best cost", "REAL"},
        {"g score", "REAL"},
        {"best weighted clearance", "REAL"},
        {"best awareness", "REAL"},
        {"best weighted clearance layer2", "REAL"},
        {"best awareness layer2", "REAL"},
        {"ompl cost", "REAL"},
    };
    for (const std::string& c : counterNames()) p.push_back({counterProperty(c), "INTEGER"});
    return p;
  }();
  return list;
}

std::string counterProperty(const std::string& counter) {
  std::string s = counter;
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

std::string columnName(const std::string& property) {
  std::string s = property;
  std::replace(s.begin(), s.end(), ' ', '_');
  return s;
}

const std::vector<std::string>& statusNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (int i = 0; i < ompl::base::PlannerStatus::TYPE_COUNT; ++i) {
      n.push_back(ompl::base::PlannerStatus(static_cast<ompl::base::PlannerStatus::StatusType>(i)).asString());
    }
    return n;
  }();
  return names;
}

}  // namespace safeplan::batch
