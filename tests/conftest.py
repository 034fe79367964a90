"""Fixtures shared across test modules."""

import pytest

from estimators.covariance import hohmann_rendezvous
from rendezvous_reference import GEOMETRY


@pytest.fixture(scope="session")
def ref():
    """The Hohmann rendezvous reference of :data:`rendezvous_reference.GEOMETRY`."""
    return hohmann_rendezvous(GEOMETRY)
