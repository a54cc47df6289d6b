# The small robot reaching: the right hand from its start, (0.574, -0.150, 0.910) m, to a
# point 0.14 m away, behind, to the right and above, along a 2 s minimum-jerk path, then held.
name: small_reach
task: sm
robot:
  urdf: small.urdf
  posture: stand
desired:
  constant: [[0.02, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]]
control:
  hierarchy: position_first
  duration: 3.0
  target: [0.55, -0.25, 1.0]
  reach_time: 2.0
