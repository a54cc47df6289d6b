# The small robot standing: the hand held where it starts, balance tasks on.
name: small_stand
task: sm
robot:
  urdf: small.urdf
  posture: stand
desired:
  constant: [[0.02, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]
control:
  hierarchy: position_first
  duration: 2.0
  target: hold
