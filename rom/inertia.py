"""Is a migration query inside the inertialess physics of the master surfaces?

The master migration surfaces describe deformability-induced drift in Stokes flow. At a finite
channel Reynolds number a particle also feels the inertial (Segré–Silberberg) lift: the
shear-gradient lift pushes it away from the axis, the wall lift back, towards off-centre
equilibria. This module estimates that lift along the focusing path and compares it with the
surface's drift.

Numbers (lengths in units of the channel side H, velocities in units of the mean velocity ū):

- channel Reynolds number Re = ρ ū H / µ (:func:`channel_reynolds`);
- particle Reynolds number Re_p = Re β², β = D/H (:func:`particle_reynolds`);
- inertial lift on a neutrally buoyant rigid sphere of radius a = βH/2 at (y, z), to leading
  order in a/H (Hood, Lee & Roper 2015, the O(a⁴) term of their asymptotic lift force; the
  Ho & Leal (1974) regular-perturbation force of a small sphere, computed for the square channel):

      F_L = ρ U_m² a⁴ c₄(y, z) / H²,

  with U_m = κ ū the centreline velocity (κ = u(0, 0)/ū ≈ 2.0962, :mod:`rom.duct`) and the
  coefficient c₄ of the authors' published square-channel table (Hood 2017, Zenodo data set
  10.5281/zenodo.833532, file ``HoLeal_channel_AR1_Re1_mesh8_05-14-15.mat``, arrays C4x/C4y).
  With the Stokes drag 6πµa that the authors' own trajectory code divides by, the lift velocity
  is

      v_L / ū = c₄ κ² Re β³ / (48 π)                                            (1)

  (:func:`lift_velocity_diagonal`, on the diagonal y = z = r, where the focusing path runs).
- the largest ratio |v_L| / |v_y(r, r)| over the focusing path r ∈ [0.01 d, 0.9 d],
  d = (1 - β)/2, of this lift to the surface's deformability drift (:func:`inertia_check`), and
  the ``regime`` it falls into:

      ratio ≤ 0.1          "deformability"  inertial lift at most a tenth of the drift: below
                                            the surrogate's own focusing-length error (8 %)
      0.1 < ratio ≤ 1      "mixed"          inertia changes the answer noticeably (warning)
      ratio > 1            "inertial"       inertia dominates somewhere on the path; the
                                            particle is carried towards off-centre equilibria
                                            and L_focus does not describe it (refused unless
                                            extrapolating)

Validity of the estimate (said with every answer in ``docs/migration.md``): the O(a⁴) force is
the leading term of an expansion for small particles, a/H ≲ 0.2 (β ≲ 0.4; the data set's
notes: "results may be inaccurate for rsph > .2L"), and of a regular perturbation in the
particle Reynolds number, Re_p ≪ 1. The O(a⁵) correction of Hood et al. is comparable to the
leading term at β ≳ 0.2 and is left out (two releases of its table disagree), the particle's
own deformation-induced lift at finite Re is not included, and the wall-corrected mobility is
replaced by 6πµa. The ratio is therefore an order-of-magnitude regime indicator, which is what
the factor-10 band between the two thresholds allows for; it is not a correction of L_focus.
"""
from collections import namedtuple

import numpy as np

from .duct import centreline_to_mean
from .migration import START_FRACTION, STOP_FRACTION, available_distance

MIXED_RATIO = 0.1
INERTIAL_RATIO = 1.0
REGIMES = ("deformability", "mixed", "inertial")
UNCHECKED = "unchecked"

# Hood (2017) data set above: the leading-order lift coefficient c4 of a sphere in a square
# channel of side L on the 8 x 8 grid x, y in {0, 1/16, ..., 7/16} L (one quadrant), here its
# diagonal x = y. The table lists the x- and y-components separately (C4x[i, i], C4y[i, i]);
# by the diagonal symmetry they are one number, and they differ only by the discretisation
# (<= 0.34 at r = 0.25); we use their mean as the component along each axis.
_DIAG_R = np.arange(8) / 16.0
_DIAG_C4X = np.array([0.0, 2.47809713, 3.95835501, 3.43692346, 1.6345474,
                      -0.91925676, -2.47735576, -2.54737872])
_DIAG_C4Y = np.array([0.0, 2.46680193, 3.96380287, 3.68597065, 1.97263577,
                      -1.00654783, -2.19965898, -2.55752141])
