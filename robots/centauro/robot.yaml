# The roles of Centauro's links and joints (the robot description format:
# docs/formats.md; docs/method.md section 1.5). Names are those of centauro.urdf beside it.

# Named postures, `home` first (the default).
postures: postures.yaml

# The wheels touch the ground: front left, front right, rear left, rear right. The radius
# comes from each wheel's collision cylinder (0.078 m).
feet: [wheel_1, wheel_2, wheel_3, wheel_4]

# The stick end-effectors. arm1 is the left arm, arm2 the right one.
hands:
  right: arm2_8
  left: arm1_8

# The joint groups of the ellipsoid (`right_arm`, `left_arm`, `torso`, `legs`).
arms:
  right: [j_arm2_1, j_arm2_2, j_arm2_3, j_arm2_4, j_arm2_5, j_arm2_6, j_arm2_7]
  left: [j_arm1_1, j_arm1_2, j_arm1_3, j_arm1_4, j_arm1_5, j_arm1_6, j_arm1_7]
torso: [torso_yaw]
legs:
  - hip_yaw_1
  - hip_pitch_1
  - knee_pitch_1
  - ankle_pitch_1
  - ankle_yaw_1
  - hip_yaw_2
  - hip_pitch_2
  - knee_pitch_2
  - ankle_pitch_2
  - ankle_yaw_2
  - hip_yaw_3
  - hip_pitch_3
  - knee_pitch_3
  - ankle_pitch_3
  - ankle_yaw_3
  - hip_yaw_4
  - hip_pitch_4
  - knee_pitch_4
  - ankle_pitch_4
  - ankle_yaw_4
# The joints that spin the wheels (part of the `legs` group; the simulator locks them).
wheels: [j_wheel_1, j_wheel_2, j_wheel_3, j_wheel_4]

# Per foot (in the order of `feet`), the joint that turns the wheel about the vertical
# through its centre (its axis passes 0.85 mm from the wheel's centre): the controller sets
# it so that no wheel's heading turns, since a locked wheel on the ground turns about the
# vertical only by scrubbing (docs/method.md 6.18).
steering: [ankle_yaw_1, ankle_yaw_2, ankle_yaw_3, ankle_yaw_4]

# Held at their initial value in the simulator: the neck, the spinning velodyne and the
# wrist force/torque joints (range [0, 0]).
frozen_joints: [neck_yaw, neck_pitch, neck_velodyne, j_ft_1, j_ft_2]

# Operational ranges (rad), narrower than the URDF's, kept by the controller; a start
# posture outside them is moved into them before the run, with the other leg joints and the
# base height re-solved so that every wheel keeps its height and orientation. Each knee
# keeps its bending side, at least 1.0 rad from straight: below that the smallest singular
# value of a leg's balance rows (level wheels) falls under the damping threshold 0.045
# (0.0048 at 0.1 rad, 0.045 at 1.0 rad; docs/method.md sections 6.13 and 8.11).
operational_ranges:
  knee_pitch_1: [-2.4056, -1.0]
  knee_pitch_2: [1.0, 2.4034]
  knee_pitch_3: [1.0, 2.4064]
  knee_pitch_4: [-2.4176, -1.0]
