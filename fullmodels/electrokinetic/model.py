"""One electrokinetic state: potential, slip data, DEP force and the free particle's velocity.

Material constants default to Zhou et al. (2016, §3): eps_f = 7.08e-10 F/m, mu = 1e-3 Pa s,
zeta_w = -60 mV, zeta_p = 20 mV. The Smoluchowski velocity scale is U0 = eps zeta_p E / mu.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import flow, potential
from .discretisation import Discretisation


@dataclass(frozen=True)
class Electrokinetics:
    """Fluid and interface properties (SI)."""

    permittivity: float = 7.08e-10
    viscosity: float = 1e-3
    zeta_wall: float = -60e-3
    zeta_particle: float = 20e-3

    def mobility(self, zeta):
        """Smoluchowski slip coefficient eps zeta / mu (u_slip = mobility * (I - nn) . grad phi)."""
        return self.permittivity * zeta / self.viscosity


@dataclass
class State:
    """Solution at one particle position/shape."""

    disc: Discretisation
    phi: np.ndarray
    dep: np.ndarray                      # Maxwell-stress force (Fx, Fy[, T]) on the particle
    motion: flow.ParticleMotion


def solve_state(tagged, props, centre, dirichlet=None, inlet_field=None, far_field=False,
                include_dep=True, wall_tags=("wall",), disc=None, phi=None):
    """Potential, DEP force and force/torque-free particle velocity on one mesh.

    ``dirichlet`` = {tag: phi} fixes the potential on the ends (the device: phi0 at the inlet, 0 at
    the outlets); ``inlet_field`` = E0 instead lets a uniform field E0 enter through "inlet" with
    phi = 0 on "outlet". ``far_field`` makes the ends Dirichlet for the velocity, carrying the
    undisturbed electro-osmotic plug u = eps zeta_w grad phi / mu (infinitely long channel, no net
    disturbance flux); otherwise the ends are traction-free (Zhou et al. 2016, eq. 8).
    ``disc`` and ``phi`` reuse a discretisation of ``tagged`` and its potential when the caller
    has them already (the soft particle's shape loop).
    """
    if disc is None:
        disc = Discretisation(tagged, axisymmetric=tagged.domain.axisymmetric)
    if phi is None and inlet_field is not None:
        phi = potential.solve_potential(disc, {"outlet": 0.0}, {"inlet": inlet_field})
    elif phi is None:
        phi = potential.solve_potential(disc, dirichlet)
    grad_phi = flow.projected_gradient(disc, phi)
    ends = [t for t in tagged.boundaries if t.startswith(("inlet", "outlet"))]
    fixed = list(wall_tags) + ["particle"] + (ends if far_field else [])
    stokes = flow.SlipStokes(disc, props.viscosity, fixed)
    data = np.zeros(disc.n_velocity)
    if far_field:
        # the plug on the end dofs: the wall slip there is the same uniform field's
        data += flow.slip_velocity(disc, grad_phi, {t: props.mobility(props.zeta_wall) for t in ends},
                                   tangential=False)
    walls = flow.slip_velocity(disc, grad_phi, {t: props.mobility(props.zeta_wall) for t in wall_tags})
    on_wall = np.concatenate(disc.vector_dofs(*wall_tags))
    data[on_wall] = walls[on_wall]
    data += flow.slip_velocity(disc, grad_phi, {"particle": props.mobility(props.zeta_particle)})
    dep = np.array(potential.maxwell_force(disc, phi, props.permittivity, centre))
    if disc.axisymmetric:
        dep = dep[1:2]
    external = dep if include_dep else np.zeros_like(dep)
    motion = flow.free_particle_motion(stokes, data, centre, external=external)
    return State(disc, phi, dep, motion)
