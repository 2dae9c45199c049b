// safeplan self-pairs URDF [--base LINK] [--tips LINK...] [--samples N] [--seed S] [--q ...]:
// which link pairs touch where, to write and check a robot's self-collision exemptions
// (issue 12: "the exemptions come from what cannot touch in the robot's range of motion").
// Every pair of links with collision geometry of which one moves with the group is
// checked with the exact model, nothing exempt, at N configurations drawn uniformly within
// the joint limits: a pair in contact in all of them cannot be separated by the group
// (adjacent or overlapping by construction), one in contact in none is still no proof that
// it cannot touch, so the exemption file lists only the former and pairs whose contact is
// decided by one joint's housing (see the file's rules). With --q, also the pairs in contact
// at that configuration (e.g. tuck).
#include <iostream>
#include <map>
#include <memory>
#include <random>

#include "commands.hpp"
#include "common.hpp"
#include "safeplan/model/configuration.hpp"
#include "safeplan/base/json.hpp"
#include "safeplan/model/robot_model.hpp"

namespace safeplan::cli {

Runner addSelfPairs(CLI::App& app) {
  struct Options {
    std::string urdf, base = "base", q;
    std::vector<std::string> tips{"right_gripper", "left_gripper"};
    int samples = 10000;
    unsigned seed = 1;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("self-pairs", "how often each link pair is in contact over the range of motion, as JSON");
  cmd->add_option("urdf", o->urdf, "URDF file")->required();
  cmd->add_option("--base", o->base, "the group's base link (default: base)");
  cmd->add_option("--tips", o->tips, "the group's tip links (default: right_gripper left_gripper)");
  cmd->add_option("--samples", o->samples, "uniform configurations within the limits (default 10000)")->check(CLI::Range(1, 100000000));
  cmd->add_option("--seed", o->seed, "seed of the samples (default 1)");
  cmd->add_option("--q", o->q, "also report the pairs in contact at NAME=VALUE,... (others 0)");
  return [cmd, o]() -> int {
    if (!*cmd) return -1;
    const RobotModel model = RobotModel::fromUrdfFile(o->urdf);
    const JointGroup group(model, o->base, o->tips);
    DistanceEngineOptions options;
    const Eigen::VectorXd at = modelConfiguration(model, parseJointAssignments(o->q, "command line", "--q"), "--q");
    options.reference = at;
    const DistanceEngine engine(model, group, {}, {}, options);  // nothing exempt
    auto ws = engine.makeWorkspace();
    std::map<std::pair<int, int>, long> contacts;
    for (const auto& p : engine.selfCollisionPairs()) contacts[p] = 0;
    std::mt19937_64 rng(o->seed);
    Eigen::VectorXd q(static_cast<Eigen::Index>(group.dof()));
    for (int s = 0; s < o->samples; ++s) {
      for (Eigen::Index j = 0; j < q.size(); ++j) {
        q[j] = std::uniform_real_distribution<double>(group.lowerLimits()[j], group.upperLimits()[j])(rng);
      }
      for (const auto& p : engine.selfCollidingPairs(q.data(), *ws)) ++contacts[p];
    }
    const auto name = [&](int l) { return model.links()[static_cast<std::size_t>(l)].name; };
    json pairs = json::array();
    for (const auto& [p, n] : contacts) {
      pairs.push_back({{"links", {name(p.first), name(p.second)}}, {"contact_fraction", static_cast<double>(n) / o->samples}});
    }
    json out{{"urdf", o->urdf}, {"samples", o->samples}, {"seed", o->seed}, {"pairs", pairs}};
    if (!o->q.empty()) {
      const Eigen::VectorXd qa = groupConfiguration(group, at);
      json touching = json::array();
      for (const auto& p : engine.selfCollidingPairs(qa.data(), *ws)) touching.push_back({name(p.first), name(p.second)});
      out["contacts_at_q"] = touching;
    }
    std::cout << jsonText(out, 1) << "\n";
    return kExitOk;
  };
}

}  // namespace safeplan::cli
