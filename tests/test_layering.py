"""estimators/ is pure numpy/scipy: it never imports mujoco, rerun, trimesh or lmatt_sim."""

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FORBIDDEN = {"mujoco", "rerun", "trimesh", "lmatt_sim", "pydantic", "yaml", "matplotlib", "dask",
             "distributed", "pyarrow"}


def test_no_forbidden_imports_in_source():
    bad = []
    for path in (ROOT / "estimators").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            bad += [f"{path.relative_to(ROOT)}:{node.lineno} imports {n}"
                    for n in names if n.split(".")[0] in FORBIDDEN]
    assert not bad, "\n".join(bad)


def test_importing_estimators_loads_no_simulation_or_viewer_module():
    code = ("import sys, estimators.attitude, estimators.conventions, estimators.ephemeris, "
            "estimators.kepler, estimators.lambert, estimators.filters; print(','.join(sorted(m for m in sys.modules "
            f"if m.split('.')[0] in {sorted(FORBIDDEN)!r})))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
