"""The 65-EG-11 reference geometry shared by the covariance and Lambert tests: the LEM at
50,000 ft after cutoff, the CSM in an 80 n.mi. circular orbit, midcourse to 6 n.mi., the
MIT range/range-rate checkpoints, the end at 250 ft."""

from estimators.conventions.constants import FT_M, GM_MOON_M3_S2, NMI_M, R_MOON_M
from estimators.covariance import RendezvousGeometry

MU = GM_MOON_M3_S2
GEOMETRY = RendezvousGeometry(R_MOON_M + 50_000 * FT_M, R_MOON_M + 80 * NMI_M, MU, 6 * NMI_M,
                              ((30_400 * FT_M, 100 * FT_M), (9_120 * FT_M, 20 * FT_M),
                               (1_520 * FT_M, 5 * FT_M)), 250 * FT_M)
