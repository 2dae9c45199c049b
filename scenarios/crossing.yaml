# People walking across the workspace (issue 11): the balloons scenario's task (Baxter's
# right arm between two balloons on rods) as it was before issue 12 closed the ring of
# balloons round the shoulder (balloons.yaml), with alice standing in front of the robot as in
# balloons.yaml and carol walking across the front of the workspace, past the balloons, in
# 10 s. The planner sees the people where they are at t = 0 (carol still 2 m to the right);
# the simulation plays carol's walk while the robot moves, and measures how near she came.
# scenarios/batches/walking.yaml varies where and when she walks.
# Root frame `base` (x forward, y left, z up); the floor is at z = -0.92; metres, radians.
robot:
  urdf: robots/baxter/baxter.urdf
  base: base
  tips: [right_gripper]

# Start, goal and balloons as balloons.yaml had them before the ring, chosen there (with bob in
# the scene instead of carol; the goal is still balloons.yaml's); here they keep 0.398 m and
# 0.368 m (planner's model; carol is 2 m away at t = 0). The walks of batches/walking.yaml
# are about the people, so this task keeps its old, easier world.
# Endpoints: at each gripper position the free inverse-kinematics solution with the largest
# weighted clearance (people included) among those with every joint at least 0.1 rad inside
# its limits (the solutions ranked above it each have a joint at a limit):
#   start: gripper at (0.75, 0.13, 0.15), 0.60 m left of balloon_near, 0.21 m below its centre:
#     safeplan ik OLD_BALLOONS --link right_gripper --position 0.75,0.13,0.15 \
#       --position-tolerance 0.02 --attempts 80 --keep 40     -> 4th, weighted clearance 0.4055 m
#   goal: gripper at (0.20, -0.95, 0.30), right of balloon_far's rod, below the balloon:
#     safeplan ik OLD_BALLOONS --link right_gripper --position 0.2,-0.95,0.3 \
#       --position-tolerance 0.02 --attempts 80 --keep 40     -> 2nd, weighted clearance 0.3692 m
#   (OLD_BALLOONS: balloons.yaml before the ring, `git show ae59d97:scenarios/balloons.yaml`
#   saved in scenarios/, where its relative URDF path resolves;
#   safeplan ik measures with the exact model; the planner's sphere model gives 0.398 and 0.368.)
start: {right_s0: 1.26349, right_s1: -0.822441, right_e0: 0.556396, right_e1: 1.64909,
        right_w0: 1.61447, right_w1: -1.14227, right_w2: -2.20516}
goal:
  joints: {right_s0: -1.5067, right_s1: -0.849792, right_e0: 0.541774, right_e1: 2.28597,
           right_w0: -1.03664, right_w1: -1.20698, right_w2: -2.37745}

obstacles:
  # Each rod stands on the floor and reaches the balloon's lowest point.
  - {name: balloon_near, category: object, shape: sphere, radius: 0.13, position: [0.75, -0.47, 0.36]}
  - {name: rod_near, category: object, shape: cylinder, radius: 0.005, length: 1.15, position: [0.75, -0.47, -0.345]}
  - {name: balloon_far, category: object, shape: sphere, radius: 0.13, position: [0.51, -0.65, 0.87]}
  - {name: rod_far, category: object, shape: cylinder, radius: 0.005, length: 1.66, position: [0.51, -0.65, -0.09]}

floor_z: -0.92
humans:
  # Facing the robot 1.3 m in front of it, looking slightly down at the workspace.
  - {name: alice, height: 1.70, feet: [1.30, -0.60], heading: 3.14159, head: {yaw: 0.0, pitch: 0.35}}
  # Walks from the robot's right to its left 1.05 m in front of it (0.25 m/s), looking
  # ahead and then at the robot as she passes.
  - name: carol
    height: 1.65
    feet: [1.05, -2.0]
    heading: 1.5708
    head: {yaw: 0.0, pitch: 0.2}
    timeline:
      - {time: 0.0, feet: [1.05, -2.0], heading: 1.5708, head: {yaw: 0.0, pitch: 0.2}}
      - {time: 4.0, feet: [1.05, -1.0], heading: 1.5708, head: {yaw: 0.8, pitch: 0.3}}
      - {time: 6.0, feet: [1.05, -0.5], heading: 1.5708, head: {yaw: 1.2, pitch: 0.3}}
      - {time: 10.0, feet: [1.05, 0.5], heading: 1.5708, head: {yaw: 0.0, pitch: 0.2}}

awareness: {threshold: 2.0, resolution: 0.02}
planner: {alpha: [0.7, 0.3], epsilon: 0.01, time: 1.0, threads: 2, seed: 1}
simulation:
  duration: 0
  camera: {position: [2.6, -2.4, 1.1], target: [0.6, -0.7, 0.0], fov: 0.9}
  # In the simulation each balloon and its rod are one light body hinged at the floor, held
  # upright by a torsional spring: touched, it swings and comes back (issue 5).
  balloons:
    - {balloon: balloon_near, rod: rod_near, mass: 0.02, stiffness: 1.0, damping: 0.05}
    - {balloon: balloon_far, rod: rod_far, mass: 0.02, stiffness: 1.0, damping: 0.05}
