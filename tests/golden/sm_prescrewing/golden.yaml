# Golden run of scenarios/sm_prescrewing.yaml, shortened to 1.5 s (the switch at 1.0 s
# stays inside the run).
scenario: scenarios/sm_prescrewing.yaml
set:
  control.duration: 1.5
tolerance: {rtol: 1.0e-3, atol: 1.0e-4}
