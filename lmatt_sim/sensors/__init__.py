"""Sensor models: rendezvous radar (and, later, the IMU gravity determination)."""

from .radar import (SHAFT_RAD_PER_COUNT, TRUNNION_RAD_PER_COUNT, RadarFrames, RadarNoise,
                    RadarPass, RadarSpec, dropout_mask, simulate_pass,
                    simulate_rr_batch, true_los_lv)

__all__ = ["SHAFT_RAD_PER_COUNT", "TRUNNION_RAD_PER_COUNT", "RadarFrames", "RadarNoise",
           "simulate_rr_batch", "true_los_lv"]
