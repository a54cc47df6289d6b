# SM pre-screwing (paper sec. V): the right hand goes to a point in front of the robot at
# the SM screwing height (1.15 m) while tracking the velocity-manipulability profile the
# synthetic participant demonstrated for the actions Ca, Pl, Fm. Manipulability has
# priority for the first second, position afterwards. Keys: scenarios/README.md.
name: sm_prescrewing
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
  hierarchy: switching
  switch_time: 1.0
  duration: 3.0
  period: 0.01
  end_effectors: [arm2_8]
  target: [0.75, -0.25, 1.15]
desired: learned
physics:
  step: 0.002
  actuation: kinematic
