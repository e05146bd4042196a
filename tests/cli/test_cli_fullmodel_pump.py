"""`partrom fullmodel pump` / `pump-sweep`: argument parsing, units, JSON keys (coarse, 1-2 phase points)."""
import json
import subprocess
import sys

import pytest

from cli.main import main

KEYS = ("design", "width_m", "Q_over_a3omega", "Q_m3_per_s", "Q_nl_per_h", "F1max", "F2max",
        "efficiency", "omega_t0", "resolution", "wall_time_s")


def test_pump_json_has_issue_keys(capsys, tmp_path):
    png = tmp_path / "q.png"
    rc = main(["fullmodel", "pump", "--design", "peristaltic", "--width", "4um", "--frequency", "2Hz",
               "--viscosity", "1mPa.s", "--resolution", "coarse", "--phases", "2", "--json",
               "--plot", str(png)])
    assert rc == 0
    rec = json.loads(capsys.readouterr().out)
    for k in KEYS:
        assert k in rec
    assert abs(rec["width_m"] - 4e-6) < 1e-18 and rec["frequency_Hz"] == 2.0
    assert rec["Q_over_a3omega"] < 0 and len(rec["omega_t0"]) == 6
    assert png.stat().st_size > 1000


def test_pump_vtk_written(tmp_path, capsys):
    vtu = tmp_path / "u.vtu"
    assert main(["fullmodel", "pump", "--phases", "1", "--vtk", str(vtu)]) == 0
    import meshio

    m = meshio.read(vtu)
    assert m.point_data["velocity"].shape[1] == 3


@pytest.mark.parametrize("argv, needle", [
    (["--width", "3kg"], "--width"),
    (["--frequency", "-1Hz"], "--frequency"),
    (["--phases", "0"], "--phases"),
    (["--parasitic-x3", "2"], "--parasitic-x3"),
    (["--design", "gear", "--parasitic-x3", "0.1"], "--parasitic-x3"),
])
def test_bad_arguments_exit_2_naming_argument(argv, needle):
    p = subprocess.run([sys.executable, "-m", "cli.main", "fullmodel", "pump", *argv, "--json"],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    assert needle in json.loads(p.stdout.strip().splitlines()[-1])["error"]


def test_sweep_json(capsys, tmp_path):
    png = tmp_path / "sweep.png"
    rc = main(["fullmodel", "pump-sweep", "--design", "peristaltic", "--widths", "4um,5um",
               "--phases", "1", "--json", "--plot", str(png)])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert [round(r["width_m"] * 1e6, 6) for r in out["sweep"]] == [4.0, 5.0]
    assert png.stat().st_size > 1000
