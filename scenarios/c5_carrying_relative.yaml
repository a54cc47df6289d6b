# C5 carrying with moving hands (what the paper proposes, sec. V): as c5_carrying.yaml,
# except that the hands keep only their relative pose (the welded 5 kg box demands it) and
# their common point may move up to 5 cm from its start along each axis and turn up to
# 0.3 rad about each, which gives the manipulability task some of the freedom the fixed
# grasp takes away. Keys: scenarios/README.md.
name: c5_carrying_relative
task: c5
robot:
  urdf: ../robots/centauro/centauro.urdf
  posture: home
world:
  ground_friction: 1.0
  load: {mass: 5.0, size: [0.30, 0.30, 0.20]}
demonstrations:
  synthetic: {task: c5, trials: 15, seed: 1, stature: 1.75}
  actions: [Pi, Ca]
learning:
  states: 5
  em_iterations: 10
control:
  hierarchy: position_first
  duration: 3.0
  period: 0.01
  end_effectors: [arm2_8, arm1_8]
  target: hold
  grasp: relative
  grasp_bound: 0.05
  grasp_rotation_bound: 0.3
desired: learned
physics:
  step: 0.002
  actuation: kinematic
