format: lmatt-initial-covariance/1
label: PGNCS A.B.H.
frame: cutoff_lv   # axes at cutoff: up (radial), downrange (along the velocity), crossrange (orbit normal)
description: >-
  PGNCS-steered abort from hover.  The hover state carries the powered-descent navigation
  errors (4000/3000/400 ft, 3 fps per axis) and the platform misalignment has grown to the
  Table I 1.5 mrad; the unplanned ascent adds insertion errors.  Sized so that the ideal
  first-correction RMS delta-v at 600 s is about 2.5 times the direct ascent's, the ratio
  the note's Table III shows for every scheme.
# Every sigma is multiplied by scale (the matrix by scale^2).  The error sources fix
# the correlation structure; the overall size of the note's matrices (its references
# 1 and 4) is unknown, so scale is the 0.05 step that brings this study's
# optical-tracker midcourse RMS delta-v within 5 % of the note's Table IIIf-1 value.
scale: 0.9
# P = sum over the independent 1-sigma sources of s s^T, s = (position_ft, velocity_fps)
error_sources:
  - name: "IMU pitch misalignment 1.5 mrad: thrust tilted in the orbit plane"
    # v_up = 1.5 mrad x 5587 fps; r_up = v_up x 215 s (error growing linearly over the 430 s burn)
    position_ft: [1801.70, 0.00, 0.00]
    velocity_fps: [8.38, 0.00, 0.00]
  - name: "IMU yaw misalignment 1.5 mrad: thrust tilted out of plane"
    # as pitch, crossrange
    position_ft: [0.00, 0.00, 1801.70]
    velocity_fps: [0.00, 0.00, 8.38]
  - name: "accelerometer scale factor 633 ppm on the (mostly downrange) thrust axis"
    # v_down = 633 ppm x 5587 fps; r_down = v_down x 215 s
    position_ft: [0.00, 760.32, 0.00]
    velocity_fps: [0.00, 3.54, 0.00]
  - name: "accelerometer bias 0.005 ft/s^2 along thrust"
    # v_down = b T; r_down = b T^2/2, T = 430 s
    position_ft: [0.00, 462.25, 0.00]
    velocity_fps: [0.00, 2.15, 0.00]
  - name: "ascent-engine cutoff (tail-off) error 1.0 fps"
    # along the thrust, downrange
    position_ft: [0.00, 0.00, 0.00]
    velocity_fps: [0.00, 1.00, 0.00]
  - name: "hover position error downrange 4000 ft"
    # the navigated local vertical is tilted by dx/r, so the steered radial rate is off by -V dx/r = -3.89 fps
    position_ft: [0.00, 4000.00, 0.00]
    velocity_fps: [-3.89, 0.00, 0.00]
  - name: "hover position error crossrange 3000 ft"
    # the navigated plane is tilted by dy/r: crossrange rate off by -V dy/r = -2.91 fps
    position_ft: [0.00, 0.00, 3000.00]
    velocity_fps: [0.00, 0.00, -2.91]
  - name: "hover radius error 400 ft"
    # altitude only
    position_ft: [400.00, 0.00, 0.00]
    velocity_fps: [0.00, 0.00, 0.00]
  - name: "hover velocity error up 3 fps"
    # powered-descent navigation error carried into the abort
    position_ft: [0.00, 0.00, 0.00]
    velocity_fps: [3.00, 0.00, 0.00]
  - name: "hover velocity error downrange 3 fps"
    # powered-descent navigation error carried into the abort
    position_ft: [0.00, 0.00, 0.00]
    velocity_fps: [0.00, 3.00, 0.00]
  - name: "hover velocity error crossrange 3 fps"
    # powered-descent navigation error carried into the abort
    position_ft: [0.00, 0.00, 0.00]
    velocity_fps: [0.00, 0.00, 3.00]
  - name: "abort insertion error: radial rate 15 fps with its altitude consequence 2500 ft"
    # unplanned ascent from hover, off-nominal insertion (correlated pair)
    position_ft: [2500.00, 0.00, 0.00]
    velocity_fps: [15.00, 0.00, 0.00]
  - name: "abort insertion error: downrange velocity 6 fps"
    # unplanned ascent from hover
    position_ft: [0.00, 0.00, 0.00]
    velocity_fps: [0.00, 6.00, 0.00]
