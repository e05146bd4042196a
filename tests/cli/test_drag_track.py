"""`partrom drag` and `partrom track` end to end (subprocess, as a user runs them)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def partrom(*args, cwd=None, timeout=240):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    return subprocess.run([sys.executable, "-m", "cli.main", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd or ROOT, env=env, timeout=timeout)


def test_drag_json_sphere_drag_seed004_eq8():
    r = partrom("drag", "--re", "100", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["model"] == "sphere-drag" and out["re"] == 100.0
    assert out["cd"] == pytest.approx(24 / 100 * (1 + 100 ** (2 / 3) / 6), rel=1e-12)


def test_drag_model_and_list():
    r = partrom("drag", "--re", "0.1", "--model", "stokes", "--json")
    assert json.loads(r.stdout)["cd"] == pytest.approx(240.0)
    r = partrom("drag", "--list", "--json")
    assert r.returncode == 0
    models = {m["model"]: m for m in json.loads(r.stdout)["models"]}
    assert {"stokes", "schiller-naumann", "sphere-drag", "morsi-alexander", "haider-levenspiel",
            "clift-grace-weber", "wen-yu", "di-felice"} <= set(models)
    assert models["stokes"]["re_max"] == 0.3 and models["wen-yu"]["citation"]


def test_drag_out_of_range_exits_2_with_range():
    r = partrom("drag", "--re", "5", "--model", "stokes")
    assert r.returncode == 2
    assert "Re <= 0.3" in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    r = partrom("drag", "--re", "5", "--model", "nope", "--json")
    assert r.returncode == 2 and "valid drag laws are" in json.loads(r.stdout)["error"]
