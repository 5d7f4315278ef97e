<?xml version="1.0"?>
<!-- pinneck head_neck: written by `python -m pinneck.occupant.seed_tables` from the seed's
     Tables 11.1.1-11.1.4 (and section 11.2.2 for the jaw). Frame: X forward, Y left,
     Z up. Each 6-DOF connection is a chain x, y, z, rz, ry, rx of 1-DOF joints through
     massless links; pinneck loads each chain as one Pinocchio composite joint.
     C5 Izz corrected from the seed's 0.41e-3 to 0.40e-3 kg m^2 (triangle
     inequality). -->
<robot name="head_neck">
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="49.14"/>
      <inertia ixx="1.243" ixy="0" ixz="0" iyy="1.243" iyz="0" izz="1.243"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.005" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/torso.obj"/></geometry>
      <material name="torso"><color rgba="0.35 0.45 0.6 1"/></material>
    </visual>
  </link>
  <link name="torso_c7__x"/>
  <joint name="torso_c7_x" type="prismatic">
    <parent link="torso"/>
    <child link="torso_c7__x"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="torso_c7__y"/>
  <joint name="torso_c7_y" type="prismatic">
    <parent link="torso_c7__x"/>
    <child link="torso_c7__y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="torso_c7__z"/>
  <joint name="torso_c7_z" type="prismatic">
    <parent link="torso_c7__y"/>
    <child link="torso_c7__z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="torso_c7__rz"/>
  <joint name="torso_c7_rz" type="revolute">
    <parent link="torso_c7__z"/>
    <child link="torso_c7__rz"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="torso_c7__ry"/>
  <joint name="torso_c7_ry" type="revolute">
    <parent link="torso_c7__rz"/>
    <child link="torso_c7__ry"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <joint name="torso_c7_rx" type="revolute">
    <parent link="torso_c7__ry"/>
    <child link="c7"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c7">
    <inertial>
      <origin xyz="0 0 0.007" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00032" iyz="0" izz="0.00064"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.007" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/vertebra.obj"/></geometry>
      <material name="vertebra"><color rgba="0.9 0.85 0.7 1"/></material>
    </visual>
  </link>
  <link name="c7_c6__x"/>
  <joint name="c7_c6_x" type="prismatic">
    <parent link="c7"/>
    <child link="c7_c6__x"/>
    <origin xyz="0 0 0.015" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c7_c6__y"/>
  <joint name="c7_c6_y" type="prismatic">
    <parent link="c7_c6__x"/>
    <child link="c7_c6__y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c7_c6__z"/>
  <joint name="c7_c6_z" type="prismatic">
    <parent link="c7_c6__y"/>
    <child link="c7_c6__z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c7_c6__rz"/>
  <joint name="c7_c6_rz" type="revolute">
    <parent link="c7_c6__z"/>
    <child link="c7_c6__rz"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c7_c6__ry"/>
  <joint name="c7_c6_ry" type="revolute">
    <parent link="c7_c6__rz"/>
    <child link="c7_c6__ry"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <joint name="c7_c6_rx" type="revolute">
    <parent link="c7_c6__ry"/>
    <child link="c6"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c6">
    <inertial>
      <origin xyz="0 0 0.007" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.00022" ixy="0" ixz="0" iyy="0.00022" iyz="0" izz="0.00044"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.007" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/vertebra.obj"/></geometry>
      <material name="vertebra"><color rgba="0.9 0.85 0.7 1"/></material>
    </visual>
  </link>
  <link name="c6_c5__x"/>
  <joint name="c6_c5_x" type="prismatic">
    <parent link="c6"/>
    <child link="c6_c5__x"/>
    <origin xyz="0 0 0.013" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c6_c5__y"/>
  <joint name="c6_c5_y" type="prismatic">
    <parent link="c6_c5__x"/>
    <child link="c6_c5__y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c6_c5__z"/>
  <joint name="c6_c5_z" type="prismatic">
    <parent link="c6_c5__y"/>
    <child link="c6_c5__z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c6_c5__rz"/>
  <joint name="c6_c5_rz" type="revolute">
    <parent link="c6_c5__z"/>
    <child link="c6_c5__rz"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c6_c5__ry"/>
  <joint name="c6_c5_ry" type="revolute">
    <parent link="c6_c5__rz"/>
    <child link="c6_c5__ry"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <joint name="c6_c5_rx" type="revolute">
    <parent link="c6_c5__ry"/>
    <child link="c5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c5">
    <inertial>
      <origin xyz="0 0 0.007" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0004"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.007" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/vertebra.obj"/></geometry>
      <material name="vertebra"><color rgba="0.9 0.85 0.7 1"/></material>
    </visual>
  </link>
  <link name="c5_c4__x"/>
  <joint name="c5_c4_x" type="prismatic">
    <parent link="c5"/>
    <child link="c5_c4__x"/>
    <origin xyz="0 0 0.013" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c5_c4__y"/>
  <joint name="c5_c4_y" type="prismatic">
    <parent link="c5_c4__x"/>
    <child link="c5_c4__y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c5_c4__z"/>
  <joint name="c5_c4_z" type="prismatic">
    <parent link="c5_c4__y"/>
    <child link="c5_c4__z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c5_c4__rz"/>
  <joint name="c5_c4_rz" type="revolute">
    <parent link="c5_c4__z"/>
    <child link="c5_c4__rz"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c5_c4__ry"/>
  <joint name="c5_c4_ry" type="revolute">
    <parent link="c5_c4__rz"/>
    <child link="c5_c4__ry"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <joint name="c5_c4_rx" type="revolute">
    <parent link="c5_c4__ry"/>
    <child link="c4"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c4">
    <inertial>
      <origin xyz="0 0 0.007" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.00019" ixy="0" ixz="0" iyy="0.00019" iyz="0" izz="0.00037"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.007" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/vertebra.obj"/></geometry>
      <material name="vertebra"><color rgba="0.9 0.85 0.7 1"/></material>
    </visual>
  </link>
  <link name="c4_c3__x"/>
  <joint name="c4_c3_x" type="prismatic">
    <parent link="c4"/>
    <child link="c4_c3__x"/>
    <origin xyz="0 0 0.014" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c4_c3__y"/>
  <joint name="c4_c3_y" type="prismatic">
    <parent link="c4_c3__x"/>
    <child link="c4_c3__y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c4_c3__z"/>
  <joint name="c4_c3_z" type="prismatic">
    <parent link="c4_c3__y"/>
    <child link="c4_c3__z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c4_c3__rz"/>
  <joint name="c4_c3_rz" type="revolute">
    <parent link="c4_c3__z"/>
    <child link="c4_c3__rz"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c4_c3__ry"/>
  <joint name="c4_c3_ry" type="revolute">
    <parent link="c4_c3__rz"/>
    <child link="c4_c3__ry"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <joint name="c4_c3_rx" type="revolute">
    <parent link="c4_c3__ry"/>
    <child link="c3"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c3">
    <inertial>
      <origin xyz="0 0 0.007" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.00018" ixy="0" ixz="0" iyy="0.00018" iyz="0" izz="0.00036"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.007" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/vertebra.obj"/></geometry>
      <material name="vertebra"><color rgba="0.9 0.85 0.7 1"/></material>
    </visual>
  </link>
  <link name="c3_c2__x"/>
  <joint name="c3_c2_x" type="prismatic">
    <parent link="c3"/>
    <child link="c3_c2__x"/>
    <origin xyz="0 0 0.014" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c3_c2__y"/>
  <joint name="c3_c2_y" type="prismatic">
    <parent link="c3_c2__x"/>
    <child link="c3_c2__y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c3_c2__z"/>
  <joint name="c3_c2_z" type="prismatic">
    <parent link="c3_c2__y"/>
    <child link="c3_c2__z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c3_c2__rz"/>
  <joint name="c3_c2_rz" type="revolute">
    <parent link="c3_c2__z"/>
    <child link="c3_c2__rz"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c3_c2__ry"/>
  <joint name="c3_c2_ry" type="revolute">
    <parent link="c3_c2__rz"/>
    <child link="c3_c2__ry"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <joint name="c3_c2_rx" type="revolute">
    <parent link="c3_c2__ry"/>
    <child link="c2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c2">
    <inertial>
      <origin xyz="0 0 0.009" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.00039"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.009" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/vertebra.obj"/></geometry>
      <material name="vertebra"><color rgba="0.9 0.85 0.7 1"/></material>
    </visual>
  </link>
  <link name="c2_c1__x"/>
  <joint name="c2_c1_x" type="prismatic">
    <parent link="c2"/>
    <child link="c2_c1__x"/>
    <origin xyz="0 0 0.017" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c2_c1__y"/>
  <joint name="c2_c1_y" type="prismatic">
    <parent link="c2_c1__x"/>
    <child link="c2_c1__y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c2_c1__z"/>
  <joint name="c2_c1_z" type="prismatic">
    <parent link="c2_c1__y"/>
    <child link="c2_c1__z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c2_c1__rz"/>
  <joint name="c2_c1_rz" type="revolute">
    <parent link="c2_c1__z"/>
    <child link="c2_c1__rz"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c2_c1__ry"/>
  <joint name="c2_c1_ry" type="revolute">
    <parent link="c2_c1__rz"/>
    <child link="c2_c1__ry"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <joint name="c2_c1_rx" type="revolute">
    <parent link="c2_c1__ry"/>
    <child link="c1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c1">
    <inertial>
      <origin xyz="0 0 0.009" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.00039"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.009" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/vertebra.obj"/></geometry>
      <material name="vertebra"><color rgba="0.9 0.85 0.7 1"/></material>
    </visual>
  </link>
  <link name="c1_head__x"/>
  <joint name="c1_head_x" type="prismatic">
    <parent link="c1"/>
    <child link="c1_head__x"/>
    <origin xyz="0 0 0.018" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c1_head__y"/>
  <joint name="c1_head_y" type="prismatic">
    <parent link="c1_head__x"/>
    <child link="c1_head__y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c1_head__z"/>
  <joint name="c1_head_z" type="prismatic">
    <parent link="c1_head__y"/>
    <child link="c1_head__z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c1_head__rz"/>
  <joint name="c1_head_rz" type="revolute">
    <parent link="c1_head__z"/>
    <child link="c1_head__rz"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="c1_head__ry"/>
  <joint name="c1_head_ry" type="revolute">
    <parent link="c1_head__rz"/>
    <child link="c1_head__ry"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <joint name="c1_head_rx" type="revolute">
    <parent link="c1_head__ry"/>
    <child link="head"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592654" upper="3.141592654" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="0.012 0 0.07" rpy="0 0 0"/>
      <mass value="4.38"/>
      <inertia ixx="0.0181" ixy="0" ixz="0" iyy="0.0215" iyz="0" izz="0.0142"/>
    </inertial>
    <visual>
      <origin xyz="0.012 0 0.07" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/head.obj"/></geometry>
      <material name="head"><color rgba="0.95 0.75 0.6 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.012 0 0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
  </link>
</robot>
