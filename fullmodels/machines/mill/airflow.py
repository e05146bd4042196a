r"""Zonal air-flow model of the beater mill (:mod:`.geometry`): the flow is turbulent (Re ~ 1e6 on
the flywheel), so instead of a viscous solve each zone has the mean flow of the mechanism that
drives it, corrected to be impermeable at its walls, and the zones hand over plug flow at their
openings. Air at 20 °C by default (ρ = 1.204 kg/m³, µ = 1.81e-5 Pa s). Per unit passage width the
air flow is q = Q/W.

- **Grinding chamber G** (x–z plane, uniform along the flywheel axis y): a Rankine vortex about the
  flywheel (Rankine 1858), the air at the beater tips turning at the slip factor σ of the tip
  speed, :math:`u_\theta = \sigma\Omega R^2/r` outside the swept radius R (σΩr inside it), plus a
  potential flow from the inlet (uniform, :math:`q/h_{in}`) to the duct opening (uniform, the
  duct's plug velocity). The sum is made impermeable at the chamber's walls, with exactly those
  normal velocities at the inlet and the opening, by the harmonic correction
  :math:`\nabla\chi` (:func:`.potential.solve_neumann`,
  ``∂χ/∂n = u_target·n − u_vortex·n``). The correction has no circulation (χ is single-valued), so
  the circulation round the flywheel stays :math:`2\pi\sigma\Omega R^2` and the mean swirl on a
  circle r is :math:`\sigma\Omega R^2/r`. The through-flow passes the flywheel (a beater wheel is
  open between its beaters); the flywheel is a wall for the particles only.
- **Duct D**: plug flow up, :math:`U_D = Q/(W(L - x_p))`. **Recirculation channel R**: still air
  (a chosen limit: the channel is closed to the air by its flap and the material in it).
- **Classifier C**: the flaps turn the up-flow into a vortex sink about the outlet tube:
  :math:`u_r = -q/(2\pi r)`, :math:`u_\theta = q\tan\alpha/(2\pi r)` (a logarithmic spiral at the
  flap angle α from the radial direction, circulation :math:`\Gamma_c = q\tan\alpha`), a Rankine
  core inside the tube (r < r_o, where the air leaves along y), plus the harmonic correction that
  makes the chamber's walls impermeable and its bottom take the duct's plug flow (none over the
  recirculation channel). The mean radial and swirl velocities on a circle about the tube are
  exactly :math:`-q/(2\pi r)` and :math:`\Gamma_c/(2\pi r)` (no flux or circulation of χ through a
  closed curve).

**Air flow and the fan law.** The seed sets the inlet mass flow to the manufacturer's figure, which
it does not quote; we take ``air_flow`` = 5 m³/s (18 000 m³/h) as the default (chosen: a small
mill of this size) and keep it a parameter independent of the rotor speed, as a mass-flow inlet
is. A beater mill is also a fan: where the system's resistance is quadratic the flow would follow
the fan law Q ∝ N (:func:`fan_law_air_flow`, an option, not the default).

Every zone's field is sampled on its own grid (``spacing``, default 25 mm, plus two nodes of
margin beyond the openings, the edge values held) as a :class:`fullmodels.dem.fields.Gridded`
that the DEM tracking interpolates; a CFD export (VTU) can replace it (:mod:`.tracking`).

Limits: no boundary layers, no turbulence (its dispersion of the small particles is missing),
no two-way coupling, a 2-D flow extruded along the flywheel axis (no end-wall effects, no axial
flow), the recirculation channel's air still, the classifier's vortex prescribed by its flap
angle rather than computed.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from .geometry import MillGeometry
from .potential import solve_neumann

AIR_DENSITY = 1.204     # kg/m3, 20 C
AIR_VISCOSITY = 1.81e-5  # Pa s, 20 C


def fan_law_air_flow(speed_rpm, air_flow_ref=5.0, speed_ref_rpm=1000.0):
    """Air flow [m³/s] of the fan law Q ∝ N (the affinity law of a fan at fixed system
    resistance, e.g. Eck 1973, §2): the option a user takes when the mill's own draught, not a set
    mass flow, drives the air."""
    return air_flow_ref * speed_rpm / speed_ref_rpm


def _rankine(dx, dz, circulation, core, sense):
    """(u_x, u_z) of a Rankine vortex of ``circulation`` and core radius ``core`` about the origin
    of (dx, dz); ``sense`` +1 turns clockwise in the (x, z) view (x to the right, z up), -1
    counter-clockwise (the flywheel: down at the front, up at the back)."""
    r2 = dx * dx + dz * dz
    ut_over_r = np.where(r2 > core * core, circulation / (2 * math.pi * np.maximum(r2, 1e-300)),
                         circulation / (2 * math.pi * core * core))
    return sense * ut_over_r * dz, -sense * ut_over_r * dx


def _sink(dx, dz, strength, core):
    """(u_x, u_z) of a line sink of ``strength`` q [m²/s] with a uniform core (u_r ∝ r inside)."""
    r2 = dx * dx + dz * dz
    ur_over_r = np.where(r2 > core * core, -strength / (2 * math.pi * np.maximum(r2, 1e-300)),
                         -strength / (2 * math.pi * core * core))
    return ur_over_r * dx, ur_over_r * dz


@dataclass(frozen=True)
class MillAirFlow:
    """Air flow in the mill: ``air_flow`` [m³/s], flywheel ``speed_rpm``, ``slip`` σ (the air's
    swirl at the beater tips over the tip speed, chosen 0.5), classifier ``flap_angle`` [deg]
    from the radial direction (chosen 75°), grid ``spacing`` [m]."""

    geometry: MillGeometry = MillGeometry()
    air_flow: float = 5.0
    speed_rpm: float = 1000.0
    slip: float = 0.5
    flap_angle: float = 75.0
    spacing: float = 0.025
    margin_nodes: int = 2
    _cache: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self):
        if not (self.air_flow > 0 and math.isfinite(self.air_flow)):
            raise ValueError(f"air_flow must be > 0 m3/s, got {self.air_flow}")
        if not (self.speed_rpm >= 0 and math.isfinite(self.speed_rpm)):
            raise ValueError(f"speed_rpm must be >= 0, got {self.speed_rpm}")
        if not (0 <= self.slip <= 1):
            raise ValueError(f"slip must be in [0, 1], got {self.slip}")
        if not (0 <= self.flap_angle < 90):
            raise ValueError(f"flap_angle must be in [0, 90) degrees, got {self.flap_angle}")
        g = self.geometry
        for zone in ("G", "D", "R", "C"):
            x0, x1, z0, z1 = g.box(zone)
            for a, b in ((x0, x1), (z0, z1)):
                n = (b - a) / self.spacing
                if abs(n - round(n)) > 1e-6 or round(n) < 2:
                    raise ValueError(f"spacing {self.spacing} m must divide the zone {zone}'s "
                                     f"sides ({b - a:g} m)")

    # ---- the numbers of the model ------------------------------------------------------------
    @property
    def q(self):
        """Air flow per unit passage width [m²/s]."""
        return self.air_flow / self.geometry.width

    @property
    def omega(self):
        return 2.0 * math.pi * self.speed_rpm / 60.0

    @property
    def tip_speed(self):
        return self.geometry.tip_speed(self.speed_rpm)

    @property
    def rotor_circulation(self):
        """2π σ Ω R² [m²/s]."""
        return 2.0 * math.pi * self.slip * self.tip_speed * self.geometry.rotor_radius

    @property
    def classifier_circulation(self):
        """q tan α [m²/s]."""
        return self.q * math.tan(math.radians(self.flap_angle))

    @property
    def duct_velocity(self):
        """The duct's plug flow U_D = Q / (W (L − x_p)) [m/s], the classifier's mean up-flow."""
        return self.air_flow / self.geometry.duct_area

    @property
    def inlet_velocity(self):
        return self.air_flow / self.geometry.inlet_area

    def classifier_velocities(self, r):
        """(u_r, u_θ) mean over a circle of radius r about the outlet tube (r ≥ r_o): −q/(2πr),
        Γ_c/(2πr) (exact: the correction has no flux or circulation)."""
        return -self.q / (2 * math.pi * r), self.classifier_circulation / (2 * math.pi * r)

    # ---- fields --------------------------------------------------------------------------------
    def analytic(self, zone, x, z):
        """(u_x, u_z) of the zone's analytic part at points (x, z)."""
        g = self.geometry
        x, z = np.asarray(x, float), np.asarray(z, float)
        zero = np.zeros(np.broadcast(x, z).shape)
        if zone == "G":
            xf, zf = g.rotor_centre
            return _rankine(x - xf, z - zf, self.rotor_circulation, g.rotor_radius, -1.0)
        if zone == "C":
            xc, zc = g.outlet_centre
            ux, uz = _rankine(x - xc, z - zc, self.classifier_circulation, g.outlet_radius, -1.0)
            sx, sz = _sink(x - xc, z - zc, self.q, g.outlet_radius)
            return ux + sx, uz + sz
        if zone == "D":
            return zero, zero + self.duct_velocity
        return zero, zero

    def _targets(self, zone, x, z):
        """Outward normal velocities wanted on the (left, right, bottom, top) edges."""
        g = self.geometry
        left, right = np.zeros_like(z), np.zeros_like(z)
        bottom, top = np.zeros_like(x), np.zeros_like(x)

        def share(s, a, b):
            # fraction of the node's trapezoid cell inside [a, b] (half at an end node)
            h = self.spacing
            return np.clip((np.minimum(s + h / 2, b) - np.maximum(s - h / 2, a)) / h, 0.0, 1.0)

        if zone == "G":
            left = -self.inlet_velocity * share(z, *g.inlet_z)
            top = self.duct_velocity * share(x, g.partition_x, g.depth)
        elif zone == "C":
            bottom = -self.duct_velocity * share(x, g.partition_x, g.depth)
        return left, right, bottom, top

    def zone_nodes(self, zone):
        x0, x1, z0, z1 = self.geometry.box(zone)
        h = self.spacing
        return (x0 + h * np.arange(round((x1 - x0) / h) + 1),
                z0 + h * np.arange(round((z1 - z0) / h) + 1))

    def zone_velocity(self, zone):
        """(x nodes, z nodes, u_x, u_z) on the zone's grid, and the potential solve's uniform
        source [1/s] (the discretisation's mismatch; 0 for the plug zones)."""
        if zone not in self._cache:
            x, z = self.zone_nodes(zone)
            X, Z = np.meshgrid(x, z, indexing="ij")
            ux, uz = self.analytic(zone, X, Z)
            source = 0.0
            if zone in ("G", "C"):
                left, right, bottom, top = self._targets(zone, x, z)
                # outward normal components of the analytic part on each edge
                g = (left + ux[0], right - ux[-1], bottom + uz[:, 0], top - uz[:, -1])
                # left edge: n = -x, so u.n = -u_x; the target minus it is left + u_x, etc.
                _, cx, cz, source = solve_neumann(*g, self.spacing)
                ux, uz = ux + cx, uz + cz
            self._cache[zone] = (x, z, ux, uz, source)
        return self._cache[zone]

    def zone_field(self, zone):
        """The zone's :class:`fullmodels.dem.fields.Gridded` (y uniform over the passage width,
        two layers; ``margin_nodes`` beyond every side with the edge values held)."""
        key = ("field", zone)
        if key not in self._cache:
            from ...dem.fields import Gridded
            x, z, ux, uz, _ = self.zone_velocity(zone)
            m, h = self.margin_nodes, self.spacing
            ux = np.pad(ux, m, mode="edge")
            uz = np.pad(uz, m, mode="edge")
            w = 0.5 * self.geometry.width + m * h
            vals = np.zeros((ux.shape[0], 2, ux.shape[1], 3))
            vals[:, :, :, 0] = ux[:, None, :]
            vals[:, :, :, 2] = uz[:, None, :]
            self._cache[key] = Gridded(vals, (x[0] - m * h, -w, z[0] - m * h), (h, 2 * w, h))
        return self._cache[key]

    def velocity(self, zone, points):
        """Velocity (n, 3) of the zone's gridded field at ``points`` (n, 3) (trilinear)."""
        return self.zone_field(zone).evaluate(points)[0]

    # ---- checks ----------------------------------------------------------------------------
    def flux(self, zone, start, end, n=400):
        """Volume flow [m³/s] through the segment ``start`` → ``end`` (x, z points) of the zone's
        gridded field, times the passage width, positive to the left of the direction of travel
        ((dz, −dx) normal: a horizontal segment drawn towards +x counts upward flow)."""
        s = (np.arange(n) + 0.5) / n
        a, b = np.asarray(start, float), np.asarray(end, float)
        P = a + np.outer(s, b - a)
        pts = np.column_stack([P[:, 0], np.zeros(n), P[:, 1]])
        u = self.velocity(zone, pts)
        d = b - a
        normal = np.array([-d[1], d[0]]) / np.hypot(*d)
        return float(np.mean(u[:, 0] * normal[0] + u[:, 2] * normal[1])
                     * np.hypot(*d) * self.geometry.width)

    def circle_means(self, zone, centre, r, n=720):
        """Means of (u_r, u_θ) of the zone's gridded field on a circle (u_θ counter-clockwise in
        the (x, z) view)."""
        th = 2 * math.pi * (np.arange(n) + 0.5) / n
        xc, zc = centre
        pts = np.column_stack([xc + r * np.cos(th), np.zeros(n), zc + r * np.sin(th)])
        u = self.velocity(zone, pts)
        ur = u[:, 0] * np.cos(th) + u[:, 2] * np.sin(th)
        ut = -u[:, 0] * np.sin(th) + u[:, 2] * np.cos(th)
        return float(ur.mean()), float(ut.mean())
