"""The LM-moved check for processing two batches together (68-FM-125, "Initialization").

Two batches may be combined only if the LM did not move between them, checked by
comparing gravity vectors downlinked (a) before the first batch, (b) between the batches
and (c) after the second.  This module takes every gravity vector from the last one
before the first batch to the first one after the second batch, and reports the largest
angle between any two of them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..conventions.gravity import angle_between

__all__ = ["GravityVector", "GravityCheck", "check_lm_stationary"]


@dataclass(frozen=True)
class GravityVector:
    """A telemetered gravity vector: ``id``, time ``t_s`` (s), unit ``g_B`` (3,) in NB."""

    id: str
    t_s: float
    g_B: NDArray


@dataclass(frozen=True)
class GravityCheck:
    """Outcome: the largest pairwise angle (rad), the tolerance, the IDs compared, and the
    categories (before / between / after) that had no vector."""

    max_angle_rad: float
    tolerance_rad: float
    compared: tuple[str, ...]
    missing: tuple[str, ...]

    @property
    def passed(self) -> bool:
        return not self.missing and self.max_angle_rad <= self.tolerance_rad


def check_lm_stationary(vectors: list[GravityVector], spans_s: list[tuple[float, float]],
                        tolerance_rad: float) -> GravityCheck:
    """Compare the gravity vectors around two batch spans ``[(t0, t1), (t0, t1)]``."""
    (a0, a1), (b0, b1) = sorted(spans_s)
    t = np.array([v.t_s for v in vectors], dtype=float)
    before = t < a0
    between = (t > a1) & (t < b0)
    after = t > b1
    missing = tuple(name for name, m in
                    [("before the first batch", before), ("between the batches", between),
                     ("after the second batch", after)]
                    if not m.any() and not (name.startswith("between") and a1 >= b0))
    lo = t[before].max() if before.any() else a0
    hi = t[after].min() if after.any() else b1
    pick = [v for v, tv in zip(vectors, t) if lo <= tv <= hi]
    if len(pick) < 2:
        return GravityCheck(0.0, tolerance_rad, tuple(v.id for v in pick), missing or ("any",))
    g = np.array([v.g_B / np.linalg.norm(v.g_B) for v in pick])
    i, j = np.triu_indices(len(pick), k=1)
    ang = angle_between(g[i], g[j])
    return GravityCheck(float(ang.max()), tolerance_rad, tuple(v.id for v in pick), missing)
