"""Quasi-static trajectory of a rigid or soft particle through the sorter, re-meshed at every position.

At zero Reynolds number the particle's velocity is a function of its position alone (Zhou et al.
2016 keep the unsteady term of eq. 6, but rho a U / mu ~ 1e-5 here), so the path solves
dc/dt = U(c) with U from :func:`~.model.solve_state` on a fresh gmsh mesh around the particle at c
(no ALE mesh motion is needed). Integration: explicit midpoint rule (second order) with a step
length fixed in space, dt = step / |U|.

With a shear modulus the particle is the incompressible neo-Hookean disc of Zhou et al. (2016,
eqs. 12-14): at each position its quasi-static shape under the Maxwell and fluid tractions comes
from :func:`~.soft_particle.soft_state`, warm-started from the previous position's shape. Without
one it is rigid (the limit G -> infinity).
The inlet potential phi0 is set so that the channel field upstream, without the particle, equals
the requested field (the paper's "electric field intensity in the channel").
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import geometry, meshing, potential
from .discretisation import Discretisation
from .model import Electrokinetics, solve_state


@dataclass
class Trajectory:
    """Times (s), centres (m) and velocities (m/s) along the path; outcome at the outlet plane."""

    t: list = field(default_factory=list)
    centres: list = field(default_factory=list)
    velocities: list = field(default_factory=list)
    outlet: str = None
    exit_position_m: float = None        # from the lower (outlet-floor) wall at the outlet plane
    phi0: float = None
    solves: int = 0
    elements: list = field(default_factory=list)
    shear_modulus: float = None          # None: rigid
    deformation: list = field(default_factory=list)     # Taylor D at each position (soft)
    surfaces: list = field(default_factory=list)        # (cos, sin) modes at each position (soft)
    shape_iterations: int = 0            # potential + elastic solves of the shape loops (soft)
    wall_contacts: int = 0               # positions held at the minimum gap from a wall
    shape_noise_stops: int = 0           # positions whose shape stopped at the noise floor (soft)


def channel_potential(device, phi0, h):
    """The potential of the device without a particle for inlet potential ``phi0``: (disc, phi)."""
    disc = Discretisation(meshing.load_or_build(device.domain(), h))
    return disc, potential.solve_potential(disc, _ends(phi0))


def inlet_potential(device, channel_field, h):
    """phi0 giving the uniform field ``channel_field`` in the inlet channel without a particle."""
    disc, phi = channel_potential(device, 1.0, h)
    return channel_field / potential.mean_field(disc, phi, "inlet")


def _ends(phi0):
    return {"inlet": phi0, "outlet_lower": 0.0, "outlet_upper": 0.0}


def rigid_state_at(device, props, radius, centre, phi0, h, h_particle, include_dep=True):
    """The rigid particle's :class:`~.model.State` at ``centre`` on a fresh mesh."""
    if not device.contains_disc(centre, radius):
        raise ValueError(f"particle at {tuple(centre)} (radius {radius}) touches or leaves the channel")
    domain = device.domain(geometry.circle_hole(tuple(centre), radius), tuple(centre))
    tagged = meshing.load_or_build(domain, h, h_particle, 4.0)
    return solve_state(tagged, props, tuple(centre), dirichlet=_ends(phi0), include_dep=include_dep)


def velocity_at(device, props, radius, centre, phi0, h, h_particle, include_dep=True):
    """Free rigid particle's velocity at ``centre`` (fresh mesh); returns (U (2,), n_elements)."""
    state = rigid_state_at(device, props, radius, centre, phi0, h, h_particle, include_dep)
    return state.motion.velocity, state.disc.tagged.n_elements


def soft_state_at(device, props, disc, centre, phi0, h, h_particle, include_dep=True, **carried):
    """The neo-Hookean particle ``disc``'s :class:`~.soft_particle.SoftState` at ``centre``."""
    from . import soft_particle

    return soft_particle.soft_state(lambda hole: _device_domain(device, hole, centre), props, disc,
                                    centre, h, h_particle, dirichlet=_ends(phi0),
                                    include_dep=include_dep, **carried)


