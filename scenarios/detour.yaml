# A scenario with room to optimise (issue 11): the paper's people (alice, bob) and one
# balloon on its rod standing across the straight way from the start to the goal, where the
# old balloons.yaml had its two. The ends keep 0.249 m and 0.287 m (weighted clearance, the
# planner's model); in the file's 1 s a path's cost is set by how it goes round the balloon
# (0.03-0.11 m over seeds 1-5), and only given 20 s does it reach the start's 0.24 m.
# Root frame `base` (x forward, y left, z up); the floor is at z = -0.92; metres, radians.
robot:
  urdf: robots/baxter/baxter.urdf
  base: base
  tips: [right_gripper]

# Endpoints: at each gripper position the free inverse-kinematics solution with the largest
# weighted clearance (people included) among those with every joint at least 0.1 rad inside
# its limits (as in balloons.yaml; these are the positions the old balloons.yaml used):
#   start: gripper at (0.72, -0.32, 0.22):
#     safeplan ik scenarios/detour.yaml --link right_gripper --position 0.72,-0.32,0.22 \
#       --position-tolerance 0.02 --attempts 80 --keep 40     -> 6th, weighted clearance 0.2506 m
#   goal: gripper at (0.60, -1.10, 0.30):
#     safeplan ik scenarios/detour.yaml --link right_gripper --position 0.6,-1.1,0.3 \
#       --position-tolerance 0.02 --attempts 80 --keep 40     -> 1st, weighted clearance 0.2897 m
start: {right_s0: -0.0886811, right_s1: -1.06236, right_e0: 1.30782, right_e1: 1.93083,
        right_w0: 1.9987, right_w1: -1.03762, right_w2: 2.05765}
goal:
  joints: {right_s0: -0.0937756, right_s1: -0.730358, right_e0: -0.60784, right_e1: 1.15495,
           right_w0: -1.5599, right_w1: -0.890083, right_w2: -0.286073}

obstacles:
  # Across the straight way from the start to the goal, 0.39 m from each end of the gripper's path.
  - {name: balloon, category: object, shape: sphere, radius: 0.12, position: [0.80, -0.71, 0.25]}
  - {name: rod, category: object, shape: cylinder, radius: 0.005, length: 1.05, position: [0.80, -0.71, -0.395]}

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
planner: {alpha: [0.7, 0.3], epsilon: 0.01, time: 1.0, threads: 2, seed: 1}
simulation:
  duration: 0
  camera: {position: [2.6, -2.4, 1.1], target: [0.6, -0.7, 0.0], fov: 0.9}
  # In the simulation each balloon and its rod are one light body hinged at the floor, held
  # upright by a torsional spring: touched, it swings and comes back (issue 5).
  balloons:
    - {balloon: balloon, rod: rod, mass: 0.02, stiffness: 1.0, damping: 0.05}
