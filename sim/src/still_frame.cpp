#include "safeplan/sim/still_frame.hpp"

#include "safeplan/sim/frame_recorder.hpp"
#include "safeplan/sim/renderer.hpp"
#include "safeplan/sim/simulation.hpp"

namespace safeplan::sim {

double renderStill(const Scenario& scenario, const std::optional<PlanPath>& plan, const StillOptions& options,
                   const std::string& out, const std::string& out_field) {
  PlanPath executed;
  if (plan) {
    executed = *plan;
  } else {
    // Holding the start is a plan of one waypoint: the same simulation moves the people and balloons.
    executed.source = "the scenario's start";
    executed.path = {scenario.start};
  }
  SimulationOptions sim_options;
  sim_options.duration = options.time;
  Simulation simulation(scenario, executed, sim_options);
  simulation.run();
  const SceneView view = frameView(simulation, plan ? executedPaths(scenario, simulation.trajectory()) : EndEffectorPaths{},
                                   options.colour_by_clearance);
  Renderer renderer(options.width, options.height);
  writePng(out, renderer.render(view), out_field);
  return simulation.time();
}

}  // namespace safeplan::sim
