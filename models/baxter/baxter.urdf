<?xml version="1.0"?>
<!--
  Rethink Robotics Baxter, primitive-geometry model written for the ConcHRC twin.
  Numbers: robot-facts.md (from baxter_common 1.2.0, baxter_interface, baxter_simulator);
  derivations, formulas and resolved conflicts: models/README.md.
  Frames: the root link `base` is the torso frame (base -> torso is identity), which sits
  0.93 m above the floor: place `base` at z = 0.93; the pedestal reaches down to the floor.
  Units: metres, radians, kilograms, seconds. URDF rpy is extrinsic X-Y-Z.
  Arm links use the facts' masses, COMs and principal inertias (diagonal in the link
  frame); pedestal, head, gripper base and fingers use solid box/cylinder formulas.
  Joint velocity limits are the upstream values; the paper's 0.6 rad/s cap belongs to the
  controllers. Damping 0.7 on every moving joint (upstream).
-->
<robot name="baxter">
  <material name="baxter_dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
  <material name="baxter_black"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="baxter_red"><color rgba="0.6 0.08 0.08 1"/></material>

  <!-- Root: the torso frame, 0.93 m above the floor. No inertial (the robot is fixed). -->
  <link name="base"/>
  <!-- base -> torso: identity (facts). -->
  <joint name="torso_t0" type="fixed">
    <parent link="base"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- torso: lower body box 0.3 x 0.37 x 0.4 m (z -0.10 .. 0.30, carries the arm mounts) and chest/neck box
       0.18 x 0.2 x 0.27 m (z 0.30 .. 0.57, under the head). Mass and inertia from the facts
       (35.336 kg; ixx 1.849, iyy 1.663, izz 0.802, ixz -0.154); the facts give no COM: it is the
       boxes' volume centroid (upstream puts it at the frame origin). -->
  <link name="torso">
    <visual>
      <origin xyz="-0.02 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.3 0.37 0.4"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.02 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.3 0.37 0.4"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.03 0 0.435" rpy="0 0 0"/>
      <geometry><box size="0.18 0.2 0.27"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.03 0 0.435" rpy="0 0 0"/>
      <geometry><box size="0.18 0.2 0.27"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.0217960089 0 0.160166297" rpy="0 0 0"/>
      <mass value="35.336"/>
      <inertia ixx="1.849" ixy="0" ixz="-0.154" iyy="1.663" iyz="0" izz="0.802"/>
    </inertial>
  </link>
  <!-- Pedestal rigidly under the torso (facts), frame = torso frame. -->
  <joint name="pedestal_fixed" type="fixed">
    <parent link="torso"/>
    <child link="pedestal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- pedestal: column 0.3 x 0.3 x 0.73 m (z -0.83 .. -0.10) on a foot 0.92 x 0.83 x 0.1 m resting on the floor -->
  <!-- (z -0.93 .. -0.83; the foot's footprint is upstream's pedestal collision box). -->
  <link name="pedestal">
    <visual>
      <origin xyz="-0.04 0 -0.465" rpy="0 0 0"/>
      <geometry><box size="0.3 0.3 0.73"/></geometry>
      <material name="baxter_black"/>
    </visual>
    <collision>
      <origin xyz="-0.04 0 -0.465" rpy="0 0 0"/>
      <geometry><box size="0.3 0.3 0.73"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.04 0 -0.88" rpy="0 0 0"/>
      <geometry><box size="0.92 0.83 0.1"/></geometry>
      <material name="baxter_black"/>
    </visual>
    <collision>
      <origin xyz="-0.04 0 -0.88" rpy="0 0 0"/>
      <geometry><box size="0.92 0.83 0.1"/></geometry>
    </collision>
    <!-- inertial: 60.864 kg (facts) spread at uniform density (428 kg/m^3, a hollow steel frame) over both boxes;
         box formulas + parallel axis about the combined COM -->
    <inertial>
      <origin xyz="-0.04 0 -0.688070534" rpy="0 0 0"/>
      <mass value="60.864"/>
      <inertia ixx="5.9723671" ixy="0" ixz="0" iyy="6.40175907" iyz="0" izz="4.60791193"/>
    </inertial>
  </link>
  <!-- head_pan: origin torso + (0.06, 0, 0.686), about z, range +-1.3963 (facts). -->
  <!-- effort 10 N m and velocity 2 rad/s are project choices: the facts give none and upstream's -->
  <!-- 50000 / 10000 are placeholders (README). -->
  <joint name="head_pan" type="revolute">
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="0.06 0 0.686" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.3963" upper="1.3963" effort="10" velocity="2"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- head: display housing box 0.05 x 0.26 x 0.18 m in front of the pan axis; the head camera sits 4 cm in -->
  <!-- front of it so the camera never renders the inside of the housing. -->
  <link name="head">
    <visual>
      <origin xyz="0.06 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.05 0.26 0.18"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0.06 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.05 0.26 0.18"/></geometry>
    </collision>
    <!-- inertial: 0.988 kg = upstream head 0.548 + screen 0.440 (not in the facts); solid box -->
    <inertial>
      <origin xyz="0.06 0 -0.01" rpy="0 0 0"/>
      <mass value="0.988"/>
      <inertia ixx="0.00823333333" ixy="0" ixz="0" iyy="0.00287343333" iyz="0" izz="0.00577156667"/>
    </inertial>
  </link>
  <!-- Head camera (facts): head + (0.12839, 0, 0.06368), rpy (1.75057, 0, pi/2); optical axis = +z, -->
  <!-- image up = +y; at pan 0: torso (0.1884, 0, 0.7497), 10.3 deg down. A MuJoCo camera needs a -->
  <!-- further 180 deg turn about this frame's y. -->
  <joint name="head_camera" type="fixed">
    <parent link="head"/>
    <child link="head_camera"/>
    <origin xyz="0.12839 0 0.06368" rpy="1.75057 0 1.57079633"/>
  </joint>
  <!-- frame link: no geometry, no inertial -->
  <link name="head_camera"/>

  <!-- ============================== left arm ============================== -->
  <!-- left arm mount (facts): torso + (0.024645, 0.219645, 0.118588), yaw +0.7854 -->
  <joint name="left_torso_arm_mount" type="fixed">
    <parent link="torso"/>
    <child link="left_arm_mount"/>
    <origin xyz="0.024645 0.219645 0.118588" rpy="0 0 0.7854"/>
  </joint>
  <!-- left_arm_mount: the shoulder flange between the torso and s0 (a disc r 0.06 filling the 11 mm -->
  <!-- from the mount plane to s0). It carries an inertial because s0 hangs below it; the facts -->
  <!-- give no mass: 0.25 kg, about a 2000 kg/m^3 flange of this size. -->
  <link name="left_arm_mount">
    <visual>
      <origin xyz="0.055695 0 0.005519" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.011038"/></geometry>
      <material name="baxter_black"/>
    </visual>
    <collision>
      <origin xyz="0.055695 0 0.005519" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.011038"/></geometry>
    </collision>
    <!-- inertial: solid cylinder -->
    <inertial>
      <origin xyz="0.055695 0 0.005519" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.00022753828" ixy="0" ixz="0" iyy="0.00022753828" iyz="0" izz="0.00045"/>
    </inertial>
  </link>
  <!-- left_s0 (facts): range -1.70168 .. 1.70168, velocity 1.5 rad/s, effort 50 N m -->
  <joint name="left_s0" type="revolute">
    <parent link="left_arm_mount"/>
    <child link="left_upper_shoulder"/>
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70168" upper="1.70168" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- left_upper_shoulder: cylinder r 0.06 L 0.2722 along the s0 axis, centred z 0.1361 (upstream collision) -->
  <link name="left_upper_shoulder">
    <visual>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="0.01783 0.00086 0.19127" rpy="0 0 0"/>
      <mass value="5.70044"/>
      <inertia ixx="0.0471" ixy="0" ixz="0" iyy="0.0377" iyz="0" izz="0.036"/>
    </inertial>
  </link>
  <!-- left_s1 (facts): range -2.147 .. 1.047, velocity 1.5 rad/s, effort 50 N m (an older upstream file says effort 100; the facts' 50 is used) -->
  <joint name="left_s1" type="revolute">
    <parent link="left_upper_shoulder"/>
    <child link="left_lower_shoulder"/>
    <origin xyz="0.069 0 0.27035" rpy="-1.57079633 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- left_lower_shoulder: cylinder r 0.06 L 0.12 on the s1 axis (upstream collision) -->
  <link name="left_lower_shoulder">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="0.06845 0.00269 -0.00529" rpy="0 0 0"/>
      <mass value="3.22698"/>
      <inertia ixx="0.0118" ixy="0" ixz="0" iyy="0.0279" iyz="0" izz="0.0208"/>
    </inertial>
  </link>
  <!-- left_e0 (facts): range -3.05418 .. 3.05418, velocity 1.5 rad/s, effort 50 N m -->
  <joint name="left_e0" type="revolute">
    <parent link="left_lower_shoulder"/>
    <child link="left_upper_elbow"/>
    <origin xyz="0.102 0 0" rpy="1.57079633 0 1.57079633"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05418" upper="3.05418" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- left_upper_elbow: tube r 0.06 from 0.09 past the s1 axis to the end of upstream's upper_elbow_visual cylinder: -->
  <!-- z -0.012 .. 0.278, L 0.29 (upstream: L 0.107 at z -0.0535 plus L 0.273 on a fixed frame 5 mm further) -->
  <link name="left_upper_elbow">
    <visual>
      <origin xyz="0 0 0.133" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.29"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.133" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.29"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="-0.00276 0.00132 0.18086" rpy="0 0 0"/>
      <mass value="4.31272"/>
      <inertia ixx="0.0266" ixy="0" ixz="0" iyy="0.0284" iyz="0" izz="0.0125"/>
    </inertial>
  </link>
  <!-- left_e1 (facts): range -0.05 .. 2.618, velocity 1.5 rad/s, effort 50 N m -->
  <joint name="left_e1" type="revolute">
    <parent link="left_upper_elbow"/>
    <child link="left_lower_elbow"/>
    <origin xyz="0.069 0 0.26242" rpy="-1.57079633 -1.57079633 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- left_lower_elbow: cylinder r 0.06 L 0.10 on the e1 axis (upstream collision) -->
  <link name="left_lower_elbow">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="0.02611 0.00159 -0.01117" rpy="0 0 0"/>
      <mass value="2.07206"/>
      <inertia ixx="0.0071" ixy="0" ixz="0" iyy="0.0132" iyz="0" izz="0.0093"/>
    </inertial>
  </link>
  <!-- left_w0 (facts): range -3.059 .. 3.059, velocity 4 rad/s, effort 15 N m -->
  <joint name="left_w0" type="revolute">
    <parent link="left_lower_elbow"/>
    <child link="left_upper_forearm"/>
    <origin xyz="0.10359 0 0" rpy="1.57079633 0 1.57079633"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- left_upper_forearm: tube r 0.06 from 0.09 past the e1 axis to the end of upstream's upper_forearm_visual cylinder: -->
  <!-- z -0.01359 .. 0.25641, L 0.27 (upstream: L 0.088 at z -0.044 plus L 0.272 on a fixed frame 15.59 mm back) -->
  <link name="left_upper_forearm">
    <visual>
      <origin xyz="0 0 0.12141" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.27"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.12141" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.27"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="-0.00168 0.0046 0.13952" rpy="0 0 0"/>
      <mass value="2.24665"/>
      <inertia ixx="0.0167" ixy="0" ixz="0" iyy="0.0168" iyz="0" izz="0.0037"/>
    </inertial>
  </link>
  <!-- left_w1 (facts): range -1.5708 .. 2.094, velocity 4 rad/s, effort 15 N m -->
  <joint name="left_w1" type="revolute">
    <parent link="left_upper_forearm"/>
    <child link="left_lower_forearm"/>
    <origin xyz="0.01 0 0.2707" rpy="-1.57079633 -1.57079633 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="2.094" effort="15" velocity="4"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- left_lower_forearm: cylinder r 0.06 L 0.10 on the w1 axis (upstream collision) -->
  <link name="left_lower_forearm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="0.06041 0.00697 0.006" rpy="0 0 0"/>
      <mass value="1.60979"/>
      <inertia ixx="0.0039" ixy="0" ixz="0" iyy="0.007" iyz="0" izz="0.0055"/>
    </inertial>
  </link>
  <!-- left_w2 (facts): range -3.059 .. 3.059, velocity 4 rad/s, effort 15 N m -->
  <joint name="left_w2" type="revolute">
    <parent link="left_lower_forearm"/>
    <child link="left_wrist"/>
    <origin xyz="0.115975 0 0" rpy="1.57079633 0 1.57079633"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- left_wrist: cylinder r 0.06 from 0.10 past the w1 axis to upstream's end: z -0.015975 .. 0.0825, -->
  <!-- L 0.098475 (upstream: L 0.165 centred on the frame) -->
  <link name="left_wrist">
    <visual>
      <origin xyz="0 0 0.0332625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.098475"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0332625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.098475"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="0.00198 0.00125 0.01855" rpy="0 0 0"/>
      <mass value="0.35093"/>
      <inertia ixx="0.00025" ixy="0" ixz="0" iyy="0.00027" iyz="0" izz="0.00031"/>
    </inertial>
  </link>
  <!-- hand: wrist + (0, 0, 0.11355) (facts) -->
  <joint name="left_hand" type="fixed">
    <parent link="left_wrist"/>
    <child link="left_hand"/>
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
  </joint>
  <!-- left_hand: cylinder r 0.04 L 0.0464 just below the hand frame (upstream collision) -->
  <link name="left_hand">
    <visual>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts -->
    <inertial>
      <origin xyz="0.01093 0.00042 -0.01532" rpy="0 0 0"/>
      <mass value="0.19125"/>
      <inertia ixx="0.00018" ixy="0" ixz="0" iyy="0.00021" iyz="0" izz="0.00024"/>
    </inertial>
  </link>
  <!-- hand camera (facts): hand + (0.03825, 0.012, 0.015355), rpy (0, 0, -pi/2), looks along +z -->
  <joint name="left_hand_camera" type="fixed">
    <parent link="left_hand"/>
    <child link="left_hand_camera"/>
    <origin xyz="0.03825 0.012 0.015355" rpy="0 0 -1.57079633"/>
  </joint>
  <!-- frame link: no geometry, no inertial -->
  <link name="left_hand_camera"/>
  <!-- gripper endpoint (facts): hand + 0.1577 along z = the fingertips' plane -->
  <joint name="left_endpoint" type="fixed">
    <parent link="left_hand"/>
    <child link="left_gripper"/>
    <origin xyz="0 0 0.1577" rpy="0 0 0"/>
  </joint>
  <!-- frame link: no geometry, no inertial -->
  <link name="left_gripper"/>
  <!-- electric gripper base (facts): hand + (0, 0, 0.025) -->
  <joint name="left_gripper_base_fixed" type="fixed">
    <parent link="left_hand"/>
    <child link="left_gripper_base"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
  </joint>
  <!-- left_gripper_base: cylinder r 0.029 L 0.1 lying along the jaw axis y (upstream collision shape) -->
  <link name="left_gripper_base">
    <visual>
      <origin xyz="0 0 0" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
      <material name="baxter_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
    </collision>
    <!-- inertial: 0.3 kg (facts), solid cylinder about y (upstream inertia is a placeholder) -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000313075" ixy="0" ixz="0" iyy="0.00012615" iyz="0" izz="0.000313075"/>
    </inertial>
  </link>
  <!-- l finger: prismatic along +y (the jaw axis), 0 = closed (17 mm gap) .. 0.020833 = open -->
  <!-- (58.7 mm gap, facts: 0.0417 m stroke). Effort 20 N, velocity 5 m/s, damping 0.7: upstream gripper values (not in the facts). -->
  <joint name="left_gripper_l_finger_joint" type="prismatic">
    <parent link="left_gripper_base"/>
    <child link="left_gripper_l_finger"/>
    <origin xyz="0 0.01525 0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.020833" effort="20" velocity="5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- left_gripper_l_finger: extended narrow finger, box 0.01 x 0.0135 x 0.1127 m (length from the facts; section from -->
  <!-- upstream's collision box), from the finger frame up to the endpoint plane -->
  <link name="left_gripper_l_finger">
    <visual>
      <origin xyz="0 0 0.05635" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05635" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <!-- inertial: 0.02 kg (facts), solid box (upstream 0.01 kg m^2 is not physical) -->
    <inertial>
      <origin xyz="0 0 0.05635" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.14725667e-05" ixy="0" ixz="0" iyy="2.13354833e-05" iyz="0" izz="4.70416667e-07"/>
    </inertial>
  </link>
  <!-- r finger: prismatic along -y (the jaw axis), 0 = closed (17 mm gap) .. 0.020833 = open -->
  <!-- (58.7 mm gap, facts: 0.0417 m stroke). Upstream drives r along +y with range -0.020833..0; here its axis is -y so both -->
  <!-- fingers open with positive values. -->
  <joint name="left_gripper_r_finger_joint" type="prismatic">
    <parent link="left_gripper_base"/>
    <child link="left_gripper_r_finger"/>
    <origin xyz="0 -0.01525 0.02" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.020833" effort="20" velocity="5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- left_gripper_r_finger: extended narrow finger, box 0.01 x 0.0135 x 0.1127 m (length from the facts; section from -->
  <!-- upstream's collision box), from the finger frame up to the endpoint plane -->
  <link name="left_gripper_r_finger">
    <visual>
      <origin xyz="0 0 0.05635" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05635" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <!-- inertial: 0.02 kg (facts), solid box (upstream 0.01 kg m^2 is not physical) -->
    <inertial>
      <origin xyz="0 0 0.05635" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.14725667e-05" ixy="0" ixz="0" iyy="2.13354833e-05" iyz="0" izz="4.70416667e-07"/>
    </inertial>
  </link>

  <!-- ============================== right arm ============================== -->
  <!-- right arm mount (facts): torso + (0.024645, -0.219645, 0.118588), yaw -0.7854 -->
  <joint name="right_torso_arm_mount" type="fixed">
    <parent link="torso"/>
    <child link="right_arm_mount"/>
    <origin xyz="0.024645 -0.219645 0.118588" rpy="0 0 -0.7854"/>
  </joint>
  <!-- right_arm_mount: the shoulder flange between the torso and s0 (a disc r 0.06 filling the 11 mm -->
  <!-- from the mount plane to s0). It carries an inertial because s0 hangs below it; the facts -->
  <!-- give no mass: 0.25 kg, about a 2000 kg/m^3 flange of this size. -->
  <link name="right_arm_mount">
    <visual>
      <origin xyz="0.055695 0 0.005519" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.011038"/></geometry>
      <material name="baxter_black"/>
    </visual>
    <collision>
      <origin xyz="0.055695 0 0.005519" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.011038"/></geometry>
    </collision>
    <!-- inertial: solid cylinder -->
    <inertial>
      <origin xyz="0.055695 0 0.005519" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.00022753828" ixy="0" ixz="0" iyy="0.00022753828" iyz="0" izz="0.00045"/>
    </inertial>
  </link>
  <!-- right_s0 (facts): range -1.70168 .. 1.70168, velocity 1.5 rad/s, effort 50 N m -->
  <joint name="right_s0" type="revolute">
    <parent link="right_arm_mount"/>
    <child link="right_upper_shoulder"/>
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70168" upper="1.70168" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- right_upper_shoulder: cylinder r 0.06 L 0.2722 along the s0 axis, centred z 0.1361 (upstream collision) -->
  <link name="right_upper_shoulder">
    <visual>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="0.01783 0.00086 0.19127" rpy="0 0 0"/>
      <mass value="5.70044"/>
      <inertia ixx="0.0471" ixy="0" ixz="0" iyy="0.0377" iyz="0" izz="0.036"/>
    </inertial>
  </link>
  <!-- right_s1 (facts): range -2.147 .. 1.047, velocity 1.5 rad/s, effort 50 N m (an older upstream file says effort 100; the facts' 50 is used) -->
  <joint name="right_s1" type="revolute">
    <parent link="right_upper_shoulder"/>
    <child link="right_lower_shoulder"/>
    <origin xyz="0.069 0 0.27035" rpy="-1.57079633 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- right_lower_shoulder: cylinder r 0.06 L 0.12 on the s1 axis (upstream collision) -->
  <link name="right_lower_shoulder">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="0.06845 0.00269 -0.00529" rpy="0 0 0"/>
      <mass value="3.22698"/>
      <inertia ixx="0.0118" ixy="0" ixz="0" iyy="0.0279" iyz="0" izz="0.0208"/>
    </inertial>
  </link>
  <!-- right_e0 (facts): range -3.05418 .. 3.05418, velocity 1.5 rad/s, effort 50 N m -->
  <joint name="right_e0" type="revolute">
    <parent link="right_lower_shoulder"/>
    <child link="right_upper_elbow"/>
    <origin xyz="0.102 0 0" rpy="1.57079633 0 1.57079633"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05418" upper="3.05418" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- right_upper_elbow: tube r 0.06 from 0.09 past the s1 axis to the end of upstream's upper_elbow_visual cylinder: -->
  <!-- z -0.012 .. 0.278, L 0.29 (upstream: L 0.107 at z -0.0535 plus L 0.273 on a fixed frame 5 mm further) -->
  <link name="right_upper_elbow">
    <visual>
      <origin xyz="0 0 0.133" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.29"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.133" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.29"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="-0.00276 0.00132 0.18086" rpy="0 0 0"/>
      <mass value="4.31272"/>
      <inertia ixx="0.0266" ixy="0" ixz="0" iyy="0.0284" iyz="0" izz="0.0125"/>
    </inertial>
  </link>
  <!-- right_e1 (facts): range -0.05 .. 2.618, velocity 1.5 rad/s, effort 50 N m -->
  <joint name="right_e1" type="revolute">
    <parent link="right_upper_elbow"/>
    <child link="right_lower_elbow"/>
    <origin xyz="0.069 0 0.26242" rpy="-1.57079633 -1.57079633 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- right_lower_elbow: cylinder r 0.06 L 0.10 on the e1 axis (upstream collision) -->
  <link name="right_lower_elbow">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="0.02611 0.00159 -0.01117" rpy="0 0 0"/>
      <mass value="2.07206"/>
      <inertia ixx="0.0071" ixy="0" ixz="0" iyy="0.0132" iyz="0" izz="0.0093"/>
    </inertial>
  </link>
  <!-- right_w0 (facts): range -3.059 .. 3.059, velocity 4 rad/s, effort 15 N m -->
  <joint name="right_w0" type="revolute">
    <parent link="right_lower_elbow"/>
    <child link="right_upper_forearm"/>
    <origin xyz="0.10359 0 0" rpy="1.57079633 0 1.57079633"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- right_upper_forearm: tube r 0.06 from 0.09 past the e1 axis to the end of upstream's upper_forearm_visual cylinder: -->
  <!-- z -0.01359 .. 0.25641, L 0.27 (upstream: L 0.088 at z -0.044 plus L 0.272 on a fixed frame 15.59 mm back) -->
  <link name="right_upper_forearm">
    <visual>
      <origin xyz="0 0 0.12141" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.27"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.12141" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.27"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="-0.00168 0.0046 0.13952" rpy="0 0 0"/>
      <mass value="2.24665"/>
      <inertia ixx="0.0167" ixy="0" ixz="0" iyy="0.0168" iyz="0" izz="0.0037"/>
    </inertial>
  </link>
  <!-- right_w1 (facts): range -1.5708 .. 2.094, velocity 4 rad/s, effort 15 N m -->
  <joint name="right_w1" type="revolute">
    <parent link="right_upper_forearm"/>
    <child link="right_lower_forearm"/>
    <origin xyz="0.01 0 0.2707" rpy="-1.57079633 -1.57079633 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="2.094" effort="15" velocity="4"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- right_lower_forearm: cylinder r 0.06 L 0.10 on the w1 axis (upstream collision) -->
  <link name="right_lower_forearm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="0.06041 0.00697 0.006" rpy="0 0 0"/>
      <mass value="1.60979"/>
      <inertia ixx="0.0039" ixy="0" ixz="0" iyy="0.007" iyz="0" izz="0.0055"/>
    </inertial>
  </link>
  <!-- right_w2 (facts): range -3.059 .. 3.059, velocity 4 rad/s, effort 15 N m -->
  <joint name="right_w2" type="revolute">
    <parent link="right_lower_forearm"/>
    <child link="right_wrist"/>
    <origin xyz="0.115975 0 0" rpy="1.57079633 0 1.57079633"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- right_wrist: cylinder r 0.06 from 0.10 past the w1 axis to upstream's end: z -0.015975 .. 0.0825, -->
  <!-- L 0.098475 (upstream: L 0.165 centred on the frame) -->
  <link name="right_wrist">
    <visual>
      <origin xyz="0 0 0.0332625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.098475"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0332625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.098475"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts (diagonal in the link frame) -->
    <inertial>
      <origin xyz="0.00198 0.00125 0.01855" rpy="0 0 0"/>
      <mass value="0.35093"/>
      <inertia ixx="0.00025" ixy="0" ixz="0" iyy="0.00027" iyz="0" izz="0.00031"/>
    </inertial>
  </link>
  <!-- hand: wrist + (0, 0, 0.11355) (facts) -->
  <joint name="right_hand" type="fixed">
    <parent link="right_wrist"/>
    <child link="right_hand"/>
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
  </joint>
  <!-- right_hand: cylinder r 0.04 L 0.0464 just below the hand frame (upstream collision) -->
  <link name="right_hand">
    <visual>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
    </collision>
    <!-- inertial: mass, COM and principal inertias from the facts -->
    <inertial>
      <origin xyz="0.01093 0.00042 -0.01532" rpy="0 0 0"/>
      <mass value="0.19125"/>
      <inertia ixx="0.00018" ixy="0" ixz="0" iyy="0.00021" iyz="0" izz="0.00024"/>
    </inertial>
  </link>
  <!-- hand camera (facts): hand + (0.03825, 0.012, 0.015355), rpy (0, 0, -pi/2), looks along +z -->
  <joint name="right_hand_camera" type="fixed">
    <parent link="right_hand"/>
    <child link="right_hand_camera"/>
    <origin xyz="0.03825 0.012 0.015355" rpy="0 0 -1.57079633"/>
  </joint>
  <!-- frame link: no geometry, no inertial -->
  <link name="right_hand_camera"/>
  <!-- gripper endpoint (facts): hand + 0.1577 along z = the fingertips' plane -->
  <joint name="right_endpoint" type="fixed">
    <parent link="right_hand"/>
    <child link="right_gripper"/>
    <origin xyz="0 0 0.1577" rpy="0 0 0"/>
  </joint>
  <!-- frame link: no geometry, no inertial -->
  <link name="right_gripper"/>
  <!-- electric gripper base (facts): hand + (0, 0, 0.025) -->
  <joint name="right_gripper_base_fixed" type="fixed">
    <parent link="right_hand"/>
    <child link="right_gripper_base"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
  </joint>
  <!-- right_gripper_base: cylinder r 0.029 L 0.1 lying along the jaw axis y (upstream collision shape) -->
  <link name="right_gripper_base">
    <visual>
      <origin xyz="0 0 0" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
      <material name="baxter_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.57079633 0 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
    </collision>
    <!-- inertial: 0.3 kg (facts), solid cylinder about y (upstream inertia is a placeholder) -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000313075" ixy="0" ixz="0" iyy="0.00012615" iyz="0" izz="0.000313075"/>
    </inertial>
  </link>
  <!-- l finger: prismatic along +y (the jaw axis), 0 = closed (17 mm gap) .. 0.020833 = open -->
  <!-- (58.7 mm gap, facts: 0.0417 m stroke). Effort 20 N, velocity 5 m/s, damping 0.7: upstream gripper values (not in the facts). -->
  <joint name="right_gripper_l_finger_joint" type="prismatic">
    <parent link="right_gripper_base"/>
    <child link="right_gripper_l_finger"/>
    <origin xyz="0 0.01525 0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.020833" effort="20" velocity="5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- right_gripper_l_finger: extended narrow finger, box 0.01 x 0.0135 x 0.1127 m (length from the facts; section from -->
  <!-- upstream's collision box), from the finger frame up to the endpoint plane -->
  <link name="right_gripper_l_finger">
    <visual>
      <origin xyz="0 0 0.05635" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05635" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <!-- inertial: 0.02 kg (facts), solid box (upstream 0.01 kg m^2 is not physical) -->
    <inertial>
      <origin xyz="0 0 0.05635" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.14725667e-05" ixy="0" ixz="0" iyy="2.13354833e-05" iyz="0" izz="4.70416667e-07"/>
    </inertial>
  </link>
  <!-- r finger: prismatic along -y (the jaw axis), 0 = closed (17 mm gap) .. 0.020833 = open -->
  <!-- (58.7 mm gap, facts: 0.0417 m stroke). Upstream drives r along +y with range -0.020833..0; here its axis is -y so both -->
  <!-- fingers open with positive values. -->
  <joint name="right_gripper_r_finger_joint" type="prismatic">
    <parent link="right_gripper_base"/>
    <child link="right_gripper_r_finger"/>
    <origin xyz="0 -0.01525 0.02" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.020833" effort="20" velocity="5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <!-- right_gripper_r_finger: extended narrow finger, box 0.01 x 0.0135 x 0.1127 m (length from the facts; section from -->
  <!-- upstream's collision box), from the finger frame up to the endpoint plane -->
  <link name="right_gripper_r_finger">
    <visual>
      <origin xyz="0 0 0.05635" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="baxter_dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05635" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <!-- inertial: 0.02 kg (facts), solid box (upstream 0.01 kg m^2 is not physical) -->
    <inertial>
      <origin xyz="0 0 0.05635" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.14725667e-05" ixy="0" ixz="0" iyy="2.13354833e-05" iyz="0" izz="4.70416667e-07"/>
    </inertial>
  </link>

</robot>
