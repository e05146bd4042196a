"""Grade efficiency of the beater mill's classifier (kind ``"grade_efficiency"``), numpy only.

The artifact ``mill`` is a fit of the full model's first-pass grade efficiency
(``fullmodels.machines.mill``: Marijnissen & Rojek 2016 §3-5 on the zonal mill of
docs/machines.md) to the law

    T(d) = 1 / (1 + (d50/d)^m)                    (the coarse, rejected fraction; passed 1 - T)

a logistic curve in ln d (an empirical form chosen here, not taken from a paper), with

    ln d50 = a0 + a1 x + a2 x^2 + a3 y,    m = b0 + b1 x + b2 y,   x = ln(Q/Q_ref), y = ln(N/N_ref)

over the air flow Q and the flywheel speed N (Q_ref = 5 m^3/s, N_ref = 1000 rpm). The quadratic
in ln Q is there because the model's d50 is not monotonic in the air flow (docs/machines.md); a3
is fitted, not assumed (the model's classifier does not feel the flywheel: a3 comes out ~0). The
model has no turbulence, so its cut is perfectly sharp and m is bounded to [m_lo, m_hi] (the
artifact's ``m_bounds``; m_hi = 25 puts T = 0.1 and 0.9 at d50/1.09 and 1.09 d50, about the 5 um
steps of the campaign's sizes near the cut: the data cannot resolve a sharper curve). The
sharpness reported is kappa = d25/d75 = 3^(-2/m).

The answer's relative uncertainty is the fit's leave-one-out RMS relative error of d50 over the
campaign's operating points. Density: the campaign is coal (1550 kg/m^3) only; another density is
outside the domain, and with ``extrapolate`` d50 is scaled as the equilibrium orbit's
(Delta rho)^(-1/2) (Barth 1956).

Anchors (closed forms with the artifact's geometry; the full model's ``study`` module computes
the same): the classifier's mean up-flow U = Q/A_duct; the gravity elutriation size whose
terminal velocity under the seed's drag law (eq. 8: C_d = 24/Re (1 + Re^(2/3)/6), 0.424 above
Re = 1000) equals U; the equilibrium-orbit cut size at the outlet tube's radius r_o,
d50 = sqrt(18 mu |u_r| r_o / (Delta rho u_theta^2)) with u_r = -q/(2 pi r_o) and
u_theta = q tan(alpha)/(2 pi r_o), q = Q/W (Barth 1956).
"""
import math
from collections import namedtuple

import numpy as np

from .artifact import resolve_artifact
from .errors import ExtrapolationWarning, OutOfDomain
from .numerics import check_domain

KIND = "grade_efficiency"
GRAVITY = 9.81


class ClassifyAnswer(namedtuple("ClassifyAnswer", "d50_m sharpness sharpness_exponent "
                                                  "uncertainty_rel sizes_m passed_fraction")):
    """Cut size d50 [m], sharpness kappa = d25/d75, the law's exponent m, the relative
    uncertainty of d50, and the passed fraction 1 - T(d) at ``sizes_m``."""

    __slots__ = ()


def coarse_fraction(d, d50, m):
    """T(d) = 1/(1 + (d50/d)^m), evaluated as a logistic in ln d (no overflow)."""
    z = m * (np.log(np.asarray(d, float)) - np.log(d50))
    return 0.5 * (1.0 + np.tanh(0.5 * z))


def kappa(m):
    """d25/d75 = 3^(-2/m) of the law."""
    return 3.0 ** (-2.0 / m)


def d50_features(air_flow, speed_rpm, q_ref, n_ref):
    """Rows [1, x, x^2, y] of ln d50 (module docstring)."""
    x = np.log(np.asarray(air_flow, float) / q_ref)
    y = np.log(np.asarray(speed_rpm, float) / n_ref)
    x, y = np.broadcast_arrays(x, y)
    return np.stack([np.ones_like(x), x, x * x, y], axis=-1)


