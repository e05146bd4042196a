r"""The beater mill's classification study (Marijnissen & Rojek 2016 §4–5): the three size
fractions of the paper tracked for 0.72 s, the grade-efficiency curve with its cut size, and the
two anchors it is read against.

- **Grade efficiency** (:func:`grade_efficiency`): particles of one size injected at the inlet and
  tracked until their first pass through the classifier has decided (the outlet, or back into the
  grinding chamber through the recirculation channel or down the duct) or ``t_limit`` has passed.
  The passed fraction P(d) is the share that left through the outlet on that first pass;
  T(d) = 1 − P(d) is the coarse fraction: rejected, plus those still suspended in the classifier
  or the duct (or never out of the grinding chamber) at ``t_limit`` (reported apart). Binomial
  standard errors √(P(1 − P)/n).
- **Cut size and sharpness** (:func:`cut_size`): d50 where T crosses 0.5, interpolated linearly in
  log d between the bracketing sizes; sharpness κ = d25/d75 (1 for a perfect cut).
- **Anchors**: gravity elutriation (:func:`elutriation_d50`: the size whose terminal velocity under
  the same drag law, seed eq. 8, equals the classifier's mean up-flow) and the equilibrium orbit
  (:func:`equilibrium_orbit_d50`, Barth 1956: the Stokes particle whose centrifugal drift
  τ_p u_θ²/r balances the radial inflow u_r at the outlet radius r_o,
  d50 = √(18 µ |u_r| r_o/(Δρ u_θ²)), with the model's mean u_r and u_θ there).
"""
from __future__ import annotations

import math

import numpy as np

from .airflow import AIR_DENSITY, AIR_VISCOSITY, MillAirFlow
from .tracking import COAL_DENSITY, FATE_PASSED, FATE_REJECTED, ZONE_OF, track_mill

GRAVITY = 9.81
SEED_SIZES = (1e-6, 1e-5, 1e-4)
SEED_SNAPSHOTS = (0.22, 0.32, 0.42, 0.52, 0.72)


def terminal_velocity(diameter, density=COAL_DENSITY, air_density=AIR_DENSITY,
                      air_viscosity=AIR_VISCOSITY, drag="sphere-drag"):
    """Settling velocity [m/s] in still air under drag law ``drag`` (default the seed's eq. 8):
    (ρ_p − ρ_f) V g = 3π µ d (C_d Re / 24) v_t."""
    from scipy.optimize import brentq

    from ...dem.drag import cdre
    d = diameter
    weight = (density - air_density) * math.pi * d ** 3 / 6 * GRAVITY
    v_stokes = weight / (3 * math.pi * air_viscosity * d)

    def balance(v):
        re = air_density * d * v / air_viscosity
        return 3 * math.pi * air_viscosity * d * cdre(drag, re) / 24 * v - weight

    return brentq(balance, 1e-12 * v_stokes, v_stokes, xtol=1e-14 * v_stokes, rtol=1e-12)


def elutriation_d50(upflow, density=COAL_DENSITY, air_density=AIR_DENSITY,
                    air_viscosity=AIR_VISCOSITY, drag="sphere-drag"):
    """The diameter [m] whose terminal velocity equals ``upflow`` [m/s]: in a uniform up-flow every
    smaller particle rises (gravity elutriation alone)."""
    from scipy.optimize import brentq
    return math.exp(brentq(lambda s: terminal_velocity(math.exp(s), density, air_density,
                                                       air_viscosity, drag) - upflow,
                           math.log(1e-7), math.log(3e-3), xtol=1e-12))


def equilibrium_orbit_d50(flow=MillAirFlow(), density=COAL_DENSITY, air_density=AIR_DENSITY,
                          air_viscosity=AIR_VISCOSITY):
    """(d50 [m], r_o, u_r, u_θ): the equilibrium-orbit cut size at the outlet radius (Barth 1956),
    d50 = √(18 µ |u_r| r_o / (Δρ u_θ²)), with the classifier vortex's mean velocities there."""
    r = flow.geometry.outlet_radius
    ur, ut = flow.classifier_velocities(r)
    d50 = math.sqrt(18 * air_viscosity * abs(ur) * r / ((density - air_density) * ut * ut))
    return d50, r, ur, ut


