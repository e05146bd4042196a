"""The trajectory writers' two VTK flavours hold the same polydata (legacy POLYDATA and XML .vtp)."""
import xml.etree.ElementTree as ET
from types import SimpleNamespace

import numpy as np

from fullmodels.dem.output import write_vtk


def _result():
    times = np.linspace(0.0, 1.0, 4)
    pos = np.arange(4 * 2 * 3, dtype=float).reshape(4, 2, 3)
    pos[2:, 1] = np.nan                       # particle 1 left after two records
    return SimpleNamespace(times=times, positions=pos, velocities=-pos)


def _arrays(piece, tag):
    return {a.get("Name"): np.array(a.text.split(), float) for a in piece.find(tag)}


def test_vtp_matches_legacy_polydata(tmp_path):
    tri = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]], float)
    res = _result()
    write_vtk(res, tmp_path / "t.vtk", surfaces=[("wall", tri)])
    write_vtk(res, tmp_path / "t.vtp", surfaces=[("wall", tri)])
    root = ET.parse(tmp_path / "t.vtp").getroot()
    assert root.get("type") == "PolyData"
    piece = root.find("PolyData/Piece")
    assert (piece.get("NumberOfPoints"), piece.get("NumberOfLines"),
            piece.get("NumberOfPolys")) == ("9", "2", "1")   # 4 + 2 trajectory points + 3 corners
    points = np.array(piece.find("Points/DataArray").text.split(), float).reshape(-1, 3)
    legacy = (tmp_path / "t.vtk").read_text().splitlines()
    assert legacy[4] == "POINTS 9 double"
    np.testing.assert_array_equal(points, np.loadtxt(legacy[5:14]))
    lines = _arrays(piece, "Lines")
    np.testing.assert_array_equal(lines["offsets"], [4, 6])
    np.testing.assert_array_equal(lines["connectivity"], np.arange(6))
    polys = _arrays(piece, "Polys")
    np.testing.assert_array_equal(polys["connectivity"], [6, 7, 8])
    data = _arrays(piece, "PointData")
    np.testing.assert_array_equal(data["particle"], [0, 0, 0, 0, 1, 1, -1, -1, -1])
    np.testing.assert_array_equal(data["velocity"].reshape(-1, 3)[:6], -points[:6])
    np.testing.assert_allclose(data["time"][:6], [0, 1 / 3, 2 / 3, 1, 0, 1 / 3], rtol=1e-8)  # %.9g
