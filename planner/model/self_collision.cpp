#include "safeplan/model/self_collision.hpp"

#include <algorithm>
#include <filesystem>

#include "safeplan/base/yaml_reader.hpp"

namespace safeplan {

std::vector<SelfCollisionExemption> loadSelfCollisionExemptions(const std::string& path,
                                                                const RobotModel& model) {
  const yaml::Field root = yaml::loadFile(path);
  root.requireMap({"urdf", "exempt"});
  const yaml::Field list = root.at("exempt");
  list.requireSequence();
  std::vector<SelfCollisionExemption> exemptions;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const yaml::Field item = list.at(i);
    item.requireMap({"links", "reason"});
    const auto links = item.at("links").asStrings();
    if (links.size() != 2) item.at("links").fail("expected two link names");
    for (std::size_t k = 0; k < 2; ++k) {
      if (model.linkIndex(links[k]) < 0) {
        item.at("links").at(k).fail("link '" + links[k] + "' is not in " + model.source());
      }
    }
    exemptions.push_back({links[0], links[1], item.at("reason").asString()});
  }
  return exemptions;
}

std::string defaultExemptionPath(const std::string& urdf_path) {
  std::filesystem::path p(urdf_path);
  p.replace_extension(".self_collision.yaml");
  return p.string();
}

std::vector<SelfCollisionExemption> adjacentLinkExemptions(const RobotModel& model) {
  std::vector<SelfCollisionExemption> exemptions;
  for (const Link& link : model.links()) {
    if (link.parent >= 0) {
      exemptions.push_back({model.links()[static_cast<std::size_t>(link.parent)].name, link.name,
                            "joined by joint " + link.joint_name});
    }
  }
  return exemptions;
}

std::vector<std::pair<int, int>> selfCollisionPairs(const RobotModel& model, const JointGroup& group,
                                                    const std::vector<SelfCollisionExemption>& exemptions) {
  std::vector<std::pair<int, int>> exempt;
  for (const auto& e : exemptions) {
    const int a = model.linkIndex(e.link_a), b = model.linkIndex(e.link_b);
    if (a >= 0 && b >= 0) exempt.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(exempt.begin(), exempt.end());
  std::vector<std::pair<int, int>> pairs;
  const auto& links = model.links();
  for (std::size_t a = 0; a < links.size(); ++a) {
    if (links[a].collisions.empty()) continue;
    for (std::size_t b = a + 1; b < links.size(); ++b) {
      if (links[b].collisions.empty()) continue;
      // No group joint between them (both static, or both moved by the same joint and the
      // ones above it only: a hand and its fingers): their relative pose never changes, so
      // they are in contact in every configuration or in none, and checking them cannot tell
      // configurations apart. MoveIt's setup assistant disables such "always" and "never"
      // pairs too; here it needs no sampling.
      if (group.nearestJointAbove(static_cast<int>(a)) == group.nearestJointAbove(static_cast<int>(b))) continue;
      const std::pair<int, int> p(static_cast<int>(a), static_cast<int>(b));
      if (std::binary_search(exempt.begin(), exempt.end(), p)) continue;
      pairs.push_back(p);
    }
  }
  return pairs;
}

}  // namespace safeplan