_DIAG_C4 = 0.5 * (_DIAG_C4X + _DIAG_C4Y)
_PATH_POINTS = 161

InertiaCheck = namedtuple(
    "InertiaCheck",
    "reynolds_channel reynolds_particle inertial_to_deformability_ratio regime "
    "ratio_position thresholds")
InertiaCheck.__doc__ = (
    "Re, Re_p, the largest lift/drift ratio on the focusing path, the regime name, where on the "
    "path (r/d) the ratio peaks, and the thresholds {mixed, inertial}. Without a Reynolds number "
    "every number is None and the regime is 'unchecked'.")


def channel_reynolds(density, mean_velocity, height, viscosity):
    """Re = ρ ū H / µ of a square channel of side H (SI inputs)."""
    return density * mean_velocity * height / viscosity


def particle_reynolds(reynolds_channel, beta):
    """Re_p = Re β² (β = D/H)."""
    return reynolds_channel * np.asarray(beta, dtype=float) ** 2


def lift_coefficient_diagonal(r):
    """c₄ at (r, r) on the diagonal (r in units of H, 0 <= r < 0.5), by linear interpolation of
    the Hood (2017) table; beyond its last node (7/16) the last value is kept."""
    r = np.abs(np.asarray(r, dtype=float))
    return np.interp(r, _DIAG_R, _DIAG_C4)


def lift_velocity_diagonal(r, beta, reynolds_channel):
    """Leading-order inertial lift velocity per axis, v_L/ū at (r, r), eq. (1) above.

    Positive: away from the axis (the shear-gradient lift near the centre); negative: towards it
    (the wall lift beyond the diagonal's zero of c₄ near r ≈ 0.29).
    """
    kappa = centreline_to_mean()
    beta = np.asarray(beta, dtype=float)
    return (lift_coefficient_diagonal(r) * kappa ** 2 * np.asarray(reynolds_channel, dtype=float)
            * beta ** 3 / (48.0 * np.pi))


def classify(ratio):
    """The regime name of one lift/drift ratio (None -> 'unchecked')."""
    if ratio is None or not np.isfinite(ratio):
        return UNCHECKED if ratio is None else "inertial"
    if ratio > INERTIAL_RATIO:
        return "inertial"
    if ratio > MIXED_RATIO:
        return "mixed"
    return "deformability"


def unchecked():
    """The :class:`InertiaCheck` of a query that gave no Reynolds number."""
    return InertiaCheck(None, None, None, UNCHECKED, None,
                        {"mixed": MIXED_RATIO, "inertial": INERTIAL_RATIO})


def inertia_check(v_y, beta, ca, reynolds_channel, lift=None):
    """Compare the inertial lift with the deformability drift along the focusing path.

    ``v_y(y, z, beta, ca)``: the surface (e.g. ``SurfaceModel.v_y``), in units of ū, scalars
    ``beta``, ``ca``; ``reynolds_channel`` Re = ρūH/µ (None: no check). The path is the one
    L_focus integrates, (r, r) for r from 0.01 d to 0.9 d, here on a geometric grid of 161
    points. Where the drift vanishes on the path the ratio is infinite ("inertial").
    ``lift(r, beta, re)``: the lift velocity per axis on the diagonal (default
    :func:`lift_velocity_diagonal`, the Hood (2017) table; :mod:`rom.attractors` passes the
    fitted FCM lift of the ``inertial-lift`` artifact).
    """
    if reynolds_channel is None:
        return unchecked()
    re = float(reynolds_channel)
    if not (np.isfinite(re) and re >= 0):
        raise ValueError(f"reynolds number = {reynolds_channel!r} must be finite and >= 0")
    beta, ca = float(beta), float(ca)
    d = float(available_distance(beta))
    frac = np.geomspace(STOP_FRACTION, START_FRACTION, _PATH_POINTS)
    r = frac * d
    drift = np.abs(np.asarray(v_y(r, r, beta, ca), dtype=float))
    lift = np.abs((lift or lift_velocity_diagonal)(r, beta, re))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(drift > 0, lift / drift, np.where(lift > 0, np.inf, 0.0))
    i = int(np.argmax(ratio))
    worst = float(ratio[i])
    return InertiaCheck(re, float(particle_reynolds(re, beta)), worst, classify(worst),
                        float(frac[i]), {"mixed": MIXED_RATIO, "inertial": INERTIAL_RATIO})
