"""The mill's recorded paths for `partrom fullmodel mill --vtk`: frames of every particle's position
and velocity (study.PathFrames) written with fullmodels.dem.output.write_vtk beside the mill's
walls (MillGeometry.wall_surfaces), read back as XML PolyData and as legacy VTK."""
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from fullmodels.dem.output import write_vtk
from fullmodels.machines.mill import study as S
from fullmodels.machines.mill.airflow import MillAirFlow


@pytest.fixture(scope="module")
def recorded():
    flow = MillAirFlow()
    runs = []
    rows = S.size_fraction_study(flow, sizes=(1e-5, 1e-4), particles=3, seed=5, t_end=0.1,
                                 snapshot_times=(0.05, 0.1), runs=runs, frame_step=0.01)
    return flow, runs, rows


def _array(piece, name):
    node = next(a for a in piece.iter("DataArray") if a.get("Name") == name)
    return np.array(node.text.split(), float)


def test_frames_are_the_runs_records_and_the_file_parses(recorded, tmp_path):
    """11 frames (0-0.1 s every 10 ms) of 2 x 3 particles: the frames at the seed's snapshot
    times are the positions the zone table counts, the first frame is the injection (at the air's
    velocity), the zone table keeps only the snapshot times; the .vtp parses with one line per
    particle over its 11 points, the walls as triangles (particle id < 0), every path point inside
    the housing's bounding box."""
    flow, runs, rows = recorded
    frames = S.PathFrames(runs)
    assert np.allclose(frames.times, np.arange(11) * 0.01)
    assert frames.positions.shape == (11, 6, 3) and frames.first == [0, 3]
    for k, run in enumerate(runs):
        for t in (0.05, 0.1):
            i = int(np.argmin(abs(frames.times - t)))
            np.testing.assert_array_equal(frames.positions[i, 3 * k:3 * k + 3], run.snapshots[t])
        x0 = frames.positions[0, 3 * k:3 * k + 3]
        np.testing.assert_allclose(frames.velocities[0, 3 * k:3 * k + 3],
                                   flow.velocity("G", x0), rtol=1e-12)
    assert set(rows[0]["zones"]) == {"0.05", "0.1"}
    walls = flow.geometry.wall_surfaces()
    n_tri = sum(len(t) for _, t in walls)
    path = write_vtk(frames, tmp_path / "traj.vtp", surfaces=walls)
    piece = ET.parse(path).getroot().find("PolyData/Piece")
    assert int(piece.get("NumberOfLines")) == 6 and int(piece.get("NumberOfPolys")) == n_tri
    assert int(piece.get("NumberOfPoints")) == 6 * 11 + 3 * n_tri
    pts = _array(piece, "Points").reshape(-1, 3)
    pid = _array(piece, "particle")
    time = _array(piece, "time")
    on_path = pid >= 0
    assert sorted(set(pid[on_path].astype(int))) == list(range(6))
    g = flow.geometry
    assert np.all(pts[on_path, 0] >= 0) and np.all(pts[on_path, 0] <= g.depth)
    assert np.all(np.abs(pts[on_path, 1]) <= 0.5 * g.width)
    assert np.all(pts[on_path, 2] >= 0) and np.all(pts[on_path, 2] <= g.height)
    assert np.all((time[on_path] >= 0) & (time[on_path] <= 0.1 + 1e-12))
    assert set(pid[~on_path].astype(int)) == {-1, -2, -3, -4}
    assert np.isfinite(_array(piece, "velocity")).all()


def test_legacy_vtk_holds_the_same_counts(recorded, tmp_path):
    """A .vtk path gets legacy POLYDATA with the same points, lines and triangles (read as text:
    meshio 5 reads no legacy POLYDATA)."""
    flow, runs, _ = recorded
    walls = flow.geometry.wall_surfaces()
    n_tri = sum(len(t) for _, t in walls)
    text = write_vtk(S.PathFrames(runs), tmp_path / "traj.vtk", surfaces=walls).read_text()
    head = {ln.split()[0]: int(ln.split()[1]) for ln in text.splitlines()
            if ln.split()[:1] in (["POINTS"], ["LINES"], ["POLYGONS"])}
    assert head == {"POINTS": 6 * 11 + 3 * n_tri, "LINES": 6, "POLYGONS": n_tri}


def test_wall_surfaces_close_the_section():
    """The housing outline is a closed loop but for the inlet (its ends are the inlet's edges);
    the circles are the flywheel's and the outlet tube's radii."""
    from fullmodels.machines.mill.geometry import MillGeometry

    g = MillGeometry()
    surf = dict(g.wall_surfaces(segments=24))
    xz = surf["housing"][:, :, [0, 2]]
    assert xz[0, 0].tolist() == [0.0, g.inlet_z[1]] and xz[-1, 1].tolist() == [0.0, g.inlet_z[0]]
    r = np.hypot(surf["flywheel"][:, :, 0] - g.rotor_centre[0],
                 surf["flywheel"][:, :, 2] - g.rotor_centre[1])
    assert np.allclose(r, g.rotor_radius) and len(surf["flywheel"]) == 48
    r = np.hypot(surf["outlet-tube"][:, :, 0] - g.outlet_centre[0],
                 surf["outlet-tube"][:, :, 2] - g.outlet_centre[1])
    assert np.allclose(r, g.outlet_radius)
