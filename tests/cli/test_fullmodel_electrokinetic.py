"""`partrom fullmodel electrokinetic`: argument checks (exit 2) and the JSON contract."""
import json
import subprocess
import sys

import pytest

PY = [sys.executable, "-m", "cli.main", "fullmodel", "electrokinetic"]


def _gmsh_or_skip():
    from fullmodels.electrokinetic.meshing import gmsh_available

    if not gmsh_available():
        pytest.skip("gmsh (optional extra) not importable")


def _run(*args):
    return subprocess.run(PY + list(args), capture_output=True, text=True, timeout=600)


@pytest.mark.parametrize("args,word", [
    (["--field", "30V", "--x=-30um", "--y", "75um"], "--field"),
    (["--field", "0kV/m", "--x=-30um", "--y", "75um"], "--field"),
    (["--field", "30kV/m", "--r1", "250um"], "--r1"),
    (["--field", "30kV/m", "--x=-30um"], "--y"),
    (["--field", "30kV/m", "--x=-30um", "--y", "62um"], "on or outside a wall"),
    (["--field", "30kV/m", "--start-y", "5um"], "on or outside a wall"),
    (["--field", "30kV/m", "--particle-radius", "60um"], "--particle-radius"),
    (["--field", "30kV/m", "--shear-modulus", "0Pa"], "--shear-modulus"),
    (["--field", "30kV/m", "--shear-modulus", "20um"], "--shear-modulus"),
    (["--field", "30kV/m", "--x=-30um", "--y", "75um", "--vtk", "out.png"], "--vtk"),
])
def test_bad_input_exits_2(args, word):
    r = _run(*args, "--json")
    assert r.returncode == 2, r.stderr
    err = json.loads(r.stdout.strip().splitlines()[-1])
    assert word in err["error"] and err["exit_code"] == 2


def test_point_mode_json():
    _gmsh_or_skip()
    r = _run("--field", "30kV/m", "--x=-30um", "--y", "75um", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["particle"] == "rigid" and out["mode"] == "point"
    u, v = out["velocity_m_per_s"]
    # lifted away from the rising arc at about half the streamwise speed (docs/electrokinetic.md)
    assert 1.9e-3 < u < 2.1e-3 and 1.0e-3 < v < 1.25e-3
    assert out["phi0_V"] == pytest.approx(30.0, rel=0.01)


def test_short_trajectory_json():
    _gmsh_or_skip()
    r = _run("--field", "30kV/m", "--start-x=-200um", "--stop-x=-195um", "--step", "8um", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["mode"] == "trajectory" and out["outlet"] in ("lower", "upper")
    assert len(out["t_s"]) == len(out["centres_m"]) == 2 and out["positions_solved"] == 3
    assert out["exit_position_m"] > 0


def test_soft_point_mode_json_and_vtk(tmp_path):
    _gmsh_or_skip()
    vtu = tmp_path / "ek.vtu"
    r = _run("--field", "30kV/m", "--shear-modulus", "20Pa", "--x=-30um", "--y", "75um",
             "--vtk", str(vtu), "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["particle"] == "neo-Hookean" and out["shear_modulus_Pa"] == 20.0
    # a few eps E^2 / (3G) = 1.06e-2 above the arc (tests/fullmodels/electrokinetic)
    assert 0.01 < out["deformation"] < 0.1
    u, v = out["velocity_m_per_s"]
    assert 1.9e-3 < u < 2.1e-3 and 1.0e-3 < v < 1.25e-3
    import meshio

    m = meshio.read(vtu)
    assert m.cells[0].type == "triangle6" and len(m.cells[0].data) == out["elements"]
    assert {"potential_V", "E_V_per_m", "velocity_m_per_s", "pressure_Pa"} <= set(m.point_data)
    assert m.point_data["potential_V"].max() == pytest.approx(out["phi0_V"], rel=1e-9)


def test_short_soft_trajectory_plot(tmp_path):
    _gmsh_or_skip()
    png = tmp_path / "traj.png"
    r = _run("--field", "30kV/m", "--shear-modulus", "20Pa", "--start-x=-200um", "--stop-x=-195um",
             "--step", "8um", "--plot", str(png), "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert len(out["deformation"]) == len(out["t_s"]) == 2 and len(out["surfaces"]) == 2
    assert png.stat().st_size > 10_000
