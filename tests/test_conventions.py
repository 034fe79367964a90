"""Every convention pinned to the formula printed in its source, not to our code.

Authorities: MSC IN 68-FM-125 (F11..F33, the SG→LV matrix, the six partials, the gravity
formulas), AGC Luminary RRNB (LOS from shaft and trunnion), RRANGLES (second gimbal
solution), RRLIMCHK (coverage limits).
"""

import math

import numpy as np
import pytest

from estimators.conventions import (
    C_BL_from_alpha, C_LV_ENU, C_LV_SG, C_SG_MCI, OMEGA_MOON_RAD_S, R1, R2, R3,
    alpha_from_C_BL, angle_partials, angles_from_los, branch_of, gravity_from_alpha,
    in_mode1_coverage, in_mode2_coverage, los_from_angles, mci_from_sg, other_branch,
    rotation_angle, sg_from_mci, site_position_sg, tilt_from_gravity, wrap_pi,
)

RNG_SEED = 20260521


def random_alphas(rng, n, max_tilt_deg=80.0):
    """Non-degenerate attitudes: every angle away from multiples of 90°."""
    a1 = rng.uniform(0, 2 * np.pi, n)
    a2 = np.radians(rng.uniform(3, max_tilt_deg, n)) * rng.choice([-1, 1], n)
    a3 = np.radians(rng.uniform(3, max_tilt_deg, n)) * rng.choice([-1, 1], n)
    return np.stack([a1, a2, a3], axis=-1)


def note_F(a1, a2, a3):
    """68-FM-125 elements F(α)11..F(α)33, typed from the note."""
    c1, s1, c2, s2, c3, s3 = (math.cos(a1), math.sin(a1), math.cos(a2), math.sin(a2),
                              math.cos(a3), math.sin(a3))
    return np.array([
        [c3 * c2, s3 * c1 + c3 * s2 * s1, s3 * s1 - c3 * s2 * c1],
        [-s3 * c2, c3 * c1 - s3 * s2 * s1, c3 * s1 + s3 * s2 * c1],
        [s2, -c2 * s1, c2 * c1],
    ])


# ---------------------------------------------------------------- rotations / F(α)

def test_axis_rotations_are_the_notes_passive_matrices():
    a = 0.37
    c, s = math.cos(a), math.sin(a)
    np.testing.assert_allclose(R1(a), [[1, 0, 0], [0, c, s], [0, -s, c]], atol=1e-15)
    np.testing.assert_allclose(R2(a), [[c, 0, -s], [0, 1, 0], [s, 0, c]], atol=1e-15)
    np.testing.assert_allclose(R3(a), [[c, s, 0], [-s, c, 0], [0, 0, 1]], atol=1e-15)


def test_F_matches_note_elements_F11_to_F33():
    rng = np.random.default_rng(RNG_SEED)
    for a in random_alphas(rng, 50):
        np.testing.assert_allclose(C_BL_from_alpha(a), note_F(*a), atol=1e-14)


def test_F_vectorised_matches_scalar():
    rng = np.random.default_rng(RNG_SEED + 1)
    A = random_alphas(rng, 7)
    F = C_BL_from_alpha(A)
    assert F.shape == (7, 3, 3)
    for a, f in zip(A, F):
        np.testing.assert_allclose(f, note_F(*a), atol=1e-14)


def test_alpha_round_trip_non_degenerate():
    rng = np.random.default_rng(RNG_SEED + 2)
    A = random_alphas(rng, 200, max_tilt_deg=89.0)
    back = alpha_from_C_BL(C_BL_from_alpha(A))
    np.testing.assert_allclose(wrap_pi(back - A), 0.0, atol=1e-12)
    assert np.all((back[:, 0] >= 0) & (back[:, 0] < 2 * np.pi))


@pytest.mark.parametrize("a2_deg", [90.0, -90.0])
def test_alpha_from_matrix_at_gimbal_lock(a2_deg):
    # At α2 = ±90° only α1 ± α3 is defined: the inverse must return α3 = 0 and a matrix
    # equal to the input.
    F = note_F(0.7, math.radians(a2_deg), 0.4)
    a = alpha_from_C_BL(F)
    assert a[2] == 0.0
    assert a[1] == pytest.approx(math.radians(a2_deg), abs=1e-12)
    np.testing.assert_allclose(C_BL_from_alpha(a), F, atol=1e-12)
    expected_a1 = 0.7 + 0.4 if a2_deg > 0 else 0.7 - 0.4
    assert a[0] == pytest.approx(expected_a1, abs=1e-12)


