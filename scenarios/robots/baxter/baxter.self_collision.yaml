# baxter.self_collision.yaml - the complete list of link pairs of baxter.urdf (the
# complete model: grippers, the torso and pedestal pieces, one head sphere) that the
# self-collision check skips. The only pairs skipped without being listed are those
# with no joint of the group between them (the hand, its gripper base and fingers):
# their relative pose never changes, so checking them cannot tell configurations
# apart (safeplan::selfCollisionPairs). Every other pair not listed here is checked,
# and the order inside a pair does not matter. The hand / gripper / finger pairs
# below are kept as a record of why they may not be checked.
#
# Only links with collision geometry appear: torso, pedestal, head, and per arm
# upper_shoulder, lower_shoulder, upper_elbow, upper_elbow_visual, lower_elbow,
# upper_forearm, upper_forearm_visual, lower_forearm, wrist, hand, gripper_base and
# the two fingers (r_/l_gripper_l_finger, r_/l_gripper_r_finger).
#
# Rule for an exemption (a pair is listed only for one of these reasons):
#   adjacent   - joined by a joint, directly or through links that carry no
#                geometry (arm_mount), or two links hung on the same parent at
#                the same joint (upper_elbow / upper_elbow_visual on
#                lower_shoulder, upper_forearm / upper_forearm_visual on
#                lower_elbow). The gripper base and its fingers are fixed to the
#                hand and to each other: they always touch.
#   mounting   - a *_visual cylinder and the link beyond the next joint: the
#                cylinders overlap in every configuration because of how the
#                model is built.
#   static     - neither link moves with an arm (torso, pedestal, head at
#                head_pan = 0): no arm motion can change whether they touch.
#   one joint  - two links on either side of one joint housing whose cylinders
#                overlap over much of that joint's range (and in the standard
#                poses) although the real links do not: upper_shoulder /
#                upper_elbow across s1 (in contact in 73 % of the samples),
#                upper_elbow_visual / upper_forearm across e1 (26 %),
#                upper_forearm_visual / wrist across w1 (54 %; neutral has
#                w1 = 1.26). Whether they meet depends on that one joint only,
#                and its limits already keep the real links apart.
# A pair is NOT exempted because it rarely meets: forearm, wrist, hand, gripper and
# fingers versus torso, pedestal, head and the other arm all stay checked. Unlike
# the primitive model, torso / lower_shoulder is checked: the real torso pieces
# leave the s1 housing free (0 of 20000 samples in contact).
#
# How it was checked: `safeplan self-pairs baxter.urdf --samples 20000` (exact
# model, nothing exempt, both arms uniform within their limits, seed 1). The pairs
# in contact in all 20000 samples are exactly the adjacent ones that touch and the
# two mounting pairs per arm; every other pair is free in some sample (the one-joint
# pairs in the fractions above). `safeplan self-pairs baxter.urdf --q ...` at zero,
# neutral, untuck and tuck (FACTS.md section 5) reports only exempt pairs.
urdf: baxter.urdf
exempt:
  # --- body ---
  - {links: [torso, pedestal], reason: "static: fixed at identity, the pieces share the seam at z = -0.061"}
  - {links: [head, torso], reason: "static at head_pan = 0 (not an arm joint): the head sphere rests on the trunk piece"}
  - {links: [head, pedestal], reason: "static: neither moves with an arm"}

  # --- right arm ---
  - {links: [torso, right_upper_shoulder], reason: "adjacent via right_arm_mount: the s0 column stands on the shoulder piece"}
  - {links: [right_upper_shoulder, right_lower_shoulder], reason: "adjacent: joint right_s1"}
  - {links: [right_lower_shoulder, right_upper_elbow], reason: "adjacent: joint right_e0"}
  - {links: [right_lower_shoulder, right_upper_elbow_visual], reason: "adjacent: fixed joint right_e0_fixed"}
  - {links: [right_upper_elbow, right_upper_elbow_visual], reason: "adjacent: siblings on right_lower_shoulder at e0"}
  - {links: [right_upper_elbow, right_lower_elbow], reason: "adjacent: joint right_e1"}
  - {links: [right_upper_elbow_visual, right_lower_elbow], reason: "mounting: upper-arm tube always overlaps the e1 housing"}
  - {links: [right_lower_elbow, right_upper_forearm], reason: "adjacent: joint right_w0"}
  - {links: [right_lower_elbow, right_upper_forearm_visual], reason: "adjacent: fixed joint right_w0_fixed"}
  - {links: [right_upper_forearm, right_upper_forearm_visual], reason: "adjacent: siblings on right_lower_elbow at w0"}
  - {links: [right_upper_forearm, right_lower_forearm], reason: "adjacent: joint right_w1"}
  - {links: [right_upper_forearm_visual, right_lower_forearm], reason: "mounting: forearm tube always overlaps the w1 housing"}
  - {links: [right_lower_forearm, right_wrist], reason: "adjacent: joint right_w2"}
  - {links: [right_wrist, right_hand], reason: "adjacent: fixed joint right_hand"}
  - {links: [right_hand, right_gripper_base], reason: "adjacent: fixed joint right_gripper_base, the gripper body sits on the flange"}
  - {links: [right_gripper_base, r_gripper_l_finger], reason: "adjacent: fixed joint r_gripper_l_finger_joint, the finger rides on the body"}
  - {links: [right_gripper_base, r_gripper_r_finger], reason: "adjacent: fixed joint r_gripper_r_finger_joint, the finger rides on the body"}
  - {links: [right_upper_shoulder, right_upper_elbow], reason: "one joint: cylinders overlap across the s1 housing"}
  - {links: [right_upper_elbow_visual, right_upper_forearm], reason: "one joint: cylinders overlap across the e1 housing"}
  - {links: [right_upper_forearm_visual, right_wrist], reason: "one joint: cylinders overlap across the w1 housing"}

  # --- left arm ---
  - {links: [torso, left_upper_shoulder], reason: "adjacent via left_arm_mount: the s0 column stands on the shoulder piece"}
  - {links: [left_upper_shoulder, left_lower_shoulder], reason: "adjacent: joint left_s1"}
  - {links: [left_lower_shoulder, left_upper_elbow], reason: "adjacent: joint left_e0"}
  - {links: [left_lower_shoulder, left_upper_elbow_visual], reason: "adjacent: fixed joint left_e0_fixed"}
  - {links: [left_upper_elbow, left_upper_elbow_visual], reason: "adjacent: siblings on left_lower_shoulder at e0"}
  - {links: [left_upper_elbow, left_lower_elbow], reason: "adjacent: joint left_e1"}
  - {links: [left_upper_elbow_visual, left_lower_elbow], reason: "mounting: upper-arm tube always overlaps the e1 housing"}
  - {links: [left_lower_elbow, left_upper_forearm], reason: "adjacent: joint left_w0"}
  - {links: [left_lower_elbow, left_upper_forearm_visual], reason: "adjacent: fixed joint left_w0_fixed"}
  - {links: [left_upper_forearm, left_upper_forearm_visual], reason: "adjacent: siblings on left_lower_elbow at w0"}
  - {links: [left_upper_forearm, left_lower_forearm], reason: "adjacent: joint left_w1"}
  - {links: [left_upper_forearm_visual, left_lower_forearm], reason: "mounting: forearm tube always overlaps the w1 housing"}
  - {links: [left_lower_forearm, left_wrist], reason: "adjacent: joint left_w2"}
  - {links: [left_wrist, left_hand], reason: "adjacent: fixed joint left_hand"}
  - {links: [left_hand, left_gripper_base], reason: "adjacent: fixed joint left_gripper_base, the gripper body sits on the flange"}
  - {links: [left_gripper_base, l_gripper_l_finger], reason: "adjacent: fixed joint l_gripper_l_finger_joint, the finger rides on the body"}
  - {links: [left_gripper_base, l_gripper_r_finger], reason: "adjacent: fixed joint l_gripper_r_finger_joint, the finger rides on the body"}
  - {links: [left_upper_shoulder, left_upper_elbow], reason: "one joint: cylinders overlap across the s1 housing"}
  - {links: [left_upper_elbow_visual, left_upper_forearm], reason: "one joint: cylinders overlap across the e1 housing"}
  - {links: [left_upper_forearm_visual, left_wrist], reason: "one joint: cylinders overlap across the w1 housing"}
