# The nominal scenario with a random LSD error (10 m per axis, drawn per case) that the
# estimate carries in its covariance as a consider parameter (lm_position_sigma_m = 10).
# With the consider term the processor's sigma includes the LM-vector error, and NEES
# should follow chi-square(3) again.  docs/sweeps.md compares it with the other families.
format: lmatt-sweep/1
description: Attitude-processor consistency, nominal with a random LSD error considered in the covariance
seed: 68125
base: {kind: scenario, file: nominal}
repetitions: 400
parameters:
  - {key: lm_vectors.LSD.east_m, values: [0.0]}
  - {key: lm_vectors.LSD.north_m, values: [0.0]}
  - {key: lm_vectors.LSD.sigma_m, values: [10.0]}
  - {key: "estimates[0].lm_position_sigma_m", values: [10.0]}