def test_rotation_angle_small_and_large():
    rng = np.random.default_rng(RNG_SEED + 3)
    a = random_alphas(rng, 1)[0]
    F = C_BL_from_alpha(a)
    for ang in [1e-9, 1e-4, 0.3, 3.0]:
        np.testing.assert_allclose(rotation_angle(R3(ang) @ F, F), ang, rtol=1e-7)


def test_wrap_pi_half_open_interval():
    x = np.array([np.pi, -np.pi, 3 * np.pi, -3 * np.pi, 0.1, 2 * np.pi + 0.1])
    np.testing.assert_allclose(wrap_pi(x), [np.pi, np.pi, np.pi, np.pi, 0.1, 0.1], atol=1e-12)


# ---------------------------------------------------------------- frames

def test_C_LV_SG_is_the_notes_matrix():
    phi, lam = math.radians(0.674), math.radians(23.473)
    cp, sp, cl, sl = math.cos(phi), math.sin(phi), math.cos(lam), math.sin(lam)
    note = [[cp * cl, cp * sl, sp], [-sl, cl, 0.0], [-sp * cl, -sp * sl, cp]]
    np.testing.assert_allclose(C_LV_SG(phi, lam), note, atol=1e-15)


def test_C_LV_SG_rows_are_up_east_north():
    # Independent geometric definition: up = r/|r|, east = ∂r/∂λ normalised,
    # north = ∂r/∂φ normalised (central finite differences of the site position).
    phi, lam, h = math.radians(-12.3), math.radians(151.7), 1e-6
    r = site_position_sg(phi, lam, 1.0)
    east = site_position_sg(phi, lam + h, 1.0) - site_position_sg(phi, lam - h, 1.0)
    north = site_position_sg(phi + h, lam, 1.0) - site_position_sg(phi - h, lam, 1.0)
    C = C_LV_SG(phi, lam)
    np.testing.assert_allclose(C[0], r, atol=1e-12)
    np.testing.assert_allclose(C[1], east / np.linalg.norm(east), atol=1e-9)
    np.testing.assert_allclose(C[2], north / np.linalg.norm(north), atol=1e-9)
    np.testing.assert_allclose(C @ r, [1, 0, 0], atol=1e-12)  # R_LM = (r, 0, 0)


def test_moon_rotates_east_so_inertial_point_drifts_west_in_sg():
    # A point fixed in MCI on the x axis appears at SG longitude −ω t after time t.
    t = 3600.0
    r_sg = sg_from_mci([1.0, 0.0, 0.0], t)
    lon = math.atan2(r_sg[1], r_sg[0])
    assert lon == pytest.approx(-OMEGA_MOON_RAD_S * t, rel=1e-12)
    np.testing.assert_allclose(mci_from_sg(r_sg, t), [1.0, 0.0, 0.0], atol=1e-15)
    assert OMEGA_MOON_RAD_S == pytest.approx(2 * math.pi / (27.321661 * 86400), rel=1e-12)
    np.testing.assert_allclose(C_SG_MCI(0.0), np.eye(3), atol=0)


def test_enu_to_lv_permutation():
    np.testing.assert_array_equal(C_LV_ENU @ [1, 0, 0], [0, 1, 0])  # east → Y_LV
    np.testing.assert_array_equal(C_LV_ENU @ [0, 1, 0], [0, 0, 1])  # north → Z_LV
    np.testing.assert_array_equal(C_LV_ENU @ [0, 0, 1], [1, 0, 0])  # up → X_LV


# ---------------------------------------------------------------- RR angles

def test_los_is_agc_rrnb_formula():
    S, T = math.radians(-61.3), math.radians(152.4)
    rrnb = [math.cos(T) * math.sin(S), -math.sin(T), math.cos(T) * math.cos(S)]
    np.testing.assert_allclose(los_from_angles(S, T), rrnb, atol=1e-15)


