"""Writers for tracking results: trajectories (CSV, NPZ, VTK polydata: legacy or XML .vtp),
summaries (JSON), plot."""
from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np

__all__ = ["write_csv", "write_npz", "write_vtk", "write_summary", "plot_trajectories",
           "write_all"]


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _umask()


def _atomic_write(path, writer, mode="w"):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".tmp")
    os.fchmod(fd, 0o666 & ~_UMASK)  # mkstemp makes 0600; a written file gets the usual mode
    os.close(fd)
    try:
        with open(tmp, mode) as f:
            writer(f)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def write_csv(res, path):
    """Long format: particle, t, x, y, z, vx, vy, vz (and wx, wy, wz with recorded spins); rows
    after a particle's exit are omitted."""
    nrec, n, _ = res.positions.shape
    pid = np.repeat(np.arange(n)[None, :], nrec, 0).ravel()
    t = np.repeat(res.times[:, None], n, 1).ravel()
    X = res.positions.reshape(-1, 3)
    V = res.velocities.reshape(-1, 3)
    ok = np.all(np.isfinite(X), axis=1)
    order = np.lexsort((t[ok], pid[ok]))
    cols = [pid[ok], t[ok], X[ok], V[ok]]
    header = "particle,t,x,y,z,vx,vy,vz"
    if res.spins is not None:
        cols.append(res.spins.reshape(-1, 3)[ok])
        header += ",wx,wy,wz"
    data = np.column_stack(cols)[order]

    def w(f):
        f.write(header + "\n")
        np.savetxt(f, data, delimiter=",", fmt=["%d"] + ["%.9g"] * (data.shape[1] - 1))
    return _atomic_write(path, w)


def write_npz(res, path):
    """All arrays of the result (loadable with ``allow_pickle=False``)."""
    arrays = dict(times=res.times, positions=res.positions, velocities=res.velocities,
                  diameters=res.diameters, exit_index=res.exit_index, exit_time=res.exit_time,
                  impacts=res.impacts, n_impacts=res.n_impacts, peak_force=res.peak_force,
                  re_max=res.re_max, final_x=res.final.x, final_v=res.final.v,
                  final_omega=res.final.omega,
                  surface_names=np.array(res.surface_names or [""], dtype="U64"),
                  wall_tallies=(np.zeros((0, 0)) if res.wall_tallies is None
                                else res.wall_tallies))
    if res.spins is not None:
        arrays["spins"] = res.spins
    return _atomic_write(path, lambda f: np.savez(f, **arrays), mode="wb")


def _polydata(res, surfaces):
    """Points, point data and cells of the trajectories and walls: ``(P, V, time, particle,
    lines, polys)``, shared by the legacy and the XML writer."""
    nrec, n, _ = res.positions.shape
    pts, tt, pp, vv, lines = [], [], [], [], []
    start = 0
    for i in range(n):
        ok = np.all(np.isfinite(res.positions[:, i]), axis=1)
        k = int(ok.sum())
        if k == 0:
            continue
        pts.append(res.positions[ok, i])
        vv.append(res.velocities[ok, i])
        tt.append(res.times[ok])
        pp.append(np.full(k, i))
        lines.append(np.arange(start, start + k))
        start += k
    tris = []
    for k, (_, T) in enumerate(surfaces):
        T = np.asarray(T, float).reshape(-1, 3)
        pts.append(T)
        vv.append(np.zeros_like(T))
        tt.append(np.full(len(T), -1.0))
        pp.append(np.full(len(T), -1 - k))
        tris.append(np.arange(start, start + len(T)).reshape(-1, 3))
        start += len(T)
    P = np.concatenate(pts) if pts else np.zeros((0, 3))
    V = np.concatenate(vv) if vv else np.zeros((0, 3))
    time = np.concatenate(tt) if tt else np.zeros(0)
    particle = np.concatenate(pp).astype(np.int64) if pp else np.zeros(0, np.int64)
    polys = np.concatenate(tris) if tris else np.zeros((0, 3), int)
    return P, V, time, particle, lines, polys


