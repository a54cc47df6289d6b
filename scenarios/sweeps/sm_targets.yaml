# Does the benefit of switching depend on where the right hand must go? Switching and
# position first at seven SM targets at the screwing height (1.15 m).
# Run: mantra sweep scenarios/sweeps/sm_targets.yaml   (then mantra compare results/sweeps/sm_targets)
base: ../sm_prescrewing.yaml
grid:
  control.hierarchy: [switching, position_first]
  control.target:
    - [0.6, -0.1, 1.15]
    - [0.6, -0.25, 1.15]
    - [0.6, -0.4, 1.15]
    - [0.75, -0.1, 1.15]
    - [0.75, -0.25, 1.15]
    - [0.75, -0.4, 1.15]
    - [0.85, -0.25, 1.15]
