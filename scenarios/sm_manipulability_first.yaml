# SM with manipulability first for the whole run (paper eq. 11), for comparison with
# the switching hierarchy of sm_prescrewing.yaml. Keys: scenarios/README.md.
name: sm_manipulability_first
task: sm
robot:
  urdf: ../robots/centauro/centauro.urdf
  posture: home
demonstrations:
  synthetic: {task: sm, trials: 15, seed: 1, stature: 1.75}
  actions: [Ca, Pl, Fm]
learning:
  states: 5
  em_iterations: 10
control:
  hierarchy: manipulability_first
  switch_time: 1.0
  duration: 3.0
  period: 0.01
  end_effectors: [arm2_8]
  target: [0.75, -0.25, 1.15]
desired: learned
physics:
  step: 0.002
  actuation: kinematic
