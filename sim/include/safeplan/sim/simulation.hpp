#pragma once
// One run of the physics harness (issue 5): a plan, time-parameterized, executed by the
// simulated Baxter among the scenario's balloons and people, measured at every control step.
//
// Clocks: physics steps of 1/physics_rate; a control step every 1/control_rate, at which the
// state is measured. The motor targets follow the trajectory at every physics step. When the
// rates do not divide (1000 Hz and 240 Hz), control step k is taken after the physics step
// nearest to k / control_rate, and is recorded at that step's exact time (never drifting).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safeplan/scenario/scenario.hpp"
#include "safeplan/sim/commanded_trajectory.hpp"
#include "safeplan/sim/measurement.hpp"
#include "safeplan/sim/physics_world.hpp"
#include "safeplan/ompl/plan_file.hpp"
#include "safeplan/sim/time_parameterization.hpp"

namespace safeplan::sim {

struct SimulationOptions {
  PhysicsOptions physics;
  double control_rate = 240.0;  ///< [Hz] measurement rate
  /// [s] how long to simulate; < 0: the scenario's simulation.duration, and when that is 0, the
  /// trajectory's duration plus settle_time.
  double duration = -1.0;
  double settle_time = 0.5;           ///< [s] after the trajectory, for the motors to come to rest
  double proximity_threshold = 0.2;   ///< [m] "near a person" for the time-near summary
  double velocity_scale = 1.0;        ///< share of the URDF velocity limits the trajectory uses, (0, 1]
  /// The URDF gives no acceleration limits: a_max = acceleration_per_velocity * v_max [1/s]
  /// (2: full speed within half a second).
  double acceleration_per_velocity = 2.0;
  double goal_tolerance = 0.02;       ///< [rad] every group joint this near the goal at the end
  /// Time-optimal along blends the planner's model checked (default), or rest to rest.
  TrajectoryOptions trajectory;
  DistanceModel distance_model = DistanceModel::Exact;
};

/// The robot's contacts during one control step, impulses summed over its physics steps.
struct ContactRecord {
  double time = 0.0;  ///< [s] the control step's time
  std::string link;
  std::string other;
  double impulse = 0.0;  ///< [N s]
};

struct StepRecord {
  double time = 0.0;            ///< [s]
  Eigen::VectorXd q;            ///< simulated group joints [rad]
  Eigen::VectorXd q_desired;    ///< trajectory at `time` [rad]
  StepMeasurement measurement;
  std::vector<ContactRecord> contacts;
  double tracking_error = 0.0;  ///< [rad] max over joints of |q - q_desired|
  /// [m] the simulated arm's weighted clearance (Eq. 3) in the scene the plan was made for:
  /// the planner's model, its obstacles and people where they were planned (issue 14: is the
  /// executed trajectory as safe as the plan says?). NaN without a model (one waypoint).
  double executed_clearance = 0.0;
};

struct ContactSummary {
  std::string link, other;
  double first_time = 0.0, last_time = 0.0;  ///< [s]
  double total_impulse = 0.0;                ///< [N s]
  std::size_t steps = 0;                     ///< control steps with this contact
};

/// A self-contact of the robot (a checked self-collision pair in contact, measured exactly at
/// the simulated configuration; Bullet does not collide the robot with itself).
struct SelfContactSummary {
  std::string link, other;
  double first_time = 0.0, last_time = 0.0;  ///< [s]
  std::size_t steps = 0;                     ///< control steps in contact
};

struct BalloonSummary {
  std::string name;
  double max_displacement = 0.0;    ///< [m] of the centre from its rest position
  double final_displacement = 0.0;  ///< [m]
};

struct SimulationSummary {
  std::array<PairDistance, 4> min_clearance;  ///< per ObstacleCategory over the run
  std::array<double, 4> min_clearance_time{};  ///< [s] when
  PairDistance min_weighted;
  double min_weighted_time = 0.0;
  double max_awareness = 0.0;                  ///< [rad] over people, the group's tips and time
  std::vector<double> max_awareness_per_human; ///< [rad] over the tips and time
  std::vector<double> max_awareness_per_tip;   ///< [rad] over people and time, JointGroup::tipLinks() order
  double time_near_humans = 0.0;               ///< [s] with any human part nearer than the threshold
  std::vector<ContactSummary> contacts;
  std::vector<SelfContactSummary> self_contacts;
  std::vector<BalloonSummary> balloons;
  double tracking_rms = 0.0;                   ///< [rad] over steps and joints
  double tracking_max = 0.0;                   ///< [rad]
  bool goal_reached = false;
  double goal_error = 0.0;                     ///< [rad] max over joints at the end
  double duration = 0.0;                       ///< [s] simulated
  double trajectory_duration = 0.0;            ///< [s]
  /// [m] the plan's weighted clearance (Eq. 7, layer 1) and a lower bound on the commanded
  /// curve's, both by the planner's model (CommandedTrajectory); min_weighted is what the
  /// simulated arm measured. Unset for a plan the model finds invalid.
  std::optional<double> plan_weighted_clearance, trajectory_weighted_clearance;
  /// [m] the smallest StepRecord::executed_clearance; unset without a model.
  std::optional<double> executed_weighted_clearance;
  std::size_t blends = 0, blends_reduced = 0, blends_removed = 0;
};

class Simulation {
 public:
  /// `scenario` must outlive this, and no other Simulation of it may live meanwhile: the
  /// measurement moves the scenario's engine's obstacles to the world's poses while it lives
  /// (a second one may find the engine not matching the scenario: std::logic_error).
  /// Throws InputError (naming the plan file) when the plan's first waypoint is not the
  /// scenario's start or the plan cannot be timed, or std::invalid_argument for bad options.
  Simulation(const Scenario& scenario, const PlanPath& plan, SimulationOptions options = {});

  const SimulationOptions& options() const { return options_; }
  const JointTrajectory& trajectory() const { return *commanded_.trajectory; }
  /// The trajectory with the plan's and the curve's clearance and what was blended.
  const CommandedTrajectory& commanded() const { return commanded_; }
  const PhysicsWorld& world() const { return world_; }
  const Measurement& measurement() const { return measurement_; }
  double duration() const { return duration_; }
  double time() const { return world_.time(); }
  bool finished() const;
  /// One control step (several physics steps), then a measurement. No-op when finished.
  void advance();
  /// advance() until finished().
  void run();
  const std::vector<StepRecord>& steps() const { return steps_; }
  SimulationSummary summary() const;

 private:
  void record(std::vector<ContactRecord> contacts);
  const Scenario& scenario_;
  SimulationOptions options_;
  CommandedTrajectory commanded_;
  std::unique_ptr<CostWorkspace> plan_ws_;  // for commanded_.model
  PhysicsWorld world_;
  Measurement measurement_;
  double duration_ = 0.0;
  long long physics_steps_ = 0;
  long long control_steps_ = 0;
  TrajectoryPoint target_;
  std::vector<StepRecord> steps_;
  std::vector<double> max_balloon_displacement_;
};

}  // namespace safeplan::sim
