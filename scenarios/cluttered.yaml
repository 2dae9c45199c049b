# A narrow passage (paper §4.1): the gripper must reach through a 24 cm window in a wall.
# Inside the window no path can keep much clearance, so the clearance objective cannot
# dominate here the way it does in open space: the awareness term and the layer-2 values
# decide between paths. Root frame `base` (x forward, y left, z up), floor at z = -0.92.
robot:
  urdf: robots/baxter/baxter.urdf
  base: base
  tips: [right_gripper]

start: {right_s0: 0.0, right_s1: -0.55, right_e0: 0.0, right_e1: 0.75, right_w0: 0.0, right_w1: 1.26, right_w2: 0.0}
goal:
  # Through the window, 12 cm beyond the wall, gripper z along +x.
  pose: {position: [0.92, -0.60, 0.25], rpy: [0.0, 1.5708, 0.0], position_tolerance: 0.02, orientation_tolerance: 0.3}

# The wall (4 cm thick, x = 0.78 to 0.82) around a window y in [-0.72, -0.48], z in [0.13, 0.37].
obstacles:
  - {name: wall_left, category: object, shape: box, size: [0.04, 0.58, 1.30], position: [0.80, -0.19, 0.25]}
  - {name: wall_right, category: object, shape: box, size: [0.04, 0.58, 1.30], position: [0.80, -1.01, 0.25]}
  - {name: wall_top, category: object, shape: box, size: [0.04, 0.24, 0.53], position: [0.80, -0.60, 0.635]}
  - {name: wall_bottom, category: object, shape: box, size: [0.04, 0.24, 0.53], position: [0.80, -0.60, -0.135]}
  - {name: table, category: object, shape: box, size: [0.60, 1.40, 0.04], position: [0.45, -0.55, -0.30]}

floor_z: -0.92
humans:
  # Watching from the side of the wall.
  - {name: dave, height: 1.78, feet: [0.55, -1.70], heading: 1.5708, head: {yaw: -0.3, pitch: 0.35}}

awareness: {threshold: 2.0, resolution: 0.02}
planner: {alpha: [0.7, 0.3], epsilon: 0.01, time: 1.0, threads: 2, seed: 1}
