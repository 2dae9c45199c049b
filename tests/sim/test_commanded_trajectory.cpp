// What the simulation commands the arm to follow (issue 14): by default a time-optimal
// trajectory along blends that limitBlends() checked with the planner's own clearance, so the
// executed arm keeps the plan's weighted clearance within the margin; rest to rest on request.
#include <gtest/gtest.h>

#include <cmath>

#include "safeplan/ompl/planning.hpp"
#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/renderer.hpp"
#include "safeplan/sim/simulation.hpp"
#include "test_support.hpp"

namespace safeplan::sim {
namespace {

const Scenario& detour() {
  static const Scenario sc = loadScenario(test::sourcePath("scenarios/detour.yaml"));
  return sc;
}

// BiRRTStar's shortened path on detour.yaml, on an iteration budget: the same every run.
const PlanOutcome& detourPlan() {
  static const PlanOutcome out = [] {
    PlanRequest r;
    r.time = 60.0;
    r.iterations = 300;
    r.threads = 1;
    r.seed = 1;
    return plan(detour(), r);
  }();
  return out;
}

PlanPath planPath(const PlanOutcome& o) { return PlanPath{"detour plan", o.path}; }

TEST(CommandedTrajectory, BlendsKeepThePlansClearanceWithinTheMarginAndSaveTime) {
  const PlanOutcome& o = detourPlan();
  ASSERT_TRUE(o.solved);
  ASSERT_GE(o.path.size(), 3u) << "a path with inner waypoints to blend";
  // One simulation at a time: each moves the scenario's engine's obstacles while it lives.
  const SimulationSummary s = [&] {
    Simulation blended(detour(), planPath(o));
    blended.run();
    return blended.summary();
  }();
  const double margin = SimulationOptions{}.trajectory.blend_margin;
  EXPECT_DOUBLE_EQ(margin, 0.005) << "the issue's default";
  ASSERT_TRUE(s.plan_weighted_clearance && s.trajectory_weighted_clearance);
  // The same model as the planner's: the same number the plan reports.
  EXPECT_DOUBLE_EQ(*s.plan_weighted_clearance, o.cost.total.clearance.layer1);
  EXPECT_GE(*s.trajectory_weighted_clearance, *s.plan_weighted_clearance - margin - 1e-12);
  EXPECT_GT(s.blends, 0u) << "the arm passes some waypoint without stopping";
  // The simulated arm in the scene the plan was made for (bob walks on afterwards, so the
  // measured clearance to him says nothing about the trajectory).
  ASSERT_TRUE(s.executed_weighted_clearance.has_value());
  EXPECT_GE(*s.executed_weighted_clearance, *s.plan_weighted_clearance - margin);
  EXPECT_TRUE(s.contacts.empty());
  EXPECT_TRUE(s.goal_reached);

  SimulationOptions stops;
  stops.trajectory.kind = TrajectoryKind::RestToRest;
  Simulation rest(detour(), planPath(o), stops);
  rest.run();
  const SimulationSummary r = rest.summary();
  EXPECT_GE(*r.executed_weighted_clearance, *r.plan_weighted_clearance - margin);
  EXPECT_EQ(r.blends, 0u);
  EXPECT_DOUBLE_EQ(*r.trajectory_weighted_clearance, *r.plan_weighted_clearance) << "never leaves the segments";
  EXPECT_TRUE(r.goal_reached);
  EXPECT_LT(s.trajectory_duration, 0.8 * r.trajectory_duration) << "blends spare the stops";
  const Trajectory plain(o.path, rest.trajectory().limits());
  EXPECT_DOUBLE_EQ(r.trajectory_duration, plain.duration());
}

TEST(CommandedTrajectory, APlanTheModelFindsInvalidIsRunWithoutBlends) {
  // A plan the planner never made: its inner waypoint past every joint's upper limit, which
  // the model finds invalid. Nothing bounds a blend's curve there, so none is made.
  const PlanOutcome& o = detourPlan();
  const std::vector<Eigen::VectorXd> path = {o.path.front(), detour().scene.group->upperLimits().array() + 0.3,
                                             o.path.back()};
  const auto n = static_cast<Eigen::Index>(detour().scene.group->dof());
  const TrajectoryLimits limits{Eigen::VectorXd::Ones(n), Eigen::VectorXd::Ones(n)};
  const CommandedTrajectory c = commandedTrajectory(detour(), path, limits, TrajectoryOptions{});
  EXPECT_FALSE(c.plan_clearance.has_value());
  EXPECT_FALSE(c.curve_clearance.has_value());
  EXPECT_EQ(c.blends, 0u);
  ASSERT_NE(c.trajectory, nullptr);
  EXPECT_LT((c.trajectory->at(c.trajectory->duration()).position - path.back()).norm(), 1e-9);
  // The valid plan is blended with the same call.
  const CommandedTrajectory v = commandedTrajectory(detour(), o.path, limits, TrajectoryOptions{});
  EXPECT_TRUE(v.plan_clearance.has_value());
  EXPECT_GT(v.blends, 0u);
  TrajectoryOptions bad;
  bad.blend_margin = -1.0;
  EXPECT_THROW(commandedTrajectory(detour(), o.path, limits, bad), std::invalid_argument);
}

TEST(CommandedTrajectory, TheExecutedEndEffectorPathFollowsTheTrajectory) {
  const PlanOutcome& o = detourPlan();
  Simulation sim(detour(), planPath(o));
  const EndEffectorPaths paths = executedPaths(detour(), sim.trajectory(), 0.01);
  ASSERT_EQ(paths.size(), detour().scene.group->tipLinks().size());
  const EndEffectorPaths planned = plannedPaths(detour(), o.path, 1);
  for (std::size_t t = 0; t < paths.size(); ++t) {
    EXPECT_GE(paths[t].size(), static_cast<std::size_t>(sim.trajectory().duration() / 0.01));
    EXPECT_LT((paths[t].front() - planned[t].front()).norm(), 1e-9) << "from the start";
    EXPECT_LT((paths[t].back() - planned[t].back()).norm(), 1e-9) << "to the goal";
  }
}

TEST(CommandedTrajectory, TrajectoryKindsHaveNames) {
  EXPECT_EQ(parseTrajectoryKind("rest-to-rest", "x"), TrajectoryKind::RestToRest);
  EXPECT_EQ(parseTrajectoryKind(trajectoryKindName(TrajectoryKind::TimeOptimal), "x"), TrajectoryKind::TimeOptimal);
  EXPECT_THROW(parseTrajectoryKind("smooth", "x"), SettingError);
}

}  // namespace
}  // namespace safeplan::sim
