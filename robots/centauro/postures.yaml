# Named postures of robots/centauro/centauro.urdf, `home` first.
# Each posture maps joint names to positions (rad); joints not named are at 0.
# A posture may also give `base: {position: [x, y, z], quaternion: [w, x, y, z]}`.
#
# home: the "home" group state of the public Centauro SRDF (legs spread and bent,
# arms folded in front of the torso, neck pitched 0.45 rad down). Its base height puts the
# four wheel centres (0.64085 m below the pelvis in this posture, by this project's
# kinematics) one wheel radius (0.078 m) above the ground plane z = 0.
home:
  base: {position: [0.0, 0.0, 0.71885], quaternion: [1.0, 0.0, 0.0, 0.0]}
  hip_yaw_1: -0.746874
  hip_pitch_1: -1.25409
  knee_pitch_1: -1.55576
  ankle_pitch_1: -0.301666
  ankle_yaw_1: 0.746874
  hip_yaw_2: 0.746874
  hip_pitch_2: 1.25409
  knee_pitch_2: 1.55576
  ankle_pitch_2: 0.301666
  ankle_yaw_2: -0.746874
  hip_yaw_3: 0.746874
  hip_pitch_3: 1.25409
  knee_pitch_3: 1.55576
  ankle_pitch_3: 0.301667
  ankle_yaw_3: -0.746874
  hip_yaw_4: -0.746874
  hip_pitch_4: -1.25409
  knee_pitch_4: -1.55576
  ankle_pitch_4: -0.301667
  ankle_yaw_4: 0.746874
  torso_yaw: 3.56617e-13
  neck_yaw: 1.22719e-16
  neck_pitch: 0.45
  j_arm1_1: 0.392
  j_arm1_2: -0.342
  j_arm1_3: 0.183
  j_arm1_4: -2.111
  j_arm1_5: -0.341
  j_arm1_6: -1.220
  j_arm1_7: 0.0
  j_arm2_1: -0.392
  j_arm2_2: 0.342
  j_arm2_3: -0.183
  j_arm2_4: 2.111
  j_arm2_5: 0.341
  j_arm2_6: 1.220
  j_arm2_7: 0.0

# straight_legs: the arms as in home, the legs stretched straight down (every leg joint at 0
# but the knees, bent 0.05 rad, and the ankles, which take the bend back so that the wheel
# axles stay horizontal), like the straight-legged stance of pyrobolearn's Centauro example.
# No base entry: the world puts the wheels on the ground.
straight_legs:
  hip_yaw_1: 0
  hip_pitch_1: 0
  knee_pitch_1: -0.05
  ankle_pitch_1: 0.05
  ankle_yaw_1: 0
  hip_yaw_2: 0
  hip_pitch_2: 0
  knee_pitch_2: 0.05
  ankle_pitch_2: -0.05
  ankle_yaw_2: 0
  hip_yaw_3: 0
  hip_pitch_3: 0
  knee_pitch_3: 0.05
  ankle_pitch_3: -0.05
  ankle_yaw_3: 0
  hip_yaw_4: 0
  hip_pitch_4: 0
  knee_pitch_4: -0.05
  ankle_pitch_4: 0.05
  ankle_yaw_4: 0
  torso_yaw: 3.56617e-13
  neck_yaw: 1.22719e-16
  neck_pitch: 0.45
  j_arm1_1: 0.392
  j_arm1_2: -0.342
  j_arm1_3: 0.183
  j_arm1_4: -2.111
  j_arm1_5: -0.341
  j_arm1_6: -1.22
  j_arm1_7: 0
  j_arm2_1: -0.392
  j_arm2_2: 0.342
  j_arm2_3: -0.183
  j_arm2_4: 2.111
  j_arm2_5: 0.341
  j_arm2_6: 1.22
  j_arm2_7: 0
