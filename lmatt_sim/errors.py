"""Errors reported to users.

:class:`InputError`: invalid user input — one line per problem, no traceback, exit code 2.
:class:`SimulationError`: the simulation could not produce a result (the LM did not settle,
MuJoCo raised a warning, a radar pass saw no frames); one line, no traceback.
"""

from __future__ import annotations

__all__ = ["InputError", "SimulationError", "DidNotSettleError", "MujocoWarningError"]


class InputError(Exception):
    """Invalid user input.  ``problems`` holds one line each: ``SOURCE: key.path: what``."""

    def __init__(self, problems: list[str] | str):
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        super().__init__("\n".join(self.problems))


class SimulationError(Exception):
    """The simulation could not produce a result; the message says why, in one line."""


class DidNotSettleError(SimulationError):
    """The LM did not come to rest within the time limit (or toppled)."""


class MujocoWarningError(SimulationError):
    """MuJoCo raised a warning (``mjData.warning``) during a run: the physics is not trusted."""
