format: lmatt-initial-covariance/1
label: AGS D.A.
frame: cutoff_lv   # axes at cutoff: up (radial), downrange (along the velocity), crossrange (orbit normal)
description: >-
  AGS-steered direct ascent: the same error mechanisms as the PGNCS case with the
  strapdown abort system's larger misalignment (1.2 mrad), scale factor (1000 ppm) and
  bias (0.008 ft/s^2), and a larger cutoff error (1.5 fps).
# Every sigma is multiplied by scale (the matrix by scale^2).  The error sources fix
# the correlation structure; the overall size of the note's matrices (its references
# 1 and 4) is unknown, so scale is the 0.05 step that brings this study's
# optical-tracker midcourse RMS delta-v within 5 % of the note's Table IIIf-1 value.
scale: 0.8
# P = sum over the independent 1-sigma sources of s s^T, s = (position_ft, velocity_fps)
error_sources:
  - name: "IMU pitch misalignment 1.2 mrad: thrust tilted in the orbit plane"
    # v_up = 1.2 mrad x 5587 fps; r_up = v_up x 215 s (error growing linearly over the 430 s burn)
    position_ft: [1441.36, 0.00, 0.00]
    velocity_fps: [6.70, 0.00, 0.00]
  - name: "IMU yaw misalignment 1.2 mrad: thrust tilted out of plane"
    # as pitch, crossrange
    position_ft: [0.00, 0.00, 1441.36]
    velocity_fps: [0.00, 0.00, 6.70]
  - name: "accelerometer scale factor 1000 ppm on the (mostly downrange) thrust axis"
    # v_down = 1000 ppm x 5587 fps; r_down = v_down x 215 s
    position_ft: [0.00, 1201.13, 0.00]
    velocity_fps: [0.00, 5.59, 0.00]
  - name: "accelerometer bias 0.008 ft/s^2 along thrust"
    # v_down = b T; r_down = b T^2/2, T = 430 s
    position_ft: [0.00, 739.60, 0.00]
    velocity_fps: [0.00, 3.44, 0.00]
  - name: "ascent-engine cutoff (tail-off) error 1.5 fps"
    # along the thrust, downrange
    position_ft: [0.00, 0.00, 0.00]
    velocity_fps: [0.00, 1.50, 0.00]
  - name: "liftoff position error downrange 1000 ft"
    # the navigated local vertical is tilted by dx/r, so the steered radial rate is off by -V dx/r = -0.97 fps
    position_ft: [0.00, 1000.00, 0.00]
    velocity_fps: [-0.97, 0.00, 0.00]
  - name: "liftoff position error crossrange 800 ft"
    # the navigated plane is tilted by dy/r: crossrange rate off by -V dy/r = -0.78 fps
    position_ft: [0.00, 0.00, 800.00]
    velocity_fps: [0.00, 0.00, -0.78]
  - name: "liftoff radius error 300 ft"
    # altitude only
    position_ft: [300.00, 0.00, 0.00]
    velocity_fps: [0.00, 0.00, 0.00]
