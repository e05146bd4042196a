"""Zhou et al. (2016), figs. 4-6: the G = 20 Pa and 200 Pa particles at r1 = 60, r2 = 120 um,
E = 30 kV/m, r_p = 10 um, starting 10 um above the lower wall (d_p read as the gap).

The paper: the soft particle stays near the lower wall and leaves through the lower outlet, the
stiff one crosses the centre line and leaves through the upper outlet (its spanwise velocity after
the throat positive, fig. 6b). Our model, on the layout inferred in docs/electrokinetic.md:
1. the softer particle exits nearer the wall it started from than the stiffer one, by more than
   their uncertainties (the paper's qualitative ordering): checked;
2. the stiff particle leaves through the upper outlet: NOT reproduced (both leave through the
   lower one), a strict expected failure with the measured numbers, so that a change of model or
   layout that agrees shows up. Never tuned toward the paper.
"""
import pytest


from fullmodels.electrokinetic.meshing import gmsh_available  # noqa: E402

pytestmark = pytest.mark.skipif(not gmsh_available(), reason="gmsh (optional extra) not importable")

from fullmodels.electrokinetic import geometry, trajectory  # noqa: E402

# Uncertainty of one exit position at the default resolution (mesh 25 um / 2 um at the particle,
# 10 um steps): the largest change of either particle's exit position under halving the step and
# refining the mesh (docs/electrokinetic.md, "Mesh and step convergence of the exit position").
EXIT_UNCERTAINTY = 1.0e-6


@pytest.fixture(scope="module")
def pair():
    device = geometry.SortingDevice(r1=60e-6, r2=120e-6)
    return {G: trajectory.particle_trajectory(device, 10e-6, (-160e-6, 20e-6), 30e3, h=25e-6,
                                              h_particle=2e-6, step=10e-6, shear_modulus=G)
            for G in (20.0, 200.0)}


@pytest.mark.validation
def test_softer_particle_exits_nearer_the_wall_it_started_from(pair):
    soft, stiff = pair[20.0], pair[200.0]
    assert soft.exit_position_m < stiff.exit_position_m - 2 * EXIT_UNCERTAINTY, \
        (soft.exit_position_m, stiff.exit_position_m)
    assert max(soft.deformation) > 5 * max(stiff.deformation)


@pytest.mark.validation
@pytest.mark.xfail(strict=True, reason="both particles leave through the lower outlet on our inferred "
                                       "layout (exit 65.7 and 68.5 um above the floor, divider at "
                                       "130 um; docs/electrokinetic.md); the paper's stiff one, the upper")
def test_stiff_particle_leaves_through_the_upper_outlet(pair):
    # after the throat the paper's stiff particle moves up (fig. 6b, v > 0)
    assert pair[200.0].outlet == "upper" and pair[20.0].outlet == "lower"
