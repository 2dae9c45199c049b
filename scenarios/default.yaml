# The default scene: Baxter's right arm above a table with a few objects.
# All poses are in the robot's root frame `base` (x forward, y left, z up), metres, radians.
# The floor is about 0.92 m below `base` (FACTS §0); the table top is at z = -0.20.
robot:
  urdf: robots/baxter/baxter.urdf
  base: base
  tips: [right_gripper]

obstacles:
  - {name: table, category: object, shape: box, size: [0.70, 1.40, 0.04], position: [0.85, -0.30, -0.22], rpy: [0, 0, 0]}
  - {name: crate, category: object, shape: box, size: [0.20, 0.20, 0.20], position: [0.75, -0.30, -0.10], rpy: [0, 0, 0.3]}
  - {name: balloon, category: object, shape: sphere, radius: 0.12, position: [0.85, -1.15, 0.45]}
  - {name: rod, category: object, shape: cylinder, radius: 0.008, length: 0.53, position: [0.85, -1.15, 0.065]}
  - {name: handle, category: object, shape: capsule, radius: 0.03, length: 0.30, position: [0.60, -0.60, -0.15], quaternion: [0, 0.7071068, 0, 0.7071068]}
