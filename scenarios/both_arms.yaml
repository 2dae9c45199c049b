# Both arms as one group (issue 12): Baxter's 14 joints planned, simulated and rendered
# together, the awareness taken at both grippers (the worst of the two). The balloons
# scenario's two-balloon scene (as crossing.yaml keeps it) with a third balloon on the left: the right arm moves from in front of the
# torso, left of the near balloon, out past the far one; at the same time the left arm moves
# the other way, from outside the left balloon to in front of the torso. The two people of
# balloons.yaml; alice faces the robot from its right side, so the left gripper is the one
# she sees worse.
# Root frame `base` (x forward, y left, z up); the floor is at z = -0.92; metres, radians.
robot:
  urdf: robots/baxter/baxter.urdf
  base: base
  tips: [right_gripper, left_gripper]

# Start and goal were found by inverse kinematics, the grippers pointing down (right start,
# left goal: at (0.68, -+0.15, 0.30)) or out and down (right goal at (0.45, -1.00, 0.45), left
# start at (0.55, 0.90, 0.45)), as the free ones with the most clearance for the primitive
# model (every link at least 0.25 m from the obstacles and the people, and a point 0.16 m
# beyond each hand at least 0.24 m, room for the gripper). With the complete model's gripper
# the nearest link is a finger: 0.222 m from balloon_near at the start, 0.195 m from
# balloon_far at the goal (exact model; `safeplan distance --model exact`). Alice sees the left
# gripper worse than the right one at both ends (1.09 and 0.82 rad against 0.58 and 0.43).
start: {right_s0: 0.253952, right_s1: -0.777732, right_e0: 1.17886, right_e1: 1.46106,
        right_w0: -0.736289, right_w1: 1.37591, right_w2: -2.46047,
        left_s0: -0.352109, left_s1: -1.02755, left_e0: 0.523041, left_e1: 1.20923,
        left_w0: 0.326688, left_w1: 0.873265, left_w2: -2.46786}
goal:
  joints: {right_s0: -0.82745, right_s1: -0.676833, right_e0: 1.32424, right_e1: 1.17404,
           right_w0: -1.55567, right_w1: 1.23571, right_w2: -0.459,
           left_s0: -0.199712, left_s1: -0.635706, left_e0: -1.36355, left_e1: 1.44511,
           left_w0: 0.904434, left_w1: 1.48723, left_w2: 2.41359}

obstacles:
  - {name: balloon_near, category: object, shape: sphere, radius: 0.12, position: [0.75, -0.55, 0.20]}
  - {name: rod_near, category: object, shape: cylinder, radius: 0.005, length: 1.00, position: [0.75, -0.55, -0.42]}
  - {name: balloon_far, category: object, shape: sphere, radius: 0.12, position: [0.75, -0.95, 0.20]}
  - {name: rod_far, category: object, shape: cylinder, radius: 0.005, length: 1.00, position: [0.75, -0.95, -0.42]}
  # The left arm's balloon, the near one's mirror image.
  - {name: balloon_left, category: object, shape: sphere, radius: 0.12, position: [0.75, 0.55, 0.20]}
  - {name: rod_left, category: object, shape: cylinder, radius: 0.005, length: 1.00, position: [0.75, 0.55, -0.42]}

floor_z: -0.92
humans:
  # Facing the robot 1.3 m in front of it, looking slightly down at the workspace.
  - {name: alice, height: 1.70, feet: [1.30, -0.60], heading: 3.14159, head: {yaw: 0.0, pitch: 0.35}}
  # At the right of the workspace, facing +y; walks a little closer and turns his head.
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
  # From the front left, above: both arms and all three balloons in view.
  camera: {position: [2.6, 0.4, 1.8], target: [0.5, -0.2, 0.0], fov: 1.0}
  balloons:
    - {balloon: balloon_near, rod: rod_near, mass: 0.02, stiffness: 1.0, damping: 0.05}
    - {balloon: balloon_far, rod: rod_far, mass: 0.02, stiffness: 1.0, damping: 0.05}
    - {balloon: balloon_left, rod: rod_left, mass: 0.02, stiffness: 1.0, damping: 0.05}
