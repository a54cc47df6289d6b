# The three hierarchies of the SM transfer side by side (paper sec. V), at three
# manipulability gains each.
# Run: mantra sweep scenarios/sweeps/hierarchies.yaml   (then mantra compare results/sweeps/hierarchies)
base: ../sm_prescrewing.yaml
grid:
  control.gains.manipulability: [1.5, 3.0, 6.0]
variants:
  - {control.hierarchy: manipulability_first}
  - {control.hierarchy: position_first}
  - {control.hierarchy: switching, control.switch_time: 1.0}
