"""Two-body (Keplerian) motion, vectorised over time.

Propagation uses the universal-variable formulation (Vallado, *Fundamentals of
Astrodynamics and Applications*, 4th ed., Algorithm 8 "KEPLER"), which has no singularity
for circular or equatorial orbits.  Elliptic orbits only (the CSM about the Moon).
Positions in m, velocities in m/s, in whatever inertial frame the initial state is given
(the Moon-centred inertial frame in this project).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .conventions.constants import GM_MOON_M3_S2
from .conventions.rotations import R1, R3

__all__ = ["KeplerElements", "propagate", "elements_to_state", "state_to_elements",
           "orbital_period"]


@dataclass(frozen=True)
class KeplerElements:
    """Classical elements of an elliptic orbit at ``epoch_s``.

    Attributes: semi-major axis ``a_m`` (m), eccentricity ``e`` (0 ≤ e < 1), inclination
    ``i_rad``, right ascension of the ascending node ``raan_rad``, argument of periapsis
    ``argp_rad``, mean anomaly ``mean_anomaly_rad`` at ``epoch_s`` (s), and the
    gravitational parameter ``mu_m3_s2``.
    """

    a_m: float
    e: float
    i_rad: float
    raan_rad: float
    argp_rad: float
    mean_anomaly_rad: float
    epoch_s: float = 0.0
    mu_m3_s2: float = GM_MOON_M3_S2

    def __post_init__(self):
        if not (self.a_m > 0 and 0 <= self.e < 1):
            raise ValueError(f"elliptic orbit needs a > 0 and 0 <= e < 1, got a={self.a_m}, e={self.e}")


def orbital_period(a_m: float, mu_m3_s2: float = GM_MOON_M3_S2) -> float:
    """Period (s) of an orbit of semi-major axis ``a_m``: 2π √(a³/μ)."""
    return 2.0 * np.pi * np.sqrt(a_m**3 / mu_m3_s2)


def _stumpff(psi: NDArray) -> tuple[NDArray, NDArray]:
    """Stumpff functions c2(ψ), c3(ψ) for ψ ≥ 0 (elliptic), series near zero."""
    c2 = np.empty_like(psi)
    c3 = np.empty_like(psi)
    small = psi < 1e-6
    sp = np.sqrt(psi[~small])
    c2[~small] = (1.0 - np.cos(sp)) / psi[~small]
    c3[~small] = (sp - np.sin(sp)) / (sp * psi[~small])
    p = psi[small]
    c2[small] = 0.5 - p / 24.0 + p * p / 720.0
    c3[small] = 1.0 / 6.0 - p / 120.0 + p * p / 5040.0
    return c2, c3


def propagate(r0_m: ArrayLike, v0_m_s: ArrayLike, dt_s: ArrayLike,
              mu_m3_s2: float = GM_MOON_M3_S2) -> tuple[NDArray, NDArray]:
    """Propagate one elliptic state (r0, v0) by each of the times ``dt_s`` (shape (N,)).

    Returns ``(r, v)`` with shapes ``dt.shape + (3,)``.
    """
    r0 = np.asarray(r0_m, dtype=float)
    v0 = np.asarray(v0_m_s, dtype=float)
    dt = np.atleast_1d(np.asarray(dt_s, dtype=float))
    sqmu = np.sqrt(mu_m3_s2)
    r0n = np.linalg.norm(r0)
    rv = float(r0 @ v0)
    # α = 1/a = 2/r0 − v0²/μ
    alpha = 2.0 / r0n - float(v0 @ v0) / mu_m3_s2
    if alpha <= 0:
        raise ValueError("propagate: only elliptic orbits are supported (energy >= 0)")
    period = 2.0 * np.pi / (sqmu * alpha**1.5)
    # Reduce to less than one period: the state repeats exactly.
    t = dt - period * np.round(dt / period)
    chi = sqmu * t * alpha
    for _ in range(60):
        psi = chi * chi * alpha
        c2, c3 = _stumpff(psi)
        # r = χ² c2 + (r0·v0)/√μ χ (1 − ψ c3) + r0 (1 − ψ c2)
        r = chi * chi * c2 + rv / sqmu * chi * (1.0 - psi * c3) + r0n * (1.0 - psi * c2)
        # Kepler's equation in χ: √μ t = χ³ c3 + (r0·v0)/√μ χ² c2 + r0 χ (1 − ψ c3)
        f = chi**3 * c3 + rv / sqmu * chi * chi * c2 + r0n * chi * (1.0 - psi * c3) - sqmu * t
        step = f / r
        chi = chi - step
        if np.all(np.abs(step) <= 1e-13 * np.maximum(1.0, np.abs(chi))):
            break
    else:  # pragma: no cover - Newton on an elliptic Kepler equation always converges
        raise RuntimeError("propagate: universal Kepler equation did not converge")
    psi = chi * chi * alpha
    c2, c3 = _stumpff(psi)
    r = chi * chi * c2 + rv / sqmu * chi * (1.0 - psi * c3) + r0n * (1.0 - psi * c2)
    # Lagrange coefficients f, g, ḟ, ġ
    f = 1.0 - chi * chi / r0n * c2
    g = t - chi**3 / sqmu * c3
    fdot = sqmu / (r * r0n) * chi * (psi * c3 - 1.0)
    gdot = 1.0 - chi * chi / r * c2
    rr = f[:, None] * r0 + g[:, None] * v0
    vv = fdot[:, None] * r0 + gdot[:, None] * v0
    shape = np.shape(dt_s) + (3,)
    return rr.reshape(shape), vv.reshape(shape)


def _solve_kepler(M: NDArray, e: float) -> NDArray:
    """Eccentric anomaly E from mean anomaly M: E − e sin E = M (Newton)."""
    E = M + e * np.sin(M)
    for _ in range(50):
        d = (E - e * np.sin(E) - M) / (1.0 - e * np.cos(E))
        E = E - d
        if np.all(np.abs(d) < 1e-15):
            break
    return E


def elements_to_state(el: KeplerElements) -> tuple[NDArray, NDArray]:
    """Position (m) and velocity (m/s) at ``el.epoch_s`` in the elements' inertial frame."""
    E = float(_solve_kepler(np.array(el.mean_anomaly_rad), el.e))
    a, e, mu = el.a_m, el.e, el.mu_m3_s2
    # perifocal position and velocity
    r_pf = a * np.array([np.cos(E) - e, np.sqrt(1 - e * e) * np.sin(E), 0.0])
    rn = a * (1 - e * np.cos(E))
    v_pf = np.sqrt(mu * a) / rn * np.array([-np.sin(E), np.sqrt(1 - e * e) * np.cos(E), 0.0])
    # perifocal → inertial: (R3(Ω) ... ) passive chain transposed
    C_PI = R3(el.argp_rad) @ R1(el.i_rad) @ R3(el.raan_rad)
    return C_PI.T @ r_pf, C_PI.T @ v_pf


