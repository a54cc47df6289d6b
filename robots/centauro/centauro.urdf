<?xml version="1.0"?>
<!-- mantra: the Centauro robot (stick end-effectors), written for this project.
     Kinematic, inertial and limit figures: the public Centauro description.
     Collision shapes: the project's own primitives (see README.md beside this file).
     No floating base here: pelvis is the root; the simulator and the kinematics add one. -->
<robot name="centauro">

  <!-- ==== pelvis and torso ==== -->
  <link name="pelvis">
    <inertial>
      <origin xyz="-0.013541342 -0.0029098264 0.01400721"/>
      <mass value="24.190945"/>
      <inertia ixx="0.20021119" ixy="-0.0038421093" ixz="-0.033298849" iyy="0.51136214" iyz="0.004469847" izz="0.54401411"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0836"/>
      <geometry>
        <box size="0.61 0.36 0.2892"/>
      </geometry>
    </collision>
  </link>

  <joint name="imu_joint" type="fixed">
    <parent link="pelvis"/>
    <child link="imu_link"/>
    <origin xyz="0 0 0"/>
  </joint>
  <link name="imu_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>

  <joint name="torso_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="torso_2"/>
    <origin xyz="0.2 0 0.256"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.618" effort="147" velocity="5.7"/>
  </joint>
  <link name="torso_2">
    <inertial>
      <origin xyz="0.0064454169 0.0021390093 0.14302095"/>
      <mass value="6.1886404"/>
      <inertia ixx="0.063643392" ixy="8.939e-05" ixz="-0.00086873" iyy="0.02680235" iyz="-4.657e-05" izz="0.04743015"/>
    </inertial>
    <collision>
      <origin xyz="0.0311 0 0.1971"/>
      <geometry>
        <box size="0.2521 0.3972 0.4981"/>
      </geometry>
    </collision>
  </link>

  <!-- ==== head: neck, velodyne and camera frames ==== -->

  <joint name="neck_yaw" type="revolute">
    <parent link="torso_2"/>
    <child link="neck_1"/>
    <origin xyz="0 0 0.2795"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.78539816" upper="0.78539816" effort="35" velocity="5.7"/>
  </joint>
  <link name="neck_1">
    <inertial>
      <origin xyz="0.040479674 0.021377573 -0.014595112"/>
      <mass value="0.33878686"/>
      <inertia ixx="0.0003718568" ixy="-9.42983e-05" ixz="-2.80644e-05" iyy="0.0001886879" iyz="-1.54534e-05" izz="0.0005023443"/>
    </inertial>
    <collision>
      <origin xyz="0.0433 -0.0023 -0.0125" rpy="-1.570796 0 0"/>
      <geometry>
        <capsule radius="0.0232" length="0.079"/>
      </geometry>
    </collision>
  </link>

  <joint name="neck_pitch" type="revolute">
    <parent link="neck_1"/>
    <child link="neck_2"/>
    <origin xyz="0.054 0.0596 -0.0124975"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.34906585" upper="0.78539816" effort="35" velocity="5.7"/>
  </joint>
  <link name="neck_2">
    <inertial>
      <origin xyz="0.048466918 -0.059852318 -0.0085314894"/>
      <mass value="0.78526942"/>
      <inertia ixx="0.0004682345" ixy="-1.05438e-05" ixz="7.24398e-05" iyy="0.0002635246" iyz="1.6904e-06" izz="0.0003763351"/>
    </inertial>
    <collision>
      <origin xyz="0.0188 -0.0596 0.0167" rpy="-1.570796 0 0"/>
      <geometry>
        <capsule radius="0.0362" length="0.0666"/>
      </geometry>
    </collision>
  </link>

  <joint name="neck_velodyne" type="continuous">
    <parent link="torso_2"/>
    <child link="neck_3"/>
    <origin xyz="0.055 0 0.473262"/>
    <axis xyz="0 0 1"/>
    <limit effort="35" velocity="5.7"/>
  </joint>
  <link name="neck_3">
    <inertial>
      <origin xyz="0.048466918 -0.059852318 -0.0085314894"/>
      <mass value="0.78526942"/>
      <inertia ixx="0.0004682345" ixy="-1.05438e-05" ixz="7.24398e-05" iyy="0.0002635246" iyz="1.6904e-06" izz="0.0003763351"/>
    </inertial>
    <collision>
      <origin xyz="-0.0555 0 -0.033"/>
      <geometry>
        <box size="0.165 0.054 0.1019"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_camera_central" type="fixed">
    <parent link="torso_2"/>
    <child link="camera_central"/>
    <origin xyz="0.0559593 5e-12 0.390626" rpy="0 0.349065586018 0"/>
  </joint>
  <link name="camera_central">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>

  <joint name="j_camera_left" type="fixed">
    <parent link="torso_2"/>
    <child link="camera_left"/>
    <origin xyz="0.0191392 0.0525845 0.390626" rpy="0 0.349065586018 1.2217302006"/>
  </joint>
  <link name="camera_left">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>

  <joint name="j_camera_right" type="fixed">
    <parent link="torso_2"/>
    <child link="camera_right"/>
    <origin xyz="0.0191392 -0.0525845 0.390626" rpy="0 0.349065586018 -1.2217302006"/>
  </joint>
  <link name="camera_right">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>

  <joint name="j_kinect" type="fixed">
    <parent link="neck_2"/>
    <child link="kinect"/>
    <origin xyz="0.03 -0.0596 0.045855"/>
  </joint>
  <link name="kinect">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>

  <joint name="j_kinect_optical_frame" type="fixed">
    <parent link="kinect"/>
    <child link="kinect2_rgb_optical_frame"/>
    <origin xyz="0.05 -0.11 -0.035" rpy="-1.5707963268 0 -1.5707963268"/>
  </joint>
  <link name="kinect2_rgb_optical_frame">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>

  <joint name="j_velodyne" type="fixed">
    <parent link="neck_3"/>
    <child link="velodyne_mount"/>
    <origin xyz="-0.138 0 -0.033" rpy="0 0 -3.14159265359"/>
  </joint>
  <link name="velodyne_mount">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>

  <!-- ==== left arm (arm1, hand link arm1_8) ==== -->

  <joint name="j_arm1_1" type="revolute">
    <parent link="torso_2"/>
    <child link="arm1_1"/>
    <origin xyz="0.04576 0.169137 0.116626" rpy="0 0 -0.523602668986"/>
    <axis xyz="0 0.984807753012 0.173648177667"/>
    <limit lower="-3.348" upper="1.578" effort="147" velocity="5.7"/>
  </joint>
  <link name="arm1_1">
    <inertial>
      <origin xyz="-0.0031005886 0.040324584 0.007451937"/>
      <mass value="1.5583338"/>
      <inertia ixx="0.0032318636" ixy="4.24587e-05" ixz="4.91626e-05" iyy="0.00275718" iyz="-0.0002387056" izz="0.004275047"/>
    </inertial>
    <collision>
      <origin xyz="0.0181 0.0532 0.0077"/>
      <geometry>
        <box size="0.1377 0.1207 0.1112"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_arm1_2" type="revolute">
    <parent link="arm1_1"/>
    <child link="arm1_2"/>
    <origin xyz="-0.09115 0.06106 0.010766"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3.42" upper="-0.056" effort="147" velocity="5.7"/>
  </joint>
  <link name="arm1_2">
    <inertial>
      <origin xyz="0.05105435 0.00011109 -0.07643596"/>
      <mass value="1.515061"/>
      <inertia ixx="0.01029558" ixy="2.846e-05" ixz="0.0036567" iyy="0.01178018" iyz="2.088e-05" izz="0.00386123"/>
    </inertial>
    <collision>
      <origin xyz="0.0657 0 -0.0851"/>
      <geometry>
        <box size="0.161 0.1101 0.2751"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_arm1_3" type="revolute">
    <parent link="arm1_2"/>
    <child link="arm1_3"/>
    <origin xyz="0.09115 0 -0.21915"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.5556" upper="2.5424" effort="147" velocity="8.2"/>
  </joint>
  <link name="arm1_3">
    <inertial>
      <origin xyz="0.01207624 0.00322013 -0.03427312"/>
      <mass value="1.5088101"/>
      <inertia ixx="0.00469819" ixy="-0.00026547" ixz="0.00077706" iyy="0.00501755" iyz="0.00029679" izz="0.00310954"/>
    </inertial>
    <collision>
      <origin xyz="0.0118 -0.0002 -0.0319"/>
      <geometry>
        <box size="0.1564 0.1197 0.1841"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_arm1_4" type="revolute">
    <parent link="arm1_3"/>
    <child link="arm1_4"/>
    <origin xyz="0.04 0.05615 -0.074"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4636" upper="0.2804" effort="147" velocity="8.2"/>
  </joint>
  <link name="arm1_4">
    <inertial>
      <origin xyz="0.010147552 -0.029928537 -0.032528288"/>
      <mass value="0.96297329"/>
      <inertia ixx="0.0026493567" ixy="5.1632e-06" ixz="0.0001292309" iyy="0.0023470955" iyz="-0.0007895755" izz="0.0012213063"/>
    </inertial>
    <collision>
      <origin xyz="-0.0089 -0.047 -0.024"/>
      <geometry>
        <box size="0.1178 0.1238 0.148"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_arm1_5" type="revolute">
    <parent link="arm1_4"/>
    <child link="arm1_5"/>
    <origin xyz="-0.015 -0.05615 -0.061"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.5406" upper="2.5534" effort="55" velocity="11.6"/>
  </joint>
  <link name="arm1_5">
    <inertial>
      <origin xyz="-0.0001574443 0.0041320907 -0.10756614"/>
      <mass value="1.4703698"/>
      <inertia ixx="0.0064160453" ixy="1.96382e-05" ixz="2.49912e-05" iyy="0.0062016367" iyz="-0.0001987903" izz="0.0017091658"/>
    </inertial>
    <collision>
      <origin xyz="0 0.001 -0.1096"/>
      <geometry>
        <capsule radius="0.0538" length="0.1192"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_arm1_6" type="revolute">
    <parent link="arm1_5"/>
    <child link="arm1_6"/>
    <origin xyz="0 0.049 -0.18"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5096" upper="1.5044" effort="55" velocity="11.6"/>
  </joint>
  <link name="arm1_6">
    <inertial>
      <origin xyz="3.23645e-05 -0.035947237 -0.080878061"/>
      <mass value="0.94693868"/>
      <inertia ixx="0.0036896582" ixy="2.63667e-05" ixz="1.4005e-06" iyy="0.0034146283" iyz="-0.0008268103" izz="0.0010790183"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.038 -0.0649"/>
      <geometry>
        <capsule radius="0.054" length="0.1078"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_arm1_7" type="revolute">
    <parent link="arm1_6"/>
    <child link="arm1_7"/>
    <origin xyz="0 -0.049 -0.169"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.5376" upper="2.5554" effort="27" velocity="20.3"/>
  </joint>
  <link name="arm1_7">
    <inertial>
      <origin xyz="2.46596e-05 -0.0001467705 -0.0052993013"/>
      <mass value="0.55981036"/>
      <inertia ixx="0.0004360175" ixy="1.397e-07" ixz="-1.382e-07" iyy="0.0004299166" iyz="-1.4752e-06" izz="0.0004522224"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0075"/>
      <geometry>
        <box size="0.105 0.105 0.066"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_ft_1" type="revolute">
    <parent link="arm1_7"/>
    <child link="ft_arm1"/>
    <origin xyz="0 0 -0.0405" rpy="0 3.14159265359 -3.14159265359"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <link name="ft_arm1">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>

  <joint name="j_arm1_8" type="fixed">
    <parent link="ft_arm1"/>
    <child link="arm1_8"/>
    <origin xyz="0 0 0" rpy="0 0 -1.5707963268"/>
  </joint>
  <link name="arm1_8">
    <inertial>
      <origin xyz="0.001 0 0.006"/>
      <mass value="0.15"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="1e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0625"/>
      <geometry>
        <capsule radius="0.0275" length="0.078"/>
      </geometry>
    </collision>
  </link>

  <!-- ==== right arm (arm2, hand link arm2_8) ==== -->

  <joint name="j_arm2_1" type="revolute">
    <parent link="torso_2"/>
    <child link="arm2_1"/>
    <origin xyz="0.04576 -0.169137 0.116626" rpy="0 0 0.523602668986"/>
    <axis xyz="0 -0.984807753012 0.173648177667"/>
    <limit lower="-1.6102" upper="3.3138" effort="147" velocity="5.7"/>
  </joint>
  <link name="arm2_1">
    <inertial>
      <origin xyz="-0.0031005886 -0.040324584 0.007451937"/>
      <mass value="1.5583338"/>
      <inertia ixx="0.0032318636" ixy="-4.24587e-05" ixz="4.91626e-05" iyy="0.00275718" iyz="0.0002387056" izz="0.004275047"/>
    </inertial>
    <collision>
      <origin xyz="0.0181 -0.0532 0.0077"/>
      <geometry>
        <box size="0.1377 0.1207 0.1112"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_arm2_2" type="revolute">
    <parent link="arm2_1"/>
    <child link="arm2_2"/>
    <origin xyz="-0.09115 -0.06106 0.010766"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0.0578" upper="3.4288" effort="147" velocity="5.7"/>
  </joint>
  <link name="arm2_2">
    <inertial>
      <origin xyz="0.05105435 -0.00011109 -0.07643596"/>
      <mass value="1.515061"/>
      <inertia ixx="0.01029558" ixy="-2.846e-05" ixz="0.0036567" iyy="0.01178018" iyz="-2.088e-05" izz="0.00386123"/>
    </inertial>
    <collision>
      <origin xyz="0.0657 0 -0.0851"/>
      <geometry>
        <box size="0.161 0.1101 0.2751"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_arm2_3" type="revolute">
    <parent link="arm2_2"/>
    <child link="arm2_3"/>
    <origin xyz="0.09115 0 -0.21915"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.5426" upper="2.5524" effort="147" velocity="8.2"/>
  </joint>
  <link name="arm2_3">
    <inertial>
      <origin xyz="0.01207624 -0.00322013 -0.03427312"/>
      <mass value="1.5088101"/>
      <inertia ixx="0.00469819" ixy="0.00026547" ixz="0.00077706" iyy="0.00501755" iyz="-0.00029679" izz="0.00310954"/>
    </inertial>
    <collision>
      <origin xyz="0.0118 0.0002 -0.0319"/>
      <geometry>
        <box size="0.1564 0.1197 0.1841"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_arm2_4" type="revolute">
    <parent link="arm2_3"/>
    <child link="arm2_4"/>
    <origin xyz="0.04 -0.05615 -0.074"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.2796" upper="2.4564" effort="147" velocity="8.2"/>
  </joint>
  <link name="arm2_4">
    <inertial>
      <origin xyz="0.010147552 0.029928537 -0.032528288"/>
      <mass value="0.96297329"/>
      <inertia ixx="0.0026493567" ixy="-5.1632e-06" ixz="0.0001292309" iyy="0.0023470955" iyz="0.0007895755" izz="0.0012213063"/>
    </inertial>
    <collision>
      <origin xyz="-0.0089 0.047 -0.024"/>
      <geometry>
        <box size="0.1178 0.1238 0.148"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_arm2_5" type="revolute">
    <parent link="arm2_4"/>
    <child link="arm2_5"/>
    <origin xyz="-0.015 0.05615 -0.061"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.5626" upper="2.5464" effort="55" velocity="11.6"/>
  </joint>
  <link name="arm2_5">
    <inertial>
      <origin xyz="-0.0001574443 -0.0041320907 -0.10756614"/>
      <mass value="1.4703698"/>
      <inertia ixx="0.0064160453" ixy="-1.96382e-05" ixz="2.49912e-05" iyy="0.0062016367" iyz="0.0001987903" izz="0.0017091658"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.001 -0.1096"/>
      <geometry>
        <capsule radius="0.0538" length="0.1192"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_arm2_6" type="revolute">
    <parent link="arm2_5"/>
    <child link="arm2_6"/>
    <origin xyz="0 -0.049 -0.18"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.4726" upper="1.5364" effort="55" velocity="11.6"/>
  </joint>
  <link name="arm2_6">
    <inertial>
      <origin xyz="3.23645e-05 0.035947237 -0.080878061"/>
      <mass value="0.94693868"/>
      <inertia ixx="0.0036896582" ixy="-2.63667e-05" ixz="1.4005e-06" iyy="0.0034146283" iyz="0.0008268103" izz="0.0010790183"/>
    </inertial>
    <collision>
      <origin xyz="0 0.038 -0.0649"/>
      <geometry>
        <capsule radius="0.054" length="0.1078"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_arm2_7" type="revolute">
    <parent link="arm2_6"/>
    <child link="arm2_7"/>
    <origin xyz="0 0.049 -0.169"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.0908" upper="2.0114" effort="27" velocity="20.3"/>
  </joint>
  <link name="arm2_7">
    <inertial>
      <origin xyz="2.46596e-05 0.0001467705 -0.0052993013"/>
      <mass value="0.55981036"/>
      <inertia ixx="0.0004360175" ixy="-1.397e-07" ixz="-1.382e-07" iyy="0.0004299166" iyz="1.4752e-06" izz="0.0004522224"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0075"/>
      <geometry>
        <box size="0.105 0.105 0.066"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_ft_2" type="revolute">
    <parent link="arm2_7"/>
    <child link="ft_arm2"/>
    <origin xyz="0 0 -0.0405" rpy="0 3.14159265359 -3.14159265359"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <link name="ft_arm2">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>

  <joint name="j_arm2_8" type="fixed">
    <parent link="ft_arm2"/>
    <child link="arm2_8"/>
    <origin xyz="0 0 0" rpy="0 0 -1.5707963268"/>
  </joint>
  <link name="arm2_8">
    <inertial>
      <origin xyz="0.001 0 0.006"/>
      <mass value="0.15"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="1e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0625"/>
      <geometry>
        <capsule radius="0.0275" length="0.078"/>
      </geometry>
    </collision>
  </link>

  <!-- ==== leg 1 (front left, wheel_1) ==== -->

  <joint name="hip_yaw_1" type="revolute">
    <parent link="pelvis"/>
    <child link="hip1_1"/>
    <origin xyz="0.25 0.125 -0.0566" rpy="3.14159265359 0 0.461416123228"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9432" upper="2.5138" effort="304" velocity="8.8"/>
  </joint>
  <link name="hip1_1">
    <inertial>
      <origin xyz="0.010214199 -0.018348359 0.038090987"/>
      <mass value="1.9194403"/>
      <inertia ixx="0.0047439572" ixy="0.0005747047" ixz="-0.0003784138" iyy="0.0040551878" iyz="0.0007407508" izz="0.0034146219"/>
    </inertial>
    <collision>
      <origin xyz="0.0023 -0.0109 0.053" rpy="0 0 -2.21876"/>
      <geometry>
        <box size="0.1245 0.1269 0.11"/>
      </geometry>
    </collision>
  </link>

  <joint name="hip_pitch_1" type="revolute">
    <parent link="hip1_1"/>
    <child link="hip2_1"/>
    <origin xyz="0 0 0.0625" rpy="1.57079632679 0 0.46141612323"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0226" upper="2.02748" effort="304" velocity="8.8"/>
  </joint>
  <link name="hip2_1">
    <inertial>
      <origin xyz="2.57966e-05 0.1810266 0.085669756"/>
      <mass value="2.7264471"/>
      <inertia ixx="0.04851869" ixy="-4.11894e-05" ixz="-1.68778e-05" iyy="0.004242055" iyz="0.0032243188" izz="0.04825583"/>
    </inertial>
    <collision>
      <origin xyz="0 0.145 0.1099" rpy="-1.570796 0 0"/>
      <geometry>
        <capsule radius="0.0771" length="0.28"/>
      </geometry>
    </collision>
  </link>

  <joint name="knee_pitch_1" type="revolute">
    <parent link="hip2_1"/>
    <child link="knee_1"/>
    <origin xyz="0 0.3 -0.0036" rpy="3.14159265359 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.4056" upper="2.3994" effort="304" velocity="8.8"/>
  </joint>
  <link name="knee_1">
    <inertial>
      <origin xyz="0.10881667 0.0001089081 -0.022638996"/>
      <mass value="1.9356754"/>
      <inertia ixx="0.0030534242" ixy="-4.22079e-05" ixz="0.0013679297" iyy="0.019603321" iyz="6.9941e-06" izz="0.019849817"/>
    </inertial>
    <collision>
      <origin xyz="0.0995 0 -0.0133" rpy="0 1.570796 0"/>
      <geometry>
        <capsule radius="0.053" length="0.199"/>
      </geometry>
    </collision>
  </link>

  <joint name="ankle_pitch_1" type="revolute">
    <parent link="knee_1"/>
    <child link="ankle1_1"/>
    <origin xyz="0.2 0 -0.10015" rpy="3.14159265359 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.4056" upper="2.3184" effort="147" velocity="8.1"/>
  </joint>
  <link name="ankle1_1">
    <inertial>
      <origin xyz="0.032137318 9.73572e-05 -0.0044222206"/>
      <mass value="1.2380744"/>
      <inertia ixx="0.0015610452" ixy="3.30597e-05" ixz="-0.0001314174" iyy="0.0037423211" iyz="-2.12589e-05" izz="0.0038312442"/>
    </inertial>
    <collision>
      <origin xyz="0.0265 0 0.0023"/>
      <geometry>
        <box size="0.157 0.104 0.123"/>
      </geometry>
    </collision>
  </link>

  <joint name="ankle_yaw_1" type="revolute">
    <parent link="ankle1_1"/>
    <child link="ankle2_1"/>
    <origin xyz="0 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5626" upper="2.5384" effort="35" velocity="20"/>
  </joint>
  <link name="ankle2_1">
    <inertial>
      <origin xyz="0.0004435803 0.0004389911 0.19392092"/>
      <mass value="1.1565926"/>
      <inertia ixx="0.0049019475" ixy="4.3032e-06" ixz="3.46491e-05" iyy="0.0038724162" iyz="1.7099e-05" izz="0.0021783198"/>
    </inertial>
    <collision>
      <origin xyz="0 0.0008 0.1939"/>
      <geometry>
        <box size="0.0936 0.136 0.1758"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_wheel_1" type="continuous">
    <parent link="ankle2_1"/>
    <child link="wheel_1"/>
    <origin xyz="0 0.00085 0.23735" rpy="1.57079632679 0 3.14159265359"/>
    <axis xyz="0 0 -1"/>
    <limit effort="35" velocity="20"/>
  </joint>
  <link name="wheel_1">
    <inertial>
      <origin xyz="0 0 0.0024271906"/>
      <mass value="1.7289003"/>
      <inertia ixx="0.0046864297" ixy="0" ixz="0" iyy="0.0046713489" iyz="0" izz="0.0053126029"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry>
        <cylinder radius="0.078" length="0.11"/>
      </geometry>
    </collision>
  </link>

  <!-- ==== leg 2 (front right, wheel_2) ==== -->

  <joint name="hip_yaw_2" type="revolute">
    <parent link="pelvis"/>
    <child link="hip1_2"/>
    <origin xyz="0.25 -0.125 -0.0566" rpy="3.14159265359 0 -0.461416123228"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.511" upper="0.943" effort="304" velocity="8.8"/>
  </joint>
  <link name="hip1_2">
    <inertial>
      <origin xyz="0.010214199 0.018348359 0.038090987"/>
      <mass value="1.9194403"/>
      <inertia ixx="0.0047439572" ixy="-0.0005747047" ixz="-0.0003784138" iyy="0.0040551878" iyz="-0.0007407508" izz="0.0034146219"/>
    </inertial>
    <collision>
      <origin xyz="0.0073 0.0084 0.053"/>
      <geometry>
        <box size="0.1245 0.1269 0.11"/>
      </geometry>
    </collision>
  </link>

  <joint name="hip_pitch_2" type="revolute">
    <parent link="hip1_2"/>
    <child link="hip2_2"/>
    <origin xyz="0 0 0.0625" rpy="1.57079632679 0 2.68017653036"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0156" upper="2.0354" effort="304" velocity="8.8"/>
  </joint>
  <link name="hip2_2">
    <inertial>
      <origin xyz="2.57966e-05 0.1810266 0.085669756"/>
      <mass value="2.7264471"/>
      <inertia ixx="0.04851869" ixy="-4.11894e-05" ixz="-1.68778e-05" iyy="0.004242055" iyz="0.0032243188" izz="0.04825583"/>
    </inertial>
    <collision>
      <origin xyz="0 0.145 0.1099" rpy="-1.570796 0 0"/>
      <geometry>
        <capsule radius="0.0771" length="0.28"/>
      </geometry>
    </collision>
  </link>

  <joint name="knee_pitch_2" type="revolute">
    <parent link="hip2_2"/>
    <child link="knee_2"/>
    <origin xyz="0 0.3 -0.0036" rpy="3.14159265359 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.4006" upper="2.4034" effort="304" velocity="8.8"/>
  </joint>
  <link name="knee_2">
    <inertial>
      <origin xyz="0.10881667 0.0001089081 -0.022638996"/>
      <mass value="1.9356754"/>
      <inertia ixx="0.0030534242" ixy="-4.22079e-05" ixz="0.0013679297" iyy="0.019603321" iyz="6.9941e-06" izz="0.019849817"/>
    </inertial>
    <collision>
      <origin xyz="0.0995 0 -0.0133" rpy="0 1.570796 0"/>
      <geometry>
        <capsule radius="0.053" length="0.199"/>
      </geometry>
    </collision>
  </link>

  <joint name="ankle_pitch_2" type="revolute">
    <parent link="knee_2"/>
    <child link="ankle1_2"/>
    <origin xyz="0.2 0 -0.10015" rpy="3.14159265359 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.3266" upper="2.3914" effort="147" velocity="8.1"/>
  </joint>
  <link name="ankle1_2">
    <inertial>
      <origin xyz="0.032137318 9.73572e-05 -0.0044222206"/>
      <mass value="1.2380744"/>
      <inertia ixx="0.0015610452" ixy="3.30597e-05" ixz="-0.0001314174" iyy="0.0037423211" iyz="-2.12589e-05" izz="0.0038312442"/>
    </inertial>
    <collision>
      <origin xyz="0.0265 0 0.0023"/>
      <geometry>
        <box size="0.157 0.104 0.123"/>
      </geometry>
    </collision>
  </link>

  <joint name="ankle_yaw_2" type="revolute">
    <parent link="ankle1_2"/>
    <child link="ankle2_2"/>
    <origin xyz="0 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5546" upper="2.5484" effort="35" velocity="20"/>
  </joint>
  <link name="ankle2_2">
    <inertial>
      <origin xyz="0.0004435803 0.0004389911 0.19392092"/>
      <mass value="1.1565926"/>
      <inertia ixx="0.0049019475" ixy="4.3032e-06" ixz="3.46491e-05" iyy="0.0038724162" iyz="1.7099e-05" izz="0.0021783198"/>
    </inertial>
    <collision>
      <origin xyz="0 0.0008 0.1939"/>
      <geometry>
        <box size="0.0936 0.136 0.1758"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_wheel_2" type="continuous">
    <parent link="ankle2_2"/>
    <child link="wheel_2"/>
    <origin xyz="0 0.00085 0.23735" rpy="1.57079632679 0 3.14159265359"/>
    <axis xyz="0 0 -1"/>
    <limit effort="35" velocity="20"/>
  </joint>
  <link name="wheel_2">
    <inertial>
      <origin xyz="0 0 0.0024271906"/>
      <mass value="1.7289003"/>
      <inertia ixx="0.0046864297" ixy="0" ixz="0" iyy="0.0046713489" iyz="0" izz="0.0053126029"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry>
        <cylinder radius="0.078" length="0.11"/>
      </geometry>
    </collision>
  </link>

  <!-- ==== leg 3 (rear left, wheel_3) ==== -->

  <joint name="hip_yaw_3" type="revolute">
    <parent link="pelvis"/>
    <child link="hip1_3"/>
    <origin xyz="-0.25 0.125 -0.0566" rpy="3.14159265359 0 2.68017653036"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.51" upper="0.943" effort="304" velocity="8.8"/>
  </joint>
  <link name="hip1_3">
    <inertial>
      <origin xyz="0.010214199 0.018348359 0.038090987"/>
      <mass value="1.9194403"/>
      <inertia ixx="0.0047439572" ixy="-0.0005747047" ixz="-0.0003784138" iyy="0.0040551878" iyz="-0.0007407508" izz="0.0034146219"/>
    </inertial>
    <collision>
      <origin xyz="0.0073 0.0084 0.053"/>
      <geometry>
        <box size="0.1245 0.1269 0.11"/>
      </geometry>
    </collision>
  </link>

  <joint name="hip_pitch_3" type="revolute">
    <parent link="hip1_3"/>
    <child link="hip2_3"/>
    <origin xyz="0 0 0.0625" rpy="1.57079632679 0 2.68017653036"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0126" upper="2.0384" effort="304" velocity="8.8"/>
  </joint>
  <link name="hip2_3">
    <inertial>
      <origin xyz="2.57966e-05 0.1810266 0.085669756"/>
      <mass value="2.7264471"/>
      <inertia ixx="0.04851869" ixy="-4.11894e-05" ixz="-1.68778e-05" iyy="0.004242055" iyz="0.0032243188" izz="0.04825583"/>
    </inertial>
    <collision>
      <origin xyz="0 0.145 0.1099" rpy="-1.570796 0 0"/>
      <geometry>
        <capsule radius="0.0771" length="0.28"/>
      </geometry>
    </collision>
  </link>

  <joint name="knee_pitch_3" type="revolute">
    <parent link="hip2_3"/>
    <child link="knee_3"/>
    <origin xyz="0 0.3 -0.0036" rpy="3.14159265359 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.4056" upper="2.4064" effort="304" velocity="8.8"/>
  </joint>
  <link name="knee_3">
    <inertial>
      <origin xyz="0.10881667 0.0001089081 -0.022638996"/>
      <mass value="1.9356754"/>
      <inertia ixx="0.0030534242" ixy="-4.22079e-05" ixz="0.0013679297" iyy="0.019603321" iyz="6.9941e-06" izz="0.019849817"/>
    </inertial>
    <collision>
      <origin xyz="0.0995 0 -0.0133" rpy="0 1.570796 0"/>
      <geometry>
        <capsule radius="0.053" length="0.199"/>
      </geometry>
    </collision>
  </link>

  <joint name="ankle_pitch_3" type="revolute">
    <parent link="knee_3"/>
    <child link="ankle1_3"/>
    <origin xyz="0.2 0 -0.10015" rpy="3.14159265359 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.4696" upper="2.4464" effort="147" velocity="8.1"/>
  </joint>
  <link name="ankle1_3">
    <inertial>
      <origin xyz="0.032137318 9.73572e-05 -0.0044222206"/>
      <mass value="1.2380744"/>
      <inertia ixx="0.0015610452" ixy="3.30597e-05" ixz="-0.0001314174" iyy="0.0037423211" iyz="-2.12589e-05" izz="0.0038312442"/>
    </inertial>
    <collision>
      <origin xyz="0.0265 0 0.0023"/>
      <geometry>
        <box size="0.157 0.104 0.123"/>
      </geometry>
    </collision>
  </link>

  <joint name="ankle_yaw_3" type="revolute">
    <parent link="ankle1_3"/>
    <child link="ankle2_3"/>
    <origin xyz="0 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5606" upper="2.5454" effort="35" velocity="20"/>
  </joint>
  <link name="ankle2_3">
    <inertial>
      <origin xyz="0.0004435803 0.0004389911 0.19392092"/>
      <mass value="1.1565926"/>
      <inertia ixx="0.0049019475" ixy="4.3032e-06" ixz="3.46491e-05" iyy="0.0038724162" iyz="1.7099e-05" izz="0.0021783198"/>
    </inertial>
    <collision>
      <origin xyz="0 0.0008 0.1939"/>
      <geometry>
        <box size="0.0936 0.136 0.1758"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_wheel_3" type="continuous">
    <parent link="ankle2_3"/>
    <child link="wheel_3"/>
    <origin xyz="0 0.00085 0.23735" rpy="1.57079632679 0 3.14159265359"/>
    <axis xyz="0 0 -1"/>
    <limit effort="35" velocity="20"/>
  </joint>
  <link name="wheel_3">
    <inertial>
      <origin xyz="0 0 0.0024271906"/>
      <mass value="1.7289003"/>
      <inertia ixx="0.0046864297" ixy="0" ixz="0" iyy="0.0046713489" iyz="0" izz="0.0053126029"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry>
        <cylinder radius="0.078" length="0.11"/>
      </geometry>
    </collision>
  </link>

  <!-- ==== leg 4 (rear right, wheel_4) ==== -->

  <joint name="hip_yaw_4" type="revolute">
    <parent link="pelvis"/>
    <child link="hip1_4"/>
    <origin xyz="-0.25 -0.125 -0.0566" rpy="3.14159265359 0 3.60300877682"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9412" upper="2.5138" effort="304" velocity="8.8"/>
  </joint>
  <link name="hip1_4">
    <inertial>
      <origin xyz="0.010214199 -0.018348359 0.038090987"/>
      <mass value="1.9194403"/>
      <inertia ixx="0.0047439572" ixy="0.0005747047" ixz="-0.0003784138" iyy="0.0040551878" iyz="0.0007407508" izz="0.0034146219"/>
    </inertial>
    <collision>
      <origin xyz="0.0023 -0.0109 0.053" rpy="0 0 -2.21876"/>
      <geometry>
        <box size="0.1245 0.1269 0.11"/>
      </geometry>
    </collision>
  </link>

  <joint name="hip_pitch_4" type="revolute">
    <parent link="hip1_4"/>
    <child link="hip2_4"/>
    <origin xyz="0 0 0.0625" rpy="1.57079632679 0 0.46141612323"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0326" upper="2.0524" effort="304" velocity="8.8"/>
  </joint>
  <link name="hip2_4">
    <inertial>
      <origin xyz="2.57966e-05 0.1810266 0.085669756"/>
      <mass value="2.7264471"/>
      <inertia ixx="0.04851869" ixy="-4.11894e-05" ixz="-1.68778e-05" iyy="0.004242055" iyz="0.0032243188" izz="0.04825583"/>
    </inertial>
    <collision>
      <origin xyz="0 0.145 0.1099" rpy="-1.570796 0 0"/>
      <geometry>
        <capsule radius="0.0771" length="0.28"/>
      </geometry>
    </collision>
  </link>

  <joint name="knee_pitch_4" type="revolute">
    <parent link="hip2_4"/>
    <child link="knee_4"/>
    <origin xyz="0 0.3 -0.0036" rpy="3.14159265359 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.4176" upper="2.3884" effort="304" velocity="8.8"/>
  </joint>
  <link name="knee_4">
    <inertial>
      <origin xyz="0.10881667 0.0001089081 -0.022638996"/>
      <mass value="1.9356754"/>
      <inertia ixx="0.0030534242" ixy="-4.22079e-05" ixz="0.0013679297" iyy="0.019603321" iyz="6.9941e-06" izz="0.019849817"/>
    </inertial>
    <collision>
      <origin xyz="0.0995 0 -0.0133" rpy="0 1.570796 0"/>
      <geometry>
        <capsule radius="0.053" length="0.199"/>
      </geometry>
    </collision>
  </link>

  <joint name="ankle_pitch_4" type="revolute">
    <parent link="knee_4"/>
    <child link="ankle1_4"/>
    <origin xyz="0.2 0 -0.10015" rpy="3.14159265359 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.3426" upper="2.3934" effort="147" velocity="8.1"/>
  </joint>
  <link name="ankle1_4">
    <inertial>
      <origin xyz="0.032137318 9.73572e-05 -0.0044222206"/>
      <mass value="1.2380744"/>
      <inertia ixx="0.0015610452" ixy="3.30597e-05" ixz="-0.0001314174" iyy="0.0037423211" iyz="-2.12589e-05" izz="0.0038312442"/>
    </inertial>
    <collision>
      <origin xyz="0.0265 0 0.0023"/>
      <geometry>
        <box size="0.157 0.104 0.123"/>
      </geometry>
    </collision>
  </link>

  <joint name="ankle_yaw_4" type="revolute">
    <parent link="ankle1_4"/>
    <child link="ankle2_4"/>
    <origin xyz="0 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6046" upper="2.5514" effort="35" velocity="20"/>
  </joint>
  <link name="ankle2_4">
    <inertial>
      <origin xyz="0.0004435803 0.0004389911 0.19392092"/>
      <mass value="1.1565926"/>
      <inertia ixx="0.0049019475" ixy="4.3032e-06" ixz="3.46491e-05" iyy="0.0038724162" iyz="1.7099e-05" izz="0.0021783198"/>
    </inertial>
    <collision>
      <origin xyz="0 0.0008 0.1939"/>
      <geometry>
        <box size="0.0936 0.136 0.1758"/>
      </geometry>
    </collision>
  </link>

  <joint name="j_wheel_4" type="continuous">
    <parent link="ankle2_4"/>
    <child link="wheel_4"/>
    <origin xyz="0 0.00085 0.23735" rpy="1.57079632679 0 3.14159265359"/>
    <axis xyz="0 0 -1"/>
    <limit effort="35" velocity="20"/>
  </joint>
  <link name="wheel_4">
    <inertial>
      <origin xyz="0 0 0.0024271906"/>
      <mass value="1.7289003"/>
      <inertia ixx="0.0046864297" ixy="0" ixz="0" iyy="0.0046713489" iyz="0" izz="0.0053126029"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry>
        <cylinder radius="0.078" length="0.11"/>
      </geometry>
    </collision>
  </link>
</robot>
