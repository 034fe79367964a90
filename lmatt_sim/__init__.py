"""lmatt simulation and tools: the LM on the Moon in MuJoCo (terrain, scene, lander, soil),
orbit, sensors, the simulation entry point, telemetry files, the covariance study, the
``lmatt`` command."""

__all__ = ["cli", "config", "covariance_config", "covariance_report", "covariance_study",
           "errors", "estimate", "fileio", "lander", "msfn", "orbit", "progress", "scene",
           "sensors", "simulate", "site", "soil", "telemetry", "terrain", "yamlio"]
