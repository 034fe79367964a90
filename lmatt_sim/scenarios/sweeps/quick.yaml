# A small attitude sweep (a minute or less on two cores): radar angle noise and the LM
# position vector's random error on the nominal site, 10 repetitions with common seeds, so
# each repetition settles once and the radar/vector variations reuse that settle.
#   lmatt sweep scenarios/sweeps/quick.yaml --out out/sweep/quick
format: lmatt-sweep/1
description: Radar noise k1 and LM-vector error against attitude error (nominal site)
seed: 1969
base: {kind: scenario, file: nominal}   # a built-in scenario name, or a path relative to this file
repetitions: 10
seeds: common                           # every grid point of a repetition shares its seed
parameters:
  - key: radar.k1_mrad                  # shaft-angle noise floor (and k3 below): mrad, as the key says
    values: [0.5, 1.0, 2.0, 4.0]
  - key: lm_vectors.LSD.sigma_m         # random error of the LSD position vector, m
    values: [0.0, 100.0, 400.0]
