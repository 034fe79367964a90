# Nonlinear Monte Carlo of two Table III sections (radar, and radar with 2-sigma angles),
# 200 cases each; case i of a point is case 0 of `lmatt montecarlo --seed SEED` with its
# own seed (the seed column).
format: lmatt-sweep/1
description: Monte Carlo of the radar scheme with 1 and 2 sigma line-of-sight angle errors
seed: 1965
base: {kind: montecarlo, file: study}
repetitions: 200
cases_per_task: 50                      # a task runs its cases vectorised
parameters:
  - key: montecarlo.section
    values: [IIIa-1, IIIa-2]
