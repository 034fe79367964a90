"""lmatt simulation and tools: orbit, sensors, telemetry files, the covariance study, the
``lmatt`` command."""

__all__ = ["cli", "covariance_config", "covariance_report", "covariance_study", "errors",
           "estimate", "fileio", "orbit", "progress", "sensors", "telemetry", "yamlio"]
