# Golden run of scenarios/c5_carrying.yaml, shortened to 1.0 s.
scenario: scenarios/c5_carrying.yaml
set:
  control.duration: 1.0
tolerance: {rtol: 1.0e-3, atol: 1.0e-4}
