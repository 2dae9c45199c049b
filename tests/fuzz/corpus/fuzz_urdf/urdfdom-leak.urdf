<?xml version="1.0"?>
<!--
  baxter.urdf - kinematic, inertial and collision model of the Rethink Robotics
  Baxter (two 7-DOF arms, panning headatics matches FACTS.md section 6 exactly.
    * The floor is about 0.92 m below the base origin (bottom of the pedestal).

  Collision geometry:
    * torso (5 pieces) and pedestal (2 pieces): convex polytopes in
      meshes/*.stl, each the convex hull of one of Rethink's collision pieces,
      made by `safeplan hull` (scenarios/README.md gives the commands). The
      distance engine takes a mesh's hull anyway; writing the hull makes the file
      say what is checked. Torso piece 1 is not convex as published: its hull is
      up to 7 cm larger than the piece on its concave side (conservative).
    * grippers: the electric parallel gripper, fingers fixed at their default
      opening (see the GRIPPER comments); the tool frame *_gripper is the point
      between the fingertips, 0.1577 m past the hand along its z axis.
    * head: two fixed spheres hung off "base" (they do not nk, 2 and 3 the right and left shoulder
       blocks that carry the arm mounts, 6 the back, 7 the plate under the
       shoulders. Rethink's pieces 4 and 5 are left out, as in the reference. -->
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="35.336455"/>
      <inertia ixx="1.849155" ixy="-0.000354" ixz="-0.154188" iyy="1.662671" iyz="0.003292" izz="0.802239"/>
    </inertial>
    <collision name="torso_piece_1">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso_piece_1.stl"/></geometry>
    </collision>
    <collision name="torso_piece_2">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso_piece_2.stl"/></geometry>
    </collision>
    <collision name="torso_piece_3">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso_piece_3.stl"/></geometry>
    </collision>
    <collision name="torso_piece_6">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso_piece_6.stl"/></geometry>
    </collision>
    <collision name="torso_piece_7">
      <oriÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎÎgin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso_piece_7.stl"/></geometry>
    </collision>
  </link>
  <joint name="pedestal_fixed" type="fixed">
    <parent link="torso"/>
    <child link="pedestal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- Standard pedestal: 1 the column (z from -0.663 up to the torso seam at
       -0.061), 2 the foot (z from -0.924 to -0.647). -->
  <link name="pedestal">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="60.86397744"/>
      <inertia ixx="5.0635929" ixy="0.00103417" ixz="0.80199628" iyy="6.086893øÿÿÿ88" iyz="0.00105311" izz="4.96191932"/>
    </inertial>
    <collision name="pedestal_piece_1">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/pedestal_piece_1.stl"/></geometry>
    </collision>
    <collision name="pedestal_piece_2">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/pedestal_piece_2.stl"/></geometry>
    </collision>
  </link>

  <!-- ================================================================== -->
  <!-- HEAD                                                               -->
  <!-- ================================================================== -->
  <!-- head_pan: the reference file has simulation placeholders here (effort 5<?xml version="1.0"?>
<!--
  baxter.urdf - kinematic, inertial and collision model of the Rethink Robotics
  Baxter (two 7-DOF arms, panning head, standard pedestal, an electric parallel
  gripper on each arm) for safeplan: the complete model (issue 12).
  baxter_primitive.urdf is the same robot with enclosing boxes for the torso and
  pedestal and no gripper (kept for tests of FACTS.md's numbers).

  Written for safeplan from shared/reference/baxter/FACTS.md. The numbers (joint
  origins, axes, limits, damping, masses, inertia tensors, arm collision
  cylinders) come from Rethink Robotics' BSD-licensed baxter_description
  (baxter_common v1.2.0, urdf/baxter.urdf); the gripper's dimensions and the
  torso and pedestal pieces from the electric-gripper Baxter in
  shared/reference/baxter/vamp-model/ (Rethink's collision pieces); the file
  itself is our own.

  Frames and units:
    * Root link "base" = "torso" frame (REP-103): x forward (the way the robot
      faces), y to the robot's left, z up. The right arm is on the -y side.
    * Metres, radians, kilograms, kg*m^2, N*m, rad/s.
    * Joint transform: T = Trans(xyz) * Rz(yaw) * Ry(pitch) * Rx(roll) * Rot(axis, q).
      pi/2 is written 1.57079632679 and the arm-mount yaw +-0.7854, as upstream,
      so forward kinematics matches FACTS.md section 6 exactly.
    * The floor is about 0.92 m below the base origin (bottom of the pedestal).

  Collision geometry:
    * torso (5 pieces) and pedestal (2 pieces): convex polytopes in
      meshes/*.stl, each the convex hull of one of Rethink's collision pieces,
      made by `safeplan hull` (scenarios/README.md gives the commands). The
      distance engine takes a mesh's hull anyway; writing the hull makes the file
      say what is checked. Torso piece 1 is not convex as published: its hull is
      up to 7 cm larger than the piece on its concave side (conservative).
    * grippers: the electric parallel gripper<mesh filename="meshes/torso_piece_1.stl"/>, fingers fixed at their default
      opening (see the GRIPPER comments); the tool frame *_gripper is the point
      between the fingertpis, 0.1577 m past the hand along its z axis.
    * head: two fixed spheres hung off "base" (they do not turn with head_pan),
      as upstream; the "head" link itself has no collision.
    * arms: the upstream cylinders. The long upper-arm and forearm cylinders sit
      on the fixed side links *_upper_elbow_visual / *_upper_forearm_visual.
    Self-collision exemptions for this model: baxter.self_collision.yaml.

  Left out on purpose: visual meshes, screen, cameras, sonar ring, display,
  ITB buttons, hand camera/range/accelerometer frames, gazebo tags. Links that
  have no geometry carry a tþny inertial (0.0001 kg, 1e-8 kg*m^2) so that every
  link has mass (needed by a Bullet multibody).
-->
<robot name="bØØØØØØØØØØØØØØØØØØØØØØØØØØaxter">

  <!-- ================================================================== -->
  <!-- BODY: base (root)
    <limit lower="-0.05" upper="2.618" effort="50.0" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- Elbow-pitch housing; its cylinder lies along the e1 axis. -->
  <link name="left_lower_elbow">
    <inertial>
      <origin xyz="0.02611 0.00159 -0.01117" rpy="0 0 0"/>
      <mass value="2.07206"/>
      <inertia ixx="0.00711582686" ixy="0.00036036173" ixz="0.0007459496" iyy="0.01318227876" iyz="-0.00019663418" izz="0.00926852064"/>
    </inertial>
    <collision name="left_lower_elbow_e1_housing">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.10"/></geometry>
    </collision>
  </link>
  <!-- w0: forearm roll. -->
  <joint name="left_w0" type="revolute">
    <parent link="left_lower_elbow"/>
    <child link="left_upper_forearm"/>
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15.0" velocity="4.0"/>
    <dynÿÿÿÿÿÿÿÿÿÿÿamics damping="0.7" friction="0"/>
  </joint>
  <!-- Forearm (moved by w0). Short stub around w0 only; the long forearm
       cylinder sits on the fixed side link below. -->
  <link name="left_upper_forearm">
    <inertial>
      <origin xyz="-0.00168 0.0046 0.13952" rpy="0 0 0"/>
      <mass value="2.24665"/>
      <inertia ixx="0.01667742825" ixy="0.00018403705" ixz="0.00018657629" iyy="0.01675457264" iyz="-0.00064732352" izz="0.0037463115"/>
    </inertial>
    <collision name="left_upper_forearm_w0_stub">
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.088"/></geometry>
    </collision>
  </link>
  <!-- Side link on lower_elbow, coaxial with w0 (starts where the w0 stub ends). -->
  <joint name="left_w0_fixed" type="fixed">
    <parent link="left_lower_elbow"/>
    <child link="left_upper_forearm_visual"/>
    <origin xyz="0.088 0 0" rpy="1.57079632679 0 1.57079632679"/>
  </joint>
  <link name="left_upper_forearm_visual">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
    <collision name="left_forearm_tube">
      <origin xyz="0 0 0.136" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.272"/></geometry>
    </collision>
  </link>
  <!-- w1: wrist pitch. -->
  <joint name="left_w1" type="revolute">
    <parent link="left_lower_forearm"/>
    <child link="left_lower_forearm"/>
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="2.094" effort="15.0" velocity="4.0"/>
    <dynSt5ctypeIcEamics damping="0.7" friction="0"/>
  </joint>
  <!-- Wrist-pitch housing; its cylinder lies along the w1 axis. -->
  <link name="left_lower_forearm">
    <inertial>
      <origin xyz="0.06041 0.00697 0.006" rpy="0 0 0"/>
      <mass value="1.60979"/>
      <inertia ixx="0.00387607152" ixy="-0.00044384784" ixz="-0.00021115038" iyy="0.00700537914" iyz="0.00015348067" izz="0.0055275524"/>
    </inertial>
    <collision name="left_lower_forearm_w1_housing">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.10"/></geometry>
    </collision>
  </link>
  <!-- w2: wrist roll. -->
 ^<joint name="left_w2" type="revolute">
    <parent link="left_lower_forearm"/>
    <child link="left_wrist"/>
    <origin xyz="0.511975 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15.0" velocity="4.0"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- Wrist-roll housing, centred on the w2 frame along the w2 axis. -->
  <link name="left_wrist">
    <inertial>
      <origin xyz="0.00198 0.00125 0.01855" rpy="0 0 0"/>
      <mass value="0.35093"/>
      <inertia ixx="0.00025289155" ixy="0.00000575311" ixz="-0.00000159345" iyy="0.0002688601" iyz="-0.00000519818" izz="0.0003074118"/>
    </inertial>
    <collision name="left_wrist_w2_housing">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
    </collision>
  </link>
  <!-- Hand flange, 0.11355 along the w2 axis. (Joint and link share the name, as upstream.) -->
  <joint name="left_hand" type="fixed">
    <parent link="left_wrist"/>
    <child link="left_hand"/>
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
  </joint>
  <link name="left_hand">
    <inertial>
      <origin xyz="0.01093 0.00042 -0.01532" rpy="0 0 0"/>
      <mass value="0.19125"/>
      <inertia ixx="0.00017588" ixy="0.00000147073" ixz="0.0000243633" iyy="0.00021166377" iyz="0.00000172689" izz="0.00023745397"/>
    </inertial>
    <collision name="left_hand_flange">
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
    </collision>
  </link>
  <!-- GRIPPER (left): Rethink's electric parallel gripper. The gripper base is
       0.025 past the hand; its body is a bar across the hand, a cylinder r 0.029,
       0.1 long along the base's y axis (the fingers' slide). The fingers are
       fixed joints at the default opening, fully open: each finger's slide sits
       0.019333 m off the axis and opens by at most 0.020833 m (the gripper's
       prismatic joint range [0, 0.020833]), so the finger frames are at
       +-0.040166 m and the paddles 0.0497 m from the axis (0.099 m apart). The
       reference URDF bakes in MotionBenchMaker's finger state, 0.05, outside that
       range (+-0.069333): with it, 38 of MotionBenchMaker's 600 bookshelf goals,
       valid for the planner that made them, put an outer finger up to 0.0207 m
       into a shelf side; fully open, none does. A MoveIt robot state's finger
       positions are ignored on import. -->
  <joint name="left_gripper_base" type="fixed">
    <parent link="left_hand"/>
    <child link="left_gripper_base"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
  </joint>
  <link name="left_gripper_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0003"/>
    </inertial>
    <collision name="left_gripper_body">
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
    </collision>
  </link>
  <!-- Each finger: a root block on the slide, the long finger (0.1127) and the
       paddle tip, boxes in the finger frame. The reference puts the right
       finger's paddle 0.0045 outside
  </joint>
 _gripper_r_finger_root">
      <origin xyz="0.005 0.003 0.0083" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
    </collision>
    <collision name="l_gripper_r_finger_long">
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
  ingertips, 0.1327 past the gripper base (0.1577
       past the hand) along its z axis; pose goals and awareness measure the end
       effector here. No collision. -->
  <joint name="left_endpoint" type="fixed">
    <parent link="left_gripper_base"/>
    <child link="left_gripper"/>
    <origin xyz="0 0 0.1327" rpy="0 0 0"/>
  </joint>
  <link name="left_gripper">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

</robot>
="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
    </collision>
  </link>
  <!-- Hand flange, 0.11355 along the w2 axis. (Joint and link share the name, as upstream.) -->
  <joint name="right_hand" type="fixed">
    <parent link="right_wrist"/>
    <child link="right_hand"/>
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
  </joint>
  <link name="right_hand">
    <inertial>
      <origin xyz="0.01093 0.00042 -0.01532" rpy="0 0 0"/>
      <mass value="0.19125"/>
      <inertia ixx="0.00017588" ixy="0.00000147073" ixz="0.0000243633" iyy="0.00021166377" iyz="0.00000172689" izz="0.00023745397"/>
    </inertial>
    <collision name="right_hand_flange">
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
    </collision>
  </link>
side; fully open, none does. A MoveIt robot state's finger
       positions are ignored on import. -->
  <joint name="right_gripper_base" type="fixed">
    <parent link="right_hand"/>
    <child link="right_gripper_base"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
  </joint>
  <link name="right_gripper_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0003"/>
    </inertial>
    <collision name="right_gripper_body">
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
    </collision>
  </link>
  <!-- Each finger: a root block on the slide, the long finger (0.1127) and the
       paddle tip, boxes in the finger frame. The reference puts the right
       finger's paddle 0.0045 outside its finger and the left one's 0.0045 inside;
       the fingers are mirror images, so both paddles face inwards here. -->
  <joint name="r_gripper_l_finger_joint" type="fixed">
    <parent link="right_gripper_base"/>
    <child link="r_gripper_l_finger"/>
    <origin xyz="0 0.040166 0.02" rpy="0 0 0"/>
  </joint>
  <link name="r_gripper_l_finger">
    <inertial>
      <origin xyz="0 0.01725 0.0615" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-05" ixy="0" ixz="0" iyy="2e-05" iyz="0" izz="1e-06"/>
    </inertial>
    <collision name="r_gripper_l_finger_root">
      <origin xyz="-0.005 -0.003 0.0083" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
    </collision>
    <collision name="r_gripper_l_finger_long">
      <origin xyz="0 0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <collision name="r_gripper_l_finger_tip">
      <origin xyz="0 0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
    </collision>
  </link>
  <joint name="r_gripper_r_finger_joint" type="fixed">
    <parent link="right_gripper_base"/>
    <child link="r_gripper_r_finger"/>
    <origin xyz="0 -0.040166 0.02" rpy="0 0 0"/>
  </joint>
  <link name="r_gripper_r_finger">
    <inertial>
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-05" ixy="0" ixz="0" iyy="2e-05" iyz="0" izz="1e-06"/>
    </inertial>
    <collision name="r_gripper_r_finger_root">
      <origin xyz="0.005 0.003 0.0083" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
    </collision>
    <collision name="r_gripper_r_finger_long">
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <collision name="r_gripper_r_finger_tip">
      <origin xyz="0 -0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
    </collision>
  </link>
  <!-- Tool point: between the fingertips, 0.1327 past the gripper base (0.1577
       past the hand) along its z axis; pose goals and awar1e400eness measure the end
       effector here. No collision. -->
  <joint name="right_endpoint" type="fixed">
    <parent link="right_gripper_base"/>
    <child link="right_gripper"/>
    <origin xyz="0 0 0.1327" rpy="0 0 0"/>
  </joint>
  <link name="right_gripper">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>

</robot>================================================================= -->
  <!-- LEFT ARM (+y side). Serial chain:                              -->
  <!--   torso > arm_mount > s0 > s1 > e0 > e1 > w0 > w1 > w2 > hand > gripper   -->
  <!-- Every revolute joint turns about the z axis of its child link frame. -->
  <!-- ================================================================== -->
  <!-- Shoulder flange on the torso, yawed out to the left by 0.7854 rad (as written upstream, not exactly pi/4). -->
  <joint name="left_torso_arm_mount" type="fixed">
    <parent link="tors<?xml version="1.0"?>
<!--
  baxter.urdf - kinematic, inertial and collision model of the Rethink Robotics
  Baxter (two 7-DOF arms, panning head, standard pedestal) for safeplan.

  Written for safeplan from shared/reference/baxter/FACTS.md. The numbers (joint
  origins, axes, limits, damping, masses, inertia tensors, arm collision
  cylinders) come from Rethink Robotics' BSD-licensed baxter_description
  (baxter_common v1.2.0o"/>
    <child link="left_arm_mount"/>
    <o,r i