"""`partrom fullmodel mill`: argument checks (exit 2, one line naming the argument) and the JSON
keys of the classification study."""
import json
import subprocess
import sys

import pytest

PY = [sys.executable, "-m", "cli.main", "fullmodel", "mill"]


def _run(*args):
    return subprocess.run(PY + list(args), capture_output=True, text=True, timeout=900)


@pytest.mark.parametrize("args,word", [
    (["--sizes", "1kg"], "--sizes"),
    (["--sizes", "5mm"], "--sizes"),
    (["--sizes", "10um,1um"], "--sizes"),
    (["--sizes", ","], "--sizes"),
    (["--particles", "0"], "--particles"),
    (["--particles", "2.5"], "--particles"),
    (["--rotor-speed", "5000rpm"], "--rotor-speed"),
    (["--air-flow", "100m3/s"], "--air-flow"),
    (["--air-flow", "5m"], "--air-flow"),
    (["--air-viscosity", "1Pa.s"], "--air-viscosity"),
    (["--t-end", "0.01s", "--dt", "3e-5s"], "whole number"),
    (["--density", "1kg/m3"], "--density"),
    (["--contact", "hertz"], "--contact"),
    (["--vtk", "paths.txt"], "--vtk"),
])
def test_bad_input_exits_2(args, word):
    r = _run(*args, "--json")
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    text = (r.stdout.strip().splitlines() or [""])[-1]
    try:
        err = json.loads(text)["error"]
    except (ValueError, KeyError):
        err = r.stderr
    assert word in err


@pytest.mark.validation
def test_json_contract(tmp_path):
    """6 particles of 10 and 100 um, 0.1 s: the keys of the study, the anchors, the plot, the
    paths (.vtp: one line per particle over the 11 frames 0-0.1 s, the walls as triangles)."""
    import xml.etree.ElementTree as ET

    png, vtp = tmp_path / "mill.png", tmp_path / "traj.vtp"
    r = _run("--sizes", "10um,100um", "--particles", "6", "--t-end", "0.1s", "--t-limit",
             "0.5s", "--json", "--plot", str(png), "--vtk", str(vtp))
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    for key in ("d50_m", "sharpness", "upflow_velocity_m_per_s", "elutriation_d50_m",
                "classifier_radius_m", "classifier_swirl_velocity_m_per_s",
                "classifier_radial_velocity_m_per_s", "equilibrium_orbit_d50_m",
                "air_density_kg_per_m3", "air_viscosity_Pa_s", "grade_efficiency", "sizes"):
        assert key in out, key
    row = out["grade_efficiency"][0]
    assert {"diameter_m", "passed_fraction", "coarse_fraction"} <= set(row)
    assert row["passed_fraction"] + row["coarse_fraction"] == pytest.approx(1.0)
    assert out["sizes"][1]["zones"]["0.1"]
    assert png.stat().st_size > 0
    assert out["vtk"]["frames"] == 11 and out["vtk"]["first_particle"] == {"1e-05": 0,
                                                                          "0.0001": 6}
    piece = ET.parse(vtp).getroot().find("PolyData/Piece")
    assert int(piece.get("NumberOfLines")) == 12 and int(piece.get("NumberOfPolys")) > 0
