<?xml version="1.0"?>
<!--
  Pioneer 3-DX, a differential-drive base (§1.1 type 2), for driftlab.

  Published data this model follows:
  - Body 485 mm long, 381 mm wide, 217 mm high; robot mass about 9 kg; 500-line
    wheel encoders (MobileRobots P3-DX datasheet, as summarised in the Webots
    Pioneer 3-DX guide).
  - Wheels 195 mm in diameter, tyres about 47 mm wide; the wheel centre lines sit
    381 - 47 = 334 mm apart (overall width less one tyre width).
  - Encoders read in quadrature (4 x 500 = 2000 counts per motor revolution)
    behind a 38.3:1 gearhead: 76,600 counts per wheel revolution, about 125
    counts per millimetre of travel.
  - Sonar ring: the 16 transducers' published positions (x, y in mm, heading in
    degrees, relative to the centre of rotation), mounted here at 190 mm.
  Frames follow REP-103/105: base_link on the floor under the midpoint of the
  axle, x forward, y left, z up. All units SI.

  The chassis box is the aluminium body between the wheels (455 x 280 x 170 mm,
  60 mm ground clearance), set 45 mm behind the axle as on the real robot; the
  passive rear caster is a 75 mm sphere fixed to the chassis (a swivel caster
  offers no resistance in any direction, so driftlab gives chassis collisions
  no friction against the floor).
