# A realistic attitude sweep: regional slope x radar noise on the nominal site, with the
# landing heading drawn at random for every case and 20 repetitions per grid point
# (5 x 4 x 20 = 400 cases, independent seeds: every case its own terrain and settle).
#   lmatt sweep scenarios/sweeps/realistic.yaml --out out/sweep/realistic
format: lmatt-sweep/1
description: Slope and radar noise against attitude error, random heading (nominal site)
seed: 20260
base: {kind: scenario, file: nominal}
repetitions: 20
parameters:
  - key: terrain.slope_deg
    range: {start: 0.0, stop: 12.0, num: 5}        # 0, 3, 6, 9, 12 deg
  - key: radar.k1_mrad
    range: {start: 0.25, stop: 4.0, num: 4, spacing: log}
  - key: lander.heading_deg
    uniform: {low: 0.0, high: 360.0}               # drawn per case from its own stream
