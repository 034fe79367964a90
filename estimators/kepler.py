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

__all__ = ["KeplerElements", "propagate", "propagate_states", "transition_matrix",
           "elements_to_state", "state_to_elements", "orbital_period"]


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
    dt = np.atleast_1d(np.asarray(dt_s, dtype=float)).ravel()
    n = dt.size
    rr, vv = propagate_states(np.broadcast_to(r0, (n, 3)), np.broadcast_to(v0, (n, 3)), dt,
                              mu_m3_s2)
    shape = np.shape(dt_s) + (3,)
    return rr.reshape(shape), vv.reshape(shape)


def propagate_states(r0_m: ArrayLike, v0_m_s: ArrayLike, dt_s: ArrayLike,
                     mu_m3_s2: float = GM_MOON_M3_S2) -> tuple[NDArray, NDArray]:
    """Propagate many elliptic states, each by its own time: the batched :func:`propagate`.

    ``r0_m``, ``v0_m_s``: (N, 3) (m, m/s, inertial); ``dt_s``: (N,) or a scalar (s).
    Returns ``(r, v)``, each (N, 3).  Same universal-variable algorithm (Vallado Alg. 8),
    vectorised over the states: one Newton iteration serves all of them.
    """
    r0 = np.atleast_2d(np.asarray(r0_m, dtype=float))
    v0 = np.atleast_2d(np.asarray(v0_m_s, dtype=float))
    n = r0.shape[0]
    dt = np.broadcast_to(np.asarray(dt_s, dtype=float), (n,))
    sqmu = np.sqrt(mu_m3_s2)
    r0n = np.linalg.norm(r0, axis=1)
    rv = np.einsum("ij,ij->i", r0, v0)
    # α = 1/a = 2/r0 − v0²/μ
    alpha = 2.0 / r0n - np.einsum("ij,ij->i", v0, v0) / mu_m3_s2
    if np.any(alpha <= 0):
        raise ValueError("propagate_states: only elliptic orbits are supported (energy >= 0)")
    period = 2.0 * np.pi / (sqmu * alpha**1.5)
    t = dt - period * np.round(dt / period)
    chi = sqmu * t * alpha
    for _ in range(60):
        psi = chi * chi * alpha
        c2, c3 = _stumpff(psi)
        # r = χ² c2 + (r0·v0)/√μ χ (1 − ψ c3) + r0 (1 − ψ c2)
        r = chi * chi * c2 + rv / sqmu * chi * (1.0 - psi * c3) + r0n * (1.0 - psi * c2)
        # √μ t = χ³ c3 + (r0·v0)/√μ χ² c2 + r0 χ (1 − ψ c3)
        f = chi**3 * c3 + rv / sqmu * chi * chi * c2 + r0n * chi * (1.0 - psi * c3) - sqmu * t
        step = f / r
        chi = chi - step
        if np.all(np.abs(step) <= 1e-13 * np.maximum(1.0, np.abs(chi))):
            break
    else:  # pragma: no cover - Newton on an elliptic Kepler equation always converges
        raise RuntimeError("propagate_states: universal Kepler equation did not converge")
    psi = chi * chi * alpha
    c2, c3 = _stumpff(psi)
    r = chi * chi * c2 + rv / sqmu * chi * (1.0 - psi * c3) + r0n * (1.0 - psi * c2)
    # Lagrange coefficients f, g, ḟ, ġ
    f = 1.0 - chi * chi / r0n * c2
    g = t - chi**3 / sqmu * c3
    fdot = sqmu / (r * r0n) * chi * (psi * c3 - 1.0)
    gdot = 1.0 - chi * chi / r * c2
    return (f[:, None] * r0 + g[:, None] * v0, fdot[:, None] * r0 + gdot[:, None] * v0)


#: central-difference steps of :func:`transition_matrix`: 1 m in position, 1 mm/s in velocity
_FD_STEP = np.array([1.0, 1.0, 1.0, 1e-3, 1e-3, 1e-3])


def transition_matrix(x0: ArrayLike, dt_s: ArrayLike, mu_m3_s2: float = GM_MOON_M3_S2
                      ) -> tuple[NDArray, NDArray]:
    """Propagated states and their two-body transition matrices, batched.

    ``x0`` (N, 6): (r, v) in m, m/s, inertial; ``dt_s`` (N,) or scalar.  Returns ``x1``
    (N, 6), the states after ``dt_s``, and Φ = ∂x1/∂x0 (N, 6, 6) by central differences of
    the universal-variable solution, all 13 N states in one :func:`propagate_states` call.
    With steps of 1 m and 1 mm/s about lunar-orbit states the truncation error is
    ~(h/r)² ≈ 1e-12 and the round-off ~1e-9 relative (checked against the integrated
    variational equations in the tests).
    """
    x0 = np.atleast_2d(np.asarray(x0, dtype=float))
    n = x0.shape[0]
    dt = np.broadcast_to(np.asarray(dt_s, dtype=float), (n,))
    # the stencil: x0, x0 + h_j e_j, x0 − h_j e_j for j = 1..6
    E = np.diag(_FD_STEP)
    X = np.concatenate([x0[:, None, :], x0[:, None, :] + E, x0[:, None, :] - E], axis=1)
    r, v = propagate_states(X[..., :3].reshape(-1, 3), X[..., 3:].reshape(-1, 3),
                            np.repeat(dt, 13), mu_m3_s2)
    Y = np.concatenate([r, v], axis=1).reshape(n, 13, 6)
    # Φ_ij = (x1_i(x0 + h_j e_j) − x1_i(x0 − h_j e_j)) / (2 h_j)
    phi = np.swapaxes((Y[:, 1:7] - Y[:, 7:13]) / (2.0 * _FD_STEP[None, :, None]), 1, 2)
    return Y[:, 0], phi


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
