"""Structured hexahedral Q2/Q1 meshes.

:class:`BoxMesh` is a uniform box ``origin + [0, Lx] x [0, Ly] x [0, Lz]`` cut into
``cells = (nx, ny, nz)`` equal hexahedra. Velocity lives on the Q2 nodes (vertices, edge midpoints,
face centres, cell centres: a lattice of spacing h/2), pressure on the Q1 vertices. On a periodic
axis the last lattice plane is identified with the first, so the node count along that axis is
``2 n`` (Q2) and ``n`` (Q1) instead of ``2 n + 1`` and ``n + 1``.

Numbering: element ``e = ex + nx (ey + ny ez)``; Q2 node ``gx + Nx (gy + Ny gz)`` with
``g = 2 e_axis + a`` (mod N on periodic axes); Q1 vertex likewise with ``e_axis + a``. Local node
orders are those of :mod:`fullmodels.fem.q2` (x fastest).

Geometry is reached only through methods (``element_quadrature``, ``basis_at_quadrature``,
``locate``, ``basis_at``, ``node_coordinates``, ``elements_near``), so a mapped (curved) hexahedral
mesh can subclass :class:`BoxMesh` (keeping its topology) and override them; ``is_affine_uniform``
tells the assembly whether the Kronecker fast path is allowed.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from . import q2 as _q2

__all__ = ["BoxMesh"]


def _as_triple(name, value, kind):
    try:
        t = tuple(value)
    except TypeError:
        raise ValueError(f"{name} must be a sequence of 3 values, got {value!r}") from None
    if len(t) != 3:
        raise ValueError(f"{name} must have 3 entries (x, y, z), got {len(t)}: {value!r}")
    return tuple(kind(v) for v in t)


@dataclass(frozen=True)
class BoxMesh:
    """Uniform hexahedral Q2/Q1 mesh of a box.

    Parameters
    ----------
    lengths : (Lx, Ly, Lz), each > 0 (m).
    cells : (nx, ny, nz) integers >= 1 (>= 2 on a periodic axis).
    periodic : (px, py, pz) booleans. Non-periodic faces are walls (no-slip in the Stokes solver).
    origin : lower corner (m).
    """

    lengths: tuple
    cells: tuple
    periodic: tuple = (False, False, False)
    origin: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self):
        lengths = _as_triple("lengths", self.lengths, float)
        try:
            cells_in = _as_triple("cells", self.cells, lambda v: v)
            cells = tuple(int(c) for c in cells_in)
        except (TypeError, ValueError) as exc:
            if isinstance(exc, ValueError) and "cells" in str(exc):
                raise
            raise ValueError(f"cells must be 3 integers >= 1, got {self.cells!r}") from None
        if any(int(c) != c for c in cells_in):
            raise ValueError(f"cells must be integers, got {self.cells!r}")
        periodic = _as_triple("periodic", self.periodic, bool)
        origin = _as_triple("origin", self.origin, float)
        for ax, L in zip("xyz", lengths):
            if not (np.isfinite(L) and L > 0):
                raise ValueError(f"lengths[{ax}] = {L!r} is invalid; must be finite and > 0")
        for ax, c, p in zip("xyz", cells, periodic):
            lo = 2 if p else 1
            if c < lo:
                raise ValueError(f"cells[{ax}] = {c} is invalid; must be an integer >= {lo}"
                                 f"{' on a periodic axis' if p else ''}")
        if not all(np.isfinite(origin)):
            raise ValueError(f"origin must be finite, got {origin!r}")
        object.__setattr__(self, "lengths", lengths)
        object.__setattr__(self, "cells", cells)
        object.__setattr__(self, "periodic", periodic)
        object.__setattr__(self, "origin", origin)

    # ------------------------------------------------------------------ sizes
    @property
    def h(self):
        """Element edge lengths (hx, hy, hz)."""
        return tuple(L / n for L, n in zip(self.lengths, self.cells))

    @property
    def is_affine_uniform(self):
        """True: every element is the same axis-aligned box (enables the Kronecker assembly)."""
        return True

    @property
    def node_shape(self):
        """Q2 node lattice size per axis (2n, or 2n+1 on non-periodic axes)."""
        return tuple(2 * n if p else 2 * n + 1 for n, p in zip(self.cells, self.periodic))

    @property
    def vertex_shape(self):
        """Q1 vertex lattice size per axis (n, or n+1 on non-periodic axes)."""
        return tuple(n if p else n + 1 for n, p in zip(self.cells, self.periodic))

    @property
    def n_elements(self):
        nx, ny, nz = self.cells
        return nx * ny * nz

    @property
    def n_nodes(self):
        return int(np.prod(self.node_shape))

    @property
    def n_vertices(self):
        return int(np.prod(self.vertex_shape))

    @property
    def n_dofs(self):
        """Stokes unknowns before boundary elimination: 3 n_nodes + n_vertices."""
        return 3 * self.n_nodes + self.n_vertices

    @property
    def volume(self):
        return float(np.prod(self.lengths))

    # --------------------------------------------------------------- topology
    def _lattice_dofs(self, local, shape, stride):
        nx, ny, nz = self.cells
        ex, ey, ez = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
        ex, ey, ez = (a.transpose(2, 1, 0).reshape(-1) for a in (ex, ey, ez))   # e = ex + nx(ey + ny ez)
        g = []
        for d, e in enumerate((ex, ey, ez)):
            gd = stride * e[:, None] + local[None, :, d]
            if self.periodic[d]:
                gd = gd % shape[d]
            g.append(gd)
        return g[0] + shape[0] * (g[1] + shape[1] * g[2])

    @cached_property
    def velocity_dofs(self):
        """``(n_elements, 27)`` Q2 node index of each local node."""
        return self._lattice_dofs(_q2.Q2_LOCAL, self.node_shape, 2)

    @cached_property
    def pressure_dofs(self):
        """``(n_elements, 8)`` Q1 vertex index of each local vertex."""
        return self._lattice_dofs(_q2.Q1_LOCAL, self.vertex_shape, 1)

    def _lattice_index(self, shape):
        idx = np.indices(shape[::-1]).reshape(3, -1)[::-1]   # rows: gx, gy, gz with gx fastest
        return idx

    def node_coordinates(self):
        """``(n_nodes, 3)`` coordinates of the Q2 nodes (periodic images folded into the box)."""
        g = self._lattice_index(self.node_shape)
        return np.stack([self.origin[d] + 0.5 * self.h[d] * g[d] for d in range(3)], axis=1)

    def vertex_coordinates(self):
        """``(n_vertices, 3)`` coordinates of the Q1 vertices."""
        g = self._lattice_index(self.vertex_shape)
        return np.stack([self.origin[d] + self.h[d] * g[d] for d in range(3)], axis=1)

    def wall_nodes(self):
        """Boolean ``(n_nodes,)``: Q2 nodes on a non-periodic (wall) face."""
        g = self._lattice_index(self.node_shape)
        mask = np.zeros(self.n_nodes, dtype=bool)
        for d in range(3):
            if not self.periodic[d]:
                mask |= (g[d] == 0) | (g[d] == self.node_shape[d] - 1)
        return mask

    def free_nodes_1d(self):
        """Per axis, the Q2 lattice indices that are not on a wall (used by the tensor assembly)."""
        out = []
        for d in range(3):
            N = self.node_shape[d]
            out.append(np.arange(N) if self.periodic[d] else np.arange(1, N - 1))
        return out

    def free_nodes(self):
        """Sorted indices of the Q2 nodes not on a wall (the velocity unknowns)."""
        fx, fy, fz = self.free_nodes_1d()
        Nx, Ny, _ = self.node_shape
        return (fx[None, None, :] + Nx * (fy[None, :, None] + Ny * fz[:, None, None])).ravel()

    # --------------------------------------------------------------- geometry
    def element_index(self, ijk):
        """Element number from integer cell coordinates ``(..., 3)``."""
        ijk = np.asarray(ijk)
        nx, ny, _ = self.cells
        return ijk[..., 0] + nx * (ijk[..., 1] + ny * ijk[..., 2])

    def element_ijk(self, elements):
        """Integer cell coordinates ``(ne, 3)`` of elements."""
        e = np.asarray(elements)
        nx, ny, _ = self.cells
        return np.stack([e % nx, (e // nx) % ny, e // (nx * ny)], axis=-1)

    def element_lower_corner(self, elements):
        """``(ne, 3)`` lower corners of elements."""
        return np.asarray(self.origin) + self.element_ijk(elements) * np.asarray(self.h)

    def _check_elements(self, elements):
        e = np.asarray(elements, dtype=np.int64).reshape(-1)
        if e.size and (e.min() < 0 or e.max() >= self.n_elements):
            bad = e[(e < 0) | (e >= self.n_elements)][0]
            raise ValueError(f"element index {bad} out of range [0, {self.n_elements - 1}]")
        return e

    def element_quadrature(self, elements=None, order=3):
        """Quadrature points ``(ne, nq, 3)`` and weights ``(ne, nq)`` (tensor Gauss, ``order`` per axis).

        With the default order 3 (nq = 27) Q2 x Q2 products are integrated exactly.
        """
        e = np.arange(self.n_elements) if elements is None else self._check_elements(elements)
        xi, w = _q2.gauss_3d(order)
        h = np.asarray(self.h)
        pts = self.element_lower_corner(e)[:, None, :] + xi[None, :, :] * h
        wts = np.broadcast_to(w * np.prod(h), (e.size, w.size)).copy()
        return pts, wts

    def basis_at_quadrature(self, elements=None, order=3):
        """Q2 values ``phi (nq, 27)`` and physical gradients ``dphi (ne, nq, 27, 3)``.

        On the uniform box ``dphi`` is the same for every element and returned as a read-only
        broadcast view (no memory per element).
        """
        ne = self.n_elements if elements is None else self._check_elements(elements).size
        xi, _ = _q2.gauss_3d(order)
        phi, dref = _q2.q2_3d(xi)
        dphi = dref / np.asarray(self.h)
        return phi, np.broadcast_to(dphi, (ne,) + dphi.shape)

    def pressure_basis_at_quadrature(self, elements=None, order=3):
        """Q1 values ``psi (nq, 8)`` and physical gradients ``dpsi (ne, nq, 8, 3)`` (broadcast view)."""
        ne = self.n_elements if elements is None else self._check_elements(elements).size
        xi, _ = _q2.gauss_3d(order)
        psi, dref = _q2.q1_3d(xi)
        dpsi = dref / np.asarray(self.h)
        return psi, np.broadcast_to(dpsi, (ne,) + dpsi.shape)

    def wrap(self, points):
        """Fold points into the box along periodic axes (others unchanged)."""
        x = np.array(points, dtype=float, copy=True)
        for d in range(3):
            if self.periodic[d]:
                x[..., d] = self.origin[d] + np.mod(x[..., d] - self.origin[d], self.lengths[d])
        return x

    def contains(self, points, tol=1e-12):
        """Boolean: point inside the (closed) box along every non-periodic axis."""
        x = np.asarray(points, dtype=float)
        ok = np.all(np.isfinite(x), axis=-1)
        for d in range(3):
            if not self.periodic[d]:
                lo, hi = self.origin[d], self.origin[d] + self.lengths[d]
                t = tol * self.lengths[d]
                ok &= (x[..., d] >= lo - t) & (x[..., d] <= hi + t)
        return ok

    def locate(self, points):
        """Element and reference coordinates of points: ``elements (N,)``, ``xi (N, 3)`` in [0,1]^3.

        Periodic axes wrap; a point outside the box along a wall axis raises ``ValueError``.
        """
        x = np.asarray(points, dtype=float).reshape(-1, 3)
        inside = self.contains(x)
        if not np.all(inside):
            bad = x[~inside][0]
            box = [(self.origin[d], self.origin[d] + self.lengths[d]) for d in range(3)]
            raise ValueError(f"point {bad.tolist()} lies outside the mesh box {box} "
                             f"(periodic axes {self.periodic} wrap)")
        return self.locate_reference(x)

    def locate_reference(self, points):
        """Element and local coordinates of points given in *reference* (box) coordinates.

        Pure lattice arithmetic (periodic wrap, clipping to the box); a mapped subclass keeps this
        meaning while overriding :meth:`locate` for physical points.
        """
        x = BoxMesh.wrap(self, np.asarray(points, dtype=float).reshape(-1, 3))
        h = np.asarray(self.h)
        s = (x - np.asarray(self.origin)) / h
        ijk = np.floor(s).astype(np.int64)
        ijk = np.clip(ijk, 0, np.asarray(self.cells) - 1)
        xi = np.clip(s - ijk, 0.0, 1.0)
        return self.element_index(ijk), xi

    def basis_at(self, elements, xi):
        """Q2 values ``(N, 27)`` and physical gradients ``(N, 27, 3)`` at reference points of elements."""
        phi, dref = _q2.q2_3d(xi)
        return phi, dref / np.asarray(self.h)

    def pressure_basis_at(self, elements, xi):
        """Q1 values ``(N, 8)`` and physical gradients ``(N, 8, 3)`` at reference points of elements."""
        psi, dref = _q2.q1_3d(xi)
        return psi, dref / np.asarray(self.h)

    def elements_near(self, point, radius):
        """Elements whose closure meets the ball ``|x - point| <= radius``, with periodic shifts.

        Returns ``elements (ne,)`` and ``shifts (ne, 3)``: for element ``elements[k]`` the ball is
        centred at ``point + shifts[k]`` (the periodic image nearest that element's copy). On a
        periodic axis a ball wider than the box returns an element once per image it meets, so
        summing a forcing over the list sums over the images. Along wall axes the ball is clipped.
        """
        p = np.asarray(point, dtype=float).reshape(3)
        r = float(radius)
        if not (np.isfinite(r) and r >= 0):
            raise ValueError(f"radius = {radius!r} is invalid; must be finite and >= 0")
        if not np.all(np.isfinite(p)):
            raise ValueError(f"point = {point!r} must be finite")
        axes_cells, axes_shift = [], []
        for d in range(3):
            h, n, o, L = self.h[d], self.cells[d], self.origin[d], self.lengths[d]
            k0 = int(np.ceil((p[d] - r - o) / h)) - 1
            k1 = int(np.floor((p[d] + r - o) / h))
            k = np.arange(k0, k1 + 1)
            if self.periodic[d]:
                m = np.floor_divide(k, n)
                cells, shift = k - m * n, -m * L
            else:
                k = k[(k >= 0) & (k < n)]
                cells, shift = k, np.zeros(k.size)
            axes_cells.append(cells)
            axes_shift.append(shift)
        if any(c.size == 0 for c in axes_cells):
            return np.zeros(0, dtype=np.int64), np.zeros((0, 3))
        I = np.stack(np.meshgrid(*axes_cells, indexing="ij"), -1).reshape(-1, 3)
        S = np.stack(np.meshgrid(*axes_shift, indexing="ij"), -1).reshape(-1, 3)
        lo = np.asarray(self.origin) + I * np.asarray(self.h)
        hi = lo + np.asarray(self.h)
        c = p[None, :] + S
        dist2 = np.sum((np.maximum(lo - c, 0.0) + np.maximum(c - hi, 0.0)) ** 2, axis=1)
        keep = dist2 <= r * r * (1 + 1e-12) + 1e-300
        return self.element_index(I[keep]).astype(np.int64), S[keep]
