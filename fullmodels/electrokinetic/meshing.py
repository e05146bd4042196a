"""Curved second-order triangle meshes of a :class:`~.geometry.Domain` with tagged boundaries.

Meshing uses gmsh's Python API (Geuzaine & Remacle 2009): it meshes arcs and ellipse arcs exactly,
places the midside nodes of second-order triangles on the curves, and grades the size near the
particle with a distance/threshold field. gmsh is an optional extra (``pip install partrom[mesh]``;
its wheel needs the system's libGLU): the meshes the tests need are shipped as ``.npz`` files in
``fullmodels/electrokinetic/meshes/`` and :func:`load_or_build` reads them without gmsh.

The result is a :class:`TaggedMesh`: a scikit-fem ``MeshTri2`` (isoparametric P2 geometry) plus the
boundary facets of each tag and the :class:`~.geometry.Domain` it came from (for exact normals).
gmsh works in micrometres (its geometric tolerances are absolute); coordinates are scaled back to
metres.
"""
from __future__ import annotations

import hashlib
import json
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .geometry import Arc, EllipseArc, FourierArc, Line

SPLINE_POINTS = 16                       # interior points of a gmsh spline per Fourier piece

GMSH_UNIT = 1e-6                         # gmsh coordinates in micrometres
SHIPPED = Path(__file__).with_name("meshes")
MESH_FORMAT = 1


@dataclass(frozen=True)
class TaggedMesh:
    """A scikit-fem quadratic triangle mesh with named boundary facet sets."""

    mesh: object                         # skfem.MeshTri2
    boundaries: dict                     # tag -> facet indices (int array)
    domain: object

    def facets(self, *tags):
        return np.unique(np.concatenate([self.boundaries[t] for t in tags if t in self.boundaries]))

    @property
    def n_elements(self):
        return self.mesh.t.shape[1]


def gmsh_available():
    """True when gmsh imports (its wheel loads libGLU at import: OSError when that is missing)."""
    try:
        import gmsh  # noqa: F401
    except (ImportError, OSError):
        return False
    return True