def m_features(air_flow, speed_rpm, q_ref, n_ref):
    """Rows [1, x, y] of m (module docstring)."""
    f = d50_features(air_flow, speed_rpm, q_ref, n_ref)
    return f[..., [0, 1, 3]]


def _law(art, air_flow, speed_rpm):
    p = art.params
    q_ref, n_ref = p["q_ref"], p["n_ref"]
    ln_d50 = d50_features(air_flow, speed_rpm, q_ref, n_ref) @ art.arrays["d50_coef"]
    lo, hi = p["m_bounds"]
    m = np.clip(m_features(air_flow, speed_rpm, q_ref, n_ref) @ art.arrays["m_coef"], lo, hi)
    return np.exp(ln_d50), m


def _density_factor(art, density):
    """d50 at ``density`` over d50 at the campaign's: (Delta rho_0 / Delta rho)^(1/2)."""
    rho0, rho_f = art.params["density"], art.params["air_density"]
    return math.sqrt((rho0 - rho_f) / (density - rho_f))


def grade_efficiency(rotor_speed_rpm, air_flow=None, density=None, sizes=None, artifact=None,
                     extrapolate=False):
    """:class:`ClassifyAnswer` at flywheel speed [rpm] and air flow [m^3/s] (default the model
    mill's 5 m^3/s); ``density`` [kg/m^3] (default the campaign's coal); ``sizes`` [m] (default
    1, 10, 100 um). :class:`~rom.errors.OutOfDomain` outside the fit's domain (or at another
    density) unless ``extrapolate``."""
    art = resolve_artifact(artifact, "mill", kind=KIND)
    p = art.params
    air_flow = p["default_air_flow"] if air_flow is None else float(air_flow)
    density = p["density"] if density is None else float(density)
    sizes = np.asarray([1e-6, 1e-5, 1e-4] if sizes is None else sizes, float)
    check_domain(art, {"rotor_speed_rpm": rotor_speed_rpm, "air_flow": air_flow}, extrapolate)
    if abs(density - p["density"]) > 1e-9 * p["density"]:
        msg = (f"density = {density:g} kg/m^3: the artifact {art.id} was calibrated for "
               f"{p['density']:g} kg/m^3 only")
        if not extrapolate:
            raise OutOfDomain(msg + "; pass extrapolate=True (--extrapolate) to scale d50 as the "
                                    "equilibrium orbit's (Delta rho)^(-1/2)")
        import warnings

        warnings.warn("extrapolating: " + msg + "; d50 scaled as (Delta rho)^(-1/2)",
                      ExtrapolationWarning, stacklevel=2)
    d50, m = _law(art, air_flow, rotor_speed_rpm)
    d50 = float(d50) * _density_factor(art, density)
    m = float(m)
    passed = 1.0 - coarse_fraction(sizes, d50, m)
    return ClassifyAnswer(d50, kappa(m), m, float(art.fit_errors["d50_loo_rms_rel"]),
                          sizes, passed)


def cdre_sphere_drag(re):
    """C_d Re/24 of the drag law of Marijnissen & Rojek (2016), eq. 8."""
    return 1.0 + re ** (2.0 / 3.0) / 6.0 if re <= 1000.0 else 0.424 * re / 24.0


def terminal_velocity(d, density, air_density, air_viscosity):
    """Settling speed [m/s] in still air under the seed's drag law, by bisection of
    (rho_p - rho_f) V g = 3 pi mu d (C_d Re/24) v."""
    weight = (density - air_density) * math.pi * d ** 3 / 6.0 * GRAVITY
    lo, hi = 0.0, weight / (3.0 * math.pi * air_viscosity * d)      # Stokes is the upper bound
    for _ in range(200):
        v = 0.5 * (lo + hi)
        drag = 3.0 * math.pi * air_viscosity * d * cdre_sphere_drag(air_density * d * v
                                                                   / air_viscosity) * v
        lo, hi = (v, hi) if drag < weight else (lo, v)
    return 0.5 * (lo + hi)


