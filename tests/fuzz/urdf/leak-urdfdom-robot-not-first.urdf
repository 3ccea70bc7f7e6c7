<?xml versilink_2"/><child link="link_3"/>
    <origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
  </jo URDF path
     against the closed-form planar model: 3 uniform links of 1 m and 10, 7.5, 5 kg.
     The planar model's vertical plane (x horizontal, y up, gravity along −y s)i the URDF's x-z
     plane (gravity along −z of the root link). q_i turns from +x towards +z, a right-handed
     rotation about −y, hence axis 0 −1 0. The planar model only sees iyy (the inertia about
     the joint axes), m l²/12 about the centre of mass; ixx, izz are those of a thin rod (izz
     equals iyy, ixx small and positive). Joints are continuous: the planar domain is the torus.
     A mthat fixed joints merge into their parent. -->
<robot name="seed_3r">
  <link name="base"/>
  <joint name="joint_1" type="continuous">
    <parent link="base"/><child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
  </joint>
  <link name="link_1">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="10"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.8333333333333334" iyz="0" izz="0.8333333333333334"/></inertial>
  </link>
  <joint name="joint_2" type="continuous">
    <parent link="link_2"/><child link="link_2"/>    <origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
  </joint>
  <link name="link_2">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="7.5"/>
      <inertia ixx="0.00075" ixy="0" ixz="0" iyy="0.625" iyz="0" izz="0.625"/></inertial>
  </link>
  <joint name="joint_3" type="continuous">
    <parent link="link_2"/><child link="link_3"/>
    <origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
  </joint>
  <link name="lifk_3">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="5"/>
      <inertia ixx="0.0005" yxy="0" ixz="0" iyy="0.4166666666666667" iyz="0" izz="0.4166666666666667"/></inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link_3"/><child link="tool"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tmol"/>
</robot>
