<?xml version="1.0"?>
<!--
  truckride: a 6x4 tractor (a steer axle and a tandem of two drive axles) as ride engineers
  model it, on a six-post rig: one plate under each wheel station. Built in the manner of
  the full truck (models/full-truck/truck.urdf): the frame in two parts that twist against
  each other, the engine on its mounts, the cab on its tilt hinge and rear modules with an
  anti-roll bar, air-suspended scissor seats.

  Vehicle frame: x forward, y left, z up, metres; origin on the ground (the top of the
  shaker plates) 2.323 m behind the front axle, as in the thesis and full trucks, so that
  the cab and seats stand where theirs do. Every pose below is the design geometry, which
  is the static equilibrium on the rig.

  Axles: front (steer) at x = 2.323; the tandem's drive_1 3.40 m behind it (x = -1.077) and
  drive_2 1.37 m further (x = -2.447): a "3400 + 1370" wheelbase, as 6x4 tractors are
  listed (3.2-3.9 m to the first drive axle, a tandem spread of 1.32-1.40 m, typical [H]).
  Masses: front axle 650 kg (a 7.5-8 t steer axle with its wheels), each drive axle
  1100 kg (a 9.5-13 t hub-reduction drive axle with twin wheels), frame front 1800 kg, frame
  rear 1400 kg (the longer rear frame of a 6x4, with its fifth wheel), engine with gearbox
  1300 kg, cabin 1000 kg, two seats 2 x 100 kg: 8550 kg, as unladen 6x4 tractors weigh
  (8.5-9.5 t, typical [H]). The cab, seats and engine are the full truck's.
    [G]  T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE, 1992
    [H]  E. Hoepke, S. Breuer (eds.), Nutzfahrzeugtechnik, 7th ed., Springer Vieweg, 2013
    [R]  J. Reimpell, H. Stoll, J. W. Betzler, The Automotive Chassis, 2nd ed., 2001
  Every other value is marked typical with the source of its order of magnitude.
