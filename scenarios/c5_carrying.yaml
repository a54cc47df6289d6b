# C5 carrying (paper sec. V): both hands grip a 5 kg box and stay where they are (position
# first for the whole run) while the posture tracks the dual-arm force-manipulability
# profile demonstrated for the actions Pi, Ca. Keys: scenarios/README.md.
name: c5_carrying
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
desired: learned
physics:
  step: 0.002
  actuation: kinematic
