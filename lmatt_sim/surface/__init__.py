"""The lunar-surface world of MSC IN 68-FM-125: the landed LM and what is measured of it.

Truth (the LM on the Moon in MuJoCo):

* :mod:`.site` — the landing site: the flat ENU patch placed on the Moon;
* :mod:`.terrain` — the generated surface patch: regional slope, :mod:`.craters`,
  :mod:`.relief`, :mod:`.rocks`; :mod:`.terrain_stats` its slope statistics;
* :mod:`.scene` — the compiled MJCF scene (``models/lm/``) with the terrain heightfield;
* :mod:`.regolith` — the soil under the footpads: bearing law and bearing planes;
* :mod:`.vehicle`, :mod:`.touchdown`, :mod:`.settling`, :mod:`.truth` — the LM's handles in
  the model, its descent state, the touchdown to rest, and the settled truth with its
  touchdown report; :mod:`.lander` composes them;
* :mod:`.soil` — the soil yielding under footpads between passes;
* :mod:`.settle_cache` — settled states shared by the processes of a sweep;
* :mod:`.truth_check` — is a settled truth converged (half step, perturbed starts).

Sky and ground: :mod:`.orbit` (the CSM's Keplerian orbit) and :mod:`.msfn` (the ground's
ephemeris of it, with its error); :mod:`.sensors` — rendezvous radar, IMU gravity (P57),
LM position vectors.

One simulation: :mod:`.config` (the validated configuration) and :mod:`.simulate`
(configuration and seed → truth and ``lmatt-rr-telemetry`` telemetry).
"""

from .config import SimulationConfig, parse_config
from .lander import Lander
from .msfn import EphemerisError, msfn_ephemeris
from .orbit import CsmOrbit
from .scene import PhysicsSpec, Scene, build_scene, model_path
from .regolith import RegolithSpec
from .settle_cache import SettleCache, settle_key
from .settling import SettleCriteria, check_warnings
from .simulate import SimulationResult, SimulationTruth, simulate
from .site import LandingSite
from .soil import SoilYieldSpec, yield_soil
from .terrain import Terrain, TerrainSpec, generate_terrain
from .touchdown import DescentState, Release, release_alpha
from .truth import LandedState, PhysicsState, TouchdownHistory, TouchdownReport
from .vehicle import LEGS, Vehicle

__all__ = ["SimulationConfig", "parse_config", "Lander", "EphemerisError", "msfn_ephemeris",
           "CsmOrbit", "PhysicsSpec", "RegolithSpec", "Scene", "build_scene", "model_path", "SettleCache",
           "settle_key", "SettleCriteria", "check_warnings", "SimulationResult",
           "SimulationTruth", "simulate", "LandingSite", "SoilYieldSpec", "yield_soil",
           "Terrain", "TerrainSpec", "generate_terrain", "DescentState", "Release",
           "release_alpha", "LandedState", "PhysicsState", "TouchdownHistory", "TouchdownReport",
           "LEGS", "Vehicle"]
