<?xml version="1.0"?>
<!--
  truckride: the Type-1 heavy truck of the thesis (Table 4.2) with its rear axle made a
  tandem (rear_1, rear_2: 1.30 m apart, centred at the thesis rear axle, each half of it),
  as a full, symmetric 3D truck on a six-post rig.

  Vehicle frame: x forward, y left, z up, metres; origin on the ground (the top of the
  shaker plates) below the chassis centre of gravity. Every pose below is the design
  geometry, which is also the static equilibrium on the rig (the force elements are
  preloaded to hold it).

  Masses and pitch inertias are twice the half-truck values of Table 4.2 (the half truck
  is one side of this truck); the seats are one per side, each the half truck's m5.
  Longitudinal positions are the thesis' L1..L4 (MATLAB listing, Section 2.2.2):
    front axle  L1 = 2.323 m ahead of the chassis CG
    rear axle   L3 = 1.875 m behind it (here the tandem's centre: rear_1 at 1.225 m,
                rear_2 at 2.525 m)
    cabin CG    above the front axle (x = L1)
    front cabin mounts L2 = 1.160 m ahead of the cabin CG (x = 3.483)
    rear cabin mounts  L4 = 0.402 m behind it (x = 1.921)
    seats       at the cabin CG's x (they couple to cabin bounce only in the half truck)
  What the thesis does not give is chosen from typical 4x2 tractors and marked "typical":
  heights, track widths, roll and yaw inertias, lateral offsets.

  Joints say how each body may move; the force elements of truck-elements.toml carry
  the loads. URDF has no two-DOF joint, so each axle is "floating" here and its
  heave-and-roll guide is written in truck-elements.toml ([[constraint]]).
