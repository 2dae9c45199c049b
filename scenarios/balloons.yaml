# The paper's validation scenario (§6.3, Fig. 11): Baxter's right arm moves between two
# joint configurations on the sides of two balloons tethered to the floor by thin rods,
# with two people standing in the workspace. The rods are obstacles too.
# Root frame `base` (x forward, y left, z up); the floor is at z = -0.92; metres, radians.
robot:
  urdf: robots/baxter/baxter_primitive.urdf
  base: base
  tips: [right_gripper]

# The gripper starts left of the near balloon (at about (0.72, -0.32, 0.22)) and ends right
# of the far one (about (0.60, -1.10, 0.30)); both configurations were found by inverse
# kinematics as the free ones with the largest clearance.
start: {right_s0: 0.187764, right_s1: -0.974003, right_e0: 0.799217, right_e1: 2.16558,
        right_w0: -2.17295, right_w1: 0.749765, right_w2: -1.38327}
goal:
  joints: {right_s0: -0.482604, right_s1: 0.110577, right_e0: 2.32471, right_e1: 0.0406302,
           right_w0: -1.06678, right_w1: 0.868917, right_w2: 0.74015}

obstacles:
  - {name: balloon_near, category: object, shape: sphere, radius: 0.12, position: [0.75, -0.55, 0.20]}
  - {name: rod_near, category: object, shape: cylinder, radius: 0.005, length: 1.00, position: [0.75, -0.55, -0.42]}
  - {name: balloon_far, category: object, shape: sphere, radius: 0.12, position: [0.75, -0.95, 0.20]}
  - {name: rod_far, category: object, shape: cylinder, radius: 0.005, length: 1.00, position: [0.75, -0.95, -0.42]}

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
    - {balloon: balloon_near, rod: rod_near, mass: 0.02, stiffness: 1.0, damping: 0.05}
    - {balloon: balloon_far, rod: rod_far, mass: 0.02, stiffness: 1.0, damping: 0.05}
