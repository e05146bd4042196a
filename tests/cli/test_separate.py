"""`partrom separate`: argument checks (exit 2), the domain (exit 3), the JSON contract, and
--solve-for field, on an artifact fitted to a smooth stand-in of the exit position
(tests/calibration/test_fit_electrokinetic.py) so that the answers are known."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "calibration"))


@pytest.fixture(scope="module")
def artifact(tmp_path_factory):
    from test_fit_electrokinetic import SPEC, records

    from calibration.fit_electrokinetic import fit_campaign
    from calibration.plans import sobol

    out = tmp_path_factory.mktemp("ek-art")
    return str(fit_campaign(records(sobol(SPEC.domain, 32, seed=1)), out, SPEC,
                            **{**SPEC.fit_hyper, "restarts": 1}))


def _run(*args):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    return subprocess.run([sys.executable, "-m", "cli.main", "separate", *args],
                          capture_output=True, text=True, cwd=ROOT, env=env, timeout=120)


@pytest.mark.parametrize("args,word,code", [
    (["--shear-modulus", "20Pa,", "--field", "30kV/m"], "--shear-modulus", 2),
    (["--shear-modulus", "-20Pa", "--field", "30kV/m"], "--shear-modulus", 2),
    (["--shear-modulus", "20Pa"], "--field", 2),
    (["--shear-modulus", "20Pa", "--field", "30V"], "--field", 2),
    (["--shear-modulus", "20Pa", "--solve-for", "field"], "two moduli", 2),
    (["--shear-modulus", "20Pa,200Pa", "--field", "30kV/m", "--solve-for", "field"], "--field", 2),
    (["--shear-modulus", "20Pa", "--field", "30kV/m", "--r1", "200um"], "--r1", 2),
    (["--shear-modulus", "20Pa", "--field", "30kV/m", "--r2", "100um"], "r1 + r2 = 180", 3),
    (["--shear-modulus", "5Pa", "--field", "30kV/m"], "shear_modulus", 3),
    (["--shear-modulus", "20Pa", "--field", "60kV/m"], "field", 3),
    (["--shear-modulus", "20Pa", "--field", "30kV/m", "--particle-radius", "20um"], "particle_radius", 3),
])
def test_bad_input_and_domain(artifact, args, word, code):
    r = _run(*args, "--artifact", artifact, "--json")
    assert r.returncode == code, (r.stdout, r.stderr)
    err = json.loads(r.stdout.strip().splitlines()[-1])
    assert word in err["error"] and err["exit_code"] == code


def test_two_moduli_json(artifact):
    from rom.artifact import load_artifact
    from rom.electrokinetic import exit_position

    r = _run("--shear-modulus", "20Pa,200Pa", "--field", "30kV/m", "--r1", "60um", "--r2", "120um",
             "--artifact", artifact, "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert [p["shear_modulus_Pa"] for p in out["particles"]] == [20.0, 200.0]   # order given
    art = load_artifact(artifact)
    for p in out["particles"]:
        a = exit_position(p["shear_modulus_Pa"], 30e3, 60e-6, 10e-6, art)
        assert p["exit_position_m"] == pytest.approx(a.exit_position_m, rel=1e-12)
        assert p["outlet"] == a.outlet and p["uncertainty_m"] > 0
    assert out["dividing_line_m"] == pytest.approx(130e-6)
    assert isinstance(out["separated"], bool) and out["artifact"] == art.id
    assert (out["margin_m"] > 0) == out["separated"]


def test_single_modulus_has_no_margin(artifact):
    r = _run("--shear-modulus", "50Pa", "--field", "20kV/m", "--artifact", artifact, "--json")
    out = json.loads(r.stdout)
    assert r.returncode == 0 and out["separated"] is None and out["margin_m"] is None


def test_solve_for_field(artifact):
    r = _run("--shear-modulus", "10Pa,500Pa", "--r1", "60um", "--solve-for", "field",
             "--artifact", artifact, "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    if out["field_V_per_m"] is None:
        assert out["particles"] == [] and out["separated"] is None
    else:
        assert 10e3 <= out["field_V_per_m"] <= 50e3 and out["separated"] is True
        assert all(abs(p["exit_position_m"] - out["dividing_line_m"]) >= 2 * p["uncertainty_m"] * 0.999
                   for p in out["particles"])


def test_query_path_imports_no_solver_or_learner(artifact):
    """The design query must not load numba, scikit-learn, scipy or the full models."""
    from inprocess_cli import heavy_imports_of

    assert heavy_imports_of(["separate", "--shear-modulus", "20Pa,200Pa", "--field", "30kV/m",
                             "--artifact", artifact, "--json"]) == "[]"




def test_without_an_artifact_it_says_how_to_make_one(tmp_path):
    """An emptied artifact folder: exit 1, one line naming the command that makes one."""
    env = dict(os.environ, OMP_NUM_THREADS="1", PARTROM_ARTIFACT_DIR=str(tmp_path))
    r = subprocess.run([sys.executable, "-m", "cli.main", "separate", "--shear-modulus", "20Pa",
                        "--field", "30kV/m", "--json"], capture_output=True, text=True, cwd=ROOT,
                       env=env, timeout=120)
    assert r.returncode == 1, r.stderr
    assert "partrom calibrate electrokinetic" in json.loads(r.stdout)["error"]


def test_shipped_artifact_answers_the_seed_pair_like_its_full_model_records():
    """The shipped surrogate at the seed's fig. 4 pair (two of its training points): outlets and
    exit positions as the kept full-model records, within 2 of its stated uncertainties."""
    from rom.electrokinetic import exit_position

    r = _run("--shear-modulus", "20Pa,200Pa", "--field", "30kV/m", "--r1", "60um", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    recs = {}
    for f in (ROOT / "campaigns" / "electrokinetic-default" / "records").glob("*.json"):
        d = json.loads(f.read_text())
        p = d["params"]
        if p["field"] == 30e3 and p["r1"] == 60e-6 and p["particle_radius"] == 10e-6:
            recs[p["shear_modulus"]] = d["outputs"]
    assert set(recs) == {20.0, 200.0}
    for p in out["particles"]:
        rec = recs[p["shear_modulus_Pa"]]
        assert p["outlet"] == rec["outlet"]
        assert abs(p["exit_position_m"] - rec["exit_position_m"]) <= 2 * p["uncertainty_m"]
        assert exit_position(p["shear_modulus_Pa"], 30e3, 60e-6, 10e-6).exit_position_m == \
            pytest.approx(p["exit_position_m"], rel=1e-12)
