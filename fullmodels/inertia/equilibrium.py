"""Equilibrium positions of the slit lift profile and their small-particle limit.

The FCM lift of a sphere of finite radius contains, besides the O(a⁴) term of Ho & Leal (1974),
finite-size terms of relative order a/ℓ (measured in docs/inertia.md), so the published
small-sphere equilibrium is approached by computing the equilibrium at several radii and
extrapolating it to a → 0 (:func:`extrapolate_to_point_particle`).

:func:`find_equilibrium` samples the lift only at Q2 node planes of the mesh, y = s (the particle
centre on a mirror plane of the discrete operator), starting at the node plane nearest
``start`` and stepping one plane at a time toward the sign change; the root is the zero of the
quadratic through the bracketing pair and the next plane on the root's nearer side. The
procedure does not use any reference value.
"""
from __future__ import annotations

import numpy as np

__all__ = ["find_equilibrium", "root_on_node_planes", "extrapolate_to_point_particle"]


def root_on_node_planes(c4, spacing, offset, s_max, start, max_steps=12, keep_out=0.0):
    """Sign change of a lift profile ``c4(s)`` sampled at the node planes s = k·spacing − offset,
    0 < s < s_max, starting at the plane nearest ``start`` (procedure: module docstring); the
    third plane of the quadratic stays below ``s_max − keep_out`` where possible.
    Returns (root, samples {s: c4}, kind) with kind "stable" (c4 > 0 inside, < 0 outside) or
    "unstable"."""
    samples = {}

    def at(k):
        s = k * spacing - offset
        if s not in samples:
            samples[s] = float(c4(s))
        return samples[s]

    k = int(round((offset + start) / spacing))
    step = 1 if at(k) > 0 else -1
    for _ in range(max_steps):
        k_next = k + step
        if not (0.0 < k_next * spacing - offset < s_max):
            raise RuntimeError(f"no sign change of the lift between s = {start} and the "
                               f"{'wall' if step > 0 else 'centreline'} (samples {sorted(samples)})")
        if (at(k_next) > 0) != (at(k) > 0):
            break
        k = k_next
    else:
        raise RuntimeError(f"no sign change within {max_steps} node planes of s = {start}")
    lo, hi = sorted((k, k_next))
    s_lo, s_hi = lo * spacing - offset, hi * spacing - offset
    c_lo, c_hi = at(lo), at(hi)
    r = s_lo + (s_hi - s_lo) * c_lo / (c_lo - c_hi)          # linear estimate picks the third plane
    third = lo - 1 if (r - s_lo) < (s_hi - r) else hi + 1
    if not (0.0 < third * spacing - offset < s_max - keep_out):
        third = hi + 1 if third == lo - 1 else lo - 1
    ks = sorted((lo, hi, third))
    ss = np.array([kk * spacing - offset for kk in ks])
    cs = np.array([at(kk) for kk in ks])
    roots = np.roots(np.polyfit(ss, cs, 2))
    roots = [float(x.real) for x in roots if abs(x.imag) < 1e-12 and s_lo <= x.real <= s_hi]
    kind = "stable" if c_lo > 0 else "unstable"
    return (roots[0] if len(roots) == 1 else r), dict(sorted(samples.items())), kind


def find_equilibrium(model, start=0.5, max_steps=12, min_gap=0.5):
    """Stable equilibrium 0 < s_eq < 1 − a (lift positive inside, negative outside) of a
    :class:`fullmodels.inertia.slit.SlitLift`. The third plane of the quadratic keeps a gap of at
    least ``min_gap`` radii between the sphere and the wall (nearer, the FCM envelopes are cut by
    the wall) and otherwise lies on the other side. Returns (s_eq, samples {s: result dict})."""
    ny = model.mesh.cells[1]
    results = {}

    def c4(s):
        results[s] = model.lift(s)
        return results[s]["c4"]

    s_eq, _, kind = root_on_node_planes(c4, 1.0 / ny, 1.0, 1.0 - model.radius, start, max_steps,
                                        min_gap * model.radius)
    if kind != "stable":
        raise RuntimeError(f"the sign change at s = {s_eq:.4g} is not a stable equilibrium")
    return s_eq, dict(sorted(results.items()))


def extrapolate_to_point_particle(radii, values):
    """Least-squares line through (a, value) evaluated at a = 0, and the quadratic fit's value
    when three or more radii are given (their difference: the extrapolation's uncertainty)."""
    a = np.asarray(radii, dtype=float)
    v = np.asarray(values, dtype=float)
    lin = float(np.polyval(np.polyfit(a, v, 1), 0.0))
    quad = float(np.polyval(np.polyfit(a, v, 2), 0.0)) if a.size >= 3 else None
    return lin, quad
