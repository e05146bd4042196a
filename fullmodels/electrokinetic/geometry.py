"""Geometry as data: boundary segments with tags, the sorting device and the verification domains.

A domain is an outer loop of segments (counter-clockwise, fluid on the left) plus optional holes
(each a closed loop, clockwise, fluid on the left again), every segment carrying a boundary tag
("wall", "inlet", "particle", ...). Segments know their outward unit normal (pointing out of the
fluid), which the Smoluchowski slip needs exactly on curved walls.

The sorting device (Zhou, Yeh, Li, Mauroy & Joo 2016, fig. 1) is inferred in docs/electrokinetic.md:
both quarter-circles sit on the lower wall and form one hump (rising arc of radius r1, falling arc
of radius r2, centred on the same vertical line), followed by an expansion split by a divider into
two outlets of equal width. All lengths are in metres.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Line:
    """Straight segment from ``start`` to ``end``."""

    start: tuple
    end: tuple
    tag: str

    def normal(self, points):
        """Unit normal to the right of the direction of travel (out of the fluid for a
        counter-clockwise outer loop or a clockwise hole)."""
        d = np.subtract(self.end, self.start)
        n = np.array([d[1], -d[0]]) / np.hypot(*d)
        return np.broadcast_to(n, (len(points), 2)).copy()

    def distance(self, points):
        p = np.asarray(points, float)
        a = np.asarray(self.start, float)
        d = np.subtract(self.end, self.start)
        s = np.clip(((p - a) @ d) / (d @ d), 0.0, 1.0)
        return np.hypot(*(p - a - s[:, None] * d).T)


@dataclass(frozen=True)
class Arc:
    """Circular arc (opening < pi) from ``start`` to ``end`` about ``centre``; ``convex`` says the
    disc bulges into the fluid (the fluid lies outside the circle)."""

    start: tuple
    centre: tuple
    end: tuple
    tag: str
    convex: bool = True

    @property
    def radius(self):
        return float(np.hypot(*np.subtract(self.start, self.centre)))

    def normal(self, points):
        d = np.asarray(points, float) - np.asarray(self.centre, float)
        n = d / np.hypot(*d.T)[:, None]
        return -n if self.convex else n

    def distance(self, points):
        d = np.asarray(points, float) - np.asarray(self.centre, float)
        ang = np.arctan2(d[:, 1], d[:, 0])
        a0 = math.atan2(self.start[1] - self.centre[1], self.start[0] - self.centre[0])
        a1 = math.atan2(self.end[1] - self.centre[1], self.end[0] - self.centre[0])
        span = (a1 - a0 + math.pi) % (2 * math.pi) - math.pi           # signed opening < pi
        rel = (ang - a0 + math.pi) % (2 * math.pi) - math.pi
        inside = (rel * span >= 0) & (np.abs(rel) <= abs(span))
        radial = np.abs(np.hypot(*d.T) - self.radius)
        ends = np.minimum(np.hypot(*(np.asarray(points) - self.start).T),
                          np.hypot(*(np.asarray(points) - self.end).T))
        return np.where(inside, radial, ends)


@dataclass(frozen=True)
class EllipseArc:
    """Arc of the ellipse ((x'/a)^2 + (y'/b)^2 = 1 in axes rotated by ``angle``) between the
    parameter angles ``t0`` and ``t1`` (|t1 - t0| < pi); the fluid lies outside the ellipse."""

    centre: tuple
    a: float
    b: float
    angle: float
    t0: float
    t1: float
    tag: str

    def point(self, t):
        c, s = math.cos(self.angle), math.sin(self.angle)
        x, y = self.a * math.cos(t), self.b * math.sin(t)
        return (self.centre[0] + c * x - s * y, self.centre[1] + s * x + c * y)

    def _local(self, points):
        c, s = math.cos(self.angle), math.sin(self.angle)
        d = np.asarray(points, float) - np.asarray(self.centre, float)
        return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)

    def normal(self, points):
        q = self._local(points)
        g = np.stack([q[:, 0] / self.a**2, q[:, 1] / self.b**2], axis=1)   # gradient of the level set
        c, s = math.cos(self.angle), math.sin(self.angle)
        g = np.stack([c * g[:, 0] - s * g[:, 1], s * g[:, 0] + c * g[:, 1]], axis=1)
        return -g / np.hypot(*g.T)[:, None]

    def distance(self, points):
        q = self._local(points)
        # algebraic distance scaled to length: exact on the curve, monotone nearby (enough to classify)
        return np.abs(np.hypot(q[:, 0] / self.a, q[:, 1] / self.b) - 1.0) * min(self.a, self.b)


@dataclass(frozen=True)
class FourierArc:
    """Piece of the closed curve x(t) = centre + radius (cos t, sin t)
    + sum_m (cos_m cos m t + sin_m sin m t) between the parameters ``t0`` and ``t1`` (a hole is
    traversed clockwise: t1 < t0); the fluid lies outside. ``cos``/``sin`` are tuples of (x, y)
    pairs, mode 0 first. The deformed particle's surface: t is the material point's angle on the
    undeformed circle, so the parameter of a surface point is its reference angle."""

    centre: tuple
    radius: float
    cos: tuple
    sin: tuple
    t0: float
    t1: float
    tag: str

    def points(self, t):
        t = np.atleast_1d(np.asarray(t, float))
        m = np.arange(len(self.cos))
        c, s = np.cos(np.multiply.outer(t, m)), np.sin(np.multiply.outer(t, m))
        base = self.radius * np.column_stack([np.cos(t), np.sin(t)]) + np.asarray(self.centre)
        return base + c @ np.asarray(self.cos) + s @ np.asarray(self.sin)

    def derivative(self, t):
        t = np.atleast_1d(np.asarray(t, float))
        m = np.arange(len(self.cos))
        c, s = np.cos(np.multiply.outer(t, m)), np.sin(np.multiply.outer(t, m))
        base = self.radius * np.column_stack([-np.sin(t), np.cos(t)])
        return base + (-s * m) @ np.asarray(self.cos) + (c * m) @ np.asarray(self.sin)

    def parameter(self, points, samples=512):
        """Curve parameter (reference angle) of the curve point nearest to each of ``points``:
        the nearest of ``samples`` samples of this piece, then Newton steps on the distance."""
        p = np.asarray(points, float)
        ts = np.linspace(self.t0, self.t1, samples)
        xs = self.points(ts)
        t = ts[np.argmin(((p[:, None, :] - xs[None]) ** 2).sum(-1), axis=1)]
        lo, hi = min(self.t0, self.t1), max(self.t0, self.t1)
        for _ in range(3):
            d, x1 = self.points(t) - p, self.derivative(t)
            h = 1e-4
            x2 = (self.derivative(t + h) - self.derivative(t - h)) / (2 * h)
            f1 = (d * x1).sum(1)
            f2 = (x1 * x1).sum(1) + (d * x2).sum(1)
            t = np.clip(t - f1 / f2, lo, hi)
        return t

    def normal(self, points):
        d = self.derivative(self.parameter(points))
        n = np.column_stack([-d[:, 1], d[:, 0]])   # into the closed curve: out of the fluid
        return n / np.hypot(*n.T)[:, None]

    def distance(self, points):
        p = np.asarray(points, float)
        return np.hypot(*(self.points(self.parameter(p)) - p).T)


SHAPE_QUANTUM = 1e-11                     # m: the deformed surface's coefficients are rounded to it


def fourier_hole(centre, radius, cos, sin, tag="particle"):
    """The deformed particle (:class:`FourierArc`, mode coefficients ``cos``/``sin`` (M + 1, 2)
    of the surface displacement) as four clockwise pieces, like :func:`circle_hole`. The
    coefficients are rounded to :data:`SHAPE_QUANTUM` (1e-6 of a 10 um radius, far below the
    shape loop's tolerance) so that the same shape gives the same mesh key on every machine, and
    shipped meshes of the verification cases are found without gmsh."""
    def rounded(a):
        q = np.round(np.asarray(a, float) / SHAPE_QUANTUM) * SHAPE_QUANTUM
        return tuple(tuple(float(v) + 0.0 for v in row) for row in q)     # + 0.0: no -0.0

    cos, sin = rounded(cos), rounded(sin)
    ts = [0.0, -0.5 * math.pi, -math.pi, -1.5 * math.pi]
    return tuple(FourierArc(tuple(centre), float(radius), cos, sin, ts[k], ts[k] - 0.5 * math.pi, tag)
                 for k in range(4))


@dataclass(frozen=True)
class Domain:
    """Outer loop (counter-clockwise) plus holes (clockwise); ``particle`` names the hole or the
    part of the outer loop that is the particle surface (centre and radius for the size field)."""

    outer: tuple
    holes: tuple = ()
    particle_centre: tuple = None
    particle_size: float = None
    axisymmetric: bool = False

    def segments(self, tag=None):
        segs = list(self.outer) + [s for h in self.holes for s in h]
        return [s for s in segs if tag is None or s.tag == tag]

    def tags(self):
        return sorted({s.tag for s in self.segments()})

    def normals(self, tag, points):
        """Outward (out of the fluid) unit normals at boundary ``points`` lying on the segments of
        ``tag`` (each point takes the normal of its nearest segment)."""
        return on_nearest_segment(self.segments(tag), points, "normal", np.empty((len(points), 2)))


def on_nearest_segment(segments, points, method, out):
    """``out`` filled, point by point, with ``segment.<method>(points)`` of each point's nearest
    segment (e.g. the normal, or a curve parameter)."""
    points = np.asarray(points, float)
    nearest = np.argmin(np.stack([s.distance(points) for s in segments]), axis=0)
    for k, s in enumerate(segments):
        sel = nearest == k
        if sel.any():
            out[sel] = getattr(s, method)(points[sel])
    return out


def circle_hole(centre, radius, tag="particle"):
    """A circular hole as four clockwise quarter arcs (gmsh arcs must open less than pi)."""
    cx, cy = centre
    pts = [(cx + radius, cy), (cx, cy - radius), (cx - radius, cy), (cx, cy + radius)]
    return tuple(Arc(pts[k], centre, pts[(k + 1) % 4], tag, convex=True) for k in range(4))


def ellipse_hole(centre, a, b, angle=0.0, tag="particle"):
    """An elliptic hole (semi-axes ``a`` along ``angle``, ``b`` across) as four clockwise arcs."""
    ts = [0.0, -0.5 * math.pi, -math.pi, -1.5 * math.pi]
    return tuple(EllipseArc(centre, a, b, angle, ts[k], ts[k] - 0.5 * math.pi, tag) for k in range(4))


def rectangle_loop(x0, x1, y0, y1, tags):
    """Counter-clockwise rectangle; ``tags`` = (bottom, right, top, left)."""
    c = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    return tuple(Line(c[k], c[(k + 1) % 4], tags[k]) for k in range(4))


def slit_with_particle(half_width, length, particle, centre=(0.0, 0.0)):
    """Straight slit |y| < half_width, |x| < length/2 (ends tagged "inlet" left, "outlet" right,
    walls "wall") with a particle hole (``particle`` = tuple of hole segments)."""
    L = 0.5 * length
    outer = rectangle_loop(-L, L, -half_width, half_width, ("wall", "outlet", "wall", "inlet"))
    return Domain(outer=outer, holes=(particle,), particle_centre=tuple(centre),
                  particle_size=_hole_size(particle))


def _hole_size(hole):
    if isinstance(hole[0], (Arc, FourierArc)):
        return hole[0].radius
    return max(hole[0].a, hole[0].b)


def tube_with_sphere(tube_radius, length, sphere_radius):
    """Meridian half-plane (r, z) = (x, y) of a tube of radius ``tube_radius`` and ``length`` with a
    sphere of radius ``sphere_radius`` centred on the axis at z = 0 (axisymmetric: x is r)."""
    R, L, a = tube_radius, 0.5 * length, sphere_radius
    outer = (
        Line((0.0, -L), (R, -L), "inlet"),
        Line((R, -L), (R, L), "wall"),
        Line((R, L), (0.0, L), "outlet"),
        Line((0.0, L), (0.0, a), "axis"),
        Arc((0.0, a), (0.0, 0.0), (a, 0.0), "particle", convex=True),
        Arc((a, 0.0), (0.0, 0.0), (0.0, -a), "particle", convex=True),
        Line((0.0, -a), (0.0, -L), "axis"),
    )
    return Domain(outer=outer, particle_centre=(0.0, 0.0), particle_size=a, axisymmetric=True)


@dataclass(frozen=True)
class SortingDevice:
    """Converging-expanding sorter of Zhou et al. (2016, fig. 1) as inferred in docs/electrokinetic.md.

    Lower wall: inlet floor y = 0 up to x = -r1; a convex quarter-circle of radius r1 about (0, 0)
    rises to the hump top (0, r1); a convex quarter-circle of radius r2 about (0, r1 - r2) falls to
    the outlet floor y = r1 - r2 at x = r2. Upper wall: y = w throughout. A divider of thickness
    ``divider_thickness`` centred between the outlet floor and the upper wall starts at
    x = r2 + ``divider_gap`` and runs to the outlet plane x = r2 + ``divider_gap`` +
    ``outlet_length``; the two outlets (tags "outlet_lower", "outlet_upper") are equally wide.
    The inlet (tag "inlet") is at x = -r1 - ``inlet_length``.
    """

    width: float = 200e-6
    r1: float = 60e-6
    r2: float = 120e-6
    inlet_length: float = 300e-6
    divider_gap: float = 150e-6
    outlet_length: float = 400e-6
    divider_thickness: float = 10e-6

    def __post_init__(self):
        for name in ("width", "r1", "r2", "inlet_length", "divider_gap", "outlet_length",
                     "divider_thickness"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)}")
        if self.r1 >= self.width:
            raise ValueError(f"r1 must be below the channel width {self.width}, got {self.r1}")

    @property
    def outlet_floor(self):
        return self.r1 - self.r2

    @property
    def divider_centre(self):
        """Height of the dividing line between the outlets (equal widths)."""
        return 0.5 * (self.outlet_floor + self.width)

    @property
    def x_inlet(self):
        return -self.r1 - self.inlet_length

    @property
    def x_divider(self):
        return self.r2 + self.divider_gap

    @property
    def x_outlet(self):
        return self.x_divider + self.outlet_length

    def loop(self):
        w, r1, r2 = self.width, self.r1, self.r2
        yf, yc, t = self.outlet_floor, self.divider_centre, 0.5 * self.divider_thickness
        xi, xd, xo = self.x_inlet, self.x_divider, self.x_outlet
        return (
            Line((xi, 0.0), (-r1, 0.0), "wall"),
            Arc((-r1, 0.0), (0.0, 0.0), (0.0, r1), "wall", convex=True),
            Arc((0.0, r1), (0.0, yf), (r2, yf), "wall", convex=True),
            Line((r2, yf), (xo, yf), "wall"),
            Line((xo, yf), (xo, yc - t), "outlet_lower"),
            Line((xo, yc - t), (xd, yc - t), "wall"),
            Line((xd, yc - t), (xd, yc + t), "wall"),
            Line((xd, yc + t), (xo, yc + t), "wall"),
            Line((xo, yc + t), (xo, w), "outlet_upper"),
            Line((xo, w), (xi, w), "wall"),
            Line((xi, w), (xi, 0.0), "inlet"),
        )

    def domain(self, particle=None, centre=None):
        """The fluid domain, with the particle hole if given."""
        holes = () if particle is None else (tuple(particle),)
        return Domain(outer=self.loop(), holes=holes,
                      particle_centre=None if centre is None else tuple(centre),
                      particle_size=None if particle is None else _hole_size(particle))

    def lower_wall_height(self, x):
        """y of the lower wall at abscissa ``x`` (inlet floor, hump, outlet floor)."""
        x = np.asarray(x, float)
        r1, r2 = self.r1, self.r2
        rise = np.sqrt(np.clip(r1**2 - x**2, 0.0, None))
        fall = self.outlet_floor + np.sqrt(np.clip(r2**2 - x**2, 0.0, None))
        return np.where(x < -r1, 0.0, np.where(x <= 0.0, rise, np.where(x <= r2, fall, self.outlet_floor)))

    def wall_clearance(self, centre):
        """Distance from ``centre`` to the nearest wall (m)."""
        p = np.array([centre], float)
        return min(float(s.distance(p)[0]) for s in self.loop() if s.tag == "wall")

    def keep_clear(self, centre, reach, gap):
        """``centre`` moved along the wall normal (the gradient of :meth:`wall_clearance`) until
        its clearance is at least ``reach + gap``; returns (centre, moved)."""
        c = np.asarray(centre, float).copy()
        need = reach + gap
        moved = False
        for _ in range(8):
            d = self.wall_clearance(c)
            if d >= need * (1 - 1e-9):
                break
            e = 1e-3 * need
            g = np.array([(self.wall_clearance(c + [e, 0]) - self.wall_clearance(c - [e, 0])) / (2 * e),
                          (self.wall_clearance(c + [0, e]) - self.wall_clearance(c - [0, e])) / (2 * e)])
            c = c + (need - d) * g / max(float(np.hypot(*g)), 1e-12)
            moved = True
        return c, moved

    def contains_disc(self, centre, radius):
        """True when a disc of ``radius`` at ``centre`` lies inside the channel, clear of the walls."""
        x, y = centre
        if not (self.x_inlet + radius < x < self.x_outlet - radius):
            return False
        segs = [s for s in self.loop() if s.tag == "wall"]
        d = min(float(s.distance(np.array([[x, y]]))[0]) for s in segs)
        in_divider = x >= self.x_divider and abs(y - self.divider_centre) <= 0.5 * self.divider_thickness
        return d > radius and float(self.lower_wall_height(x)) < y < self.width and not in_divider


def disc_with_particle(outer_radius, particle, centre=(0.0, 0.0)):
    """A disc of ``outer_radius`` about the origin (boundary tag "outer") with a particle hole:
    the domain of the verification problems posed with Dirichlet data from an exact solution."""
    R = outer_radius
    pts = [(R, 0.0), (0.0, R), (-R, 0.0), (0.0, -R)]
    outer = tuple(Arc(pts[k], (0.0, 0.0), pts[(k + 1) % 4], "outer", convex=False) for k in range(4))
    return Domain(outer=outer, holes=(tuple(particle),), particle_centre=tuple(centre),
                  particle_size=_hole_size(particle))
