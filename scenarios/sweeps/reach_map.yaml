# The reach map (issue 26, docs/method.md 8.13): does the balance hold wherever the right
# hand can go? 60 right-hand targets on a grid about the right shoulder (0.246, -0.169,
# 1.091) m, at 55 to 95 % of the arm's reach R = 0.81 m (the largest distance from the
# shoulder to the hand over 200 000 joint samples): azimuth 0 (ahead), -30, -60, -90 deg
# (to the right side), elevation -30, 0, +30 deg, radius 0.55, 0.65, 0.75, 0.85, 0.95 R;
# from `home` and `straight_legs`, in both actuation modes, under position first and
# switching: 480 runs (2.5 minutes on two cores).
# Run: mantra sweep scenarios/sweeps/reach_map.yaml -j 2
#      mantra reach-map results/sweeps/reach_map
base: ../sm_prescrewing.yaml
grid:
  robot.posture: [home, straight_legs]
  physics.actuation: [kinematic, motors]
  control.hierarchy: [position_first, switching]
  control.target:
    - [0.632, -0.169, 0.868]   # phi 0, theta -30, rho 0.55
    - [0.702, -0.169, 0.828]   # phi 0, theta -30, rho 0.65
    - [0.772, -0.169, 0.787]   # phi 0, theta -30, rho 0.75
    - [0.842, -0.169, 0.747]   # phi 0, theta -30, rho 0.85
    - [0.912, -0.169, 0.706]   # phi 0, theta -30, rho 0.95
    - [0.692, -0.169, 1.091]   # phi 0, theta 0, rho 0.55
    - [0.773, -0.169, 1.091]   # phi 0, theta 0, rho 0.65
    - [0.854, -0.169, 1.091]   # phi 0, theta 0, rho 0.75
    - [0.934, -0.169, 1.091]   # phi 0, theta 0, rho 0.85
    - [1.015, -0.169, 1.091]   # phi 0, theta 0, rho 0.95
    - [0.632, -0.169, 1.314]   # phi 0, theta 30, rho 0.55
    - [0.702, -0.169, 1.354]   # phi 0, theta 30, rho 0.65
    - [0.772, -0.169, 1.395]   # phi 0, theta 30, rho 0.75
    - [0.842, -0.169, 1.435]   # phi 0, theta 30, rho 0.85
    - [0.912, -0.169, 1.476]   # phi 0, theta 30, rho 0.95
    - [0.580, -0.362, 0.868]   # phi -30, theta -30, rho 0.55
    - [0.641, -0.397, 0.828]   # phi -30, theta -30, rho 0.65
    - [0.702, -0.432, 0.787]   # phi -30, theta -30, rho 0.75
    - [0.762, -0.467, 0.747]   # phi -30, theta -30, rho 0.85
    - [0.823, -0.502, 0.706]   # phi -30, theta -30, rho 0.95
    - [0.632, -0.392, 1.091]   # phi -30, theta 0, rho 0.55
    - [0.702, -0.432, 1.091]   # phi -30, theta 0, rho 0.65
    - [0.772, -0.473, 1.091]   # phi -30, theta 0, rho 0.75
    - [0.842, -0.513, 1.091]   # phi -30, theta 0, rho 0.85
    - [0.912, -0.554, 1.091]   # phi -30, theta 0, rho 0.95
    - [0.580, -0.362, 1.314]   # phi -30, theta 30, rho 0.55
    - [0.641, -0.397, 1.354]   # phi -30, theta 30, rho 0.65
    - [0.702, -0.432, 1.395]   # phi -30, theta 30, rho 0.75
    - [0.762, -0.467, 1.435]   # phi -30, theta 30, rho 0.85
    - [0.823, -0.502, 1.476]   # phi -30, theta 30, rho 0.95
    - [0.439, -0.503, 0.868]   # phi -60, theta -30, rho 0.55
    - [0.474, -0.564, 0.828]   # phi -60, theta -30, rho 0.65
    - [0.509, -0.625, 0.787]   # phi -60, theta -30, rho 0.75
    - [0.544, -0.685, 0.747]   # phi -60, theta -30, rho 0.85
    - [0.579, -0.746, 0.706]   # phi -60, theta -30, rho 0.95
    - [0.469, -0.555, 1.091]   # phi -60, theta 0, rho 0.55
    - [0.509, -0.625, 1.091]   # phi -60, theta 0, rho 0.65
    - [0.550, -0.695, 1.091]   # phi -60, theta 0, rho 0.75
    - [0.590, -0.765, 1.091]   # phi -60, theta 0, rho 0.85
    - [0.631, -0.835, 1.091]   # phi -60, theta 0, rho 0.95
    - [0.439, -0.503, 1.314]   # phi -60, theta 30, rho 0.55
    - [0.474, -0.564, 1.354]   # phi -60, theta 30, rho 0.65
    - [0.509, -0.625, 1.395]   # phi -60, theta 30, rho 0.75
    - [0.544, -0.685, 1.435]   # phi -60, theta 30, rho 0.85
    - [0.579, -0.746, 1.476]   # phi -60, theta 30, rho 0.95
    - [0.246, -0.555, 0.868]   # phi -90, theta -30, rho 0.55
    - [0.246, -0.625, 0.828]   # phi -90, theta -30, rho 0.65
    - [0.246, -0.695, 0.787]   # phi -90, theta -30, rho 0.75
    - [0.246, -0.765, 0.747]   # phi -90, theta -30, rho 0.85
    - [0.246, -0.835, 0.706]   # phi -90, theta -30, rho 0.95
    - [0.246, -0.615, 1.091]   # phi -90, theta 0, rho 0.55
    - [0.246, -0.696, 1.091]   # phi -90, theta 0, rho 0.65
    - [0.246, -0.777, 1.091]   # phi -90, theta 0, rho 0.75
    - [0.246, -0.858, 1.091]   # phi -90, theta 0, rho 0.85
    - [0.246, -0.939, 1.091]   # phi -90, theta 0, rho 0.95
    - [0.246, -0.555, 1.314]   # phi -90, theta 30, rho 0.55
    - [0.246, -0.625, 1.354]   # phi -90, theta 30, rho 0.65
    - [0.246, -0.695, 1.395]   # phi -90, theta 30, rho 0.75
    - [0.246, -0.765, 1.435]   # phi -90, theta 30, rho 0.85
    - [0.246, -0.835, 1.476]   # phi -90, theta 30, rho 0.95
