"""A soft particle at one position: the quasi-static shape and the free motion of that shape.

Zhou et al. (2016, §2.3, eqs. 12-14) deform an incompressible neo-Hookean particle by the Maxwell
stress and the fluid stress. Here (docs/electrokinetic.md, "Soft particle"):

1. the fluid domain is meshed around the current shape (a :func:`~.geometry.fourier_hole`),
2. the potential is solved and the Maxwell traction sigma_E . n_p sampled at the facet quadrature
   points of the particle surface, each weighted by its arc length (point forces at the points'
   reference angles, the parameters of the Fourier curve),
3. the traction of the fluid (-p I + 2 mu E(u)) . n_p from the last flow solve is added (it is
   ~1e-3 of the Maxwell traction at the seed's operating point, mu U / r_p against eps E^2 / 2,
   so it is lagged by one flow solve instead of iterated),
4. :class:`~.elastic_disc.NeoHookeanDisc` finds the equilibrium under that load (a dead load on
   the reference circle),
5. repeat from 1 with the new shape until the surface moves by less than ``tol`` particle radii
   between iterations (or, after ``max_iter`` iterations, by less than the re-meshing noise floor,
   max(1e-3 radii, 2 % of the displacement): counted in ``SoftState.converged``) (a fixed point: the converged shape carries the traction of its own deformed
   surface; the contraction factor is of order eps E^2 / G, so a few iterations suffice).

The flow is then solved on the last mesh (the shape used there differs from the fixed point by
less than ``tol``): rigid motion of the deformed shape plus Smoluchowski slip on it, force- and
torque-free (:func:`~.model.solve_state`). The shape's own rate of change along the path is
neglected (quasi-static; its relaxation time mu/G is ~1e-3 of the transit time).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import geometry, meshing, potential
from .discretisation import Discretisation
from .elastic_disc import DiscShape, SurfaceLoad
from .model import solve_state

MODES = 12                                # Fourier modes of the load and of the surface
NOISE_FLOOR = 1e-3                        # radii: surface change accepted after max_iter


@dataclass
class SoftState:
    """Converged shape at one position, the free motion of that shape and the loop's cost."""

    shape: DiscShape
    surface: tuple                        # (cos, sin) coefficients (M + 1, 2) of the displacement
    state: object                         # the :class:`~.model.State` on the last mesh
    fluid_load: SurfaceLoad               # the fluid's traction here (lagged into the next load)
    iterations: int
    deformation: float                    # Taylor D of the surface
    converged: bool = True                # False: stopped at the re-meshing noise floor

    @property
    def velocity(self):
        return self.state.motion.velocity

    @property
    def angular_velocity(self):
        return self.state.motion.angular_velocity

    @property
    def dep(self):
        return self.state.dep

    @property
    def elements(self):
        return self.state.disc.tagged.n_elements


def surface_modes(shape, modes=MODES):
    """Fourier coefficients (cos, sin), each (modes + 1, 2), of the boundary displacement of a
    :class:`DiscShape` (least squares over its boundary nodes, which are nearly equally spaced)."""
    th = shape.theta
    m = np.arange(modes + 1)
    A = np.hstack([np.cos(np.multiply.outer(th, m)), np.sin(np.multiply.outer(th, m[1:]))])
    coef, *_ = np.linalg.lstsq(A, shape.boundary_displacement, rcond=None)
    cos = coef[: modes + 1]
    sin = np.vstack([np.zeros((1, 2)), coef[modes + 1:]])
    return cos, sin


def zero_surface(modes=MODES):
    return np.zeros((modes + 1, 2)), np.zeros((modes + 1, 2))


def _facet_basis(disc, element):
    from skfem import FacetBasis

    tagged = disc.tagged
    return FacetBasis(tagged.mesh, element, facets=tagged.boundaries["particle"], intorder=6)


def maxwell_point_forces(disc, phi, permittivity):
    """Maxwell traction sigma_E . n_p (Zhou et al. 2016, eq. 14) times arc length at the facet
    quadrature points of the particle surface: (points (n, 2), forces (n, 2))."""
    fb = _facet_basis(disc, disc.scalar.elem)
    g = fb.interpolate(phi).grad                       # (2, nf, nq)
    E = -g
    n = -fb.normals                                    # out of the particle
    En = E[0] * n[0] + E[1] * n[1]
    half = 0.5 * (E[0] ** 2 + E[1] ** 2)
    t = permittivity * (E * En - half * n)
    return _flatten(fb, t)


def fluid_point_forces(disc, motion, viscosity):
    """Fluid traction (-p I + mu (grad u + grad u^T)) . n_p times arc length at the particle's
    facet quadrature points: (points, forces)."""
    fv = _facet_basis(disc, disc.vector.elem)
    fp = fv.with_element(disc.pressure.elem)
    gu = fv.interpolate(motion.velocity_field).grad    # (2, 2, nf, nq)
    p = np.asarray(fp.interpolate(motion.pressure))
    n = -fv.normals
    s = viscosity * (gu + np.swapaxes(gu, 0, 1))
    t = np.stack([s[0, 0] * n[0] + s[0, 1] * n[1] - p * n[0],
                  s[1, 0] * n[0] + s[1, 1] * n[1] - p * n[1]])
    return _flatten(fv, t)


