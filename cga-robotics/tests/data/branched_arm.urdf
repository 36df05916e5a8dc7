<?xml version="1.0"?>
<!-- For the Python tests of lock / lock_others: cga-robotics/tests/data/paper_arm.urdf
     with a two-finger gripper hanging off link5 (movable prismatic fingers with mass, on a
     fixed palm) and a movable head off the base. Below, the original comment.
     The paper's 5-DOF humanoid arm (eq. 27 and section 5), in metres, kilograms, seconds.
     Every link frame is world-aligned at q = 0 and sits on its joint's axis point x_i.
     e2 (y) points up; gravity is -9.81 m/s^2 along y.
     Not given by the paper, chosen here (see docs/model.md): link inertias (rods are
     solid cylinders of radius 2 cm along the arm, links 2 and 4 are solid spheres of radius
     2 cm) and the tool frame: the end-effector point x_p = (-0.5328, 0.25, 0) on the last
     axis, and the orientation line through x_p with direction z (e3) at q = 0. -->
<robot name="branched_arm">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0.25 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="10" velocity="10"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="-0.0891 -0.0008 0" rpy="0 0 0"/><mass value="0.45"/>
      <inertia ixx="9.0e-5" ixy="0" ixz="0" iyy="9.228e-4" iyz="0" izz="9.228e-4"/></inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="-0.153 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="10" velocity="10"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0.0007 0 0.001" rpy="0 0 0"/><mass value="0.05"/>
      <inertia ixx="8.0e-6" ixy="0" ixz="0" iyy="8.0e-6" iyz="0" izz="8.0e-6"/></inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="10" velocity="10"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="-0.065 0.001 0" rpy="0 0 0"/><mass value="0.34"/>
      <inertia ixx="6.8e-5" ixy="0" ixz="0" iyy="6.886e-4" iyz="0" izz="6.886e-4"/></inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="-0.152 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="10" velocity="10"/>
  </joint>
  <link name="link4">
    <inertial><origin xyz="-0.0058 0.0023 0.0079" rpy="0 0 0"/><mass value="0.1"/>
      <inertia ixx="1.6e-5" ixy="0" ixz="0" iyy="1.6e-5" iyz="0" izz="1.6e-5"/></inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/><child link="link5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-1 0 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="10" velocity="10"/>
  </joint>
  <link name="link5">
    <inertial><origin xyz="-0.1139 0.0022 0" rpy="0 0 0"/><mass value="0.11"/>
      <inertia ixx="2.2e-5" ixy="0" ixz="0" iyy="4.867e-4" iyz="0" izz="4.867e-4"/></inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link5"/><child link="tool"/>
    <origin xyz="-0.2278 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
  <!-- added: a gripper off link5 (fixed palm, two prismatic fingers) and a head off the base -->
  <joint name="palm_joint" type="fixed">
    <parent link="link5"/><child link="palm"/>
    <origin xyz="-0.2 0.01 0" rpy="0.1 0 0.2"/>
  </joint>
  <link name="palm">
    <inertial><origin xyz="-0.01 0 0" rpy="0 0 0"/><mass value="0.05"/>
      <inertia ixx="1.0e-5" ixy="0" ixz="0" iyy="1.2e-5" iyz="0" izz="1.1e-5"/></inertial>
  </link>
  <joint name="finger_left" type="prismatic">
    <parent link="palm"/><child link="finger_left_link"/>
    <origin xyz="-0.02 0.015 0" rpy="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.03" effort="5" velocity="0.1"/>
  </joint>
  <link name="finger_left_link">
    <inertial><origin xyz="-0.01 0 0.002" rpy="0.2 0 0"/><mass value="0.02"/>
      <inertia ixx="2.0e-6" ixy="1.0e-7" ixz="0" iyy="3.0e-6" iyz="0" izz="2.5e-6"/></inertial>
  </link>
  <joint name="finger_right" type="prismatic">
    <parent link="palm"/><child link="finger_right_link"/>
    <origin xyz="-0.02 -0.015 0" rpy="0 0 -0.3"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.03" effort="5" velocity="0.1"/>
  </joint>
  <link name="finger_right_link">
    <inertial><origin xyz="-0.01 0 -0.002" rpy="-0.2 0 0"/><mass value="0.02"/>
      <inertia ixx="2.0e-6" ixy="-1.0e-7" ixz="0" iyy="3.0e-6" iyz="0" izz="2.5e-6"/></inertial>
  </link>
  <joint name="head_pan" type="revolute">
    <parent link="base"/><child link="head"/>
    <origin xyz="0.1 0.4 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="1"/>
  </joint>
  <link name="head">
    <inertial><origin xyz="0 0.05 0" rpy="0 0 0"/><mass value="0.5"/>
      <inertia ixx="1.0e-3" ixy="0" ixz="0" iyy="1.0e-3" iyz="0" izz="1.0e-3"/></inertial>
  </link>
</robot>