def elutriation_d50(upflow, density, air_density, air_viscosity):
    """The diameter [m] whose terminal velocity equals ``upflow``: bisection in ln d over
    0.1 um-3 mm (terminal velocity rises with d)."""
    lo, hi = math.log(1e-7), math.log(3e-3)
    for _ in range(200):
        s = 0.5 * (lo + hi)
        if terminal_velocity(math.exp(s), density, air_density, air_viscosity) < upflow:
            lo = s
        else:
            hi = s
    return math.exp(0.5 * (lo + hi))


Anchors = namedtuple("Anchors", "upflow_velocity_m_per_s elutriation_d50_m classifier_radius_m "
                                "classifier_swirl_velocity_m_per_s "
                                "classifier_radial_velocity_m_per_s equilibrium_orbit_d50_m "
                                "air_density_kg_per_m3 air_viscosity_Pa_s")


def anchors(air_flow, density=None, artifact=None):
    """:class:`Anchors` of the model mill at air flow [m^3/s] (module docstring), with the
    geometry and air stored in the artifact."""
    art = resolve_artifact(artifact, "mill", kind=KIND)
    p = art.params
    density = p["density"] if density is None else float(density)
    rho_f, mu = p["air_density"], p["air_viscosity"]
    up = air_flow / p["duct_area_m2"]
    q = air_flow / p["passage_width_m"]
    r = p["outlet_radius_m"]
    u_r = -q / (2 * math.pi * r)
    u_t = q * math.tan(math.radians(p["flap_angle_deg"])) / (2 * math.pi * r)
    d_orbit = math.sqrt(18 * mu * abs(u_r) * r / ((density - rho_f) * u_t * u_t))
    return Anchors(up, elutriation_d50(up, density, rho_f, mu), r, u_t, u_r, d_orbit, rho_f, mu)


def fan_law_air_flow(speed_rpm, air_flow_ref, speed_ref_rpm=1000.0):
    """Q = Q_ref N/N_ref (the fan affinity law at fixed system resistance, Eck 1973)."""
    return air_flow_ref * np.asarray(speed_rpm, float) / speed_ref_rpm


def speed_for_d50(target_d50, air_flow_ref, density=None, artifact=None, extrapolate=False,
                  n=2001):
    """Flywheel speeds [rpm] inside the fit's speed range at which d50 = ``target_d50`` when the
    air flow follows the fan law Q = ``air_flow_ref`` N/1000 rpm: ``(roots, (d50_min, d50_max))``,
    the roots in increasing order (the fitted d50 need not be monotonic), found on a grid of ``n``
    speeds and refined by bisection; the d50 range along the path is returned for the message when
    there is none. The fan-law path must stay inside the air-flow domain unless ``extrapolate``."""
    art = resolve_artifact(artifact, "mill", kind=KIND)
    dom = art.domain["rotor_speed_rpm"]
    speeds = np.linspace(dom["lo"], dom["hi"], n)
    flows = fan_law_air_flow(speeds, air_flow_ref)
    check_domain(art, {"air_flow": flows}, extrapolate,
                 {"air_flow": f"the fan law from {air_flow_ref:g} m^3/s at 1000 rpm"})
    density = art.params["density"] if density is None else float(density)
    scale = _density_factor(art, density)

    def g(speed):
        d50, _ = _law(art, fan_law_air_flow(speed, air_flow_ref), speed)
        return np.log(d50 * scale) - math.log(target_d50)

    vals = g(speeds)
    roots = []
    for k in np.flatnonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) <= 0):
        a, b = speeds[k], speeds[k + 1]
        if vals[k] == 0.0:
            roots.append(float(a))
            continue
        for _ in range(100):
            c = 0.5 * (a + b)
            if np.sign(g(c)) == np.sign(g(a)):
                a = c
            else:
                b = c
        roots.append(float(0.5 * (a + b)))
    roots = sorted(set(round(r, 9) for r in roots))
    d = np.exp(vals) * target_d50
    return roots, (float(d.min()), float(d.max()))
