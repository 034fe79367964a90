"""Sensor models: the rendezvous radar shaft/trunnion frames of the surface problem, and the
relative-navigation instruments and measurement schemes of the 65-EG-11 covariance study."""

from .radar import (SHAFT_RAD_PER_COUNT, TRUNNION_RAD_PER_COUNT, RadarFrames, RadarNoise,
                    simulate_rr_batch, true_los_lv)
from .rendezvous import (QUANTITIES, AngleSigmaTable, Instrument, SigmaSpans,
                         calibrated_angle_variances)
from .schemes import PHASES, Channel, MeasurementScheme

__all__ = ["SHAFT_RAD_PER_COUNT", "TRUNNION_RAD_PER_COUNT", "RadarFrames", "RadarNoise",
           "simulate_rr_batch", "true_los_lv",
           "QUANTITIES", "AngleSigmaTable", "Instrument", "SigmaSpans",
           "calibrated_angle_variances",
           "PHASES", "Channel", "MeasurementScheme"]