def write_vtk(res, path, surfaces=()):
    """One polyline per particle over its recorded (finite) positions, with point data ``time``,
    ``particle`` and ``velocity``; ``surfaces``: walls to draw beside them, ``(name, triangles
    (nt, 3, 3))`` each, as triangles whose points have ``particle`` = -1 - the surface's index
    (time -1, velocity 0). A path ending in ``.vtp`` gets VTK's XML PolyData (ASCII), any other
    legacy VTK POLYDATA; ParaView opens both (meshio reads neither: it has no POLYDATA reader)."""
    P, V, time, particle, lines, polys = _polydata(res, surfaces)
    if Path(path).suffix.lower() == ".vtp":
        return _atomic_write(path, lambda f: _write_vtp(f, P, V, time, particle, lines, polys))

    def w(f):
        f.write("# vtk DataFile Version 3.0\npartrom trajectories\nASCII\nDATASET POLYDATA\n")
        f.write(f"POINTS {len(P)} double\n")
        np.savetxt(f, P, fmt="%.9g")
        size = sum(len(ln) + 1 for ln in lines)
        f.write(f"LINES {len(lines)} {size}\n")
        for ln in lines:
            f.write(f"{len(ln)} " + " ".join(map(str, ln)) + "\n")
        if len(polys):
            f.write(f"POLYGONS {len(polys)} {4 * len(polys)}\n")
            np.savetxt(f, np.column_stack([np.full(len(polys), 3), polys]), fmt="%d")
        f.write(f"POINT_DATA {len(P)}\nSCALARS time double 1\nLOOKUP_TABLE default\n")
        np.savetxt(f, time, fmt="%.9g")
        f.write("SCALARS particle int 1\nLOOKUP_TABLE default\n")
        np.savetxt(f, particle, fmt="%d")
        f.write("VECTORS velocity double\n")
        np.savetxt(f, V, fmt="%.9g")
    return _atomic_write(path, w)


def _write_vtp(f, P, V, time, particle, lines, polys):
    """VTK XML PolyData, ASCII (Kitware, "VTK File Formats", XML PolyData: Points, PointData,
    Lines and Polys each as connectivity + offsets). Written here because meshio has no PolyData
    writer for polylines and the vtk wheel is far too big a dependency for one file format."""
    def array(name, values, typ, comps=1, fmt="%.9g"):
        f.write(f'<DataArray type="{typ}" Name="{name}" NumberOfComponents="{comps}" '
                'format="ascii">\n')
        np.savetxt(f, np.asarray(values).reshape(-1, comps) if comps > 1
                   else np.asarray(values).reshape(-1), fmt=fmt)
        f.write("</DataArray>\n")

    def cells(tag, conn, offsets):
        f.write(f"<{tag}>\n")
        array("connectivity", conn, "Int64", fmt="%d")
        array("offsets", offsets, "Int64", fmt="%d")
        f.write(f"</{tag}>\n")

    f.write('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1" '
            'byte_order="LittleEndian">\n<PolyData>\n')
    f.write(f'<Piece NumberOfPoints="{len(P)}" NumberOfVerts="0" NumberOfLines="{len(lines)}" '
            f'NumberOfStrips="0" NumberOfPolys="{len(polys)}">\n')
    f.write('<PointData Scalars="time" Vectors="velocity">\n')
    array("time", time, "Float64")
    array("particle", particle, "Int64", fmt="%d")
    array("velocity", V, "Float64", comps=3)
    f.write("</PointData>\n<Points>\n")
    array("Points", P, "Float64", comps=3)
    f.write("</Points>\n")
    line_conn = np.concatenate(lines) if lines else np.zeros(0, int)
    cells("Lines", line_conn, np.cumsum([len(ln) for ln in lines], dtype=np.int64))
    cells("Polys", polys.reshape(-1), 3 * np.arange(1, len(polys) + 1))
    f.write("</Piece>\n</PolyData>\n</VTKFile>\n")


def write_summary(res, path, extra=None):
    """JSON with the ensemble statistics and one record per particle."""
    doc = {"ensemble": res.ensemble(), "particles": res.particle_summary(), "info": res.info}
    if extra:
        doc.update(extra)
    return _atomic_write(path, lambda f: json.dump(doc, f, indent=1, default=float))


def plot_trajectories(res, path, axes=(0, 2), max_particles=200):
    """Projected trajectories (default x–z) to a PNG (matplotlib, Agg backend)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = "xyz"
    fig, ax = plt.subplots(figsize=(6, 5), dpi=100)
    n = res.positions.shape[1]
    for i in range(0, n, max(1, n // max_particles)):
        ax.plot(res.positions[:, i, axes[0]], res.positions[:, i, axes[1]], lw=0.8)
    ax.set_xlabel(f"{names[axes[0]]} [m]")
    ax.set_ylabel(f"{names[axes[1]]} [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"{n} particles, t = {res.t_end:g} s")
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return Path(path)


def write_all(res, outdir, extra=None):
    outdir = Path(outdir)
    return {"csv": str(write_csv(res, outdir / "trajectories.csv")),
            "npz": str(write_npz(res, outdir / "trajectories.npz")),
            "vtk": str(write_vtk(res, outdir / "trajectories.vtk")),
            "summary": str(write_summary(res, outdir / "summary.json", extra))}