-->
<robot name="type1_truck">
  <material name="chassis_grey"><color rgba="0.35 0.36 0.38 1"/></material>
  <material name="cabin_blue"><color rgba="0.16 0.38 0.67 1"/></material>
  <material name="seat_black"><color rgba="0.12 0.12 0.13 1"/></material>
  <material name="axle_steel"><color rgba="0.55 0.56 0.58 1"/></material>
  <material name="tyre_rubber"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="plate_orange"><color rgba="0.93 0.53 0.12 1"/></material>
  <material name="rig_grey"><color rgba="0.25 0.25 0.27 1"/></material>

  <!-- The rig's ground: the vehicle frame at design ride height, with the rig's floor. -->
  <link name="world">
    <visual name="rig_floor">
      <origin xyz="0.2 0 -0.12" rpy="0 0 0"/>
      <geometry><box size="9.0 4.0 0.04"/></geometry>
      <material name="rig_grey"/>
    </visual>
  </link>

  <!-- Chassis (frame, engine, gearbox, fuel: the thesis' "equivalent mass of chassis").
       2 x m3 = 2088 kg. In pitch the half truck's 2 x I3 = 2992 kg m^2 is the chassis with
       the axles, whose pitch rides on it: 2932 kg m^2 here plus the front axle's 30 and the tandem's 15 kg m^2 each.
       Roll 900 and yaw 3400 kg m^2 (typical). CG 1.05 m above ground (typical). -->
  <link name="chassis">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2088"/>
      <inertia ixx="900" ixy="0" ixz="0" iyy="2932" iyz="0" izz="3400"/>
    </inertial>
    <visual name="frame_rail_left">
      <origin xyz="0.3 0.43 -0.05" rpy="0 0 0"/>
      <geometry><box size="7.6 0.09 0.30"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <visual name="frame_rail_right">
      <origin xyz="0.3 -0.43 -0.05" rpy="0 0 0"/>
      <geometry><box size="7.6 0.09 0.30"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <visual name="cross_member_front">
      <origin xyz="3.6 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.12 0.77 0.22"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <visual name="cross_member_rear">
      <origin xyz="-3.3 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.12 0.77 0.22"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <visual name="engine">
      <origin xyz="2.0 0 -0.15" rpy="0 0 0"/>
      <geometry><box size="1.2 0.75 0.70"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <visual name="fifth_wheel">
      <origin xyz="-1.6 0 0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.45" length="0.08"/></geometry>
      <material name="axle_steel"/>
    </visual>
  </link>
  <joint name="chassis_free" type="floating">
    <origin xyz="0 0 1.05" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="chassis"/>
  </joint>

  <!-- Front axle (beam, hubs, brakes, wheels): 2 x m1 = 450 kg. Wheel radius 0.50 m,
       track 2.05 m (typical). Roll 320, pitch 30, yaw 320 kg m^2 (typical). -->
  <link name="front_axle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="450"/>
      <inertia ixx="320" ixy="0" ixz="0" iyy="30" iyz="0" izz="320"/>
    </inertial>
    <visual name="beam">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.07" length="1.85"/></geometry>
      <material name="axle_steel"/>
    </visual>
    <visual name="wheel_left">
      <origin xyz="0 1.025 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.32"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
    <visual name="wheel_right">
      <origin xyz="0 -1.025 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.32"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
  </link>
  <joint name="front_axle_guide" type="floating">
    <origin xyz="2.323 0 -0.55" rpy="0 0 0"/>
    <parent link="chassis"/>
    <child link="front_axle"/>
  </joint>

  <!-- Tandem axle 1 of 2 (a drive axle with twin tyres): half the thesis rear axle,
       m2 = 225 kg. Track 1.85 m between the twin-tyre centres (typical). Roll 145,
       pitch 15, yaw 145 kg m^2 (half the thesis rear axle's). -->
  <link name="rear_1_axle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="225"/>
      <inertia ixx="145" ixy="0" ixz="0" iyy="15" iyz="0" izz="145"/>
    </inertial>
    <visual name="beam">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="1.55"/></geometry>
      <material name="axle_steel"/>
    </visual>
    <visual name="differential">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.22"/></geometry>
      <material name="axle_steel"/>
    </visual>
    <visual name="twin_wheel_left">
      <origin xyz="0 0.925 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.60"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
    <visual name="twin_wheel_right">
      <origin xyz="0 -0.925 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.60"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
  </link>
  <joint name="rear_1_axle_guide" type="floating">
    <origin xyz="-1.225 0 -0.55" rpy="0 0 0"/>
    <parent link="chassis"/>
    <child link="rear_1_axle"/>
  </joint>

  <!-- Tandem axle 2 of 2 (a drive axle with twin tyres): half the thesis rear axle,
       m2 = 225 kg. Track 1.85 m between the twin-tyre centres (typical). Roll 145,
       pitch 15, yaw 145 kg m^2 (half the thesis rear axle's). -->
  <link name="rear_2_axle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="225"/>
      <inertia ixx="145" ixy="0" ixz="0" iyy="15" iyz="0" izz="145"/>
    </inertial>
    <visual name="beam">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="1.55"/></geometry>
      <material name="axle_steel"/>
    </visual>
    <visual name="differential">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.22"/></geometry>
      <material name="axle_steel"/>
    </visual>
    <visual name="twin_wheel_left">
      <origin xyz="0 0.925 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.60"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
    <visual name="twin_wheel_right">
      <origin xyz="0 -0.925 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.60"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
  </link>
  <joint name="rear_2_axle_guide" type="floating">
    <origin xyz="-2.525 0 -0.55" rpy="0 0 0"/>
    <parent link="chassis"/>
    <child link="rear_2_axle"/>
  </joint>

  <!-- Cabin (sleeper cab, trimmed): 2 x m4 = 1000 kg. In pitch the half truck's 2 x I4 =
       386 kg m^2 is the cabin with the seats that ride on it: 374 kg m^2 here plus the two
       seats' 6 kg m^2. Roll 700 and yaw 650 kg m^2 (typical). CG above the front axle
       (x = L1), 2.30 m above ground; floor at 1.45 m. -->
  <link name="cabin">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1000"/>
      <inertia ixx="700" ixy="0" ixz="0" iyy="374" iyz="0" izz="650"/>
    </inertial>
    <visual name="shell">
      <origin xyz="0.33 0 0.20" rpy="0 0 0"/>
      <geometry><box size="2.10 2.30 2.10"/></geometry>
      <material name="cabin_blue"/>
    </visual>
  </link>
  <joint name="cabin_free" type="floating">
    <origin xyz="2.323 0 1.25" rpy="0 0 0"/>
    <parent link="chassis"/>
    <child link="cabin"/>
  </joint>

  <!-- Driver's seat (left-hand drive, y = +0.55 m typical) with the driver:
       m5 = 100 kg, the thesis' "seat + driver". The cushion is at the seat link's origin;
       seat and seated driver have their CG 0.40 m above it (typical), level with the cabin
       CG. Its rotation rides on the cabin (it only slides), so its 6 kg m^2 of pitch
       inertia belongs to the half truck's I4. -->
  <link name="driver_seat">
    <inertial>
      <origin xyz="0 0 0.40" rpy="0 0 0"/>
      <mass value="100"/>
      <inertia ixx="6" ixy="0" ixz="0" iyy="6" iyz="0" izz="4"/>
    </inertial>
    <visual name="cushion">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.50 0.50 0.10"/></geometry>
      <material name="seat_black"/>
    </visual>
    <visual name="backrest">
      <origin xyz="-0.27 0 0.35" rpy="0 -0.2 0"/>
      <geometry><box size="0.10 0.50 0.75"/></geometry>
      <material name="seat_black"/>
    </visual>
  </link>
  <joint name="driver_seat_slide" type="prismatic">
    <origin xyz="0 0.55 -0.40" rpy="0 0 0"/>
    <parent link="cabin"/>
    <child link="driver_seat"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="10000" velocity="5"/>
  </joint>

  <!-- Co-driver's seat, mirrored (y = -0.55 m), with an occupant of the same mass. -->
  <link name="codriver_seat">
    <inertial>
      <origin xyz="0 0 0.40" rpy="0 0 0"/>
      <mass value="100"/>
      <inertia ixx="6" ixy="0" ixz="0" iyy="6" iyz="0" izz="4"/>
    </inertial>
    <visual name="cushion">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.50 0.50 0.10"/></geometry>
      <material name="seat_black"/>
    </visual>
    <visual name="backrest">
      <origin xyz="-0.27 0 0.35" rpy="0 -0.2 0"/>
      <geometry><box size="0.10 0.50 0.75"/></geometry>
      <material name="seat_black"/>
    </visual>
  </link>
  <joint name="codriver_seat_slide" type="prismatic">
    <origin xyz="0 -0.55 -0.40" rpy="0 0 0"/>
    <parent link="cabin"/>
    <child link="codriver_seat"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="10000" velocity="5"/>
  </joint>

  <!-- The six shaker plates, one under each wheel station, each on its servo-hydraulic actuator
       (models/rig.toml). A plate's mass is the actuator's moving mass: platen, wheel pan,
       load cell, rod and piston (150 kg). Its joint's limit is the actuator's: stroke
       +-0.125 m, velocity 2.0 m/s, force (effort) 130 kN; see models/rig.toml for why. -->
  <link name="plate_front_left">
    <inertial><mass value="150"/><inertia ixx="6" ixy="0" ixz="0" iyy="6" iyz="0" izz="12"/></inertial>
    <visual name="plate">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.80 0.60 0.10"/></geometry>
      <material name="plate_orange"/>
    </visual>
  </link>
  <joint name="plate_front_left_actuator" type="prismatic">
    <origin xyz="2.323 1.025 0" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="plate_front_left"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.125" upper="0.125" effort="130000" velocity="2.0"/>
  </joint>

  <link name="plate_front_right">
    <inertial><mass value="150"/><inertia ixx="6" ixy="0" ixz="0" iyy="6" iyz="0" izz="12"/></inertial>
    <visual name="plate">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.80 0.60 0.10"/></geometry>
      <material name="plate_orange"/>
    </visual>
  </link>
  <joint name="plate_front_right_actuator" type="prismatic">
    <origin xyz="2.323 -1.025 0" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="plate_front_right"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.125" upper="0.125" effort="130000" velocity="2.0"/>
  </joint>

  <link name="plate_rear_1_left">
    <inertial><mass value="150"/><inertia ixx="6" ixy="0" ixz="0" iyy="6" iyz="0" izz="12"/></inertial>
    <visual name="plate">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.90 0.80 0.10"/></geometry>
      <material name="plate_orange"/>
    </visual>
  </link>
  <joint name="plate_rear_1_left_actuator" type="prismatic">
    <origin xyz="-1.225 0.925 0" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="plate_rear_1_left"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.125" upper="0.125" effort="130000" velocity="2.0"/>
  </joint>

  <link name="plate_rear_1_right">
    <inertial><mass value="150"/><inertia ixx="6" ixy="0" ixz="0" iyy="6" iyz="0" izz="12"/></inertial>
    <visual name="plate">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.90 0.80 0.10"/></geometry>
      <material name="plate_orange"/>
    </visual>
  </link>
  <joint name="plate_rear_1_right_actuator" type="prismatic">
    <origin xyz="-1.225 -0.925 0" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="plate_rear_1_right"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.125" upper="0.125" effort="130000" velocity="2.0"/>
  </joint>
  <link name="plate_rear_2_left">
    <inertial><mass value="150"/><inertia ixx="6" ixy="0" ixz="0" iyy="6" iyz="0" izz="12"/></inertial>
    <visual name="plate">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.90 0.80 0.10"/></geometry>
      <material name="plate_orange"/>
    </visual>
  </link>
  <joint name="plate_rear_2_left_actuator" type="prismatic">
    <origin xyz="-2.525 0.925 0" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="plate_rear_2_left"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.125" upper="0.125" effort="130000" velocity="2.0"/>
  </joint>

  <link name="plate_rear_2_right">
    <inertial><mass value="150"/><inertia ixx="6" ixy="0" ixz="0" iyy="6" iyz="0" izz="12"/></inertial>
    <visual name="plate">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.90 0.80 0.10"/></geometry>
      <material name="plate_orange"/>
    </visual>
  </link>
  <joint name="plate_rear_2_right_actuator" type="prismatic">
    <origin xyz="-2.525 -0.925 0" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="plate_rear_2_right"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.125" upper="0.125" effort="130000" velocity="2.0"/>
  </joint>
</robot>
