r"""Particles through the beater mill zone by zone with the DEM engine
(:func:`fullmodels.dem.tracking.track`).

Each zone of :mod:`.geometry` is convex (a box, the grinding chamber less the flywheel's swept
cylinder), so its walls are planes and a cylinder, whose signed gaps hold at any flow step (a
particle cannot tunnel through them, which the engine's two-sided meshes would need
|v| dt < R for: 5 ns for a 1 µm particle at 100 m/s). The zones' openings are outlet planes; a
particle that leaves one is handed to the zone beyond it (:meth:`.MillGeometry.next_zone`) with
its position, velocity and spin, and its own clock. The runs go in chunks of ``chunk`` seconds: in
each round every zone tracks the particles it holds for one chunk (or until they leave it), so
each particle advances on its own clock; the flow is steady in every zone (the flywheel is its
swept cylinder, axisymmetric), so a run may start a particle at any time. In the classifier a
particle whose centre enters the outlet tube has left the mill (tested on every flow step's
recorded position).

Physics (Marijnissen & Rojek 2016): the particle equation of their eq. 5 with the drag of eqs. 6–8
(the engine's ``sphere-drag``), gravity and buoyancy, one-way coupled; the exact (exponential)
integration of the drag over each flow step with the exponential-midpoint scheme (a 1 µm coal
particle has τ_p = 4.8 µs against the seed's flow step of 5e-5 s). Wall contacts, per
:func:`contact_for`: by default the impulse law (Walton 1993: restitution and Coulomb friction in
one step; the collision of a 1–300 µm coal particle with steel lasts far less than a flow step),
or the linear spring–dashpot of the paper's eqs. 9–12 (a stiffness per size, sub-stepped).
Contact parameters of coal on steel (chosen; the paper gives none): restitution 0.5, friction 0.3
on the housing, 0.5 on the flywheel (its beaters drag the particles round).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .airflow import AIR_DENSITY, AIR_VISCOSITY, MillAirFlow

ZONE_INDEX = {"G": 0, "D": 1, "R": 2, "C": 3}
ZONE_OF = "GDRC"
ACTIVE, PASSED, TIMED_OUT = 0, 1, 2
FATE_NONE, FATE_PASSED, FATE_REJECTED = 0, 1, 2
COAL_DENSITY = 1550.0
HOUSING_RESTITUTION, HOUSING_FRICTION, ROTOR_FRICTION = 0.5, 0.3, 0.5
COAL_E, COAL_NU = 3.0e9, 0.3       # elastic constants of coal (the Material; unused by the impulse law)
LINEAR_REFERENCE_SPEED = 20.0      # m/s: the impact speed at which the linear law's overlap is 5 % R


def contact_for(law, diameter, density=COAL_DENSITY):
    """(housing, flywheel) :class:`fullmodels.dem.contacts.WallContact` of ``law`` (``"impulse"``
    or ``"linear-spring-dashpot"``). The linear law's stiffness is chosen per size so that the
    largest overlap of an impact at 20 m/s is 5 % of the radius, k = m (20 m/s / 0.05 R)² (the
    paper gives no stiffness); its friction is constant (β(u) of eq. 12 at its glide value)."""
    from ...dem import contact_laws as L
    from ...dem import contacts as C
    if law == "impulse":
        lw = "impulse"
    elif law == "linear-spring-dashpot":
        m = density * math.pi * diameter ** 3 / 6
        k = m * (LINEAR_REFERENCE_SPEED / (0.05 * 0.5 * diameter)) ** 2
        lw = L.LinearSpringDashpot(stiffness=k)
    else:
        raise ValueError(f"contact law must be 'impulse' or 'linear-spring-dashpot', got {law!r}")
    steel = C.MATERIALS["steel-shi2025"]
    return (C.WallContact(steel, HOUSING_RESTITUTION, HOUSING_FRICTION, 0.0, lw),
            C.WallContact(steel, HOUSING_RESTITUTION, ROTOR_FRICTION, 0.0, lw))


def inlet_positions(geometry, diameter, particles, seed):
    """``particles`` points spread uniformly (random, ``seed``) over the inlet, one radius plus
    1 mm inside the front wall."""
    rng = np.random.default_rng(seed)
    R = 0.5 * diameter
    w = 0.5 * geometry.width - R
    z0, z1 = geometry.inlet_z
    return np.column_stack([np.full(particles, R + 1e-3), rng.uniform(-w, w, particles),
                            rng.uniform(z0 + R, min(z1, geometry.chamber_height) - R - 1e-3,
                                        particles)])


@dataclass
class MillRun:
    """Per-particle records of a run through the mill (arrays over the particles)."""

    diameter: float
    density: float
    zone: np.ndarray           # zone index at the end (ZONE_OF)
    status: np.ndarray         # ACTIVE (still inside at t_end), PASSED, TIMED_OUT
    clock: np.ndarray          # s: time of leaving (PASSED) or t_end
    fate: np.ndarray           # first pass through the classifier: FATE_NONE/PASSED/REJECTED
    classifier_entries: np.ndarray
    impacts: np.ndarray        # wall impacts per particle
    snapshots: dict            # time -> (n, 3) positions (NaN once left)
    t_end: float
    info: dict = field(default_factory=dict)
    snapshot_velocities: dict = field(default_factory=dict)   # time -> (n, 3) (NaN once left)

    @property
    def n(self):
        return len(self.zone)

    def passed_fraction(self, t=None):
        """Fraction that left through the outlet by time ``t`` (default the run's end)."""
        t = self.t_end if t is None else t
        return float(np.mean((self.status == PASSED) & (self.clock <= t + 1e-12)))

    def first_pass(self):
        """(passed, rejected, undecided) counts of the first pass through the classifier."""
        return (int(np.sum(self.fate == FATE_PASSED)), int(np.sum(self.fate == FATE_REJECTED)),
                int(np.sum(self.fate == FATE_NONE)))

    def zone_counts(self):
        """Particles per zone at the end (and ``outlet``: left)."""
        out = {ZONE_OF[k]: int(np.sum((self.zone == k) & (self.status != PASSED))) for k in range(4)}
        out["outlet"] = int(np.sum(self.status == PASSED))
        return out


def track_mill(flow=MillAirFlow(), diameter=1e-5, density=COAL_DENSITY, particles=360, seed=0,
               t_end=0.72, dt=5e-5, chunk=0.02, contact="impulse", air_density=AIR_DENSITY,
               air_viscosity=AIR_VISCOSITY, snapshot_times=(0.22, 0.32, 0.42, 0.52, 0.72),
               stop_at_fate=False, fields=None, max_rounds=20000):
    """Coal particles of ``diameter`` injected uniformly over the inlet at the air's velocity
    (seed §4), tracked through the zones for ``t_end`` seconds each (or, with ``stop_at_fate``,
    until the first pass through the classifier has decided: the outlet or back into the grinding
    chamber). ``fields``: a dict zone -> field replacing the model's (a CFD export, e.g.
    :func:`fullmodels.dem.fields.gridded_from_vtk`, may be given for every zone). ``seed`` and
    ``particles`` make a run deterministic. Returns a :class:`MillRun`."""
    from ...dem import contacts as C
    from ...dem import tracking as T
    if not (isinstance(particles, (int, np.integer)) and particles >= 1):
        raise ValueError(f"particles must be an integer >= 1, got {particles!r}")
    steps = chunk / dt
    if abs(steps - round(steps)) > 1e-9 * steps:
        raise ValueError("chunk must be a whole number of flow steps dt")
    g = flow.geometry
    fluid = T.Fluid(air_density, air_viscosity)
    housing, rotor = contact_for(contact, diameter, density)
    material = C.Material(COAL_E, COAL_NU, density)
    walls = {z: g.walls(z, housing, rotor, flow.speed_rpm) for z in ZONE_OF}
    field_of = {z: (fields or {}).get(z) or flow.zone_field(z) for z in ZONE_OF}
    n = int(particles)
    x = inlet_positions(g, diameter, n, seed)
    v = flow.velocity("G", x)
    w = np.zeros((n, 3))
    zone = np.zeros(n, int)
    clock = np.zeros(n)
    status = np.full(n, ACTIVE)
    fate = np.full(n, FATE_NONE)
    entries = np.zeros(n, int)
    impacts = np.zeros(n, int)
    snaps = {float(s): np.full((n, 3), np.nan) for s in snapshot_times if s <= t_end + 1e-12}
    snap_v = {s: np.full((n, 3), np.nan) for s in snaps}
    if 0.0 in snaps:
        snaps[0.0][:], snap_v[0.0][:] = x, v
    snap_t = np.array(sorted(snaps))
    rounds = runs = 0
    wall_impacts = {}
    while True:
        live = (status == ACTIVE) & (clock < t_end - 1e-12)
        if stop_at_fate:
            live &= fate == FATE_NONE
        if not live.any() or rounds >= max_rounds:
            break
        rounds += 1
        for k, zname in enumerate(ZONE_OF):
            idx = np.flatnonzero(live & (zone == k))
            if len(idx) == 0:
                continue
            runs += 1
            span = min(chunk, float(np.max(t_end - clock[idx])))
            span = max(dt, dt * math.ceil(span / dt - 1e-9))
            p = T.Particles.create(x[idx], diameter, density, velocity=v[idx], omega=w[idx],
                                   material=material)
            res = T.track(field_of[zname], fluid, p, dt=dt, t_end=span, drag="sphere-drag",
                          forces=("gravity", "buoyancy"), walls=walls[zname], scheme="midpoint",
                          record_every=1, max_impacts=0)
            impacts[idx] += res.wall_impact_counts.sum(axis=1).astype(int)
            for name, count in zip(res.surface_names, res.wall_impact_counts.sum(axis=0)):
                if count:
                    wall_impacts[name] = wall_impacts.get(name, 0) + int(count)
            P, times = res.positions, res.times
            for j, i in enumerate(idx):
                te = res.exit_time[j]
                seg = span if np.isnan(te) else float(te)
                passed_at = None
                if zname == "C":
                    ok = np.isfinite(P[:, j, 0])
                    inside = ok & g.in_outlet(P[:, j, 0], P[:, j, 2])
                    if inside.any():
                        kk = int(np.argmax(inside))
                        passed_at = float(times[kk])
                        seg = passed_at
                # snapshots inside this segment, cut at the run's end
                lo = np.searchsorted(snap_t, clock[i], side="right")
                hi = np.searchsorted(snap_t, min(clock[i] + seg, t_end) + 1e-12, side="right")
                for s in snap_t[lo:hi]:
                    kk = min(int(round((s - clock[i]) / dt)), len(times) - 1)
                    # the record of the step that left the zone is NaN: the final state
                    left = not np.isfinite(P[kk, j, 0])
                    snaps[s][i] = res.final.x[j] if left else P[kk, j]
                    snap_v[s][i] = res.final.v[j] if left else res.velocities[kk, j]
                if clock[i] + seg > t_end + 1e-12:
                    # the run's end falls inside this segment: the particle is in this zone then
                    clock[i] = t_end
                    status[i] = TIMED_OUT
                    continue
                clock[i] += seg
                if passed_at is not None:
                    status[i] = PASSED
                    if fate[i] == FATE_NONE:
                        fate[i] = FATE_PASSED
                    continue
                x[i], v[i], w[i] = res.final.x[j], res.final.v[j], res.final.omega[j]
                if not np.isnan(te):
                    name = res.exit_surface(j)
                    if name == "left-field":
                        raise RuntimeError(f"a particle left the field of zone {zname} at "
                                           f"{x[i]} (the grid's margin is too small)")
                    new = g.next_zone(zname, name, x[i, 0])
                    if new == "C":
                        entries[i] += 1
                    if new == "G" and entries[i] > 0 and fate[i] == FATE_NONE:
                        fate[i] = FATE_REJECTED
                    zone[i] = ZONE_INDEX[new]
    status[(status == ACTIVE) & (clock >= t_end - 1e-12)] = TIMED_OUT
    return MillRun(diameter, density, zone, status, clock, fate, entries, impacts, snaps, t_end,
                   {"rounds": rounds, "runs": runs, "contact": contact, "dt": dt,
                    "chunk": chunk, "unfinished": int(np.sum(status == ACTIVE)),
                    "impacts_by_wall": wall_impacts}, snap_v)