def mesh_key(domain, h, h_particle, grading):
    """Content hash of everything that determines a mesh (file name of the cache)."""
    blob = json.dumps({"domain": repr(domain), "h": h, "hp": h_particle, "g": grading,
                       "format": MESH_FORMAT}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def build(domain, h, h_particle=None, grading=4.0):
    """Mesh ``domain`` with gmsh: element size ``h`` away from the particle, ``h_particle`` on it,
    growing linearly to ``h`` over ``grading`` particle sizes. Returns the raw arrays
    ``(points (N, 2), triangles (ne, 6), edges {tag: (nf, 2) vertex pairs})``."""
    try:
        import gmsh
    except (ImportError, OSError) as exc:       # optional extra; OSError: its libGLU is missing
        raise ImportError("meshing a new geometry needs gmsh (pip install gmsh; its wheel "
                          f"needs libGLU, e.g. apt-get install libglu1-mesa): {exc}") from exc
    s = 1.0 / GMSH_UNIT
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.NumThreads", 1)
        gmsh.model.add("ek")
        geo = gmsh.model.geo
        cache = {}

        def pt(p):
            key = (round(p[0] * s, 9), round(p[1] * s, 9))
            if key not in cache:
                cache[key] = geo.addPoint(key[0], key[1], 0.0, h * s)
            return cache[key]

        tagged = {}

        def curve(seg):
            if isinstance(seg, Line):
                c = geo.addLine(pt(seg.start), pt(seg.end))
            elif isinstance(seg, Arc):
                c = geo.addCircleArc(pt(seg.start), pt(seg.centre), pt(seg.end))
            elif isinstance(seg, EllipseArc):
                p0, p1 = seg.point(seg.t0), seg.point(seg.t1)
                major = seg.point(0.0)
                c = geo.addEllipseArc(pt(p0), pt(seg.centre), pt(major), pt(p1))
            elif isinstance(seg, FourierArc):
                # gmsh's interpolating spline through samples of the curve (the slip uses the
                # exact normal of the Fourier curve; the spline is within ~1e-5 radii of it)
                xs = seg.points(np.linspace(seg.t0, seg.t1, SPLINE_POINTS + 2))
                c = geo.addSpline([pt(tuple(x)) for x in xs])
            else:
                raise TypeError(f"unknown segment {seg!r}")
            tagged.setdefault(seg.tag, []).append(c)
            return c

        loops = [geo.addCurveLoop([curve(sg) for sg in domain.outer])]
        for hole in domain.holes:
            loops.append(geo.addCurveLoop([curve(sg) for sg in hole]))
        surf = geo.addPlaneSurface(loops)
        geo.synchronize()
        for tag, curves in tagged.items():
            gmsh.model.addPhysicalGroup(1, curves, name=tag)
        gmsh.model.addPhysicalGroup(2, [surf], name="fluid")
        if h_particle is not None and "particle" in tagged:
            f = gmsh.model.mesh.field
            dist = f.add("Distance")
            f.setNumbers(dist, "CurvesList", tagged["particle"])
            f.setNumber(dist, "Sampling", 200)
            thr = f.add("Threshold")
            f.setNumber(thr, "InField", dist)
            f.setNumber(thr, "SizeMin", h_particle * s)
            f.setNumber(thr, "SizeMax", h * s)
            f.setNumber(thr, "DistMin", 0.0)
            f.setNumber(thr, "DistMax", grading * domain.particle_size * s)
            f.setAsBackgroundMesh(thr)
            gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
            gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.Algorithm", 6)
        gmsh.model.mesh.generate(2)
        gmsh.model.mesh.setOrder(2)
        node_tags, coords, _ = gmsh.model.mesh.getNodes()
        index = np.full(int(node_tags.max()) + 1, -1, dtype=np.int64)
        index[node_tags.astype(np.int64)] = np.arange(len(node_tags))
        points = coords.reshape(-1, 3)[:, :2] / s
        etypes, _, enodes = gmsh.model.mesh.getElements(2, surf)
        tri = [index[n.astype(np.int64)].reshape(-1, 6) for t, n in zip(etypes, enodes) if t == 9]
        if not tri:
            raise RuntimeError("gmsh produced no second-order triangles")
        triangles = tri[0]
        edges = {}
        for tag, curves in tagged.items():
            pairs = []
            for c in curves:
                ct, _, cn = gmsh.model.mesh.getElements(1, c)
                for t, n in zip(ct, cn):
                    if t == 8:                                      # 3-node line
                        pairs.append(index[n.astype(np.int64)].reshape(-1, 3)[:, :2])
            edges[tag] = np.concatenate(pairs)
    finally:
        gmsh.finalize()
    # gmsh orients triangles counter-clockwise already; keep them so (positive Jacobians)
    return points, triangles, edges


def to_skfem(points, triangles, edges, domain):
    """Wrap raw arrays into a :class:`TaggedMesh` (scikit-fem reorders the P2 nodes itself)."""
    from skfem import MeshTri2

    mesh = MeshTri2(np.ascontiguousarray(points.T), np.ascontiguousarray(triangles.T))
    # MeshTri2 renumbers the vertex nodes to 0..nv-1 in sorted order of the original indices
    uniq = np.unique(triangles[:, :3])
    lookup = {tuple(sorted(f)): k for k, f in enumerate(mesh.facets.T)}
    boundaries = {}
    for tag, pairs in edges.items():
        new = np.searchsorted(uniq, pairs)
        boundaries[tag] = np.array([lookup[tuple(sorted(p))] for p in new], dtype=np.int64)
    return TaggedMesh(mesh=mesh, boundaries=boundaries, domain=domain)


def save(path, points, triangles, edges, domain):
    """Atomic .npz of the raw mesh arrays (loadable without gmsh, allow_pickle=False)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    arrays = {"points": points, "triangles": triangles, "format": np.array(MESH_FORMAT)}
    arrays.update({f"edges__{t}": e for t, e in edges.items()})
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".npz")
    os.close(fd)
    np.savez_compressed(tmp, **arrays)
    os.chmod(tmp, 0o644)                 # mkstemp makes it private; shipped meshes are data
    os.replace(tmp, path)


def load_raw(path):
    with np.load(path, allow_pickle=False) as z:
        if int(z["format"]) != MESH_FORMAT:
            raise ValueError(f"{path}: mesh format {int(z['format'])}, expected {MESH_FORMAT}")
        edges = {k[len("edges__"):]: z[k] for k in z.files if k.startswith("edges__")}
        return z["points"], z["triangles"], edges


def load_or_build(domain, h, h_particle=None, grading=4.0, cache_dir=None):
    """The shipped or cached mesh of these parameters, else a new gmsh mesh (cached if
    ``cache_dir`` or the environment variable ``PARTROM_MESH_CACHE`` names a folder; the shipped
    meshes were written with ``PARTROM_MESH_CACHE=fullmodels/electrokinetic/meshes``)."""
    key = mesh_key(domain, h, h_particle, grading)
    cache_dir = cache_dir or os.environ.get("PARTROM_MESH_CACHE") or None
    for folder in [SHIPPED] + ([Path(cache_dir)] if cache_dir else []):
        path = folder / f"{key}.npz"
        if path.exists():
            return to_skfem(*load_raw(path), domain)
    raw = build(domain, h, h_particle, grading)
    if cache_dir:
        save(Path(cache_dir) / f"{key}.npz", *raw, domain)
    return to_skfem(*raw, domain)
