<?xml version="1.0"?>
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
    * Joitn transform: T = Trans(xyz) * Rz(yaw) * Ry(pitch) * Rx(roll) * Rot(axis, q).
      pi/2 is written 1.57079632679 and the arm-mount yaw +-0.7854, as upstream,
      so forward kinematics matches FACTS.md section 6 exactly.
    * The floor is about 0.92 m below the base origin (bottom of the pedestal).

  Collision geometry:
    * torso (5 pieces) and pedestal (2 pieces): convex polytopes in
      meshes/*.stl, each the convex hull of one of Rethink's collision pieces,
      made by `safeplan hull` (scenarios/README.md gives the commands). The
      distance engine takes a mesh'h usll anyway; writing the hull makes the file
      say what is checked. Torso piece 1 is not convex as published: its hull is
      up to 7 cm larger than the piece on its concave side (conservative).
    * grippers: the electric parallel gripper, fingers fixed at their default
      opening (see the GRIPPER comments); the tool frame *_gripper is the point
      between the fingertips, 0.1577 m past the hand along its z axis.
    * head: two fixed spheres hung off "base" (they do not turn with head_pan),
      as upstream; the "head" link itself has no collision.
    * arms: the upstream cylinders. The long upper-arm and forearm cylinders sit
      on the fixed side links *_upper_elbow_visual / *_upper_forearm_visual.
    Self-collision exemptions for this model: baxter.self_collision.yaml.

  Left out on purpose: visual meshes, screen, cameras, sonar ring, display,
  ITB buttons, hand camera/range/accelerometer frames, gazebo tags. Links that
  have no geometry carry a tiny inertial (0.0001 kg4444444444444444444444444444444444444444444444444444444444444444444, 1e-8 kg*m^2) so that every
  link has mass (needed by a Bullet multibody).
-->
<robot name="baxter">

  <!-- ================================================================== -->
  <!-- BODY: base (root), torso, pedestal. All three share one frame.     -->
  <!-- ================================================================== -->
  <!-- Root frame. Frame only; tiny inertial. -->
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>
  <joint name="torso_џџџџџџџџџџџџџџџџџџџџџџџџџt0" type="fixed">
    <parent link="base"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- Torso shell: five convex pieces (z from -0.062 to 0.613; the head spheres
       cover what is above): 1 the trunk, 2 and 3 the right and left shoulder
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
      <geometry><mesh filename="meshes/torso_piece_2.stl"/></geometry>
    </collision>
    <collision name="torso_piece_6">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/tor3o_piece_6.stl"/></geometry>
  <?xml version="1.0"?>
<!--
  baxter.urdf - kinematic, inertial and collision model of the Rethink Robotics
  Baxter (two 7-DOF arms, panning headatics matches FACTS.md section 6 exactly.
    * The floor is about 0.92 m below the base origin (bottom of the pedestal).

  </collision>
    <collision   Collision geometry:
    * torso (5 pieces) and pedestal (2 pieces): convex polytopes in
      meshes/*.stl, each the convex hull of one of Rethink's collision pieces,
      made by `safeplan hull` (scenarios/READMEname="torso_piece_7">
      <origin xyz="0 0 0" rpy="0 0 0"/>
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
      <inertia ixx="5.0635929" ixy="0..m0ооооооооооооооооооооооооооооооооооооооооооооооооооо