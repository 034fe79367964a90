# Diagnostic for consistency_nominal.yaml: the same scenario with an exact LSD vector
# (its fixed 8 m east, -6 m north offset removed), 400 cases.  If the nominal family's
# excess scatter in alpha2 and alpha3 is the unmodelled LM-vector bias, this family is
# consistent.  docs/sweeps.md compares the two.
format: lmatt-sweep/1
description: Attitude-processor consistency, nominal with an exact LSD vector (diagnostic)
seed: 68125
base: {kind: scenario, file: nominal}
repetitions: 400
parameters:
  - {key: lm_vectors.LSD.east_m, values: [0.0]}
  - {key: lm_vectors.LSD.north_m, values: [0.0]}
