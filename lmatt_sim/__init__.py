"""lmatt simulation and tools: orbit, sensors, telemetry files, the ``lmatt`` command."""

__all__ = ["cli", "errors", "estimate", "fileio", "orbit", "sensors", "telemetry"]