def _crossing(sizes, T, level):
    """The size where T first rises through ``level``, linear in log d; None if not bracketed."""
    for a, b, ta, tb in zip(sizes[:-1], sizes[1:], T[:-1], T[1:]):
        if ta < level <= tb:
            f = (level - ta) / (tb - ta)
            return math.exp(math.log(a) + f * (math.log(b) - math.log(a)))
    return None


def cut_size(sizes, coarse):
    """(d50, sharpness κ = d25/d75) of a coarse-fraction curve T(d) at increasing ``sizes``;
    None where T does not cross the level."""
    d25, d50, d75 = (_crossing(list(sizes), list(coarse), q) for q in (0.25, 0.5, 0.75))
    return d50, (d25 / d75 if d25 and d75 else None)


def grade_efficiency(flow=MillAirFlow(), sizes=None, particles=200, seed=0, t_limit=5.0,
                     density=COAL_DENSITY, air_density=AIR_DENSITY, air_viscosity=AIR_VISCOSITY,
                     contact="impulse", dt=5e-5, runs=None):
    """The first-pass grade efficiency (module docstring) at ``sizes`` [m] (default 12 sizes
    1–300 µm): ``{"rows": [{diameter_m, passed_fraction, coarse_fraction, stderr, passed,
    rejected, undecided, particles}], "d50_m", "sharpness"}``. ``runs``: a list that receives
    the :class:`.tracking.MillRun` of each size (e.g. to count particle-steps)."""
    sizes = list(sizes) if sizes is not None else list(np.geomspace(1e-6, 3e-4, 12))
    rows = []
    for d in sizes:
        run = track_mill(flow, diameter=d, density=density, particles=particles, seed=seed,
                         t_end=t_limit, dt=dt, contact=contact, air_density=air_density,
                         air_viscosity=air_viscosity, snapshot_times=(), stop_at_fate=True)
        if runs is not None:
            runs.append(run)
        n = run.n
        passed = int(np.sum(run.fate == FATE_PASSED))
        rejected = int(np.sum(run.fate == FATE_REJECTED))
        P = passed / n
        rows.append({"diameter_m": float(d), "passed_fraction": P, "coarse_fraction": 1.0 - P,
                     "stderr": math.sqrt(P * (1.0 - P) / n), "passed": passed,
                     "rejected": rejected, "undecided": n - passed - rejected, "particles": n})
    d50, sharp = cut_size(sizes, [r["coarse_fraction"] for r in rows])
    return {"rows": rows, "d50_m": d50, "sharpness": sharp, "t_limit_s": t_limit,
            "particles": particles, "seed": seed}


