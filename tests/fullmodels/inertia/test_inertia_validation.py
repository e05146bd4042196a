"""Slow checks of the inertial-lift model against published lift profiles (pytest -m validation).

The full level of ``inertia-slit-equilibrium`` is computed once (``run_cases(reuse=True)``) and
serves every test here; numbers are recorded in docs/inertia.md. Run with ``-s`` to see them.
"""
import json

import pytest

from fullmodels.verification import run_cases
from fullmodels.verification.inertia_cases import (HOOD_AR8_C4, PROFILE_POINTS, PROFILE_TOLERANCE,
                                                   REFERENCE, TOLERANCE)

pytestmark = pytest.mark.validation


@pytest.fixture(scope="module")
def full():
    r = run_cases(["inertia-slit-equilibrium"], "full", reuse=True)[0]
    print(json.dumps(r.to_json(), indent=1, default=str))
    return r


def test_slit_equilibrium_small_sphere_limit(full):
    """Equilibrium of a small sphere in plane Poiseuille flow: 0.6 of the half-width (Ho & Leal
    1974; Vasseur & Cox 1976), tolerance 5 % (the case's). The quadratic extrapolation through the
    three smallest radii must agree with the line within the same tolerance (the extrapolation is
    not the dominant error), and the finite-size equilibria move toward the wall as a decreases
    (the trend of Hood, Lee & Roper 2015: larger particles focus nearer the centre)."""
    s = full.computed["equilibrium_over_half_width"]
    assert abs(s - REFERENCE) <= TOLERANCE * REFERENCE
    quad = full.details["quadratic_extrapolation"]
    assert abs(quad - s) <= TOLERANCE * REFERENCE
    sizes = sorted(full.details["sizes"], key=lambda d: d["radius"])
    roots = [d["equilibrium"] for d in sizes]
    assert all(x > y for x, y in zip(roots, roots[1:])), roots


@pytest.mark.xfail(strict=True, reason="the extrapolated FCM lift amplitude is 20-40 % below the "
                   "Hood (2017) leading-order table (docs/inertia.md: 3.9 / 4.7 / 2.9 against "
                   "4.9 / 6.0 / 5.0 at s = 0.25 / 0.375 / 0.5)")
def test_slit_profile_shape_against_the_leading_order_table(full):
    """c₄(s) extrapolated to a → 0 (line through the two smallest radii) against the Hood (2017)
    aspect-ratio-8 mid-plane column (the slit's leading-order lift, Ho & Leal 1974 computed by Hood,
    Lee & Roper 2015's method), at s = 0.25, 0.375, 0.5: |c₄ − C4| ≤ 15 % of max |C4|."""
    peak = max(abs(v) for v in HOOD_AR8_C4.values())
    prof = full.details["c4_extrapolated"]
    errors = {s: abs(prof[s]["line_two_smallest"] - HOOD_AR8_C4[s]) / peak for s in PROFILE_POINTS}
    print("profile errors / peak:", errors)
    assert max(errors.values()) <= PROFILE_TOLERANCE
