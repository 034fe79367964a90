# The linear covariance study under varied Table I errors: tail-off and platform
# misalignment for the two direct-ascent initial cases of the Table III section named by
# the study's montecarlo.section (deterministic: one case per grid point).
format: lmatt-sweep/1
description: Tail-off and platform misalignment against RMS dV and dispersions (65-EG-11)
seed: 1965
base: {kind: covariance, file: study}   # `study`: the built-in 65-EG-11 study file
parameters:
  - key: montecarlo.case
    values: [pgncs_da, mit_da]
  - key: system_errors.tailoff_fps
    values: [0.25, 0.5, 1.0, 2.0]
  - key: system_errors.platform_misalignment_mrad
    range: {start: 0.5, stop: 3.0, num: 6}
