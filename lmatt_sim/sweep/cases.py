"""The cases of a sweep: grid points x repetitions, their parameter values and seeds.

Numbering.  Grid parameters span points in file order, the first parameter varying
slowest (``itertools.product``); case ``i = repetition * n_points + point``, so adding
repetitions appends cases and leaves every existing case — its number, its values and its
seed — as it was.

Seeds.  Case ``i`` has the *seed index* ``k = i`` (``seeds: independent``, the default) or
``k = repetition`` (``seeds: common``: every grid point of a repetition shares the seed —
common random numbers, so differences between points come from the parameters alone, and
an attitude sweep over sensor settings reuses one settle per repetition).  Its seed is the
integer :func:`case_seed` ``(S, k)`` = the first 63 bits of
``SeedSequence(S, spawn_key=(k,)).generate_state`` — independent of how many cases the
sweep has, the batch a case runs in, or the worker.  A random parameter's value comes from
its own stream, ``SeedSequence(S, spawn_key=(k, DRAW_STREAM, crc32(key)))``, one uniform
variate per case: adding or removing another parameter does not change it.
"""

from __future__ import annotations

import itertools
import zlib
from dataclasses import dataclass

import numpy as np

from .spec import SweepSpec

__all__ = ["Case", "case_seed", "draw_variate", "enumerate_cases", "point_values",
           "DRAW_STREAM"]

#: second spawn-key element of the random-parameter streams
DRAW_STREAM = 0x64726177


@dataclass(frozen=True)
class Case:
    """One case: ``index`` i, grid ``point``, ``repetition``, ``seed`` (the integer a run
    takes, 0 ≤ seed < 2⁶³) and ``values``: key path → value, grid then random parameters
    in file order."""

    index: int
    point: int
    repetition: int
    seed: int
    values: dict


def case_seed(sweep_seed: int, seed_index: int) -> int:
    """The integer seed of seed index ``k``: 63 bits of ``SeedSequence(S, spawn_key=(k,))``."""
    ss = np.random.SeedSequence(int(sweep_seed), spawn_key=(int(seed_index),))
    return int(ss.generate_state(1, np.uint64)[0]) >> 1


def draw_variate(sweep_seed: int, seed_index: int, key: str) -> float:
    """The uniform variate in [0, 1) behind a random parameter's value for one case."""
    ss = np.random.SeedSequence(int(sweep_seed), spawn_key=(int(seed_index), DRAW_STREAM,
                                                            zlib.crc32(key.encode("utf-8"))))
    return float(np.random.default_rng(ss).random())


def point_values(spec: SweepSpec, point: int) -> dict:
    """The grid values (key path → value) of grid point ``point``."""
    grid = spec.grid
    sizes = [len(p.values) for p in grid]
    out = {}
    for p, n, j in zip(grid, sizes, np.unravel_index(point, sizes) if grid else ()):
        out[p.key] = p.values[int(j)]
    return out


def enumerate_cases(spec: SweepSpec) -> list[Case]:
    """Every case of the sweep, in case order."""
    grid = spec.grid
    points = [dict(zip([p.key for p in grid], combo))
              for combo in itertools.product(*[p.values for p in grid])] if grid else [{}]
    cases = []
    n_points = len(points)
    for r in range(spec.repetitions):
        for p, gv in enumerate(points):
            i = r * n_points + p
            k = r if spec.seeds == "common" else i
            values = dict(gv)
            for prm in spec.random:
                values[prm.key] = prm.draw(draw_variate(spec.seed, k, prm.key))
            cases.append(Case(i, p, r, case_seed(spec.seed, k), values))
    return cases
