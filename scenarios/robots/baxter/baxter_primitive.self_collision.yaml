# baxter_primitive.self_collision.yaml - the complete list of link pairs of baxter_primitive.urdf that
# the self-collision check skips. The only pairs skipped without being listed are
# those with no joint of the group between them (their relative pose never changes:
# safeplan::selfCollisionPairs). Every other pair not listed here is checked, and the
# order inside a pair does not matter.
#
# Only links with collision geometry appear: torso, pedestal, the two head
# spheres (collision_head_link_1/2), and per arm upper_shoulder, lower_shoulder,
# upper_elbow, upper_elbow_visual, lower_elbow, upper_forearm,
# upper_forearm_visual, lower_forearm, wrist, hand.
#
# Rule for an exemption (a pair is listed only for one of these reasons):
#   adjacent   - joined by a joint, directly or through links that carry no
#                geometry (arm_mount), or two links hung on the same parent at
#                the same joint (upper_elbow / upper_elbow_visual on
#                lower_shoulder, upper_forearm / upper_forearm_visual on
#                lower_elbow).
#   mounting   - a *_visual cylinder and the link beyond the next joint: the
#                cylinders overlap in every configuration because of how the
#                model is built.
#   shoulder   - torso boxes versus the shoulder cylinders (FACTS.md section 2b):
#                the upper_shoulder column stands on the shoulder-block box, and
#                the lower_shoulder housing reaches into the chest box.
#   static     - both links are fixed to the base frame and overlap by
#                construction (head spheres with each other and with the torso).
#   one joint  - two links on either side of one joint housing whose cylinders
#                overlap over much of that joint's range (and in the standard
#                poses of FACTS.md section 5) although the real links do not:
#                upper_shoulder/upper_elbow across s1 (contact for s1 < -0.79 or
#                > 0.07), upper_elbow_visual/upper_forearm across e1 (e1 < 0 or
#                > 1.97), upper_forearm_visual/wrist across w1 (w1 < -0.72 or
#                > 0.98; neutral has 1.26). Whether they meet depends on that one
#                joint only, and its limits already keep the real links apart.
# A pair is NOT exempted just because it rarely meets: e.g. forearm, wrist or
# hand versus torso stays checked.
#
# How it was checked (throwaway script, not kept): exact signed distances
# between the primitives (support-function method, cylinders/boxes/spheres as
# in baxter.urdf) over 20000 uniform random configurations of both arms within
# the joint limits. The pairs in contact in ALL samples are exactly the
# adjacent ones that touch plus the two "mounting" pairs per arm; every other
# pair is free in some sample. upper_elbow / upper_elbow_visual never touch
# (5 mm axial gap) but are listed as siblings on the same joint.
urdf: baxter_primitive.urdf
exempt:
  # --- body ---
  - {links: [torso, pedestal], reason: "adjacent: fixed at identity, boxes share the seam at z = -0.0615"}
  - {links: [collision_head_link_1, collision_head_link_2], reason: "static: both head spheres fixed to base, always overlapping"}
  - {links: [collision_head_link_1, torso], reason: "static: head sphere fixed to base, overlaps the neck box"}
  - {links: [collision_head_link_2, torso], reason: "static: head sphere fixed to base, overlaps the neck box"}

  # --- right arm ---
  - {links: [torso, right_upper_shoulder], reason: "adjacent via right_arm_mount; shoulder: column stands on the shoulder block"}
  - {links: [torso, right_lower_shoulder], reason: "shoulder: s1 housing reaches into the chest box"}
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
  - {links: [right_upper_shoulder, right_upper_elbow], reason: "one joint: cylinders overlap across the s1 housing"}
  - {links: [right_upper_elbow_visual, right_upper_forearm], reason: "one joint: cylinders overlap across the e1 housing"}
  - {links: [right_upper_forearm_visual, right_wrist], reason: "one joint: cylinders overlap across the w1 housing"}

  # --- left arm (mirror of the right) ---
  - {links: [torso, left_upper_shoulder], reason: "adjacent via left_arm_mount; shoulder: column stands on the shoulder block"}
  - {links: [torso, left_lower_shoulder], reason: "shoulder: s1 housing reaches into the chest box"}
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
  - {links: [left_upper_shoulder, left_upper_elbow], reason: "one joint: cylinders overlap across the s1 housing"}
  - {links: [left_upper_elbow_visual, left_upper_forearm], reason: "one joint: cylinders overlap across the e1 housing"}
  - {links: [left_upper_forearm_visual, left_wrist], reason: "one joint: cylinders overlap across the w1 housing"}