def test_los_satisfies_note_tanS_sinT():
    rng = np.random.default_rng(RNG_SEED + 4)
    S = rng.uniform(-3.0, 3.0, 100)
    T = rng.uniform(-3.0, 3.0, 100)
    u = los_from_angles(S, T)
    np.testing.assert_allclose(np.tan(S), u[:, 0] / u[:, 2], rtol=1e-9)  # tan S = X_b/Z_b
    np.testing.assert_allclose(np.sin(T), -u[:, 1], atol=1e-15)          # sin T = −Y_b


def test_mode2_designate_points_up():
    # AGC: T = 180°, S = −90° in mode 2 on the lunar surface → antenna along +X_B.
    np.testing.assert_allclose(los_from_angles(-math.pi / 2, math.pi), [1, 0, 0], atol=1e-15)
    assert branch_of(math.pi) == -1


@pytest.mark.parametrize("branch", [1, -1])
def test_angles_round_trip_on_each_branch(branch):
    rng = np.random.default_rng(RNG_SEED + 5)
    u = rng.normal(size=(500, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    u = u[np.hypot(u[:, 0], u[:, 2]) > 1e-3]
    S, T = angles_from_los(u, branch)
    np.testing.assert_allclose(los_from_angles(S, T), u, atol=1e-12)
    assert np.all(branch * np.cos(T) > 0)
    assert np.all(branch_of(T) == branch)


def test_two_gimbal_solutions_give_one_los():
    rng = np.random.default_rng(RNG_SEED + 6)
    S, T = rng.uniform(-3, 3, 50), rng.uniform(-1.5, 1.5, 50)
    S2, T2 = other_branch(S, T)
    np.testing.assert_allclose(los_from_angles(S2, T2), los_from_angles(S, T), atol=1e-14)
    np.testing.assert_allclose(wrap_pi(S2 - S), np.pi, atol=1e-12)  # S + π
    np.testing.assert_allclose(wrap_pi(T2 + T), np.pi, atol=1e-12)  # π − T


def test_singular_los_gives_finite_angles():
    S, T = angles_from_los(np.array([[0.0, 1.0, 0.0], [0.0, -1.0, 0.0]]), -1)
    assert np.all(np.isfinite(S)) and np.all(np.isfinite(T))
    np.testing.assert_allclose(np.abs(T), np.pi / 2)


def test_rrlimchk_coverage_limits():
    d = np.radians
    # mode 2: |T| > 125°, −139° < S < −25°
    assert in_mode2_coverage(d(-90), d(180))
    assert in_mode2_coverage(d(-138.9), d(-125.1))
    assert not in_mode2_coverage(d(-139.1), d(180))
    assert not in_mode2_coverage(d(-24.9), d(180))
    assert not in_mode2_coverage(d(-90), d(124.9))
    # mode 1: |T| < 55°, −70° < S < 59°
    assert in_mode1_coverage(d(0), d(0))
    assert in_mode1_coverage(d(58.9), d(-54.9))
    assert not in_mode1_coverage(d(59.1), d(0))
    assert not in_mode1_coverage(d(-70.1), d(0))
    assert not in_mode1_coverage(d(0), d(55.1))
    # vectorised
    np.testing.assert_array_equal(in_mode2_coverage(d([-90, -20]), d([170, 170])), [True, False])


@pytest.mark.parametrize("branch", [1, -1])
def test_note_partials_match_finite_differences(branch):
    """The six partials of 68-FM-125 against central differences of the full model."""
    rng = np.random.default_rng(RNG_SEED + 7 + branch)
    alphas = random_alphas(rng, 40, max_tilt_deg=60.0)
    for a in alphas:
        u_L = rng.normal(size=3)
        u_L /= np.linalg.norm(u_L)
        S0, T0 = angles_from_los(C_BL_from_alpha(a) @ u_L, branch)
        if abs(math.cos(T0)) < 0.1:  # keep away from the tan T singularity
            continue
        A = angle_partials(S0, T0, a)
        h = 1e-6
        for j in range(3):
            dp, dm = np.zeros(3), np.zeros(3)
            dp[j], dm[j] = h, -h
            Sp, Tp = angles_from_los(C_BL_from_alpha(a + dp) @ u_L, branch)
            Sm, Tm = angles_from_los(C_BL_from_alpha(a + dm) @ u_L, branch)
            fd = np.array([wrap_pi(Sp - Sm), wrap_pi(Tp - Tm)]) / (2 * h)
            # central-difference truncation error ~ h² |f'''| ≲ 1e-10 / cos³T
            np.testing.assert_allclose(A[:, j], fd, atol=1e-7, rtol=1e-7)


def test_partials_vectorised_shape():
    A = angle_partials(np.zeros(5), np.full(5, 3.0), np.array([0.1, 0.2, 0.3]))
    assert A.shape == (5, 2, 3)


# ---------------------------------------------------------------- gravity

def test_gravity_is_minus_first_column_of_note_F():
    rng = np.random.default_rng(RNG_SEED + 8)
    for a in random_alphas(rng, 30, max_tilt_deg=30.0):
        F = note_F(*a)
        np.testing.assert_allclose(gravity_from_alpha(a), F @ [-1.0, 0.0, 0.0], atol=1e-15)
        c2, s2, c3, s3 = math.cos(a[1]), math.sin(a[1]), math.cos(a[2]), math.sin(a[2])
        np.testing.assert_allclose(gravity_from_alpha(a), [-c3 * c2, s3 * c2, -s2], atol=1e-15)


def test_tilt_from_gravity_recovers_alpha2_alpha3():
    rng = np.random.default_rng(RNG_SEED + 9)
    A = random_alphas(rng, 100, max_tilt_deg=60.0)
    g = gravity_from_alpha(A) * 9.81 / 6  # any length
    a2, a3 = tilt_from_gravity(g)
    np.testing.assert_allclose(a2, A[:, 1], atol=1e-13)
    np.testing.assert_allclose(a3, A[:, 2], atol=1e-13)
    np.testing.assert_allclose(a2, np.arcsin(-g[:, 2] / np.linalg.norm(g, axis=1)), atol=1e-12)


def test_gravity_erratum_note_formula_gives_minus_alpha3():
    # ERRATUM: the note prints α3 = atan(g_y/g_x). With the note's F(α), an upright LM has
    # g_x < 0, and that formula returns −α3. We follow F(α): α3 = atan2(g_y, −g_x).
    a = np.array([1.1, math.radians(7.0), math.radians(11.0)])
    g = gravity_from_alpha(a)
    assert g[0] < 0
    printed = math.atan(g[1] / g[0])
    assert printed == pytest.approx(-a[2], abs=1e-14)
    assert tilt_from_gravity(g)[1] == pytest.approx(a[2], abs=1e-14)


def test_tilt_from_gravity_rejects_zero_vector():
    with pytest.raises(ValueError):
        tilt_from_gravity([0.0, 0.0, 0.0])


def test_partials_broadcast_over_attitudes_and_scalars():
    rng = np.random.default_rng(RNG_SEED + 10)
    A = random_alphas(rng, 4)
    S, T = 0.3, 2.6
    batch = angle_partials(S, T, A)
    assert batch.shape == (4, 2, 3)
    for k in range(4):
        np.testing.assert_allclose(batch[k], angle_partials(S, T, A[k]), atol=1e-15)
    assert angle_partials(S, T, A[0]).shape == (2, 3)


def test_single_and_batched_paths_agree():
    """One-attitude fast paths (scalar arithmetic) equal the vectorised paths."""
    rng = np.random.default_rng(RNG_SEED + 11)
    A = random_alphas(rng, 25, max_tilt_deg=85.0)
    F = C_BL_from_alpha(A)
    back = alpha_from_C_BL(F)
    for a, f, b in zip(A, F, back):
        np.testing.assert_allclose(C_BL_from_alpha(a), f, atol=1e-15)
        np.testing.assert_allclose(alpha_from_C_BL(f), b, atol=1e-14)
    lat, lon = rng.uniform(-1.5, 1.5, 6), rng.uniform(-3, 3, 6)
    batch = C_LV_SG(lat, lon)
    for k in range(6):
        np.testing.assert_allclose(C_LV_SG(float(lat[k]), float(lon[k])), batch[k], atol=1e-15)
