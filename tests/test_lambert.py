"""Lambert solver and batched two-body propagation against independent references.

Authorities: Curtis, *Orbital Mechanics for Engineering Students* (3rd ed.), Example 5.2;
numerical shooting (SciPy DOP853 two-body integration + ``least_squares`` on the initial
velocity); the universal-variable Kepler solution (time-of-flight consistency); the
linearised Lambert matrix of 65-EG-11 Appendix C for small perturbations of the reference;
the integrated variational equations for the finite-difference transition matrix.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import least_squares

from estimators.covariance import integrate_arc
from estimators.kepler import propagate, propagate_states, transition_matrix
from estimators.lambert import lambert, stumpff
from rendezvous_reference import MU



def test_curtis_example_5_2():
    """Earth, μ = 398600 km³/s²; r₁ = (5000, 10000, 2100) km, r₂ = (−14600, 2500, 7000) km,
    Δt = 1 h, prograde: v₁ = (−5.9925, 1.9254, 3.2456), v₂ = (−3.3125, −4.1966, −0.38529) km/s."""
    v1, v2 = lambert(np.array([5000.0, 10000.0, 2100.0]) * 1e3,
                     np.array([-14600.0, 2500.0, 7000.0]) * 1e3, 3600.0, 398600.0e9)
    assert np.allclose(v1[0] / 1e3, [-5.9925, 1.9254, 3.2456], atol=6e-5)
    assert np.allclose(v2[0] / 1e3, [-3.3125, -4.1966, -0.38529], atol=6e-5)


def _shoot(r1, r2, tof, v_guess):
    """Initial velocity reaching r2 after tof by integrating r̈ = −μ r/|r|³ (DOP853)."""
    def miss(v0):
        sol = solve_ivp(lambda t, y: np.r_[y[3:], -MU * y[:3] / np.linalg.norm(y[:3]) ** 3],
                        (0.0, tof), np.r_[r1, v0], method="DOP853", rtol=1e-12, atol=1e-9)
        return (sol.y[:3, -1] - r2) / 1.0
    return least_squares(miss, v_guess, x_scale=10.0, xtol=1e-15, ftol=1e-15, gtol=1e-15).x


@pytest.mark.parametrize("t_s", [600.0, 1500.0, 2400.0, 3100.0])
def test_midcourse_geometry_against_numerical_shooting(ref, t_s):
    """A dispersed LEM at the midcourse check times, aimed at r_CSM(t_f) (fixed time):
    the solver and shooting agree to 1e-6 m/s (the guess is 5 m/s off)."""
    x = ref.lem_state([t_s])[0] + np.r_[2000.0, -1500.0, 800.0, 0, 0, 0]
    r_target = ref.csm_state([ref.t_intercept_s])[0, :3]
    tof = ref.t_intercept_s - t_s
    v1, _ = lambert(x[:3], r_target, tof, MU)
    v_shot = _shoot(x[:3], r_target, tof, x[3:] + np.array([3.0, -4.0, 0.0]))
    assert np.abs(v1[0] - v_shot).max() < 1e-6


def test_lambert_at_the_reference_returns_the_reference_velocity(ref):
    """The reference coasts to r_CSM(t_f) at t_f, so Lambert from r_ref(t) is v_ref(t)."""
    t = np.array([600.0, 1200.0, 2000.0, 2800.0, 3050.0])  # the coasting arc
    x = ref.lem_state(t)
    v1, v2 = lambert(x[:, :3], ref.csm_state([ref.t_intercept_s])[0, :3], ref.t_intercept_s - t, MU)
    assert np.abs(v1 - x[:, 3:]).max() < 1e-5  # m/s; the reference itself is DOP853 at 1e-12
    assert np.abs(v2 - ref.arcs[0].lem_state(ref.t_intercept_s)[0, 3:]).max() < 1e-5


def test_small_perturbations_follow_the_linearised_lambert_matrix(ref):
    """65-EG-11 App. C: Δv ≈ B δx, B = [−Ψ₂⁻¹Ψ₁, −I₃]; the nonlinear solver's increment for
    a 30 m / 0.03 m/s perturbation agrees to second order (relative 1e-4)."""
    rng = np.random.default_rng(6511)
    for t in (700.0, 1800.0, 3000.0):
        x = ref.lem_state([t])[0]
        B = ref.midcourse_guidance([t])[0]
        for _ in range(3):
            dx = np.r_[30.0 * rng.standard_normal(3), 0.03 * rng.standard_normal(3)]
            v1, _ = lambert(x[:3] + dx[:3], ref.csm_state([ref.t_intercept_s])[0, :3],
                            ref.t_intercept_s - t, MU)
            dv = v1[0] - (x[3:] + dx[3:])
            lin = B @ dx
            assert np.linalg.norm(dv - lin) < 1e-4 * np.linalg.norm(lin) + 1e-9


def test_time_of_flight_consistency_and_sense_of_motion():
    """Random lunar problems (both senses, short and long way, 200–6000 s): propagating
    (r₁, v₁) for the time of flight with the Kepler solution lands on r₂ with v₂."""
    rng = np.random.default_rng(42)
    n = 400
    def pos():
        u = rng.standard_normal((n, 3))
        return u / np.linalg.norm(u, axis=1, keepdims=True) * rng.uniform(1.75e6, 1.95e6, (n, 1))
    r1, r2 = pos(), pos()
    tof = rng.uniform(200.0, 6000.0, n)
    sense = np.where(rng.uniform(size=n) < 0.5, 1.0, -1.0)
    normal = np.cross(r1, r2) * sense[:, None]
    ang = np.degrees(np.arccos(np.einsum("ij,ij->i", r1, r2) /
                               (np.linalg.norm(r1, axis=1) * np.linalg.norm(r2, axis=1))))
    keep = (ang > 5.0) & (ang < 175.0)
    r1, r2, tof, normal = r1[keep], r2[keep], tof[keep], normal[keep]
    v1, v2 = lambert(r1, r2, tof, MU, normal)
    h = np.cross(r1, v1)
    assert np.all(np.einsum("ij,ij->i", h, normal) > 0)
    # elliptic arcs with perilune above 1000 km (the propagator's domain)
    rn = np.linalg.norm(r1, axis=1)
    energy = 0.5 * np.einsum("ij,ij->i", v1, v1) - MU / rn
    e = np.linalg.norm(np.cross(v1, h) / MU - r1 / rn[:, None], axis=1)
    a = -MU / (2 * energy)
    ok = (energy < 0) & (a * (1 - e) > 1.0e6)
    assert ok.sum() > 100
    r, v = propagate_states(r1[ok], v1[ok], tof[ok], MU)
    assert np.abs(r - r2[ok]).max() < 1e-3  # m
    assert np.abs(v - v2[ok]).max() < 1e-6  # m/s


def test_refuses_degenerate_problems():
    r1 = np.array([1.8e6, 0.0, 0.0])
    with pytest.raises(ValueError, match="180 deg"):
        lambert(r1, -r1, 3000.0, MU)
    with pytest.raises(ValueError, match="positive"):
        lambert(r1, np.array([0.0, 1.8e6, 0.0]), 0.0, MU)


def test_stumpff_series_joins_the_closed_forms():
    """Either side of the series switch (|z| = 1e-4) the series equals the closed forms
    (cos/sin above 0, cosh/sinh below) to their round-off, ~1e-12."""
    for z in (0.9999e-4, 1.0001e-4):
        C, S = stumpff(np.array([z]))
        sz = np.sqrt(z)
        assert abs(C[0] - (1 - np.cos(sz)) / z) < 1e-11 and abs(S[0] - (sz - np.sin(sz)) / sz**3) < 1e-9
    for z in (-0.9999e-4, -1.0001e-4):
        C, S = stumpff(np.array([z]))
        sz = np.sqrt(-z)
        assert abs(C[0] - (np.cosh(sz) - 1) / -z) < 1e-11 and abs(S[0] - (np.sinh(sz) - sz) / sz**3) < 1e-9


def test_batched_propagation_equals_the_single_state_one():
    x = np.array([[1.75e6, 1.0e5, -2.0e4, -50.0, 1690.0, 12.0],
                  [-1.2e6, 1.3e6, 1.0e4, -1100.0, -1000.0, 3.0]])
    dt = np.array([345.6, 2222.2])
    r, v = propagate_states(x[:, :3], x[:, 3:], dt, MU)
    for i in range(2):
        ri, vi = propagate(x[i, :3], x[i, 3:], [dt[i]], MU)
        assert np.allclose(r[i], ri[0], rtol=0, atol=1e-8) and np.allclose(v[i], vi[0], rtol=0, atol=1e-11)


@pytest.mark.parametrize("dt_s", [5.0, 60.0, 600.0])
def test_transition_matrix_matches_the_variational_equations(ref, dt_s):
    """Φ by central differences of the Kepler solution against Φ̇ = FΦ integrated (DOP853,
    rtol 1e-12), in units where every block is O(1): agreement to 1e-7."""
    x0 = ref.lem_state([1500.0])[0]
    x1, phi = transition_matrix(x0[None], dt_s, MU)
    arc = integrate_arc(x0, ref.csm_state([1500.0])[0], 0.0, dt_s, MU)
    assert np.allclose(x1[0], arc.lem_state(dt_s)[0], rtol=0, atol=1e-6)
    d = np.r_[np.full(3, 1.0), np.full(3, 1.0 / dt_s)]
    scale = lambda p: p * d[None, :] / d[:, None]  # noqa: E731  (D⁻¹ Φ D)
    assert np.abs(scale(phi[0]) - scale(arc.stm(dt_s)[0])).max() < 1e-7
