"""Preprocessor: telemetered RR counts → working batches (68-FM-125, "Preprocessor").

Angles are ``counts × granularity`` (rad per count), wrapped to (−π, π].  Counts of valid
frames are non-negative; a frame whose shaft or trunnion count carries a minus sign was
marked invalid by editing and is skipped (and counted).  A minus sign on a zero count
("-0") is recorded in ``RawBatch.invalid`` by the file reader, since an integer −0 equals 0.
The working batch holds observation times ``t_tag + time_tag_offset`` (the CDUs are read
5–10 ms after the middle of the Doppler count; the note adds about 50 ms).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..conventions.rotations import wrap_pi

__all__ = ["RawBatch", "WorkingBatch", "make_working_batch"]


@dataclass(frozen=True)
class RawBatch:
    """One telemetered RR batch.

    Attributes
    ----------
    id : batch ID ("RR1").
    t_tag_s : (N,) frame time tags, s, strictly increasing.
    shaft_counts, trunnion_counts : (N,) signed integer counts.
    invalid : (N,) bool, frames marked invalid (a minus sign on either count).  Defaults
        to ``counts < 0`` on either angle.
    """

    id: str
    t_tag_s: NDArray[np.float64]
    shaft_counts: NDArray[np.int64]
    trunnion_counts: NDArray[np.int64]
    invalid: NDArray[np.bool_] | None = None

    def __post_init__(self):
        t = np.asarray(self.t_tag_s, dtype=float)
        s = np.asarray(self.shaft_counts, dtype=np.int64)
        tr = np.asarray(self.trunnion_counts, dtype=np.int64)
        if not (t.ndim == 1 and s.shape == t.shape and tr.shape == t.shape):
            raise ValueError(f"batch {self.id}: t, shaft, trunnion must be (N,) arrays; "
                             f"got {t.shape}, {s.shape}, {tr.shape}")
        inv = (s < 0) | (tr < 0)
        if self.invalid is not None:
            inv = inv | np.asarray(self.invalid, dtype=bool)
        object.__setattr__(self, "t_tag_s", t)
        object.__setattr__(self, "shaft_counts", s)
        object.__setattr__(self, "trunnion_counts", tr)
        object.__setattr__(self, "invalid", inv)


@dataclass(frozen=True)
class WorkingBatch:
    """Valid frames of one batch, ready for the attitude processor.

    ``t_s`` (M,) observation times (tag + offset), s; ``shaft_rad``, ``trunnion_rad`` (M,)
    observed angles in (−π, π]; ``n_invalid`` frames skipped as invalid.
    """

    id: str
    t_s: NDArray[np.float64]
    shaft_rad: NDArray[np.float64]
    trunnion_rad: NDArray[np.float64]
    n_invalid: int = 0

    @property
    def span_s(self) -> tuple[float, float]:
        return float(self.t_s[0]), float(self.t_s[-1])


def make_working_batch(raw: RawBatch, shaft_rad_per_count: float,
                       trunnion_rad_per_count: float, time_tag_offset_s: float) -> WorkingBatch:
    """Skip invalid frames, scale counts to angles and apply the time-tag offset."""
    keep = ~raw.invalid
    # angle = counts × granularity, wrapped to (−π, π]
    S = wrap_pi(raw.shaft_counts[keep] * shaft_rad_per_count)
    T = wrap_pi(raw.trunnion_counts[keep] * trunnion_rad_per_count)
    return WorkingBatch(raw.id, raw.t_tag_s[keep] + time_tag_offset_s, S, T,
                        int(raw.invalid.sum()))
