"""Square-duct inertial lift (pytest -m validation; 290 s at load average 2):
equilibria of a rigid sphere at the four face centres (stable) and on the diagonals (saddles), and the
face-centred position against the leading-order table of Hood, Lee & Roper (2015) (Hood 2017,
Zenodo 10.5281/zenodo.833532, file HoLeal_channel_AR1_Re1_mesh8_05-14-15.mat).

Reference numbers transcribed here (the mean of the table's two face-line columns, C4y at x = 0 and
C4x at y = 0, and of C5y/C5x): the sign change of C4 along the face line, the root of the quadratic
through the nodes 0.25, 0.3125, 0.375 H, is y = 0.354 H from the axis; with the O(a⁵) term,
C4 + (a/H) C5, it is 0.273 H at a/H = 0.075 and 0.250 H at a/H = 0.1. Tolerance 5 % (as for the
slit). By the square's symmetry the four face centres are one computation (the face line z = 0,
y > 0); the diagonal saddle likewise.
"""
import json

import pytest

from fullmodels.inertia.duct import duct_equilibria

pytestmark = pytest.mark.validation

FACE_C4 = 0.354
FACE_C4_C5 = {0.075: 0.273, 0.1: 0.250}
TOLERANCE = 0.05


@pytest.fixture(scope="module")
def duct():
    r = duct_equilibria()
    print(json.dumps(r, indent=1, default=str))
    return r


def test_face_centres_are_stable(duct):
    """Hood, Lee & Roper (2015): stable equilibria at the face centres (stable along the face line
    and pushed back to it across), at every size."""
    for d in duct["sizes"]:
        assert d["face"]["stable"], d["face"]


def test_diagonal_points_are_saddles(duct):
    """Hood, Lee & Roper (2015): the diagonal equilibria are saddles (stable along the diagonal,
    pushed off it across), at every size."""
    for d in duct["sizes"]:
        assert d["diagonal"]["saddle"], d["diagonal"]


@pytest.mark.xfail(strict=True, reason="extrapolated face position 0.327 H against 0.354 H (-7.6 %, "
                   "tolerance 5 %): docs/inertia.md")
def test_face_position_small_sphere_limit(duct):
    """Face-centred equilibrium extrapolated to a → 0 against the C4 root 0.354 H, tolerance 5 %."""
    assert abs(duct["face_a_to_0"] - FACE_C4) <= TOLERANCE * FACE_C4


@pytest.mark.xfail(strict=True, reason="0.299 / 0.290 H at a/H = 0.075 / 0.1 against 0.273 / 0.250 H: "
                   "FCM's finite-size shift of the face equilibrium is much smaller than the "
                   "rigid-sphere O(a^5) term of Hood, Lee & Roper (2015): docs/inertia.md")
def test_face_position_at_finite_size_against_the_a5_table(duct):
    """Face-centred equilibrium at a/H = 0.075 and 0.1 against the C4 + (a/H) C5 roots of the
    Hood (2017) table (0.273, 0.250 H), tolerance 5 %."""
    got = {d["radius"]: d["face"]["y"] for d in duct["sizes"]}
    assert all(abs(got[a] - ref) <= TOLERANCE * ref for a, ref in FACE_C4_C5.items()), got
