# The paper's validation scene (§6.3, Fig. 11): Baxter's right arm works between two
# balloons tethered to the floor by thin rods, with two people standing in the workspace.
# Root frame `base` (x forward, y left, z up); the floor is at z = -0.92; metres, radians.
#
# This is the scene part of the scenario (robot and obstacles); the scenario format of
# issue 3 adds the start and goal configurations, the humans as parametric models with
# their gaze, and the planner settings. Until then the people are given part by part
# (head sphere, torso and limb capsules, proportions of Drillis & Contini for a 1.75 m
# person standing with the arms down): alice faces the robot 1.25 m in front of it, bob
# stands at the right of the workspace facing +y.
robot:
  urdf: robots/baxter/baxter.urdf
  base: base
  tips: [right_gripper]

obstacles:
  - {name: balloon_near, category: object, shape: sphere, radius: 0.12, position: [0.90, -0.45, 0.20]}
  - {name: rod_near, category: object, shape: cylinder, radius: 0.005, length: 1.00, position: [0.90, -0.45, -0.42]}
  - {name: balloon_far, category: object, shape: sphere, radius: 0.12, position: [0.90, -1.00, 0.20]}
  - {name: rod_far, category: object, shape: cylinder, radius: 0.005, length: 1.00, position: [0.90, -1.00, -0.42]}
  - {name: alice/head, category: head, shape: sphere, radius: 0.11, position: [1.25, -0.6, 0.716]}
  - {name: alice/torso, category: torso, shape: capsule, radius: 0.14, length: 0.40, position: [1.25, -0.6, 0.2595]}
  - {name: alice/left_upper_arm, category: limb, shape: capsule, radius: 0.045, length: 0.235, position: [1.25, -0.81, 0.3485]}
  - {name: alice/left_forearm, category: limb, shape: capsule, radius: 0.04, length: 0.365, position: [1.25, -0.81, -0.036]}
  - {name: alice/left_thigh, category: limb, shape: capsule, radius: 0.07, length: 0.289, position: [1.25, -0.69, -0.207]}
  - {name: alice/left_shank, category: limb, shape: capsule, radius: 0.05, length: 0.33, position: [1.25, -0.69, -0.637]}
  - {name: alice/right_upper_arm, category: limb, shape: capsule, radius: 0.045, length: 0.235, position: [1.25, -0.39, 0.3485]}
  - {name: alice/right_forearm, category: limb, shape: capsule, radius: 0.04, length: 0.365, position: [1.25, -0.39, -0.036]}
  - {name: alice/right_thigh, category: limb, shape: capsule, radius: 0.07, length: 0.289, position: [1.25, -0.51, -0.207]}
  - {name: alice/right_shank, category: limb, shape: capsule, radius: 0.05, length: 0.33, position: [1.25, -0.51, -0.637]}
  - {name: bob/head, category: head, shape: sphere, radius: 0.11, position: [0.45, -1.45, 0.716]}
  - {name: bob/torso, category: torso, shape: capsule, radius: 0.14, length: 0.40, position: [0.45, -1.45, 0.2595]}
  - {name: bob/left_upper_arm, category: limb, shape: capsule, radius: 0.045, length: 0.235, position: [0.24, -1.45, 0.3485]}
  - {name: bob/left_forearm, category: limb, shape: capsule, radius: 0.04, length: 0.365, position: [0.24, -1.45, -0.036]}
  - {name: bob/left_thigh, category: limb, shape: capsule, radius: 0.07, length: 0.289, position: [0.36, -1.45, -0.207]}
  - {name: bob/left_shank, category: limb, shape: capsule, radius: 0.05, length: 0.33, position: [0.36, -1.45, -0.637]}
  - {name: bob/right_upper_arm, category: limb, shape: capsule, radius: 0.045, length: 0.235, position: [0.66, -1.45, 0.3485]}
  - {name: bob/right_forearm, category: limb, shape: capsule, radius: 0.04, length: 0.365, position: [0.66, -1.45, -0.036]}
  - {name: bob/right_thigh, category: limb, shape: capsule, radius: 0.07, length: 0.289, position: [0.54, -1.45, -0.207]}
  - {name: bob/right_shank, category: limb, shape: capsule, radius: 0.05, length: 0.33, position: [0.54, -1.45, -0.637]}