-->
<robot name="tractor_6x4">
  <material name="chassis_grey"><color rgba="0.35 0.36 0.38 1"/></material>
  <material name="engine_green"><color rgba="0.25 0.42 0.30 1"/></material>
  <material name="cabin_blue"><color rgba="0.16 0.38 0.67 1"/></material>
  <material name="seat_black"><color rgba="0.12 0.12 0.13 1"/></material>
  <material name="axle_steel"><color rgba="0.55 0.56 0.58 1"/></material>
  <material name="tyre_rubber"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="plate_orange"><color rgba="0.93 0.53 0.12 1"/></material>
  <material name="rig_grey"><color rgba="0.25 0.25 0.27 1"/></material>
  <material name="hinge_red"><color rgba="0.75 0.15 0.12 1"/></material>

  <link name="world">
    <visual name="rig_floor">
      <origin xyz="0.2 0 -0.12" rpy="0 0 0"/>
      <geometry><box size="9.0 4.0 0.04"/></geometry>
      <material name="rig_grey"/>
    </visual>
  </link>

  <!-- Frame, front part (x = 0 to 3.8 m): rails, cross-members, bumper, radiator, fuel
       tanks, batteries, air tanks: 1800 kg, CG 1.2 m ahead of the origin, 0.95 m high
       (typical [H]). Roll 500, pitch 2500, yaw 2700 kg m^2 (typical: the rails' and tanks'
       spread, about m l^2 / 12 over its 3.8 m). -->
  <link name="chassis">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1800"/>
      <inertia ixx="500" ixy="0" ixz="0" iyy="2500" iyz="0" izz="2700"/>
    </inertial>
    <visual name="frame_rail_left">
      <origin xyz="0.7 0.43 0.0" rpy="0 0 0"/>
      <geometry><box size="3.8 0.09 0.30"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <visual name="frame_rail_right">
      <origin xyz="0.7 -0.43 0.0" rpy="0 0 0"/>
      <geometry><box size="3.8 0.09 0.30"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <visual name="cross_member_front">
      <origin xyz="2.5 0 0.0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.77 0.22"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <visual name="bumper">
      <origin xyz="2.65 0 -0.15" rpy="0 0 0"/>
      <geometry><box size="0.20 2.30 0.35"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <visual name="fuel_tank_left">
      <origin xyz="-0.4 0.75 -0.25" rpy="1.5707963267948966 0 1.5707963267948966"/>
      <geometry><cylinder radius="0.30" length="1.2"/></geometry>
      <material name="axle_steel"/>
    </visual>
    <visual name="battery_box_right">
      <origin xyz="-0.4 -0.75 -0.25" rpy="0 0 0"/>
      <geometry><box size="1.0 0.5 0.5"/></geometry>
      <material name="chassis_grey"/>
    </visual>
  </link>
  <joint name="chassis_free" type="floating">
    <origin xyz="1.2 0 0.95" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="chassis"/>
  </joint>

  <!-- Frame, rear part (x = 0 to -3.6 m): rails, cross-members, the tandem's brackets,
       fifth wheel: 1400 kg, CG at x = -1.7 m, 1.0 m high (typical [H]). Roll 350, pitch
       1500, yaw 1700 kg m^2 (typical: about m l^2 / 12 over its 3.6 m). It twists against
       the front part about the frame's axis (x, 0.95 m high) at x = 0: the joint is at
       this link's origin. -->
  <link name="rear_frame">
    <inertial>
      <origin xyz="-1.7 0 0.05" rpy="0 0 0"/>
      <mass value="1400"/>
      <inertia ixx="350" ixy="0" ixz="0" iyy="1500" iyz="0" izz="1700"/>
    </inertial>
    <visual name="frame_rail_left">
      <origin xyz="-1.8 0.43 0.0" rpy="0 0 0"/>
      <geometry><box size="3.6 0.09 0.30"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <visual name="frame_rail_right">
      <origin xyz="-1.8 -0.43 0.0" rpy="0 0 0"/>
      <geometry><box size="3.6 0.09 0.30"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <visual name="cross_member_rear">
      <origin xyz="-3.55 0 0.0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.77 0.22"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <visual name="fifth_wheel">
      <origin xyz="-1.9 0 0.22" rpy="0 0 0"/>
      <geometry><cylinder radius="0.45" length="0.10"/></geometry>
      <material name="axle_steel"/>
    </visual>
  </link>
  <joint name="frame_torsion_joint" type="revolute">
    <origin xyz="-1.2 0 0" rpy="0 0 0"/>
    <parent link="chassis"/>
    <child link="rear_frame"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="100000" velocity="10"/>
  </joint>

  <!-- Engine with gearbox: 1300 kg (a 13 l six-cylinder diesel with its 12-speed
       gearbox, typical [H]), CG 0.32 m behind the front axle and 0.85 m high. Roll 120,
       pitch 400, yaw 380 kg m^2 (typical: a 1.6 m long, 0.8 m high block). On four rubber
       mounts (truck.toml, engine_mount_*). -->
  <link name="engine">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1300"/>
      <inertia ixx="120" ixy="0" ixz="0" iyy="400" iyz="0" izz="380"/>
    </inertial>
    <visual name="block">
      <origin xyz="0.2 0 0.05" rpy="0 0 0"/>
      <geometry><box size="1.1 0.70 0.80"/></geometry>
      <material name="engine_green"/>
    </visual>
    <visual name="gearbox">
      <origin xyz="-0.65 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.60 0.45 0.45"/></geometry>
      <material name="engine_green"/>
    </visual>
  </link>
  <joint name="engine_free" type="floating">
    <origin xyz="0.8 0 -0.10" rpy="0 0 0"/>
    <parent link="chassis"/>
    <child link="engine"/>
  </joint>

  <!-- Front (steer) axle with hubs, brakes and two wheels 385/65 R22.5: 650 kg
       (typical [G], [H]). Track 2.05 m. Roll 410, pitch 40, yaw 410 kg m^2 (typical:
       the wheels at +-1.025 m). -->
  <link name="front_axle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="650"/>
      <inertia ixx="410" ixy="0" ixz="0" iyy="40" iyz="0" izz="410"/>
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
    <origin xyz="1.123 0 -0.45" rpy="0 0 0"/>
    <parent link="chassis"/>
    <child link="front_axle"/>
  </joint>

  <!-- The tandem's first drive axle, with differential and the inter-axle differential,
       hub reduction and four wheels (twin tyres 315/80 R22.5, 0.32 m apart, centres at
       +-0.925 m): 1100 kg (typical [G], [H]). Roll 650, pitch 75, yaw 650 kg m^2 (typical).
       On its own air springs, dampers and trailing arms (truck.toml). -->
  <link name="drive_1_axle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1100"/>
      <inertia ixx="650" ixy="0" ixz="0" iyy="75" iyz="0" izz="650"/>
    </inertial>
    <visual name="beam">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="1.40"/></geometry>
      <material name="axle_steel"/>
    </visual>
    <visual name="differential">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.25"/></geometry>
      <material name="axle_steel"/>
    </visual>
    <visual name="wheel_left_outer">
      <origin xyz="0 1.085 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.28"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
    <visual name="wheel_left_inner">
      <origin xyz="0 0.765 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.28"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
    <visual name="wheel_right_inner">
      <origin xyz="0 -0.765 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.28"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
    <visual name="wheel_right_outer">
      <origin xyz="0 -1.085 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.28"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
  </link>
  <joint name="drive_1_axle_guide" type="floating">
    <origin xyz="-1.077 0 -0.45" rpy="0 0 0"/>
    <parent link="rear_frame"/>
    <child link="drive_1_axle"/>
  </joint>

  <!-- The tandem's second drive axle, with differential,
       hub reduction and four wheels (twin tyres 315/80 R22.5, 0.32 m apart, centres at
       +-0.925 m): 1100 kg (typical [G], [H]). Roll 650, pitch 75, yaw 650 kg m^2 (typical).
       On its own air springs, dampers and trailing arms (truck.toml). -->
  <link name="drive_2_axle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1100"/>
      <inertia ixx="650" ixy="0" ixz="0" iyy="75" iyz="0" izz="650"/>
    </inertial>
    <visual name="beam">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="1.40"/></geometry>
      <material name="axle_steel"/>
    </visual>
    <visual name="differential">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.25"/></geometry>
      <material name="axle_steel"/>
    </visual>
    <visual name="wheel_left_outer">
      <origin xyz="0 1.085 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.28"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
    <visual name="wheel_left_inner">
      <origin xyz="0 0.765 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.28"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
    <visual name="wheel_right_inner">
      <origin xyz="0 -0.765 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.28"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
    <visual name="wheel_right_outer">
      <origin xyz="0 -1.085 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.50" length="0.28"/></geometry>
      <material name="tyre_rubber"/>
    </visual>
  </link>
  <joint name="drive_2_axle_guide" type="floating">
    <origin xyz="-2.447 0 -0.45" rpy="0 0 0"/>
    <parent link="rear_frame"/>
    <child link="drive_2_axle"/>
  </joint>

  <!-- Cabin (sleeper cab, trimmed): 1000 kg, pitch 374 kg m^2, CG above the front axle
       and 2.30 m high: the thesis' (Table 4.2 and Section 2.2.2, as in truck.urdf).
       Roll 700 and yaw 650 kg m^2 (typical). Floor at 1.45 m. On a front tilt hinge and
       two rear air-spring modules (truck.toml). -->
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
    <visual name="tilt_hinge">
      <origin xyz="1.16 0 -0.95" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="1.20"/></geometry>
      <material name="hinge_red"/>
    </visual>
  </link>
  <joint name="cabin_free" type="floating">
    <origin xyz="1.123 0 1.35" rpy="0 0 0"/>
    <parent link="chassis"/>
    <child link="cabin"/>
  </joint>

  <!-- Driver seat: an air-suspended scissor seat. Its frame (the
       scissor's upper frame with the seat pan's base, 25 kg, typical) slides vertically in
       the cabin on the seat's suspension; the pan with the seated occupant (75 kg: seat
       and occupant together are the thesis' m5 = 100 kg) sits on the cushion above it.
       The cushion's surface is the seat link's origin (where ISO 2631-1 measures), 1.90 m
       high; the occupant's CG 0.40 m above it, level with the cabin CG. -->
  <link name="driver_seat_frame">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="25"/>
      <inertia ixx="1.0" ixy="0" ixz="0" iyy="1.0" iyz="0" izz="1.5"/>
    </inertial>
    <visual name="scissor">
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <geometry><box size="0.45 0.40 0.20"/></geometry>
      <material name="axle_steel"/>
    </visual>
  </link>
  <joint name="driver_seat_frame_slide" type="prismatic">
    <origin xyz="0 0.55 -0.50" rpy="0 0 0"/>
    <parent link="cabin"/>
    <child link="driver_seat_frame"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="10000" velocity="5"/>
  </joint>
  <link name="driver_seat">
    <inertial>
      <origin xyz="0 0 0.40" rpy="0 0 0"/>
      <mass value="75"/>
      <inertia ixx="5" ixy="0" ixz="0" iyy="5" iyz="0" izz="3"/>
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
  <joint name="driver_seat_cushion" type="prismatic">
    <origin xyz="0 0 0.10" rpy="0 0 0"/>
    <parent link="driver_seat_frame"/>
    <child link="driver_seat"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.05" effort="10000" velocity="5"/>
  </joint>

  <!-- Codriver seat: an air-suspended scissor seat. Its frame (the
       scissor's upper frame with the seat pan's base, 25 kg, typical) slides vertically in
       the cabin on the seat's suspension; the pan with the seated occupant (75 kg: seat
       and occupant together are the thesis' m5 = 100 kg) sits on the cushion above it.
       The cushion's surface is the seat link's origin (where ISO 2631-1 measures), 1.90 m
       high; the occupant's CG 0.40 m above it, level with the cabin CG. -->
  <link name="codriver_seat_frame">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="25"/>
      <inertia ixx="1.0" ixy="0" ixz="0" iyy="1.0" iyz="0" izz="1.5"/>
    </inertial>
    <visual name="scissor">
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <geometry><box size="0.45 0.40 0.20"/></geometry>
      <material name="axle_steel"/>
    </visual>
  </link>
  <joint name="codriver_seat_frame_slide" type="prismatic">
    <origin xyz="0 -0.55 -0.50" rpy="0 0 0"/>
    <parent link="cabin"/>
    <child link="codriver_seat_frame"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="10000" velocity="5"/>
  </joint>
  <link name="codriver_seat">
    <inertial>
      <origin xyz="0 0 0.40" rpy="0 0 0"/>
      <mass value="75"/>
      <inertia ixx="5" ixy="0" ixz="0" iyy="5" iyz="0" izz="3"/>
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
  <joint name="codriver_seat_cushion" type="prismatic">
    <origin xyz="0 0 0.10" rpy="0 0 0"/>
    <parent link="codriver_seat_frame"/>
    <child link="codriver_seat"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.05" effort="10000" velocity="5"/>
  </joint>

  <!-- The six shaker plates, one under each wheel station (a twin pair shares one), each on its servo-hydraulic actuator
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

  <link name="plate_drive_1_left">
    <inertial><mass value="150"/><inertia ixx="6" ixy="0" ixz="0" iyy="6" iyz="0" izz="12"/></inertial>
    <visual name="plate">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.90 0.80 0.10"/></geometry>
      <material name="plate_orange"/>
    </visual>
  </link>
  <joint name="plate_drive_1_left_actuator" type="prismatic">
    <origin xyz="-1.077 0.925 0" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="plate_drive_1_left"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.125" upper="0.125" effort="130000" velocity="2.0"/>
  </joint>

  <link name="plate_drive_1_right">
    <inertial><mass value="150"/><inertia ixx="6" ixy="0" ixz="0" iyy="6" iyz="0" izz="12"/></inertial>
    <visual name="plate">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.90 0.80 0.10"/></geometry>
      <material name="plate_orange"/>
    </visual>
  </link>
  <joint name="plate_drive_1_right_actuator" type="prismatic">
    <origin xyz="-1.077 -0.925 0" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="plate_drive_1_right"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.125" upper="0.125" effort="130000" velocity="2.0"/>
  </joint>
  <link name="plate_drive_2_left">
    <inertial><mass value="150"/><inertia ixx="6" ixy="0" ixz="0" iyy="6" iyz="0" izz="12"/></inertial>
    <visual name="plate">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.90 0.80 0.10"/></geometry>
      <material name="plate_orange"/>
    </visual>
  </link>
  <joint name="plate_drive_2_left_actuator" type="prismatic">
    <origin xyz="-2.447 0.925 0" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="plate_drive_2_left"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.125" upper="0.125" effort="130000" velocity="2.0"/>
  </joint>

  <link name="plate_drive_2_right">
    <inertial><mass value="150"/><inertia ixx="6" ixy="0" ixz="0" iyy="6" iyz="0" izz="12"/></inertial>
    <visual name="plate">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.90 0.80 0.10"/></geometry>
      <material name="plate_orange"/>
    </visual>
  </link>
  <joint name="plate_drive_2_right_actuator" type="prismatic">
    <origin xyz="-2.447 -0.925 0" rpy="0 0 0"/>
    <parent link="world"/>
    <child link="plate_drive_2_right"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.125" upper="0.125" effort="130000" velocity="2.0"/>
  </joint>
</robot>
