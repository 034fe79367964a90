"""Sensor models: rendezvous radar, IMU gravity determination (P57), LM position vectors."""

from .imu import GravityMeasurement, ImuSpec, gravity_determination
from .position import PositionError, lm_vector_estimate
from .radar import (SHAFT_RAD_PER_COUNT, TRUNNION_RAD_PER_COUNT, RadarFrames, RadarNoise,
                    RadarPass, RadarSpec, dropout_mask, simulate_pass, simulate_rr_batch,
                    true_los_lv)

__all__ = ["SHAFT_RAD_PER_COUNT", "TRUNNION_RAD_PER_COUNT", "RadarFrames", "RadarNoise",
           "RadarPass", "RadarSpec", "dropout_mask", "simulate_pass", "simulate_rr_batch",
           "true_los_lv", "GravityMeasurement", "ImuSpec", "gravity_determination",
           "PositionError", "lm_vector_estimate"]
