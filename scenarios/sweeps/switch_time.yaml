# When should the SM pre-screwing switch from manipulability first to position first?
# Five switch times over the 3 s reproduction, two synthetic participants (seeds) each.
# Run: mantra sweep scenarios/sweeps/switch_time.yaml   (then mantra compare results/sweeps/switch_time)
base: ../sm_prescrewing.yaml
grid:
  control.switch_time: [0.0, 0.5, 1.0, 1.5, 2.0]
repetitions: 2
seed_key: demonstrations.synthetic.seed
