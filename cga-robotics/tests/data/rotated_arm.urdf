<?xml version="1.0"?>
<!-- A 6-DOF test arm for the URDF importer (cga-robotics/tests/urdf_import.rs).
     Nothing here is world-aligned: every joint origin has a non-trivial rpy, every inertial
     frame is rotated and most inertia tensors have products of inertia. It also has
       * a fixed world -> base_link joint (the root and the base merge; the base mass is not
         part of any body),
       * a continuous joint (joint3) and a non-unit axis (joint4, "0 3 4", normalised on import),
       * a fixed link in the middle of the chain (elbow_link -> forearm),
       * a fixed sensor link with mass hanging off a middle link (imu_link on upper_arm),
       * a fixed hand with mass at the end, and a tool frame (tool) beyond it with an rpy.
     Units: metres, kilograms. Gravity for the expected values: -9.81 m/s^2 along z.
     Expected values: rotated_arm.json, written by gen_expected.py. -->
<robot name="rotated_arm">
  <link name="world"/>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/><child link="base_link"/>
    <origin xyz="0.1 -0.05 0.02" rpy="0 0 0.3"/>
  </joint>
  <link name="base_link">
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.008"/></inertial>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="shoulder_pan"/>
    <origin xyz="0 0 0.12" rpy="0.1 -0.05 0.4"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="40" velocity="3"/>
  </joint>
  <link name="shoulder_pan">
    <inertial><origin xyz="0.01 0.005 0.04" rpy="0.2 0.3 -0.1"/><mass value="1.2"/>
      <inertia ixx="0.004" ixy="0.0002" ixz="-0.0001" iyy="0.005" iyz="0.0003" izz="0.003"/></inertial>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="shoulder_pan"/><child link="upper_arm"/>
    <origin xyz="0.03 0.0 0.08" rpy="1.5707963267948966 0.2 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.8" upper="1.8" effort="40" velocity="3"/>
  </joint>
  <link name="upper_arm">
    <inertial><origin xyz="0.14 0.01 -0.02" rpy="-0.4 0.1 0.25"/><mass value="0.9"/>
      <inertia ixx="0.0009" ixy="-0.00005" ixz="0.00003" iyy="0.006" iyz="0.0001" izz="0.0058"/></inertial>
  </link>

  <!-- a sensor hanging off a middle link by a fixed joint -->
  <joint name="imu_joint" type="fixed">
    <parent link="upper_arm"/><child link="imu_link"/>
    <origin xyz="0.05 0.02 0.1" rpy="0.3 0 1.0"/>
  </joint>
  <link name="imu_link">
    <inertial><origin xyz="0.005 -0.002 0.01" rpy="0.5 -0.2 0.7"/><mass value="0.08"/>
      <inertia ixx="2.0e-5" ixy="1.0e-6" ixz="0" iyy="3.0e-5" iyz="-2.0e-6" izz="4.0e-5"/></inertial>
  </link>

  <joint name="joint3" type="continuous">
    <parent link="upper_arm"/><child link="elbow_link"/>
    <origin xyz="0.28 0.0 0.01" rpy="0 0 -0.6"/><axis xyz="1 0 0"/>
  </joint>
  <link name="elbow_link">
    <inertial><origin xyz="0.02 0 0" rpy="0 0.5 0"/><mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.00025"/></inertial>
  </link>
  <!-- a fixed link in the middle of the chain: merges into joint3's body -->
  <joint name="elbow_flange_joint" type="fixed">
    <parent link="elbow_link"/><child link="forearm"/>
    <origin xyz="0.04 0.01 0" rpy="0.25 -0.15 0.35"/>
  </joint>
  <link name="forearm">
    <inertial><origin xyz="0.1 0.0 0.005" rpy="0.1 0.2 0.3"/><mass value="0.6"/>
      <inertia ixx="0.0004" ixy="0.00002" ixz="-0.00001" iyy="0.0031" iyz="0.00001" izz="0.003"/></inertial>
  </link>

  <joint name="joint4" type="revolute">
    <parent link="forearm"/><child link="wrist1"/>
    <origin xyz="0.22 0.0 0.0" rpy="-0.3 0.4 0.1"/><axis xyz="0 3 4"/>
    <limit lower="-3.0" upper="3.0" effort="10" velocity="5"/>
  </joint>
  <link name="wrist1">
    <inertial><origin xyz="0.0 0.01 0.02" rpy="0.3 0.3 0.3"/><mass value="0.25"/>
      <inertia ixx="0.00012" ixy="0.00001" ixz="0.000005" iyy="0.0001" iyz="-0.00001" izz="0.00009"/></inertial>
  </link>

  <joint name="joint5" type="revolute">
    <parent link="wrist1"/><child link="wrist2"/>
    <origin xyz="0.0 0.03 0.05" rpy="0.7 0 -0.2"/><axis xyz="-1 0 0"/>
    <limit lower="-2.0" upper="2.0" effort="10" velocity="5"/>
  </joint>
  <link name="wrist2">
    <inertial><origin xyz="0.01 0.0 0.015" rpy="-0.2 0.6 0"/><mass value="0.2"/>
      <inertia ixx="0.00008" ixy="0" ixz="0.000004" iyy="0.00007" iyz="0" izz="0.00006"/></inertial>
  </link>

  <joint name="joint6" type="revolute">
    <parent link="wrist2"/><child link="flange"/>
    <origin xyz="0.04 0.0 0.02" rpy="0 -0.5 0.8"/><axis xyz="0 0 -1"/>
    <limit lower="-3.0" upper="3.0" effort="5" velocity="6"/>
  </joint>
  <link name="flange">
    <inertial><origin xyz="0 0 0.01" rpy="0 0 0.4"/><mass value="0.05"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.000015"/></inertial>
  </link>

  <!-- a fixed hand with mass at the end, and the tool frame beyond it -->
  <joint name="hand_joint" type="fixed">
    <parent link="flange"/><child link="hand"/>
    <origin xyz="0 0 0.02" rpy="0.1 0.2 -0.3"/>
  </joint>
  <link name="hand">
    <inertial><origin xyz="0.0 0.005 0.05" rpy="0.4 -0.3 0.2"/><mass value="0.4"/>
      <inertia ixx="0.0003" ixy="0.00001" ixz="-0.00002" iyy="0.00028" iyz="0.000015" izz="0.00015"/></inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="hand"/><child link="tool"/>
    <origin xyz="0.0 0.0 0.11" rpy="-0.2 0.35 0.15"/>
  </joint>
  <link name="tool"/>
</robot>