def _flatten(fb, traction):
    ds = fb.dx                                         # quadrature weight x facet Jacobian
    x = np.asarray(fb.global_coordinates())            # (2, nf, nq)
    pts = x.reshape(2, -1).T
    forces = (traction * ds).reshape(2, -1).T
    return pts, forces


def load_from_points(hole, points, forces, modes=MODES):
    """:class:`SurfaceLoad` of point forces on the deformed surface ``hole`` (its pieces give each
    point's reference angle)."""
    theta = geometry.on_nearest_segment(hole, points, "parameter", np.empty(len(points)))
    return SurfaceLoad.from_point_forces(np.mod(theta, 2 * np.pi), forces, modes)


def _elastic_shape(disc, load, previous_load, previous_shape):
    """The disc's equilibrium under ``load``, warm-started from the previous shape; if Newton
    fails there, under ``previous_load + w (load - previous_load)`` for w = 1/2, then 1/4 (from no
    load at the first iteration): an under-relaxed step of the shape loop, whose fixed point is the
    same. Why: the dead-load problem the loop solves at each iterate can lose uniqueness. At a
    campaign point (G = 16.9 Pa, r_p = 8.26 um) the lowest eigenvalue of the disc's constrained
    tangent, followed along the iterate's load from zero, fell 8-fold between 0.9 and 0.99 of it
    and crossed zero near 1.0 (near 0.95 on a disc mesh one refinement finer, so not a mesh
    artefact), and Newton cannot converge at a singular tangent; the coupled shape, whose traction
    follows the shape, need not sit there. Returns ``(shape, applied load)``."""
    try:
        return disc.solve(load, initial=previous_shape), load
    except RuntimeError as exc:
        failure = exc
    base_cos = 0.0 if previous_load is None else previous_load.cos
    base_sin = 0.0 if previous_load is None else previous_load.sin
    for weight in (0.5, 0.25):
        mixed = SurfaceLoad(base_cos + weight * (load.cos - base_cos),
                            base_sin + weight * (load.sin - base_sin))
        try:
            return disc.solve(mixed, initial=previous_shape), mixed
        except RuntimeError:
            pass
    raise failure


def soft_state(domain_with, props, disc, centre, h, h_particle, dirichlet=None, inlet_field=None,
               far_field=False, surface=None, fluid_load=None, tol=1e-4, max_iter=12,
               include_dep=True):
    """The quasi-static shape and free motion of the neo-Hookean particle ``disc``
    (:class:`~.elastic_disc.NeoHookeanDisc`) at ``centre`` (module docstring).

    ``domain_with(hole)`` returns the fluid :class:`~.geometry.Domain` around a particle hole
    (e.g. the sorter's; it may raise ``ValueError`` when the particle does not fit); ``dirichlet``,
    ``inlet_field`` and ``far_field`` are the potential and flow ends of :func:`~.model.solve_state`.
    ``surface`` and ``fluid_load`` carry the previous position's shape and fluid traction (warm
    start). Raises ``RuntimeError`` when the shape does not converge in ``max_iter`` iterations
    (surface change below ``tol`` particle radii between iterations)."""
    R = disc.radius
    cos, sin = surface if surface is not None else zero_surface()
    shape = applied = None
    converged = True
    for it in range(1, max_iter + 1):
        hole = geometry.fourier_hole(centre, R, cos, sin)
        tagged = meshing.load_or_build(domain_with(hole), h, h_particle, 4.0)
        dsc = Discretisation(tagged)
        if inlet_field is not None:
            phi = potential.solve_potential(dsc, {"outlet": 0.0}, {"inlet": inlet_field})
        else:
            phi = potential.solve_potential(dsc, dirichlet)
        pts, f = maxwell_point_forces(dsc, phi, props.permittivity)
        load = load_from_points(hole, pts, f)
        if fluid_load is not None:
            load = SurfaceLoad(load.cos + fluid_load.cos, load.sin + fluid_load.sin)
        shape, applied = _elastic_shape(disc, load, applied, shape)
        new_cos, new_sin = surface_modes(shape)
        change = float(np.abs(np.concatenate([new_cos - cos, new_sin - sin])).max()) / R
        if change < tol:
            break
        if it == max_iter:
            # Each iteration meshes anew, so the traction carries mesh-to-mesh noise; on a
            # strongly deformed particle that noise alone can move the surface by a few 1e-4
            # radii. Accept the last meshed shape when the change is within the noise floor
            # (NOISE_FLOOR radii, or 2 % of the displacement), counted as not converged.
            amplitude = float(np.abs(np.concatenate([new_cos, new_sin])).sum()) / R
            if change < max(NOISE_FLOOR, 0.02 * amplitude):
                converged = False
                break
            raise RuntimeError(f"soft particle shape did not converge at {tuple(centre)} in "
                               f"{max_iter} iterations (surface change {change:.2e} radii, "
                               f"displacement {amplitude:.2e} radii)")
        cos, sin = new_cos, new_sin
    state = solve_state(tagged, props, tuple(centre), dirichlet=dirichlet, inlet_field=inlet_field,
                        far_field=far_field, include_dep=include_dep, disc=dsc, phi=phi)
    fpts, ff = fluid_point_forces(state.disc, state.motion, props.viscosity)
    return SoftState(shape=shape, surface=(cos, sin), state=state,
                     fluid_load=load_from_points(hole, fpts, ff), iterations=it,
                     deformation=shape.taylor_deformation(R), converged=converged)
