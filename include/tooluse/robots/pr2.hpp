#pragma once
// The project's own PR2: the kinematic tree of the PR2 (base, torso, head, both arms, grippers)
// with the joint origins, axes, limits, soft limits and link masses of the robot's published
// description, and simple collision shapes (boxes, cylinders, spheres) instead of meshes, so that
// it loads and simulates with no asset files. Load it with kinematics::parse_urdf(pr2_urdf).
#include <string_view>

namespace tooluse::robots {

/// URDF text of the default robot. Chains used by the skills: "base_link" to
/// "r_gripper_tool_frame" (torso + right arm, 8 joints) and the same for the left arm.
inline constexpr std::string_view pr2_urdf = R"URDF(<?xml version="1.0"?>
<robot name="pr2">
  <link name="base_footprint"/>
  <link name="base_link">
    <inertial>
      <mass value="116.0"/>
      <origin xyz="-0.061 0 0.1465" rpy="0 0 0"/>
      <inertia ixx="5.652" ixy="-0.0097" ixz="1.294" iyy="5.669" iyz="-0.0074" izz="3.683"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <geometry><box size="0.668 0.668 0.25"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <geometry><box size="0.668 0.668 0.25"/></geometry>
    </collision>
  </link>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.051" rpy="0 0 0"/>
  </joint>
  <link name="torso_lift_link">
    <inertial>
      <mass value="36.248"/>
      <origin xyz="-0.1 0 -0.0885" rpy="0 0 0"/>
      <inertia ixx="2.7717" ixy="0.0043" ixz="-0.1604" iyy="2.51" iyz="0.0297" izz="0.5264"/>
    </inertial>
    <visual>
      <origin xyz="-0.1 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.3 0.62 0.4"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.1 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.3 0.62 0.4"/></geometry>
    </collision>
  </link>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="torso_lift_link"/>
    <origin xyz="-0.05 0 0.739675" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.33" effort="10000" velocity="0.013"/>
    <safety_controller soft_lower_limit="0.0115" soft_upper_limit="0.325" k_position="100" k_velocity="10"/>
  </joint>
  <link name="head_pan_link">
    <inertial>
      <mass value="6.339"/>
      <origin xyz="0.010907 0.031693 0.090507" rpy="0 0 0"/>
      <inertia ixx="0.0325" ixy="0.00064" ixz="0.0026" iyy="0.0465" iyz="-0.0025" izz="0.0577"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.2 0.25 0.14"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.2 0.25 0.14"/></geometry>
    </collision>
  </link>
  <joint name="head_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="head_pan_link"/>
    <origin xyz="-0.01707 0 0.38145" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.007" upper="3.007" effort="2.645" velocity="6.0"/>
    <safety_controller soft_lower_limit="-2.857" soft_upper_limit="2.857" k_position="100" k_velocity="10"/>
  </joint>
  <link name="head_tilt_link">
    <inertial>
      <mass value="4.479"/>
      <origin xyz="0.001716 -0.019556 0.055002" rpy="0 0 0"/>
      <inertia ixx="0.0242" ixy="0.00062" ixz="-0.0001" iyy="0.0547" iyz="0.0028" izz="0.0673"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0.06" rpy="0 0 0"/>
      <geometry><box size="0.14 0.3 0.1"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.02 0 0.06" rpy="0 0 0"/>
      <geometry><box size="0.14 0.3 0.1"/></geometry>
    </collision>
  </link>
  <joint name="head_tilt_joint" type="revolute">
    <parent link="head_pan_link"/>
    <child link="head_tilt_link"/>
    <origin xyz="0.068 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.471238" upper="1.39626" effort="18" velocity="5.0"/>
    <safety_controller soft_lower_limit="-0.3712" soft_upper_limit="1.29626" k_position="100" k_velocity="10"/>
  </joint>
  <link name="head_plate_frame"/>
  <joint name="head_plate_frame_joint" type="fixed">
    <parent link="head_tilt_link"/>
    <child link="head_plate_frame"/>
    <origin xyz="0.0232 0 0.0645" rpy="0 0 0"/>
  </joint>
  <link name="r_shoulder_pan_link">
    <inertial>
      <mass value="25.799322"/>
      <origin xyz="-0.001201 0.024513 -0.098231" rpy="0 0 0"/>
      <inertia ixx="0.8662" ixy="-0.0609" ixz="-0.1212" iyy="0.8742" iyz="-0.0589" izz="0.2735"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.35"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.35"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="r_shoulder_pan_link"/>
    <origin xyz="0 -0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2853981634" upper="0.714601836603" effort="30" velocity="2.088"/>
    <safety_controller soft_lower_limit="-2.1353981634" soft_upper_limit="0.564601836603" k_position="100" k_velocity="10"/>
  </joint>
  <link name="r_shoulder_lift_link">
    <inertial>
      <mass value="2.74988"/>
      <origin xyz="0.02195 -0.02664 -0.03127" rpy="0 0 0"/>
      <inertia ixx="0.02106" ixy="0.00497" ixz="-0.00195" iyy="0.02127" iyz="0.0011" izz="0.01976"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_lift_joint" type="revolute">
    <parent link="r_shoulder_pan_link"/>
    <child link="r_shoulder_lift_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
    <safety_controller soft_lower_limit="-0.3536" soft_upper_limit="1.2963" k_position="100" k_velocity="10"/>
  </joint>
  <link name="r_upper_arm_roll_link">
    <inertial>
      <mass value="0.1"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="r_upper_arm_roll_joint" type="revolute">
    <parent link="r_shoulder_lift_link"/>
    <child link="r_upper_arm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.9" upper="0.8" effort="30" velocity="3.27"/>
    <safety_controller soft_lower_limit="-3.75" soft_upper_limit="0.65" k_position="100" k_velocity="10"/>
  </joint>
  <link name="r_upper_arm_link">
    <inertial>
      <mass value="6.01769"/>
      <origin xyz="0.21398 -0.01621 -0.0002" rpy="0 0 0"/>
      <inertia ixx="0.01538" ixy="0.00376" ixz="-0.00071" iyy="0.07474" iyz="-0.00018" izz="0.07609"/>
    </inertial>
    <visual>
      <origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.075" length="0.3"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.075" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="r_upper_arm_joint" type="fixed">
    <parent link="r_upper_arm_roll_link"/>
    <child link="r_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_elbow_flex_link">
    <inertial>
      <mass value="1.90327"/>
      <origin xyz="0.01014 0.00032 -0.01211" rpy="0 0 0"/>
      <inertia ixx="0.003465" ixy="4.07e-05" ixz="0.000432" iyy="0.004416" iyz="-3.97e-05" izz="0.003592"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
  </link>
  <joint name="r_elbow_flex_joint" type="revolute">
    <parent link="r_upper_arm_link"/>
    <child link="r_elbow_flex_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3213" upper="0.0" effort="30" velocity="3.3"/>
    <safety_controller soft_lower_limit="-2.1213" soft_upper_limit="-0.15" k_position="100" k_velocity="10"/>
  </joint>
  <link name="r_forearm_roll_link">
    <inertial>
      <mass value="0.1"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="r_forearm_roll_joint" type="continuous">
    <parent link="r_elbow_flex_link"/>
    <child link="r_forearm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.6"/>
  </joint>
  <link name="r_forearm_link">
    <inertial>
      <mass value="2.57968"/>
      <origin xyz="0.18791 -0.00017 -0.00912" rpy="0 0 0"/>
      <inertia ixx="0.003649" ixy="5.22e-05" ixz="0.000715" iyy="0.015077" iyz="-1.31e-05" izz="0.016593"/>
    </inertial>
    <visual>
      <origin xyz="0.17 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.17 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
    </collision>
  </link>
  <joint name="r_forearm_joint" type="fixed">
    <parent link="r_forearm_roll_link"/>
    <child link="r_forearm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_wrist_flex_link">
    <inertial>
      <mass value="0.61402"/>
      <origin xyz="-0.00157 0 -0.00075" rpy="0 0 0"/>
      <inertia ixx="0.000652" ixy="0" ixz="3e-06" iyy="0.000198" iyz="0" izz="0.000645"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="r_wrist_flex_joint" type="revolute">
    <parent link="r_forearm_link"/>
    <child link="r_wrist_flex_link"/>
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.18" upper="0.0" effort="10" velocity="3.078"/>
    <safety_controller soft_lower_limit="-2.0" soft_upper_limit="-0.1" k_position="100" k_velocity="10"/>
  </joint>
  <link name="r_wrist_roll_link">
    <inertial>
      <mass value="0.1"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="r_wrist_roll_joint" type="continuous">
    <parent link="r_wrist_flex_link"/>
    <child link="r_wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.6"/>
  </joint>
  <link name="r_gripper_palm_link">
    <inertial>
      <mass value="0.58007"/>
      <origin xyz="0.06623 0.00053 -0.00119" rpy="0 0 0"/>
      <inertia ixx="0.000352" ixy="-1.58e-05" ixz="-9e-07" iyy="0.000677" iyz="-6e-07" izz="0.000866"/>
    </inertial>
    <visual>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.08 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.08 0.06"/></geometry>
    </collision>
  </link>
  <joint name="r_gripper_palm_joint" type="fixed">
    <parent link="r_wrist_roll_link"/>
    <child link="r_gripper_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_gripper_l_finger_link">
    <inertial>
      <mass value="0.17126"/>
      <origin xyz="0.035 0.005 0" rpy="0 0 0"/>
      <inertia ixx="7.7e-05" ixy="0" ixz="0" iyy="0.000198" iyz="0" izz="0.000181"/>
    </inertial>
    <visual>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.02 0.025"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.02 0.025"/></geometry>
    </collision>
  </link>
  <joint name="r_gripper_l_finger_joint" type="revolute">
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_l_finger_link"/>
    <origin xyz="0.07691 0.01 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
  </joint>
  <link name="r_gripper_l_finger_tip_link">
    <inertial>
      <mass value="0.04419"/>
      <origin xyz="0.004 0.002 0" rpy="0 0 0"/>
      <inertia ixx="8.4e-06" ixy="0" ixz="0" iyy="7.5e-06" iyz="0" izz="1.38e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.015 0.02"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.015 0.02"/></geometry>
    </collision>
  </link>
  <joint name="r_gripper_l_finger_tip_joint" type="revolute">
    <parent link="r_gripper_l_finger_link"/>
    <child link="r_gripper_l_finger_tip_link"/>
    <origin xyz="0.09137 0.00495 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <mimic joint="r_gripper_l_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="r_gripper_r_finger_link">
    <inertial>
      <mass value="0.17126"/>
      <origin xyz="0.035 -0.005 0" rpy="0 0 0"/>
      <inertia ixx="7.7e-05" ixy="0" ixz="0" iyy="0.000198" iyz="0" izz="0.000181"/>
    </inertial>
    <visual>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.02 0.025"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.02 0.025"/></geometry>
    </collision>
  </link>
  <joint name="r_gripper_r_finger_joint" type="revolute">
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_r_finger_link"/>
    <origin xyz="0.07691 -0.01 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <mimic joint="r_gripper_l_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="r_gripper_r_finger_tip_link">
    <inertial>
      <mass value="0.04419"/>
      <origin xyz="0.004 -0.002 0" rpy="0 0 0"/>
      <inertia ixx="8.4e-06" ixy="0" ixz="0" iyy="7.5e-06" iyz="0" izz="1.38e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.015 0.02"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.015 0.02"/></geometry>
    </collision>
  </link>
  <joint name="r_gripper_r_finger_tip_joint" type="revolute">
    <parent link="r_gripper_r_finger_link"/>
    <child link="r_gripper_r_finger_tip_link"/>
    <origin xyz="0.09137 -0.00495 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <mimic joint="r_gripper_l_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="r_gripper_tool_frame"/>
  <joint name="r_gripper_tool_joint" type="fixed">
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_tool_frame"/>
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_shoulder_pan_link">
    <inertial>
      <mass value="25.799322"/>
      <origin xyz="-0.001201 -0.024513 -0.098231" rpy="0 0 0"/>
      <inertia ixx="0.8662" ixy="0.0609" ixz="-0.1212" iyy="0.8742" iyz="0.0589" izz="0.2735"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.35"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.35"/></geometry>
    </collision>
  </link>
  <joint name="l_shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="l_shoulder_pan_link"/>
    <origin xyz="0 0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.714601836603" upper="2.2853981634" effort="30" velocity="2.088"/>
    <safety_controller soft_lower_limit="-0.564601836603" soft_upper_limit="2.1353981634" k_position="100" k_velocity="10"/>
  </joint>
  <link name="l_shoulder_lift_link">
    <inertial>
      <mass value="2.74988"/>
      <origin xyz="0.02195 0.02664 -0.03127" rpy="0 0 0"/>
      <inertia ixx="0.02106" ixy="-0.00497" ixz="-0.00195" iyy="0.02127" iyz="-0.0011" izz="0.01976"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </collision>
  </link>
  <joint name="l_shoulder_lift_joint" type="revolute">
    <parent link="l_shoulder_pan_link"/>
    <child link="l_shoulder_lift_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
    <safety_controller soft_lower_limit="-0.3536" soft_upper_limit="1.2963" k_position="100" k_velocity="10"/>
  </joint>
  <link name="l_upper_arm_roll_link">
    <inertial>
      <mass value="0.1"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="l_upper_arm_roll_joint" type="revolute">
    <parent link="l_shoulder_lift_link"/>
    <child link="l_upper_arm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="3.9" effort="30" velocity="3.27"/>
    <safety_controller soft_lower_limit="-0.65" soft_upper_limit="3.75" k_position="100" k_velocity="10"/>
  </joint>
  <link name="l_upper_arm_link">
    <inertial>
      <mass value="6.01769"/>
      <origin xyz="0.21398 0.01621 -0.0002" rpy="0 0 0"/>
      <inertia ixx="0.01538" ixy="-0.00376" ixz="-0.00071" iyy="0.07474" iyz="0.00018" izz="0.07609"/>
    </inertial>
    <visual>
      <origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.075" length="0.3"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.075" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="l_upper_arm_joint" type="fixed">
    <parent link="l_upper_arm_roll_link"/>
    <child link="l_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_elbow_flex_link">
    <inertial>
      <mass value="1.90327"/>
      <origin xyz="0.01014 -0.00032 -0.01211" rpy="0 0 0"/>
      <inertia ixx="0.003465" ixy="-4.07e-05" ixz="0.000432" iyy="0.004416" iyz="3.97e-05" izz="0.003592"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
  </link>
  <joint name="l_elbow_flex_joint" type="revolute">
    <parent link="l_upper_arm_link"/>
    <child link="l_elbow_flex_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3213" upper="0.0" effort="30" velocity="3.3"/>
    <safety_controller soft_lower_limit="-2.1213" soft_upper_limit="-0.15" k_position="100" k_velocity="10"/>
  </joint>
  <link name="l_forearm_roll_link">
    <inertial>
      <mass value="0.1"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="l_forearm_roll_joint" type="continuous">
    <parent link="l_elbow_flex_link"/>
    <child link="l_forearm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.6"/>
  </joint>
  <link name="l_forearm_link">
    <inertial>
      <mass value="2.57968"/>
      <origin xyz="0.18791 0.00017 -0.00912" rpy="0 0 0"/>
      <inertia ixx="0.003649" ixy="-5.22e-05" ixz="0.000715" iyy="0.015077" iyz="1.31e-05" izz="0.016593"/>
    </inertial>
    <visual>
      <origin xyz="0.17 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.17 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
    </collision>
  </link>
  <joint name="l_forearm_joint" type="fixed">
    <parent link="l_forearm_roll_link"/>
    <child link="l_forearm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_wrist_flex_link">
    <inertial>
      <mass value="0.61402"/>
      <origin xyz="-0.00157 0 -0.00075" rpy="0 0 0"/>
      <inertia ixx="0.000652" ixy="0" ixz="3e-06" iyy="0.000198" iyz="0" izz="0.000645"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="l_wrist_flex_joint" type="revolute">
    <parent link="l_forearm_link"/>
    <child link="l_wrist_flex_link"/>
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.18" upper="0.0" effort="10" velocity="3.078"/>
    <safety_controller soft_lower_limit="-2.0" soft_upper_limit="-0.1" k_position="100" k_velocity="10"/>
  </joint>
  <link name="l_wrist_roll_link">
    <inertial>
      <mass value="0.1"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="l_wrist_roll_joint" type="continuous">
    <parent link="l_wrist_flex_link"/>
    <child link="l_wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.6"/>
  </joint>
  <link name="l_gripper_palm_link">
    <inertial>
      <mass value="0.58007"/>
      <origin xyz="0.06623 -0.00053 -0.00119" rpy="0 0 0"/>
      <inertia ixx="0.000352" ixy="1.58e-05" ixz="-9e-07" iyy="0.000677" iyz="6e-07" izz="0.000866"/>
    </inertial>
    <visual>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.08 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.08 0.06"/></geometry>
    </collision>
  </link>
  <joint name="l_gripper_palm_joint" type="fixed">
    <parent link="l_wrist_roll_link"/>
    <child link="l_gripper_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_gripper_l_finger_link">
    <inertial>
      <mass value="0.17126"/>
      <origin xyz="0.035 0.005 0" rpy="0 0 0"/>
      <inertia ixx="7.7e-05" ixy="0" ixz="0" iyy="0.000198" iyz="0" izz="0.000181"/>
    </inertial>
    <visual>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.02 0.025"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.02 0.025"/></geometry>
    </collision>
  </link>
  <joint name="l_gripper_l_finger_joint" type="revolute">
    <parent link="l_gripper_palm_link"/>
    <child link="l_gripper_l_finger_link"/>
    <origin xyz="0.07691 0.01 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
  </joint>
  <link name="l_gripper_l_finger_tip_link">
    <inertial>
      <mass value="0.04419"/>
      <origin xyz="0.004 0.002 0" rpy="0 0 0"/>
      <inertia ixx="8.4e-06" ixy="0" ixz="0" iyy="7.5e-06" iyz="0" izz="1.38e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.015 0.02"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.015 0.02"/></geometry>
    </collision>
  </link>
  <joint name="l_gripper_l_finger_tip_joint" type="revolute">
    <parent link="l_gripper_l_finger_link"/>
    <child link="l_gripper_l_finger_tip_link"/>
    <origin xyz="0.09137 0.00495 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <mimic joint="l_gripper_l_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="l_gripper_r_finger_link">
    <inertial>
      <mass value="0.17126"/>
      <origin xyz="0.035 -0.005 0" rpy="0 0 0"/>
      <inertia ixx="7.7e-05" ixy="0" ixz="0" iyy="0.000198" iyz="0" izz="0.000181"/>
    </inertial>
    <visual>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.02 0.025"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.02 0.025"/></geometry>
    </collision>
  </link>
  <joint name="l_gripper_r_finger_joint" type="revolute">
    <parent link="l_gripper_palm_link"/>
    <child link="l_gripper_r_finger_link"/>
    <origin xyz="0.07691 -0.01 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <mimic joint="l_gripper_l_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="l_gripper_r_finger_tip_link">
    <inertial>
      <mass value="0.04419"/>
      <origin xyz="0.004 -0.002 0" rpy="0 0 0"/>
      <inertia ixx="8.4e-06" ixy="0" ixz="0" iyy="7.5e-06" iyz="0" izz="1.38e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.015 0.02"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.015 0.02"/></geometry>
    </collision>
  </link>
  <joint name="l_gripper_r_finger_tip_joint" type="revolute">
    <parent link="l_gripper_r_finger_link"/>
    <child link="l_gripper_r_finger_tip_link"/>
    <origin xyz="0.09137 -0.00495 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.548" effort="1000" velocity="0.5"/>
    <mimic joint="l_gripper_l_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="l_gripper_tool_frame"/>
  <joint name="l_gripper_tool_joint" type="fixed">
    <parent link="l_gripper_palm_link"/>
    <child link="l_gripper_tool_frame"/>
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
  </joint>
</robot>
)URDF";

}  // namespace tooluse::robots
