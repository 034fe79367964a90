"""Sensor models: the rendezvous radar shaft/trunnion frames, the IMU gravity determination
(P57) and LM position vectors of the surface problem; the relative-navigation instruments
and measurement schemes of the 65-EG-11 covariance study."""

from .imu import GravityMeasurement, ImuSpec, gravity_determination
from .position import PositionError, lm_vector_estimate
from .radar import (SHAFT_RAD_PER_COUNT, TRUNNION_RAD_PER_COUNT, RadarFrames, RadarNoise,
                    RadarPass, RadarSpec, dropout_mask, simulate_pass, simulate_rr_batch,
                    true_los_lv)
from .rendezvous import (QUANTITIES, AngleSigmaTable, Instrument, SigmaSpans,
                         calibrated_angle_variances)
from .schemes import PHASES, Channel, MeasurementScheme

__all__ = ["SHAFT_RAD_PER_COUNT", "TRUNNION_RAD_PER_COUNT", "RadarFrames", "RadarNoise",
           "RadarPass", "RadarSpec", "dropout_mask", "simulate_pass", "simulate_rr_batch",
           "true_los_lv", "GravityMeasurement", "ImuSpec", "gravity_determination",
           "PositionError", "lm_vector_estimate",
           "QUANTITIES", "AngleSigmaTable", "Instrument", "SigmaSpans",
           "calibrated_angle_variances",
           "PHASES", "Channel", "MeasurementScheme"]
