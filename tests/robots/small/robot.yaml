# The roles of the links and joints of small.urdf: four wheeled legs and one (right) arm.
postures: postures.yaml
feet: [wheel_1, wheel_2, wheel_3, wheel_4]
hands:
  right: hand
arms:
  right: [shoulder_yaw, shoulder_pitch, elbow_pitch]
torso: [torso_yaw]
legs:
  - hip_roll_1
  - hip_pitch_1
  - knee_pitch_1
  - ankle_pitch_1
  - ankle_roll_1
  - hip_roll_2
  - hip_pitch_2
  - knee_pitch_2
  - ankle_pitch_2
  - ankle_roll_2
  - hip_roll_3
  - hip_pitch_3
  - knee_pitch_3
  - ankle_pitch_3
  - ankle_roll_3
  - hip_roll_4
  - hip_pitch_4
  - knee_pitch_4
  - ankle_pitch_4
  - ankle_roll_4
wheels: [wheel_joint_1, wheel_joint_2, wheel_joint_3, wheel_joint_4]