-->
<robot name="pioneer3dx">
  <link name="base_link">
    <inertial>
      <origin xyz="-0.060 0 0.120" rpy="0 0 0"/>
      <mass value="8.0"/>
      <!-- solid box 0.455 x 0.28 x 0.17 m of 8 kg -->
      <inertia ixx="0.0715" ixy="0" ixz="0" iyy="0.1573" iyz="0" izz="0.1903"/>
    </inertial>
    <visual>
      <origin xyz="-0.045 0 0.145" rpy="0 0 0"/>
      <geometry><box size="0.455 0.280 0.170"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.045 0 0.145" rpy="0 0 0"/>
      <geometry><box size="0.455 0.280 0.170"/></geometry>
    </collision>
  </link>

  <link name="left_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <!-- solid cylinder r = 0.0975 m, w = 0.047 m along y -->
      <inertia ixx="0.00128" ixy="0" ixz="0" iyy="0.002377" iyz="0" izz="0.00128"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.047"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.047"/></geometry>
    </collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.167 0.0975" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="right_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00128" ixy="0" ixz="0" iyy="0.002377" iyz="0" izz="0.00128"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.047"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.047"/></geometry>
    </collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.167 0.0975" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="caster">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0375"/></geometry>
    </collision>
  </link>
  <joint name="caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster"/>
    <origin xyz="-0.200 0 0.0375" rpy="0 0 0"/>
  </joint>

  <!-- The sonar ring, sonar 0 (front left, facing left) round to 15; beams along each frame's x. -->
  <link name="sonar_0"/>
  <joint name="sonar_0_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_0"/>
    <origin xyz="0.069 0.136 0.190" rpy="0 0 1.570796"/>  <!-- 69 mm, 136 mm, 90 deg -->
  </joint>
  <link name="sonar_1"/>
  <joint name="sonar_1_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_1"/>
    <origin xyz="0.114 0.119 0.190" rpy="0 0 0.872665"/>  <!-- 114 mm, 119 mm, 50 deg -->
  </joint>
  <link name="sonar_2"/>
  <joint name="sonar_2_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_2"/>
    <origin xyz="0.148 0.078 0.190" rpy="0 0 0.523599"/>  <!-- 148 mm, 78 mm, 30 deg -->
  </joint>
  <link name="sonar_3"/>
  <joint name="sonar_3_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_3"/>
    <origin xyz="0.166 0.027 0.190" rpy="0 0 0.174533"/>  <!-- 166 mm, 27 mm, 10 deg -->
  </joint>
  <link name="sonar_4"/>
  <joint name="sonar_4_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_4"/>
    <origin xyz="0.166 -0.027 0.190" rpy="0 0 -0.174533"/>  <!-- 166 mm, -27 mm, -10 deg -->
  </joint>
  <link name="sonar_5"/>
  <joint name="sonar_5_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_5"/>
    <origin xyz="0.148 -0.078 0.190" rpy="0 0 -0.523599"/>  <!-- 148 mm, -78 mm, -30 deg -->
  </joint>
  <link name="sonar_6"/>
  <joint name="sonar_6_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_6"/>
    <origin xyz="0.114 -0.119 0.190" rpy="0 0 -0.872665"/>  <!-- 114 mm, -119 mm, -50 deg -->
  </joint>
  <link name="sonar_7"/>
  <joint name="sonar_7_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_7"/>
    <origin xyz="0.069 -0.136 0.190" rpy="0 0 -1.570796"/>  <!-- 69 mm, -136 mm, -90 deg -->
  </joint>
  <link name="sonar_8"/>
  <joint name="sonar_8_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_8"/>
    <origin xyz="-0.157 -0.136 0.190" rpy="0 0 -1.570796"/>  <!-- -157 mm, -136 mm, -90 deg -->
  </joint>
  <link name="sonar_9"/>
  <joint name="sonar_9_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_9"/>
    <origin xyz="-0.203 -0.119 0.190" rpy="0 0 -2.268928"/>  <!-- -203 mm, -119 mm, -130 deg -->
  </joint>
  <link name="sonar_10"/>
  <joint name="sonar_10_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_10"/>
    <origin xyz="-0.237 -0.078 0.190" rpy="0 0 -2.617994"/>  <!-- -237 mm, -78 mm, -150 deg -->
  </joint>
  <link name="sonar_11"/>
  <joint name="sonar_11_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_11"/>
    <origin xyz="-0.255 -0.027 0.190" rpy="0 0 -2.967060"/>  <!-- -255 mm, -27 mm, -170 deg -->
  </joint>
  <link name="sonar_12"/>
  <joint name="sonar_12_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_12"/>
    <origin xyz="-0.255 0.027 0.190" rpy="0 0 2.967060"/>  <!-- -255 mm, 27 mm, 170 deg -->
  </joint>
  <link name="sonar_13"/>
  <joint name="sonar_13_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_13"/>
    <origin xyz="-0.237 0.078 0.190" rpy="0 0 2.617994"/>  <!-- -237 mm, 78 mm, 150 deg -->
  </joint>
  <link name="sonar_14"/>
  <joint name="sonar_14_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_14"/>
    <origin xyz="-0.203 0.119 0.190" rpy="0 0 2.268928"/>  <!-- -203 mm, 119 mm, 130 deg -->
  </joint>
  <link name="sonar_15"/>
  <joint name="sonar_15_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_15"/>
    <origin xyz="-0.157 0.136 0.190" rpy="0 0 1.570796"/>  <!-- -157 mm, 136 mm, 90 deg -->
  </joint>
  <!-- The laser on the top plate, facing forward, its scan plane 0.3 m up. -->
  <link name="laser"/>
  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/>
    <child link="laser"/>
    <origin xyz="0.160 0.0 0.300" rpy="0 0 0"/>
  </joint>

  <!--
    driftlab's extension element; other URDF tools ignore it.
    drive: the joints of the two driven wheels, the encoder counts per motor
      revolution and the gear ratio between motor and wheel (their product is
      counts per wheel revolution), the most torque a motor can put on its wheel
      (N m) and the fastest a wheel may turn (rad/s; 12.3 rad/s is 1.2 m/s).
    sonar: the transducer frames in firing order; index i is sonar i.
    laser: a SICK LMS-200 on the top plate: 181 beams over 180 degrees (1 degree
      apart), 10 scans a second, 8 m range (its millimetre mode). A scenario
      turns it on with `laser: {enabled: true}`.
  -->
  <driftlab>
    <drive left_wheel_joint="left_wheel_joint" right_wheel_joint="right_wheel_joint"
           encoder_ticks_per_motor_rev="2000" gear_ratio="38.3"
           max_wheel_torque_nm="3.0" max_wheel_speed_rad_s="12.3"/>
    <sonar link="sonar_0"/>
    <sonar link="sonar_1"/>
    <sonar link="sonar_2"/>
    <sonar link="sonar_3"/>
    <sonar link="sonar_4"/>
    <sonar link="sonar_5"/>
    <sonar link="sonar_6"/>
    <sonar link="sonar_7"/>
    <sonar link="sonar_8"/>
    <sonar link="sonar_9"/>
    <sonar link="sonar_10"/>
    <sonar link="sonar_11"/>
    <sonar link="sonar_12"/>
    <sonar link="sonar_13"/>
    <sonar link="sonar_14"/>
    <sonar link="sonar_15"/>
    <laser link="laser" beams="181" fov_rad="3.141592653589793" rate_hz="10" range_min_m="0.02" range_max_m="8"/>
  </driftlab>
</robot>
