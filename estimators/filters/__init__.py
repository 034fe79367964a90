"""Onboard navigation filters, batched over independent cases.

* :mod:`.ekf` — extended Kalman filter steps: covariance prediction with a transition
  matrix, scalar measurement updates in Joseph form, the normalised estimation error.

Pure numpy: the measurement models (instrument values and gradients) are supplied by the
caller, the two-body transition matrix by :func:`estimators.kepler.transition_matrix`.
"""

from .ekf import nees, predict_covariance, scalar_update

__all__ = ["nees", "predict_covariance", "scalar_update"]
