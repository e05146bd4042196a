"""`partrom fullmodel spiral-pump`: argument checks (exit 2, one line naming the argument) and the
JSON contract of issue #16 (``profile`` samples per region downstream, per-surface statistics)."""
import json
import subprocess
import sys

import pytest

PY = [sys.executable, "-m", "cli.main", "fullmodel", "spiral-pump"]


def _run(*args):
    return subprocess.run(PY + list(args), capture_output=True, text=True, timeout=900)


@pytest.mark.parametrize("args,word", [
    (["--particle-diameter", "1kg"], "--particle-diameter"),
    (["--particle-diameter", "9mm"], "--particle-diameter"),
    (["--particle-diameter", "1mm", "--particles", "0"], "--particles"),
    (["--particle-diameter", "1mm", "--particles", "2.5"], "--particles"),
    (["--particle-diameter", "1mm", "--speed", "30000rpm"], "--speed"),
    (["--particle-diameter", "1mm", "--flow-rate", "300m3/h"], "--flow-rate"),
    (["--particle-diameter", "1mm", "--t-end", "0.01s", "--dt", "3e-4s"], "whole number"),
    (["--particle-diameter", "1mm", "--vtk", "out.vtu"], "--vtk"),
])
def test_bad_input_exits_2(args, word):
    r = _run(*args, "--json")
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    err = json.loads(r.stdout.strip().splitlines()[-1])
    assert word in err["error"] and err["exit_code"] == 2


@pytest.mark.validation
def test_json_contract(tmp_path):
    """8 particles of 1.75 mm for 50 ms: the keys of the issue, profile samples downstream with at
    least 4 per region, surface names of the four kinds, the plot and the XML PolyData written."""
    png, vtk = tmp_path / "fig.png", tmp_path / "traj.vtp"
    r = _run("--particle-diameter", "1.75mm", "--particles", "8", "--t-end", "0.05s", "--json",
             "--plot", str(png), "--vtk", str(vtk))
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    prof = out["profile"]
    z = [p["axial_position_m"] for p in prof]
    assert z == sorted(z)
    regions = [p["region"] for p in prof]
    for name in ("impeller-1", "guide-1", "impeller-2", "guide-2", "impeller-3", "guide-3"):
        assert regions.count(name) >= 4
    for key in ("circumferential_velocity_m_per_s", "axial_velocity_m_per_s"):
        assert key in prof[0] and prof[0][key] is not None
    kinds = {k for s in out["surfaces"] for k in ("impeller", "guide", "hub", "casing")
             if k in s["name"]}
    assert kinds == {"impeller", "guide", "hub", "casing"}
    assert {"impacts_per_particle", "v_n", "peak_force_N"} <= set(out["surfaces"][0])
    assert [r["region"] for r in out["regions"]][:2] == ["impeller-1", "guide-1"]
    assert out["particles"] == 8 and png.stat().st_size > 0
    text = vtk.read_text()
    assert '<VTKFile type="PolyData"' in text and "<Polys>" in text and "<Lines>" in text
