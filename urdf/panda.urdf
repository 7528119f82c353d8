<?xml version="1.0" encoding="utf-8"?>
<!--
  Franka Emika Panda (7 arm joints, Franka Hand with fingers fixed fully open),
  written from published figures (shared/franka_facts.md):
    joint origins and limits: franka_description (equal to the modified DH frames),
    inertials: Gaz et al. 2019 identified set (as franka_ros inertial.yaml),
    hand/TCP: F_T_EE rotation -pi/4, TCP 0.1034 m past the hand,
    geometry: primitive fit to the franka_ros meshes (capsule = cylinder + two spheres).
  Finger joints are fixed at 0.04 m each (hand open), so the arm is a 7-DoF serial chain.
  Acceleration, jerk and torque-rate limits (not expressible in URDF) live in
  config/joint_limits.yaml.
  The <mujoco> element is read by the MuJoCo URDF importer only.
-->
<robot name="panda">
  <mujoco>
    <compiler angle="radian" discardvisual="true" fusestatic="false" balanceinertia="false"/>
  </mujoco>
  <material name="panda_white"><color rgba="0.95 0.95 0.95 1"/></material>
  <material name="panda_dark"><color rgba="0.25 0.25 0.25 1"/></material>
  <link name="panda_link0">
    <inertial>
      <origin xyz="-0.041018 -0.00014 0.049974" rpy="0 0 0"/>
      <mass value="0.629769"/>
      <inertia ixx="0.00315" iyy="0.00388" izz="0.004285" ixy="8.2904e-07" ixz="0.00015" iyz="8.2299e-06"/>
    </inertial>
    <visual>
      <origin xyz="-0.041 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.226 0.19 0.14"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="-0.041 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.226 0.19 0.14"/></geometry>
    </collision>
  </link>
  <link name="panda_link1">
    <inertial>
      <origin xyz="0.003875 0.002081 -0.04762" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="0.70337" iyy="0.70661" izz="0.009117" ixy="-0.000139" ixz="0.006772" iyz="0.019169"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.105" rpy="0 0 0"/>
      <geometry><cylinder radius="0.056" length="0.17"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 -0.045 0" rpy="0 1.5707963268 -1.5707963268"/>
      <geometry><cylinder radius="0.063" length="0.05"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 -0.02 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.063"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 -0.07 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.063"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 -0.0375 -0.0525" rpy="0 2.3561944902 -1.5707963268"/>
      <geometry><cylinder radius="0.06" length="0.02121320344"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 -0.03 -0.045" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 -0.045 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.105" rpy="0 0 0"/>
      <geometry><cylinder radius="0.056" length="0.17"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.045 0" rpy="0 1.5707963268 -1.5707963268"/>
      <geometry><cylinder radius="0.063" length="0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.02 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.063"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.07 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.063"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.0375 -0.0525" rpy="0 2.3561944902 -1.5707963268"/>
      <geometry><cylinder radius="0.06" length="0.02121320344"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.03 -0.045" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.045 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <link name="panda_link2">
    <inertial>
      <origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="0.007962" iyy="0.02811" izz="0.025995" ixy="-0.003925" ixz="0.010254" iyz="0.000704"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.061" length="0.07"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.061"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.061"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 -0.1 0" rpy="0 1.5707963268 -1.5707963268"/>
      <geometry><cylinder radius="0.056" length="0.18"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 -0.01 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 -0.19 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 -0.0525 0.0375" rpy="0 0.7853981634 -1.5707963268"/>
      <geometry><cylinder radius="0.06" length="0.02121320344"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 -0.045 0.03" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 -0.06 0.045" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.061" length="0.07"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.061"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.061"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.1 0" rpy="0 1.5707963268 -1.5707963268"/>
      <geometry><cylinder radius="0.056" length="0.18"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.01 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.19 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.0525 0.0375" rpy="0 0.7853981634 -1.5707963268"/>
      <geometry><cylinder radius="0.06" length="0.02121320344"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.045 0.03" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.06 0.045" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <link name="panda_link3">
    <inertial>
      <origin xyz="0.027518 0.039252 -0.066502" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="0.037242" iyy="0.036155" izz="0.01083" ixy="-0.004761" ixz="-0.011396" iyz="-0.012805"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0575" rpy="0 0 0"/>
      <geometry><cylinder radius="0.056" length="0.115"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.115" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0.0825 0.031 0" rpy="0 1.5707963268 1.5707963268"/>
      <geometry><cylinder radius="0.056" length="0.062"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0.0825 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0.0825 0.062 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0.035 0.03 -0.04" rpy="0 1.0643516834 0.5880026035"/>
      <geometry><cylinder radius="0.058" length="0.04123105626"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0.02 0.02 -0.05" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0.05 0.04 -0.03" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0575" rpy="0 0 0"/>
      <geometry><cylinder radius="0.056" length="0.115"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.115" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0825 0.031 0" rpy="0 1.5707963268 1.5707963268"/>
      <geometry><cylinder radius="0.056" length="0.062"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0825 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0825 0.062 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.035 0.03 -0.04" rpy="0 1.0643516834 0.5880026035"/>
      <geometry><cylinder radius="0.058" length="0.04123105626"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.02 0.02 -0.05" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.05 0.04 -0.03" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
    </collision>
  </link>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.05317 0.104419 0.027454" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="0.025853" iyy="0.019552" izz="0.028323" ixy="0.007796" ixz="-0.001332" iyz="0.008641"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0315" rpy="0 0 0"/>
      <geometry><cylinder radius="0.056" length="0.063"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.063" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="-0.0825 0.0585 0" rpy="0 1.5707963268 1.5707963268"/>
      <geometry><cylinder radius="0.056" length="0.117"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="-0.0825 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="-0.0825 0.117 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="-0.035 0.03 0.04" rpy="0 2.0772409702 2.55359005"/>
      <geometry><cylinder radius="0.059" length="0.04123105626"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="-0.02 0.02 0.05" rpy="0 0 0"/>
      <geometry><sphere radius="0.059"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="-0.05 0.04 0.03" rpy="0 0 0"/>
      <geometry><sphere radius="0.059"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0315" rpy="0 0 0"/>
      <geometry><cylinder radius="0.056" length="0.063"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.063" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.0825 0.0585 0" rpy="0 1.5707963268 1.5707963268"/>
      <geometry><cylinder radius="0.056" length="0.117"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.0825 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.0825 0.117 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.035 0.03 0.04" rpy="0 2.0772409702 2.55359005"/>
      <geometry><cylinder radius="0.059" length="0.04123105626"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.02 0.02 0.05" rpy="0 0 0"/>
      <geometry><sphere radius="0.059"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.05 0.04 0.03" rpy="0 0 0"/>
      <geometry><sphere radius="0.059"/></geometry>
    </collision>
  </link>
  <link name="panda_link5">
    <inertial>
      <origin xyz="-0.011953 0.041065 -0.038437" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="0.035549" iyy="0.029474" izz="0.008627" ixy="-0.002117" ixz="-0.004037" iyz="0.000229"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.056" length="0.115"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0.04 -0.185" rpy="0 0.3805063771 1.5707963268"/>
      <geometry><cylinder radius="0.048" length="0.05385164807"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0.03 -0.21" rpy="0 0 0"/>
      <geometry><sphere radius="0.048"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0.05 -0.16" rpy="0 0 0"/>
      <geometry><sphere radius="0.048"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0.085 -0.11" rpy="0 0.1973955598 1.5707963268"/>
      <geometry><cylinder radius="0.042" length="0.1019803903"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0.075 -0.16" rpy="0 0 0"/>
      <geometry><sphere radius="0.042"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0.095 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.042"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0.0375 0" rpy="0 1.5707963268 1.5707963268"/>
      <geometry><cylinder radius="0.058" length="0.075"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0.075 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.2075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.056" length="0.115"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.04 -0.185" rpy="0 0.3805063771 1.5707963268"/>
      <geometry><cylinder radius="0.048" length="0.05385164807"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.03 -0.21" rpy="0 0 0"/>
      <geometry><sphere radius="0.048"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.05 -0.16" rpy="0 0 0"/>
      <geometry><sphere radius="0.048"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.085 -0.11" rpy="0 0.1973955598 1.5707963268"/>
      <geometry><cylinder radius="0.042" length="0.1019803903"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.075 -0.16" rpy="0 0 0"/>
      <geometry><sphere radius="0.042"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.095 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.042"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.0375 0" rpy="0 1.5707963268 1.5707963268"/>
      <geometry><cylinder radius="0.058" length="0.075"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.075 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
    </collision>
  </link>
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.060149 -0.014117 -0.010517" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="0.001964" iyy="0.004354" izz="0.005433" ixy="0.000109" ixz="-0.001158" iyz="0.000341"/>
    </inertial>
    <visual>
      <origin xyz="0.0215 0 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.062" length="0.043"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0.043 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0.085 0.005 0" rpy="0 1.5707963268 1.5707963268"/>
      <geometry><cylinder radius="0.058" length="0.05"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0.085 -0.02 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0.085 0.03 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0.045 0.045 0" rpy="0 1.5707963268 0.7853981634"/>
      <geometry><cylinder radius="0.03" length="0.02828427125"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0.035 0.035 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual>
      <origin xyz="0.055 0.055 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="0.0215 0 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.062" length="0.043"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.043 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.085 0.005 0" rpy="0 1.5707963268 1.5707963268"/>
      <geometry><cylinder radius="0.058" length="0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.085 -0.02 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.085 0.03 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.045 0.045 0" rpy="0 1.5707963268 0.7853981634"/>
      <geometry><cylinder radius="0.03" length="0.02828427125"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.035 0.035 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.055 0.055 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
  <link name="panda_link7">
    <inertial>
      <origin xyz="0.010517 -0.004252 0.061597" rpy="0 0 0"/>
      <mass value="0.735522"/>
      <inertia ixx="0.012516" iyy="0.010027" izz="0.004815" ixy="-0.000428" ixz="-0.001196" iyz="-0.000741"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0795" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.055"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <visual>
      <origin xyz="0.05 0.05 0.088" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <visual>
      <origin xyz="0.035 0.035 0.085" rpy="0 1.5707963268 2.3561944902"/>
      <geometry><cylinder radius="0.04" length="0.04242640687"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <visual>
      <origin xyz="0.05 0.02 0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <visual>
      <origin xyz="0.02 0.05 0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0795" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.055"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.05 0.05 0.088" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.035 0.035 0.085" rpy="0 1.5707963268 2.3561944902"/>
      <geometry><cylinder radius="0.04" length="0.04242640687"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.05 0.02 0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.02 0.05 0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>
  <link name="panda_link8">
  </link>
  <link name="panda_hand">
    <inertial>
      <origin xyz="-0.01 0 0.03" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.001" iyy="0.0025" izz="0.0017" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.002 0.02" rpy="0 0 0"/>
      <geometry><box size="0.064 0.205 0.093"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision>
      <origin xyz="0 -0.002 0.02" rpy="0 0 0"/>
      <geometry><box size="0.064 0.205 0.093"/></geometry>
    </collision>
  </link>
  <link name="panda_hand_tcp">
  </link>
  <link name="panda_leftfinger">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" iyy="2.375e-06" izz="7.5e-07" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0.0185 0.011" rpy="0 0 0"/>
      <geometry><box size="0.022 0.015 0.02"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0.0068 0.0022" rpy="0 0 0"/>
      <geometry><box size="0.022 0.0088 0.0038"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0.0159 0.02835" rpy="0.5235987756 0 0"/>
      <geometry><box size="0.0175 0.007 0.0235"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0.00758 0.04525" rpy="0 0 0"/>
      <geometry><box size="0.0175 0.0152 0.0185"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0.0185 0.011" rpy="0 0 0"/>
      <geometry><box size="0.022 0.015 0.02"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.0068 0.0022" rpy="0 0 0"/>
      <geometry><box size="0.022 0.0088 0.0038"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.0159 0.02835" rpy="0.5235987756 0 0"/>
      <geometry><box size="0.0175 0.007 0.0235"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.00758 0.04525" rpy="0 0 0"/>
      <geometry><box size="0.0175 0.0152 0.0185"/></geometry>
    </collision>
  </link>
  <link name="panda_rightfinger">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" iyy="2.375e-06" izz="7.5e-07" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.0185 0.011" rpy="0 0 0"/>
      <geometry><box size="0.022 0.015 0.02"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <visual>
      <origin xyz="0 -0.0068 0.0022" rpy="0 0 0"/>
      <geometry><box size="0.022 0.0088 0.0038"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <visual>
      <origin xyz="0 -0.0159 0.02835" rpy="-0.5235987756 0 0"/>
      <geometry><box size="0.0175 0.007 0.0235"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <visual>
      <origin xyz="0 -0.00758 0.04525" rpy="0 0 0"/>
      <geometry><box size="0.0175 0.0152 0.0185"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <collision>
      <origin xyz="0 -0.0185 0.011" rpy="0 0 0"/>
      <geometry><box size="0.022 0.015 0.02"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.0068 0.0022" rpy="0 0 0"/>
      <geometry><box size="0.022 0.0088 0.0038"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.0159 0.02835" rpy="-0.5235987756 0 0"/>
      <geometry><box size="0.0175 0.007 0.0235"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.00758 0.04525" rpy="0 0 0"/>
      <geometry><box size="0.0175 0.0152 0.0185"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
    <dynamics damping="0.003" friction="0.0"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="87"/>
    <dynamics damping="0.003" friction="0.0"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
    <dynamics damping="0.003" friction="0.0"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="87"/>
    <dynamics damping="0.003" friction="0.0"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
    <dynamics damping="0.003" friction="0.0"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="12"/>
    <dynamics damping="0.003" friction="0.0"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
    <dynamics damping="0.003" friction="0.0"/>
  </joint>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>
  <joint name="panda_hand_tcp_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_hand_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
  <joint name="panda_finger_joint1" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0.04 0.0584" rpy="0 0 0"/>
  </joint>
  <joint name="panda_finger_joint2" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 -0.04 0.0584" rpy="0 0 0"/>
  </joint>
</robot>
