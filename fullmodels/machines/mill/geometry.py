r"""The beater mill of Marijnissen & Rojek (2016, J. Phys.: Conf. Ser. 760, 012017) as data: the
few dimensions the paper gives and the ones we chose, laid out as convex zones the DEM engine can
bound with planes and cylinders.

Given (§3–4): gross dimensions 5.5 m high, 3 m deep, 2.5 m wide; a flywheel just below 2 m in
diameter at 1000 rpm with its axis normal to the flow; the particles are shed upward into a
classifier, too big ones recirculate to the flywheel; the outlet is a pressure outlet at −50 Pa;
the inlet a mass-flow inlet. Coordinates: x the depth (front, the inlet side, at x = 0), y the
width (the flywheel axis, y = 0 mid-width), z up. Everything else is chosen (docs/machines.md):

- the flow passage is ``width`` = 1 m wide (y) throughout; the 2.5 m gross width also holds the
  bearings and drive;
- grinding chamber ``G``: x ∈ [0, 3], z ∈ [0, 2.5] m, with the flywheel (beater tips at
  ``rotor_radius`` = 1.0 m, so the tip speed is 104.7 m/s at 1000 rpm) about the y axis through
  (1.5, 1.25) m, turning so that its rim moves down at the front (the inlet side) and up at the
  back, throwing the material up the duct; the air inlet is the upper front wall, z ∈ [1.5, 2.5]
  m at x = 0;
- above it, divided by a vertical partition at ``partition_x`` = 0.6 m: the duct ``D`` (x ∈
  [0.6, 3], z ∈ [2.5, 3.5] m) that carries the air up into the classifier, and in front of it
  the recirculation channel ``R`` (x ∈ [0, 0.6]) through which the classifier's rejects fall
  back onto the flywheel;
- classifier chamber ``C``: x ∈ [0, 3], z ∈ [3.5, 5.5] m, its flaps turning the up-flow into a
  vortex about an outlet tube (the vortex finder) of ``outlet_radius`` = 0.3 m along y through
  (1.5, 4.5) m, through which the air leaves sideways at −50 Pa; a particle whose centre enters the
  tube has left the mill (deleted, as at the seed's outlet).

Each zone is a box (the grinding chamber less the flywheel's swept cylinder); a face is either a
wall (a plane) or an opening into one neighbour (an outlet plane of the engine), so a particle is
tracked zone by zone and handed over at the openings (:mod:`.tracking`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

ZONES = ("G", "D", "R", "C")
ZONE_NAMES = {"G": "grinding chamber", "D": "duct", "R": "recirculation channel",
              "C": "classifier"}


@dataclass(frozen=True)
class MillGeometry:
    """Lengths in m (module docstring: the paper's and the chosen ones)."""

    height: float = 5.5
    depth: float = 3.0
    gross_width: float = 2.5
    width: float = 1.0
    chamber_height: float = 2.5
    rotor_centre: tuple = (1.5, 1.25)
    rotor_radius: float = 1.0
    beaters: int = 8
    inlet_z: tuple = (1.5, 2.5)
    partition_x: float = 0.6
    duct_top: float = 3.5
    outlet_centre: tuple = (1.5, 4.5)
    outlet_radius: float = 0.3
    outlet_pressure: float = -50.0
    chamfer: float = 0.5

    def __post_init__(self):
        xf, zf = self.rotor_centre
        if not (0 < self.rotor_radius < min(xf, self.depth - xf, zf, self.chamber_height - zf)):
            raise ValueError("the flywheel must fit inside the grinding chamber")
        if not (0 < self.partition_x < self.depth):
            raise ValueError("partition_x must lie inside the depth")
        if not (0 <= self.inlet_z[0] < self.inlet_z[1] <= self.chamber_height):
            raise ValueError("the inlet must lie on the chamber's front wall")
        if not (self.chamber_height < self.duct_top < self.height):
            raise ValueError("the duct must end below the top")
        xc, zc = self.outlet_centre
        if not (0 < self.outlet_radius < min(xc, self.depth - xc, zc - self.duct_top,
                                             self.height - zc)):
            raise ValueError("the outlet tube must fit inside the classifier")

    def box(self, zone):
        """(x0, x1, z0, z1) of a zone."""
        L, H, Hg, Hd, xp = self.depth, self.height, self.chamber_height, self.duct_top, \
            self.partition_x
        return {"G": (0.0, L, 0.0, Hg), "D": (xp, L, Hg, Hd), "R": (0.0, xp, Hg, Hd),
                "C": (0.0, L, Hd, H)}[zone]

    @property
    def inlet_area(self):
        return self.width * (self.inlet_z[1] - self.inlet_z[0])

    @property
    def duct_area(self):
        return self.width * (self.depth - self.partition_x)

    def wall_surfaces(self, segments=48):
        """The walls as triangles for drawing (``[(name, (nt, 3, 3))]``: the housing's section
        outline with its chamfers and the inlet left open, the duct's partition, the flywheel's
        swept cylinder and the outlet tube), each edge of the x-z section extruded over the
        passage width; circles as ``segments``-gons."""
        c, L, H, w = self.chamfer, self.depth, self.height, 0.5 * self.width
        z0, z1 = self.inlet_z
        outline = [(0.0, z1), (0.0, H - c), (c, H), (L - c, H), (L, H - c), (L, c), (L - c, 0.0),
                   (c, 0.0), (0.0, c), (0.0, z0)]
        housing = list(zip(outline[:-1], outline[1:]))
        partition = [((self.partition_x, self.chamber_height), (self.partition_x, self.duct_top))]

        def circle(centre, r):
            a = np.linspace(0.0, 2.0 * math.pi, segments + 1)
            pts = list(zip(centre[0] + r * np.cos(a), centre[1] + r * np.sin(a)))
            return list(zip(pts[:-1], pts[1:]))

        def extrude(edges):
            tris = []
            for (xa, za), (xb, zb) in edges:
                p00, p01 = (xa, -w, za), (xa, w, za)
                p10, p11 = (xb, -w, zb), (xb, w, zb)
                tris += [(p00, p10, p11), (p00, p11, p01)]
            return np.array(tris, dtype=float)

        return [("housing", extrude(housing)), ("partition", extrude(partition)),
                ("flywheel", extrude(circle(self.rotor_centre, self.rotor_radius))),
                ("outlet-tube", extrude(circle(self.outlet_centre, self.outlet_radius)))]

    def tip_speed(self, speed_rpm):
        """Beater tip speed Ω R [m/s] (104.7 m/s at 1000 rpm)."""
        return 2.0 * math.pi * speed_rpm / 60.0 * self.rotor_radius

    def volume(self, zone):
        x0, x1, z0, z1 = self.box(zone)
        a = (x1 - x0) * (z1 - z0)
        if zone == "G":
            a -= math.pi * self.rotor_radius ** 2
        return a * self.width

    def walls(self, zone, contact, rotor_contact, speed_rpm):
        """The engine walls of a zone (planes facing into it; in ``G`` the flywheel's swept
        cylinder turning at ``speed_rpm`` about −y: down at the front, up at the back) and its openings (outlet planes named
        ``"<zone>-bottom"`` / ``"<zone>-top"``). ``contact``: the housing's
        :class:`fullmodels.dem.contacts.WallContact`, ``rotor_contact``: the flywheel's."""
        from ...dem import contacts as C
        x0, x1, z0, z1 = self.box(zone)
        w = 0.5 * self.width
        out = [C.Plane((x0, 0.0, 0.0), (1.0, 0.0, 0.0), f"{zone}-front", contact),
               C.Plane((x1, 0.0, 0.0), (-1.0, 0.0, 0.0), f"{zone}-back", contact),
               C.Plane((0.0, -w, 0.0), (0.0, 1.0, 0.0), f"{zone}-side-a", contact),
               C.Plane((0.0, w, 0.0), (0.0, -1.0, 0.0), f"{zone}-side-b", contact)]
        if zone == "G":
            out.append(C.Plane((0.0, 0.0, z0), (0.0, 0.0, 1.0), "G-floor", contact))
            xf, zf = self.rotor_centre
            out.append(C.Cylinder((xf, 0.0, zf), (0.0, -1.0, 0.0), self.rotor_radius, False,
                                  2.0 * math.pi * speed_rpm / 60.0, "flywheel", rotor_contact))
        else:
            out.append(C.Outlet((0.0, 0.0, z0), (0.0, 0.0, 1.0), f"{zone}-bottom"))
        # 45-degree chamfers of the legs ``chamfer`` across the corners where the zone's potential
        # flow stagnates (the grinding chamber's floor corners, the classifier's ceiling corners)
        c, s = self.chamfer, math.sqrt(0.5)
        if c > 0 and zone == "G":
            out += [C.Plane((x0 + c, 0.0, z0), (s, 0.0, s), "G-chamfer-front", contact),
                    C.Plane((x1 - c, 0.0, z0), (-s, 0.0, s), "G-chamfer-back", contact)]
        if c > 0 and zone == "C":
            out += [C.Plane((x0 + c, 0.0, z1), (s, 0.0, -s), "C-chamfer-front", contact),
                    C.Plane((x1 - c, 0.0, z1), (-s, 0.0, -s), "C-chamfer-back", contact)]
        if zone == "C":
            out.append(C.Plane((0.0, 0.0, z1), (0.0, 0.0, -1.0), "C-ceiling", contact))
        else:
            out.append(C.Outlet((0.0, 0.0, z1), (0.0, 0.0, -1.0), f"{zone}-top"))
        return out

    def next_zone(self, zone, opening, x):
        """The zone a particle enters through ``opening`` of ``zone`` at depth ``x``."""
        if opening.endswith("top"):
            if zone == "G":
                return "R" if x < self.partition_x else "D"
            return "C"
        if zone == "C":
            return "R" if x < self.partition_x else "D"
        return "G"

    def in_outlet(self, x, z):
        """Whether points (x, z) are inside the outlet tube (the particle has left the mill)."""
        xc, zc = self.outlet_centre
        return (x - xc) ** 2 + (z - zc) ** 2 < self.outlet_radius ** 2
