# Handover (paper Fig. 1 and Fig. 19): a person faces the robot and holds out her right
# hand; the goal is an end-effector pose just in front of the hand, the gripper pointing at
# it. The goal is a pose, so the planner gets its goal configurations from inverse
# kinematics. Root frame `base` (x forward, y left, z up), floor at z = -0.92.
robot:
  urdf: robots/baxter/baxter.urdf
  base: base
  tips: [right_gripper]

start: {right_s0: 0.0, right_s1: -0.55, right_e0: 0.0, right_e1: 0.75, right_w0: 0.0, right_w1: 1.26, right_w2: 0.0}
goal:
  # The gripper's tool point (between its fingertips) 13 cm short of carol's right fingertip,
  # which is at (0.708, -0.281, 0.303), the gripper's z axis pointing at it. Straight ahead
  # (z along +x, the position 0.578, -0.281, 0.303) is out of reach since the tool point sits
  # 0.158 m past the hand: directly in front of the right shoulder the wrist would have to
  # come within 0.3 m of it, and `safeplan ik` finds no configuration there even with no
  # obstacles at all (nor pitched 15 degrees down). Turned 15 degrees about z, so that the
  # gripper comes in a little from the robot's right, it is reachable and free (30 of 100 IK
  # searches; weighted clearance 0.109 m, to carol's forearm):
  #   safeplan ik scenarios/handover.yaml --link right_gripper --position 0.582,-0.315,0.303 \
  #     --rpy 0,1.5708,0.2618 --orientation-tolerance 0.3 --position-tolerance 0.02 --attempts 100
  pose: {link: right_gripper, position: [0.582, -0.315, 0.303], rpy: [0.0, 1.5708, 0.2618],
         position_tolerance: 0.02, orientation_tolerance: 0.3}

floor_z: -0.92
humans:
  - name: carol
    height: 1.65
    feet: [1.40, -0.45]
    heading: 3.14159
    right_arm: {shoulder_flexion: 1.1, shoulder_abduction: 0.0, elbow_flexion: 0.5}
    head: {yaw: 0.0, pitch: 0.4}

awareness: {threshold: 2.0, resolution: 0.02}
planner: {alpha: [0.7, 0.3], epsilon: 0.01, time: 1.0, threads: 2, seed: 1}
simulation:
  camera: {position: [2.4, 1.2, 1.0], target: [0.7, -0.4, 0.1], fov: 0.9}
