"""The grid index of a mesh wall (:mod:`fullmodels.dem.mesh_index`) filled by a counting sort:
two passes over the triangles' cell ranges, no sort (numpy's argsort of the (cell, triangle)
pairs took ~0.4 s for 1.4e6 pairs, longer than a short run's stepping)."""
import numpy as np

from .common import jit


@jit
def cell_ranges(tmin, tmax, lo, h, dims):
    """First and last cell per axis (nt, 3) of each triangle's bounding box grown by h, clipped to
    the grid, and the total number of (cell, triangle) entries."""
    nt = tmin.shape[0]
    first = np.empty((nt, 3), np.int64)
    last = np.empty((nt, 3), np.int64)
    total = 0
    for t in range(nt):
        cnt = 1
        for a in range(3):
            f = int(np.floor((tmin[t, a] - h - lo[a]) / h))
            e = int(np.floor((tmax[t, a] + h - lo[a]) / h))
            f = min(max(f, 0), dims[a] - 1)
            e = min(max(e, 0), dims[a] - 1)
            first[t, a] = f
            last[t, a] = e
            cnt *= e - f + 1
        total += cnt
    return first, last, total


@jit
def fill_cells(first, last, dims, total):
    """Cell starts (ncell + 1,) and items (total,) of the grid: cell c lists, in ascending order,
    the triangles whose range covers it."""
    ncell = dims[0] * dims[1] * dims[2]
    start = np.zeros(ncell + 1, np.int64)
    nt = first.shape[0]
    for t in range(nt):
        for ix in range(first[t, 0], last[t, 0] + 1):
            for iy in range(first[t, 1], last[t, 1] + 1):
                base = (ix * dims[1] + iy) * dims[2]
                for iz in range(first[t, 2], last[t, 2] + 1):
                    start[base + iz + 1] += 1
    for c in range(ncell):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    items = np.empty(total, np.int64)
    for t in range(nt):
        for ix in range(first[t, 0], last[t, 0] + 1):
            for iy in range(first[t, 1], last[t, 1] + 1):
                base = (ix * dims[1] + iy) * dims[2]
                for iz in range(first[t, 2], last[t, 2] + 1):
                    c = base + iz
                    items[fill[c]] = t
                    fill[c] += 1
    return start, items
