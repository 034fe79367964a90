# Monte Carlo consistency of the attitude processor on the nominal scenario: 1000
# independent cases (terrain, settle, radar noise, LM-vector draws); the report's
# consistency section compares NEES with chi-square(3) and the sample-to-reported sigma
# ratio per axis with 1 +- 3/sqrt(2N).  docs/sweeps.md quotes the result.
format: lmatt-sweep/1
description: Attitude-processor consistency, nominal (mode I, LSD vector)
seed: 68125
base: {kind: scenario, file: nominal}
repetitions: 1000
