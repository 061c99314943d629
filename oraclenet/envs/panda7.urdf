<?xml version="1.0"?>
<!--
  panda7: this project's own 7-DOF arm, Franka-Panda-like.

  The joint origins, axes and limits follow the published Franka Emika Panda kinematics (the DH
  parameters: d1 = 0.333, d3 = 0.316, a3 = 0.0825, a4 = -0.0825, d5 = 0.384, a6 = 0.088, flange
  d = 0.107). The collision geometry is this project's approximation: a few cylinders, spheres and
  boxes per link, sized roughly like the real arm. None of this is Franka's description files or
  meshes, and it is not meant for controlling a real robot.

  Link frames are those of the Panda: each link's frame sits on its joint, with z along the joint's
  axis. Adjacent links overlap at their joint by construction (the planner never checks adjacent
  links against each other); links two apart that meet at a joint housing are listed in the spec's
  robot.allowed_contacts.
-->
<robot name="panda7">

  <link name="panda_link0">
    <!-- the base: a drum with the cable housing at its back -->
    <collision>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.14"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.09 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.12 0.14 0.1"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>

  <link name="panda_link1">
    <!-- the shoulder column, from the base's top to just below joint 2 -->
    <collision>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.26"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>

  <link name="panda_link2">
    <!-- joint 2's housing (along its axis) and the lower upper arm (along -y, towards joint 3) -->
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.14"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.1 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.12"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>

  <link name="panda_link3">
    <!-- the upper upper arm (along -z, back towards joint 2) and the elbow bulge towards joint 4 -->
    <collision>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.16"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.03 0 -0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>

  <link name="panda_link4">
    <!-- the elbow: joint 4's housing and the start of the forearm (along +y, towards joint 5) -->
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.13"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.04 0.06 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>

  <link name="panda_link5">
    <!-- the forearm (along -z, back towards the elbow): thick near the elbow, slim towards the wrist,
         and a small shell at joint 5; slim on purpose, so the hand can fold down beside it (q6 near 0) -->
    <collision>
      <origin xyz="0 0 -0.27" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.01 0 -0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.16"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>

  <link name="panda_link6">
    <!-- the wrist: joint 6's housing and the arm towards joint 7 (along +x) -->
    <collision>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.06 0 0.0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>

  <link name="panda_link7">
    <!-- the flange's drum, along joint 7's axis (joint 7 itself sits in link 6's housing) -->
    <collision>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>

  <!-- the flange frame: no geometry of its own -->
  <link name="panda_link8"/>

  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>

  <link name="panda_hand">
    <!-- a simple parallel gripper: the hand's body across y, and the open fingers as one block; the
         tool point (between the fingertips) is 0.1034 along z -->
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.065 0.205 0.07"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.09" rpy="0 0 0"/>
      <geometry><box size="0.025 0.09 0.04"/></geometry>
    </collision>
  </link>

</robot>
