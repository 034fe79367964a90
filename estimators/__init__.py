"""lmatt estimators: pure numpy/scipy analysis code.

This package never imports mujoco, rerun, trimesh or ``lmatt_sim`` (enforced by
``tests/test_layering.py``).  Public entry points:

* :func:`estimators.attitude.estimate_attitude` — the 68-FM-125 attitude processor;
* :mod:`estimators.conventions` — frames, attitude angles, RR gimbal angles, gravity;
* :class:`estimators.ephemeris.Ephemeris` — six-point Lagrange ephemeris;
* :mod:`estimators.kepler` — two-body propagation (single and batched, with transition
  matrices);
* :func:`estimators.lambert.lambert` — Lambert's problem, batched;
* :mod:`estimators.filters` — batched extended-Kalman-filter steps;
* :mod:`estimators.covariance` — the 65-EG-11 linear covariance analysis of LEM ascent and
  rendezvous (dispersions, uncertainties, linearised guidance).
"""

__all__ = ["attitude", "conventions", "covariance", "ephemeris", "filters", "kepler", "lambert"]