def state_to_elements(r_m: ArrayLike, v_m_s: ArrayLike, epoch_s: float = 0.0,
                      mu_m3_s2: float = GM_MOON_M3_S2) -> KeplerElements:
    """Classical elements of an elliptic state.  For circular or equatorial orbits the
    undefined angles are set to zero and the phase carried by the mean anomaly."""
    r = np.asarray(r_m, dtype=float)
    v = np.asarray(v_m_s, dtype=float)
    mu = mu_m3_s2
    h = np.cross(r, v)
    rn, hn = np.linalg.norm(r), np.linalg.norm(h)
    n = np.cross([0.0, 0.0, 1.0], h)
    nn = np.linalg.norm(n)
    e_vec = np.cross(v, h) / mu - r / rn
    e = float(np.linalg.norm(e_vec))
    a = 1.0 / (2.0 / rn - float(v @ v) / mu)
    i = float(np.arccos(np.clip(h[2] / hn, -1, 1)))
    eps = 1e-11
    raan = float(np.arctan2(n[1], n[0])) if nn > eps * hn else 0.0
    node = n / nn if nn > eps * hn else np.array([1.0, 0.0, 0.0])
    # in-plane unit vectors: node line and 90° ahead of it
    w_hat = h / hn
    q_hat = np.cross(w_hat, node)
    if e > eps:
        argp = float(np.arctan2(e_vec @ q_hat, e_vec @ node))
        p_hat = e_vec / e
        nu = float(np.arctan2(np.cross(p_hat, r) @ w_hat, p_hat @ r))
    else:
        argp = 0.0
        nu = float(np.arctan2(r @ q_hat, r @ node))
    E = 2.0 * np.arctan2(np.sqrt(1 - e) * np.sin(nu / 2), np.sqrt(1 + e) * np.cos(nu / 2))
    M = float(E - e * np.sin(E))
    return KeplerElements(a, e, i, raan % (2 * np.pi), argp % (2 * np.pi), M % (2 * np.pi),
                          epoch_s, mu)
