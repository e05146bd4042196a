"""The shipped migration artifact is what its kept records refit to, byte for byte.

``rom/artifacts/migration.{json,npz}`` was fitted by ``OMP_NUM_THREADS=1 partrom calibrate migration
--plan default --out campaigns/migration-default --refit`` (one BLAS thread: the last bits of a
least-squares fit depend on how many threads share it); the test runs that command, in a fresh
process, on a copy of the folder (no model runs: every point of the plan has its record) with the
shipped artifact's creation time as ``SOURCE_DATE_EPOCH``, and compares both files. It fails when a change of the fitter, the
writer, the record keys or the package version would ship different bytes: refit and re-ship
then (docs/surrogates.md, "Shipping")."""
import datetime as dt
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SHIPPED = REPO / "rom" / "artifacts"
KEPT = REPO / "campaigns" / "migration-default"


def test_shipped_migration_artifact_refits_byte_identically(tmp_path):
    meta = json.loads((SHIPPED / "migration.json").read_text())
    out = tmp_path / "migration-default"
    shutil.copytree(KEPT, out)
    created = dt.datetime.fromisoformat(meta["created"])
    env = {**os.environ, "SOURCE_DATE_EPOCH": str(int(created.timestamp())),
           "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
           "PYTHONPATH": os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")])}
    p = subprocess.run([sys.executable, "-m", "cli.main", "calibrate", "migration", "--plan",
                        "default", "--out", str(out), "--refit", "--json"], cwd=REPO, env=env,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    summary = json.loads(p.stdout)
    path = Path(summary["artifact"])
    assert summary["model_version"] == meta["model_version"] and summary["refit"] is True
    assert sorted(p.name for p in (out / "records").iterdir()) == \
        sorted(p.name for p in (KEPT / "records").iterdir())  # nothing re-keyed or added
    assert (out / "migration.npz").read_bytes() == (SHIPPED / "migration.npz").read_bytes()
    assert path.read_bytes() == (SHIPPED / "migration.json").read_bytes()


def test_refit_refuses_a_plan_without_all_its_records(tmp_path):
    from calibration import registry

    out = tmp_path / "migration-default"
    shutil.copytree(KEPT, out)
    for p in sorted((out / "records").glob("*.json"))[:3]:
        p.unlink()
    with pytest.raises(registry.FitError, match="3 of the 420 points of plan 'default' have no "
                                                "record"):
        registry.refit("migration", "default", out)
