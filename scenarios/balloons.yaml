# The paper's validation scenario (§6.3, Fig. 11): Baxter's right arm moves between two
# joint configurations on the sides of two balloons tethered to the floor by thin rods,
# among three more, with two people standing in the workspace. The rods are obstacles too.
# Root frame `base` (x forward, y left, z up); the floor is at z = -0.92; metres, radians.
#
# balloon_near (the start's side) floats at shoulder height in front of the arm, balloon_far
# (the goal's side) high up in front of the right shoulder on a 1.66 m rod. Three more close
# the ring round the right shoulder that every way from the start to the goal crosses (the
# arm sweeps from the front, s0 = 1.53, to the right, s0 = -1.51): balloon_above hangs over
# the shoulder and balloon_upper between it and balloon_far, both on strings from the
# ceiling, and balloon_low stands low in front of the pedestal. Every way then passes one of
# them, or their rods, close: over the head, between the ring and the robot (the arm folded
# in), through the ring or below it. The start keeps 0.382 m and the goal 0.361 m of weighted
# clearance (people included, the planner's model); the best path clearance alone found in
# searches of 1 to 10 minutes keeps 0.170 m, so the ends keep at least 2.1 times the best
# path and the planner, not the endpoints, decides the cost. The numbers, and how they were measured:
# scenarios/README.md, "How the endpoints were chosen".
robot:
  urdf: robots/baxter/baxter.urdf
  base: base
  tips: [right_gripper]

# Endpoints: at each gripper position the free inverse-kinematics solution with the largest
# weighted clearance (people included) among those with every joint at least 0.1 rad inside
# its limits (the solutions ranked above it each have a joint at a limit):
#   start: gripper at (0.75, 0.13, 0.15), 0.60 m left of balloon_near, 0.21 m below its centre:
#     safeplan ik scenarios/balloons.yaml --link right_gripper --position 0.75,0.13,0.15 \
#       --position-tolerance 0.02 --attempts 80 --keep 40     -> 2nd, weighted clearance 0.3846 m
#   goal: gripper at (0.20, -0.95, 0.30), right of balloon_far's rod, below the balloon:
#     safeplan ik scenarios/balloons.yaml --link right_gripper --position 0.2,-0.95,0.3 \
#       --position-tolerance 0.02 --attempts 80 --keep 40     -> 2nd, weighted clearance 0.3689 m
#   (safeplan ik measures with the exact model; the planner's sphere model gives 0.382 and 0.361.
#   Both ends' upper shoulder, which turns only with s0, keeps 0.385 m from balloon_low.)
start: {right_s0: 1.529502, right_s1: -0.627195, right_e0: -0.461227, right_e1: 0.726587,
        right_w0: 0.289362, right_w1: 1.476371, right_w2: 1.47116}
goal:
  joints: {right_s0: -1.5067, right_s1: -0.849792, right_e0: 0.541774, right_e1: 2.28597,
           right_w0: -1.03664, right_w1: -1.20698, right_w2: -2.37745}

obstacles:
  # Each rod stands on the floor and reaches the balloon's lowest point; each string hangs
  # from the ceiling (z = 1.60, 2.52 m above the floor) to the balloon's highest point.
  - {name: balloon_near, category: object, shape: sphere, radius: 0.13, position: [0.75, -0.47, 0.36]}
  - {name: rod_near, category: object, shape: cylinder, radius: 0.005, length: 1.15, position: [0.75, -0.47, -0.345]}
  - {name: balloon_far, category: object, shape: sphere, radius: 0.13, position: [0.51, -0.65, 0.87]}
  - {name: rod_far, category: object, shape: cylinder, radius: 0.005, length: 1.66, position: [0.51, -0.65, -0.09]}
  # The three that close the ring round the right shoulder (see the header):
  - {name: balloon_above, category: object, shape: sphere, radius: 0.13, position: [0.127, -0.288, 1.147]}
  - {name: string_above, category: object, shape: cylinder, radius: 0.005, length: 0.323, position: [0.127, -0.288, 1.4385]}
  - {name: balloon_upper, category: object, shape: sphere, radius: 0.13, position: [0.30, -0.504, 1.02]}
  - {name: string_upper, category: object, shape: cylinder, radius: 0.005, length: 0.45, position: [0.30, -0.504, 1.375]}
  - {name: balloon_low, category: object, shape: sphere, radius: 0.13, position: [0.513, -0.468, -0.145]}
  - {name: rod_low, category: object, shape: cylinder, radius: 0.005, length: 0.645, position: [0.513, -0.468, -0.5975]}
floor_z: -0.92
humans:
  # Facing the robot 1.3 m in front of it, looking slightly down at the workspace.
  - {name: alice, height: 1.70, feet: [1.30, -0.60], heading: 3.14159, head: {yaw: 0.0, pitch: 0.35}}
  # At the right of the workspace, facing +y; walks a little closer and turns her head.
  - name: bob
    height: 1.80
    feet: [0.35, -1.75]
    heading: 1.5708
    head: {yaw: 0.0, pitch: 0.3}
    timeline:
      - {time: 0.0, feet: [0.35, -1.75], heading: 1.5708, head: {yaw: 0.0, pitch: 0.3}}
      - {time: 4.0, feet: [0.45, -1.55], heading: 1.5708, head: {yaw: 0.5, pitch: 0.3}}
      - {time: 8.0, feet: [0.45, -1.55], heading: 1.2, head: {yaw: 0.0, pitch: 0.2}}

awareness: {threshold: 2.0, resolution: 0.02}
# range: the steering step [rad]. This scene has room: 2 rad gives more clearance at every
# planning time than the 0.7 rad default (README, "The steering step").
planner: {alpha: [0.7, 0.3], epsilon: 0.01, time: 1.0, threads: 2, seed: 1, range: 2.0}
simulation:
  duration: 0
  camera: {position: [3.0, -2.8, 1.4], target: [0.4, -0.5, 0.35], fov: 0.9}
  # In the simulation each balloon and its rod are one light body hinged at the floor, held
  # upright by a torsional spring: touched, it swings and comes back (issue 5).
  balloons:
    - {balloon: balloon_near, rod: rod_near, mass: 0.02, stiffness: 1.0, damping: 0.05}
    - {balloon: balloon_far, rod: rod_far, mass: 0.02, stiffness: 1.0, damping: 0.05}
    - {balloon: balloon_above, rod: string_above, mass: 0.02, stiffness: 1.0, damping: 0.05}
    - {balloon: balloon_upper, rod: string_upper, mass: 0.02, stiffness: 1.0, damping: 0.05}
    - {balloon: balloon_low, rod: rod_low, mass: 0.02, stiffness: 1.0, damping: 0.05}