def size_fraction_study(flow=MillAirFlow(), sizes=SEED_SIZES, particles=360, seed=0,
                        t_end=0.72, snapshot_times=SEED_SNAPSHOTS, density=COAL_DENSITY,
                        air_density=AIR_DENSITY, air_viscosity=AIR_VISCOSITY, contact="impulse",
                        dt=5e-5, runs=None, frame_step=None):
    """The paper's study (§4): each size injected alone at the inlet, tracked for ``t_end``, the
    escaped fraction counted then (fig. 7), and where the particles are at ``snapshot_times``
    (figs. 3–6): per size ``{diameter_m, escaped_fraction, stderr, zones: {time: {zone:
    fraction}}, recirculated_fraction (entered the recirculation channel or fell back down the
    duct after reaching the classifier), classifier_entries, impacts_per_particle}``. ``runs``: a
    list that receives the :class:`.tracking.MillRun` of each size (for plots); ``frame_step``
    [s]: its runs also record every particle's position and velocity every ``frame_step`` from
    0 to ``t_end`` (the paths of :class:`PathFrames`; a whole number of flow steps)."""
    wanted = {float(s) for s in snapshot_times}
    times = sorted(wanted)
    if frame_step is not None:
        k = round(frame_step / dt)
        if k < 1 or abs(frame_step - k * dt) > 1e-9 * frame_step:
            raise ValueError("frame_step must be a whole number of flow steps dt")
        times = sorted(wanted | {round(j * k * dt, 12) for j in range(int(t_end / (k * dt)) + 1)})
    out = []
    for d in sizes:
        run = track_mill(flow, diameter=d, density=density, particles=particles, seed=seed,
                         t_end=t_end, dt=dt, contact=contact, air_density=air_density,
                         air_viscosity=air_viscosity, snapshot_times=tuple(times))
        if runs is not None:
            runs.append(run)
        n = run.n
        P = run.passed_fraction()
        zones = {}
        for s, pos in run.snapshots.items():
            if s not in wanted:
                continue
            counts = {z: 0 for z in ZONE_OF}
            inside = np.isfinite(pos[:, 0])
            for p in pos[inside]:
                counts[_zone_at(flow.geometry, p[0], p[2])] += 1
            counts = {z: c / n for z, c in counts.items()}
            counts["outlet"] = float(np.mean(~inside))
            zones[f"{s:g}"] = counts
        out.append({"diameter_m": float(d), "escaped_fraction": P,
                    "stderr": math.sqrt(P * (1 - P) / n), "particles": n, "zones": zones,
                    "recirculated_fraction": float(np.mean(run.fate == FATE_REJECTED)),
                    "classifier_entries": float(run.classifier_entries.mean()),
                    "impacts_per_particle": float(run.impacts.mean())})
    return out


class PathFrames:
    """The recorded paths of several runs as one set of particles (what
    :func:`fullmodels.dem.output.write_vtk` draws): ``times`` (nrec,), ``positions`` and
    ``velocities`` (nrec, n, 3), NaN once a particle has left; the particles of run k are
    ``first[k]`` to ``first[k] + n_k - 1``. The runs must share their recorded times (e.g.
    :func:`size_fraction_study` with ``frame_step``)."""

    def __init__(self, runs):
        self.times = np.array(sorted(runs[0].snapshots))
        self.positions = np.concatenate([np.stack([r.snapshots[t] for t in self.times])
                                         for r in runs], axis=1)
        self.velocities = np.concatenate([np.stack([r.snapshot_velocities[t]
                                                    for t in self.times]) for r in runs], axis=1)
        self.first = [int(x) for x in np.cumsum([0] + [r.n for r in runs[:-1]])]


def _zone_at(geometry, x, z):
    for zone in ("G", "D", "R", "C"):
        x0, x1, z0, z1 = geometry.box(zone)
        if x0 <= x <= x1 and z0 <= z <= z1:
            return zone
    return "C" if z > geometry.duct_top else "G"


def operating_sweep(air_flows=(3.0, 5.0, 8.0), speeds_rpm=(800.0, 1000.0, 1250.0), sizes=None,
                    particles=40, seed=1, t_limit=5.0, **kw):
    """The grade efficiency at every air flow (at 1000 rpm) and every flywheel speed (at the
    default air flow, 5 m³/s): ``[{air_flow_m3_per_s, speed_rpm, d50_m, sharpness,
    equilibrium_orbit_d50_m, elutriation_d50_m, rows}]``."""
    points = [(q, 1000.0) for q in air_flows] + [(5.0, n) for n in speeds_rpm
                                                  if (5.0, n) not in [(q, 1000.0)
                                                                      for q in air_flows]]
    out = []
    for q, n in points:
        flow = MillAirFlow(air_flow=q, speed_rpm=n)
        ge = grade_efficiency(flow, sizes=sizes, particles=particles, seed=seed,
                              t_limit=t_limit, **kw)
        out.append({"air_flow_m3_per_s": q, "speed_rpm": n, "d50_m": ge["d50_m"],
                    "sharpness": ge["sharpness"],
                    "equilibrium_orbit_d50_m": equilibrium_orbit_d50(flow)[0],
                    "elutriation_d50_m": elutriation_d50(flow.duct_velocity),
                    "rows": ge["rows"]})
    return out