def _device_domain(device, hole, centre):
    """The sorter around a (deformed) particle hole; ``ValueError`` when it does not fit."""
    reach = max(float(np.hypot(*(seg.points(np.linspace(seg.t0, seg.t1, 33))
                                 - np.asarray(centre)).T).max()) for seg in hole)
    if not device.contains_disc(centre, reach):
        raise ValueError(f"deformed particle at {tuple(centre)} (reach {reach:.3g} m) touches or "
                         "leaves the channel")
    return device.domain(hole, tuple(centre))


MIN_GAP = 0.1                            # least wall gap, in particle radii (hard contact)
# The path ends this far before the outlet plane, 300 um into the divided outlet channels, where
# the flow is uniform and the particle no longer moves across; nearer, a small particle's last
# step could reach the open end, and the mesh between them degrades.
STOP_BEFORE_OUTLET = 100e-6


def particle_trajectory(device, radius, start, channel_field, props=None, h=20e-6,
                        h_particle=None, step=10e-6, max_steps=200, include_dep=True, stop_x=None,
                        shear_modulus=None, progress=None, min_gap=MIN_GAP):
    """Integrate the path from ``start`` until the centre passes ``stop_x`` (default:
    :data:`STOP_BEFORE_OUTLET` before the outlet plane). ``shear_modulus`` (Pa) makes the particle a neo-Hookean disc; None
    keeps it rigid. The outlet is the side of the divider's centre line the particle is on there;
    the exit position is measured from the outlet floor. ``progress(x)`` is called at every
    position (for a progress bar).

    A step that would bring the particle's surface closer than ``min_gap`` particle radii to a
    wall (e.g. onto the divider's tip) is ended at that gap instead, the centre moved back along
    the wall normal: a frictionless hard contact. The gap's lubrication film is not resolved by
    the mesh (its particle elements are r_p/5), and a touching particle cannot be meshed, so the
    particle then slides along the wall, as a DEM contact of infinite stiffness would make it.
    ``Trajectory.wall_contacts`` counts such positions (docs/electrokinetic.md)."""
    from .elastic_disc import NeoHookeanDisc

    props = props or Electrokinetics()
    h_particle = h_particle or radius / 10.0
    stop_x = device.x_outlet - STOP_BEFORE_OUTLET if stop_x is None else stop_x
    phi0 = inlet_potential(device, channel_field, h)
    out = Trajectory(phi0=float(phi0), shear_modulus=shear_modulus)
    disc = None if shear_modulus is None else NeoHookeanDisc(radius, shear_modulus)
    carried = {"surface": None, "fluid_load": None}

    def velocity(c, record):
        if disc is None:
            u, n = velocity_at(device, props, radius, c, phi0, h, h_particle, include_dep)
            if record:
                out.elements.append(n)
            return u
        st = soft_state_at(device, props, disc, c, phi0, h, h_particle, include_dep, **carried)
        carried.update(surface=st.surface, fluid_load=st.fluid_load)
        out.shape_iterations += st.iterations
        out.shape_noise_stops += not st.converged
        if record:
            out.elements.append(st.elements)
            out.deformation.append(st.deformation)
            out.surfaces.append(np.concatenate(st.surface).tolist())
        return st.velocity

    def clear(c):
        reach = radius * (1.0 + (out.deformation[-1] if out.deformation else 0.0))
        c, moved = device.keep_clear(c, reach, min_gap * radius)
        out.wall_contacts += moved
        return c

    c = np.asarray(start, float)
    t = 0.0
    for _ in range(max_steps):
        u1 = velocity(c, True)
        out.t.append(t)
        out.centres.append(c.tolist())
        out.velocities.append(u1.tolist())
        if progress is not None:
            progress(float(c[0]))
        if c[0] >= stop_x:
            break
        dt = step / np.hypot(*u1)
        mid = clear(c + 0.5 * dt * u1)
        u2 = velocity(mid, False)
        out.solves += 2
        c = clear(c + dt * u2)
        t += dt
    else:
        raise RuntimeError(f"trajectory did not reach x = {stop_x} in {max_steps} steps")
    y = out.centres[-1][1]
    out.outlet = "upper" if y > device.divider_centre else "lower"
    out.exit_position_m = float(y - device.outlet_floor)
    out.solves += 1
    return out


def rigid_trajectory(device, radius, start, channel_field, **kwargs):
    """:func:`particle_trajectory` of the rigid particle (no shear modulus)."""
    return particle_trajectory(device, radius, start, channel_field, shear_modulus=None, **kwargs)
