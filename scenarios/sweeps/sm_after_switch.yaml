# What does the SM tracking after the switch depend on? The shipped run (the empty variant)
# and one factor changed at a time: the target (a quarter and half of the way from the
# initial hand position (0.48, -0.14, 1.04) to the shipped target, farther forward, farther
# out), the gains, the joints that build the robot's ellipsoid (`all` builds the same one
# as the default [torso, right_arm]: the legs and the left arm do not move the right hand
# relative to the pelvis), the reach time and the switch time.
# `mantra paper` runs it and reports the after-switch figures of every run.
# Run: mantra sweep scenarios/sweeps/sm_after_switch.yaml   (then mantra compare results/sweeps/sm_after_switch)
base: ../sm_prescrewing.yaml
variants:
  - {}
  - {control.target: [0.549, -0.169, 1.065]}
  - {control.target: [0.616, -0.196, 1.093]}
  - {control.target: [0.85, -0.25, 1.15]}
  - {control.target: [0.75, -0.4, 1.15]}
  - {control.gains.manipulability: 1.5}
  - {control.gains.manipulability: 6.0}
  - {control.gains.manipulability: 12.0}
  - {control.gains.position: 1.0}
  - {control.gains.position: 4.0}
  - {control.ellipsoid_joints: [right_arm]}
  - {control.reach_time: 0.6}
  - {control.reach_time: 1.9}
  - {control.switch_time: 0.5}
  - {control.switch_time: 2.0}
  - {control.ellipsoid_joints: [right_arm], control.gains.manipulability: 6.0}
  - {control.ellipsoid_joints: [right_arm], control.target: [0.549, -0.169, 1.065]}
