# Golden run of scenarios/sm_position_first.yaml, shortened to 1.0 s.
scenario: scenarios/sm_position_first.yaml
set:
  control.duration: 1.0
tolerance: {rtol: 1.0e-3, atol: 1.0e-4}
