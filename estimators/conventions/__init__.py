"""The project's conventions in one place: frames, attitude angles, RR gimbal angles, gravity.

The simulator (``lmatt_sim``) and the estimators both use these definitions; the tests in
``tests/test_conventions_*.py`` pin each one to the formula printed in its source.
"""

from .constants import (DAY_S, FT_M, GM_MOON_M3_S2, NMI_M, OMEGA_MOON_RAD_S, R_MOON_M,
                        SIDEREAL_MONTH_S)
from .frames import (C_LV_ENU, C_LV_SG, C_SG_MCI, latitude_longitude_radius, mci_from_sg,
                     sg_from_mci, site_position_sg)
from .gravity import angle_between, gravity_from_alpha, tilt_from_gravity
from .radar import (MODE1_LIMITS_DEG, MODE2_LIMITS_DEG, angle_partials, angles_from_los,
                    branch_of, in_mode1_coverage, in_mode2_coverage, los_from_angles,
                    other_branch, partials_from_trig)
from .rotations import (GIMBAL_LOCK_COS, R1, R2, R3, C_BL_from_alpha, alpha_from_C_BL,
                        rotation_angle, wrap_2pi, wrap_pi)

__all__ = [
    "DAY_S", "FT_M", "GM_MOON_M3_S2", "NMI_M", "OMEGA_MOON_RAD_S", "R_MOON_M",
    "SIDEREAL_MONTH_S",
    "C_LV_ENU", "C_LV_SG", "C_SG_MCI", "latitude_longitude_radius", "mci_from_sg",
    "sg_from_mci", "site_position_sg",
    "angle_between", "gravity_from_alpha", "tilt_from_gravity",
    "MODE1_LIMITS_DEG", "MODE2_LIMITS_DEG", "angle_partials", "angles_from_los",
    "branch_of", "in_mode1_coverage", "in_mode2_coverage", "los_from_angles", "other_branch",
    "partials_from_trig",
    "GIMBAL_LOCK_COS", "R1", "R2", "R3", "C_BL_from_alpha", "alpha_from_C_BL",
    "rotation_angle", "wrap_2pi", "wrap_pi",
]
