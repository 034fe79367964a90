format: lmatt-initial-covariance/1
label: MIT D.A.
frame: cutoff_lv   # axes at cutoff: up (radial), downrange (along the velocity), crossrange (orbit normal)
description: >-
  The direct-ascent matrix of the MIT studies (MIT IL report R-446, not available here):
  represented as uncorrelated errors, the note's point of contrast with the highly
  correlated PGNCS case, with magnitudes comparable to the PGNCS direct ascent
  (2000/3000/2000 ft, 8/6/8 fps).
# Every sigma is multiplied by scale (the matrix by scale^2).  The error sources fix
# the correlation structure; the overall size of the note's matrices (its references
# 1 and 4) is unknown, so scale is the 0.05 step that brings this study's
# optical-tracker midcourse RMS delta-v within 5 % of the note's Table IIIf-1 value.
scale: 0.8
sigma_position_ft: [2000.0, 3000.0, 2000.0]   # up, downrange, crossrange
sigma_velocity_fps: [8.0, 6.0, 8.0]
# order: r_up, r_down, r_cross, v_up, v_down, v_cross
correlation:
  - [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  - [0.0, 1.0, 0.0, 0.0, 0.0, 0.0]
  - [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
  - [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]
  - [0.0, 0.0, 0.0, 0.0, 1.0, 0.0]
  - [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
