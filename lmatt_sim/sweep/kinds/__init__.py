"""The base kinds a sweep can run, by name (see :mod:`.base` for the interface)."""

from __future__ import annotations

from .base import Base, Kind
from .rendezvous import CovarianceKind, MonteCarloKind

__all__ = ["Kind", "Base", "get_kind", "KIND_CLASSES"]

KIND_CLASSES: dict[str, type[Kind]] = {"covariance": CovarianceKind,
                                       "montecarlo": MonteCarloKind}


def get_kind(name: str) -> Kind:
    """An instance of the kind ``name``."""
    if name == "scenario" and "scenario" not in KIND_CLASSES:
        from ...errors import InputError
        raise InputError("base.kind: scenario: attitude scenarios need lmatt_sim.runner, "
                         "which this installation does not have")
    return KIND_CLASSES[name]()
