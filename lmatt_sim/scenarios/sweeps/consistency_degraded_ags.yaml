# Monte Carlo consistency on the degraded-AGS scenario: the same pass processed with the
# LSD vector (about 10 m off) and the AGS vector (about 2 km off), 1000 cases.  The LM
# position error is not in the processor's covariance: expect the AGS family to fail the
# test, and read the size of the effect from the sigma ratios.
format: lmatt-sweep/1
description: Attitude-processor consistency, degraded AGS LM vector (LSD and AGS estimates)
seed: 68126
base: {kind: scenario, file: degraded_ags}
repetitions: 1000
