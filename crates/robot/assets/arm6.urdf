<?xml version="1.0"?>
<!--
  A 6-DOF collaborative arm of the paper's robot class (Sec. 3.1): modelled after a Huashu
  HSR-Co603-type cobot with 3 kg payload and about 0.6 m reach. The kinematics are an
  anthropomorphic arm (base yaw, shoulder and elbow pitch, forearm roll, wrist pitch, tool roll);
  masses, inertias, limits and friction are plausible round numbers, not the vendor's data.
  The tool stack of Sec. 3.1 (load cell, then gripper) hangs off the flange on fixed joints;
  the brick is attached in code as a payload. Units: m, kg, kg·m², rad, rad/s, N·m.
-->
<robot name="trowel_arm6">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="4.0"/>
      <inertia ixx="0.012" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.01"/>
    </inertial>
    <visual><geometry><cylinder radius="0.07" length="0.1"/></geometry></visual>
  </link>

  <joint name="joint1" type="revolute">
    <origin xyz="0 0 0.152" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="150" velocity="3.1416"/>
    <dynamics damping="0.8" friction="2.5"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 0.01 -0.02"/>
      <mass value="2.0"/>
      <inertia ixx="0.0045" ixy="0" ixz="0" iyy="0.0042" iyz="0.0002" izz="0.0036"/>
    </inertial>
    <collision><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
  </link>

  <joint name="joint2" type="revolute">
    <origin xyz="0 0.12 0" rpy="0 0 0"/>
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="150" velocity="3.1416"/>
    <dynamics damping="0.8" friction="2.5"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="0.004 0 0.135"/>
      <mass value="3.4"/>
      <inertia ixx="0.026" ixy="0" ixz="0.0004" iyy="0.025" iyz="0" izz="0.0045"/>
    </inertial>
    <collision><origin xyz="0 0 0.135"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
  </link>

  <joint name="joint3" type="revolute">
    <origin xyz="0 -0.093 0.27" rpy="0 0 0"/>
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="2.8" effort="60" velocity="3.1416"/>
    <dynamics damping="0.5" friction="1.8"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="0 0.002 0.12"/>
      <mass value="1.4"/>
      <inertia ixx="0.0085" ixy="0" ixz="0" iyy="0.0082" iyz="0.0001" izz="0.0016"/>
    </inertial>
    <collision><origin xyz="0 0 0.12"/><geometry><cylinder radius="0.04" length="0.26"/></geometry></collision>
  </link>

  <joint name="joint4" type="revolute">
    <origin xyz="0 0 0.24" rpy="0 0 0"/>
    <parent link="forearm_link"/>
    <child link="wrist1_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="28" velocity="6.2832"/>
    <dynamics damping="0.2" friction="0.5"/>
  </joint>
  <link name="wrist1_link">
    <inertial>
      <origin xyz="0 0.004 0.03"/>
      <mass value="0.8"/>
      <inertia ixx="0.0013" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0009"/>
    </inertial>
    <collision><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.035" length="0.07"/></geometry></collision>
  </link>

  <joint name="joint5" type="revolute">
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <parent link="wrist1_link"/>
    <child link="wrist2_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2" upper="2.2" effort="28" velocity="6.2832"/>
    <dynamics damping="0.2" friction="0.5"/>
  </joint>
  <link name="wrist2_link">
    <inertial>
      <origin xyz="0 0 0.035"/>
      <mass value="0.8"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0009"/>
    </inertial>
    <collision><origin xyz="0 0 0.035"/><geometry><cylinder radius="0.035" length="0.07"/></geometry></collision>
  </link>

  <joint name="joint6" type="revolute">
    <origin xyz="0 0 0.075" rpy="0 0 0"/>
    <parent link="wrist2_link"/>
    <child link="flange"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="28" velocity="6.2832"/>
    <dynamics damping="0.2" friction="0.5"/>
  </joint>
  <link name="flange">
    <inertial>
      <origin xyz="0 0 0.01"/>
      <mass value="0.35"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0003"/>
    </inertial>
  </link>

  <!-- The tool stack of Sec. 3.1: a six-axis load cell between flange and gripper. -->
  <joint name="flange_to_load_cell" type="fixed">
    <origin xyz="0 0 0.02"/>
    <parent link="flange"/>
    <child link="load_cell"/>
  </joint>
  <link name="load_cell">
    <inertial>
      <origin xyz="0 0 0.015"/>
      <mass value="0.25"/>
      <inertia ixx="0.00008" ixy="0" ixz="0" iyy="0.00008" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="load_cell_to_gripper" type="fixed">
    <origin xyz="0 0 0.03"/>
    <parent link="load_cell"/>
    <child link="gripper"/>
  </joint>
  <link name="gripper">
    <inertial>
      <origin xyz="0 0 0.045"/>
      <mass value="0.55"/>
      <inertia ixx="0.0007" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="gripper_to_tip" type="fixed">
    <origin xyz="0 0 0.1"/>
    <parent link="gripper"/>
    <child link="gripper_tip"/>
  </joint>
  <link name="gripper_tip"/>
</robot>
