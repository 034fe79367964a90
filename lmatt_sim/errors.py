"""Input errors reported to users: one line per problem, no traceback, exit code 2."""

from __future__ import annotations

__all__ = ["InputError"]


class InputError(Exception):
    """Invalid user input.  ``problems`` holds one line each: ``SOURCE: key.path: what``."""

    def __init__(self, problems: list[str] | str):
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        super().__init__("\n".join(self.problems))
