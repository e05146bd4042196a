"""The soft (neo-Hookean) particle at single positions in the sorter (meshed on the fly: gmsh)."""
import numpy as np
import pytest

from fullmodels.electrokinetic.meshing import gmsh_available  # noqa: E402

pytestmark = pytest.mark.skipif(not gmsh_available(), reason="gmsh (optional extra) not importable")

from fullmodels.electrokinetic import geometry, trajectory  # noqa: E402
from fullmodels.electrokinetic.elastic_disc import NeoHookeanDisc  # noqa: E402
from fullmodels.electrokinetic.model import Electrokinetics  # noqa: E402

DEVICE = geometry.SortingDevice(r1=60e-6, r2=120e-6)
RADIUS, H = 10e-6, 25e-6
ABOVE_ARC = (-30e-6, 75e-6)


@pytest.fixture(scope="module")
def phi0():
    return trajectory.inlet_potential(DEVICE, 30e3, H)


@pytest.fixture(scope="module")
def states(phi0):
    props = Electrokinetics()
    out = {G: trajectory.soft_state_at(DEVICE, props, NeoHookeanDisc(RADIUS, G), ABOVE_ARC, phi0, H,
                                       RADIUS / 5) for G in (20.0, 200.0)}
    out["rigid"] = trajectory.rigid_state_at(DEVICE, props, RADIUS, ABOVE_ARC, phi0, H, RADIUS / 5)
    return out


def test_deformation_scales_with_the_maxwell_stress_over_the_modulus(states):
    """Above the rising arc the local field is ~1.5-2x the channel's 30 kV/m, so D is a few times
    eps E^2/(3G) = 1.06e-2 (G = 20 Pa); a tenfold modulus gives a tenfold smaller D (linear range,
    within the 10 % the nonlinearity and the shape's own field correction allow)."""
    d20, d200 = states[20.0].deformation, states[200.0].deformation
    assert 0.01 < d20 < 0.1
    assert d20 / d200 == pytest.approx(10.0, rel=0.1)
    assert states[20.0].iterations <= 6


def test_softer_particle_is_lifted_less_by_dep(states):
    """The Maxwell stress stretches the particle along the field (here along the wall), which
    weakens its negative DEP away from the wall (Zhou et al. 2016, fig. 3; the ellipse ratio of
    ek-dep-cylinder): the soft particle's upward velocity is smaller (measured 2.3 %), by more
    than the coarse mesh's 0.7 % scatter (docs/electrokinetic.md), while the stiff one is within
    that scatter of the rigid particle."""
    up = {k: float((s.velocity if k != "rigid" else s.motion.velocity)[1]) for k, s in states.items()}
    assert up[20.0] < (1 - 0.01) * up[200.0]
    assert up[200.0] == pytest.approx(up["rigid"], rel=0.007)


def test_fluid_traction_is_small_against_the_maxwell_stress(states):
    """mu U / r_p ~ 2e-4 Pa against eps E^2/2 ~ 0.3-1 Pa: the lagged fluid load is ~1e-3 of the
    Maxwell load, and their net forces balance (force-free particle): the fluid's net force is
    minus the DEP force within 2 % (pointwise tractions against the residual form)."""
    st = states[20.0]
    fluid = st.fluid_load.net_force
    assert np.hypot(*fluid) == pytest.approx(np.hypot(*st.dep[:2]), rel=0.02)
    assert np.dot(fluid, st.dep[:2]) < 0


def test_short_soft_trajectory_records_the_shape():
    tr = trajectory.particle_trajectory(DEVICE, RADIUS, (-200e-6, 20e-6), 30e3, h=H,
                                        h_particle=RADIUS / 5, step=8e-6, stop_x=-195e-6,
                                        shear_modulus=20.0)
    assert len(tr.t) == 2 and len(tr.deformation) == 2 and len(tr.surfaces) == 2
    assert all(0.0 < d < 0.05 for d in tr.deformation)
    assert tr.shear_modulus == 20.0 and tr.shape_iterations >= 3
