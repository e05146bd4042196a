"""Particle impacts in the spiral-vane pump of Shi et al. (2025) (kind ``"spiral_pump_impacts"``),
numpy only.

The artifact ``spiral-pump`` fits the full model's particle study (``fullmodels.machines``:
passage-mean flow and DEM walls, docs/machines.md) over the particle diameter d, the particle
density ρ_p, the rotor speed n (Hz) and the flow rate Q. Each input enters as its logarithm mapped
to [-1, 1] over the calibrated box, u = (2 ln x − ln lo − ln hi)/(ln hi − ln lo), and each
output y as ln y = Σ_j c_j Π_i u_i^{e_ij} over the artifact's ``terms`` (exponents e; the shipped
fit: 1, u_d, u_d², u_ρ, u_n, u_Q: quadratic in ln d, where the impact rates are not monotonic,
log-linear in the others), fitted by weighted least squares to the campaign's records
(``calibration.fit_spiral_pump``). Per surface kind (impeller blades, guide vanes, hubs, casing;
the three stages pooled) the outputs are

- ``impacts_per_particle``: impacts on that kind per particle through the pump (fitted as
  impacts per particle + 0.5/N, N the particles of the run: half a count keeps a run without
  hub impacts finite in logs; the 0.5/N is taken off again here, at the campaign's N);
- ``normal_speed_m_per_s``: the mean normal impact speed (relative to the wall);
- ``erosion_per_impact_J``: the mean Finnie (1960) indicator m V² f(α) per impact (K = 2;
  ``fullmodels.dem.erosion``), so the erosion indicator per particle is its product with the
  impact rate.

The uncertainty of each output is the fit's leave-one-out RMS error of ln y (a relative error
against a fresh full-model run of N particles: it includes that run's own sampling error).
"""
import math
from collections import namedtuple

import numpy as np

from .artifact import resolve_artifact
from .errors import OutOfDomain
from .numerics import check_domain

KIND = "spiral_pump_impacts"
INPUTS = ("particle_diameter", "density", "speed", "flow_rate")
SURFACE_KINDS = ("impeller", "guide", "hub", "casing")
QUANTITIES = ("impacts_per_particle", "normal_speed_m_per_s", "erosion_per_impact_J")
SURFACE_NAMES = {"impeller": "impeller blades", "guide": "guide vanes", "hub": "hub",
                 "casing": "casing"}


class SurfaceImpacts(namedtuple("SurfaceImpacts", "kind name impacts_per_particle "
                                "normal_speed_m_per_s erosion_finnie_J_per_particle "
                                "uncertainty_rel normal_speed_uncertainty_rel "
                                "erosion_uncertainty_rel")):
    """One surface kind: impacts per particle, mean normal impact speed (m/s), Finnie erosion
    indicator per particle (J), and the one-sigma relative uncertainties of the three."""

    __slots__ = ()


def output_name(kind, quantity):
    """The artifact's name of one fitted output, e.g. ``guide/impacts_per_particle``."""
    return f"{kind}/{quantity}"


def log_unit(values, domain):
    """Rows of u = the inputs' logarithms mapped to [-1, 1] over ``domain`` ({input: {lo, hi}})
    for ``values`` ({input: array}), shape (n, 4) in the order of :data:`INPUTS`."""
    cols = []
    for name in INPUTS:
        lo, hi = math.log(domain[name]["lo"]), math.log(domain[name]["hi"])
        x = np.log(np.asarray(values[name], dtype=float))
        cols.append((2.0 * x - lo - hi) / (hi - lo))
    return np.column_stack(cols)


def basis(u, terms):
    """Design matrix Π_i u_i^{e_ij}: rows of ``u`` (n, 4), one column per row of ``terms``."""
    u = np.atleast_2d(u)
    return np.prod(u[:, None, :] ** np.asarray(terms)[None, :, :], axis=-1)


def predict_log(artifact, values):
    """ln y of every fitted output at ``values`` ({input: array}): (n, outputs) in the order of
    the artifact's ``params["outputs"]``."""
    X = basis(log_unit(values, artifact.domain), artifact.arrays["terms"])
    return X @ artifact.arrays["coef"].T


def impacts(particle_diameter, density, speed, flow_rate, artifact=None, extrapolate=False):
    """[:class:`SurfaceImpacts`] per surface kind at one operating point (SI; ``speed`` in Hz);
    :class:`~rom.errors.OutOfDomain` outside the calibrated box unless ``extrapolate``."""
    art = resolve_artifact(artifact, "spiral-pump", kind=KIND)
    values = {"particle_diameter": particle_diameter, "density": density, "speed": speed,
              "flow_rate": flow_rate}
    check_domain(art, values, extrapolate)
    p = art.params
    names = p["outputs"]
    y = np.exp(predict_log(art, {k: [v] for k, v in values.items()})[0])
    loo = art.fit_errors
    shift = 0.5 / float(p["particles"])
    out = []
    for kind in SURFACE_KINDS:
        def get(q):
            return float(y[names.index(output_name(kind, q))])

        def err(q):
            return float(loo[f"{output_name(kind, q)}_loo_rms_log"])
        rate = max(get("impacts_per_particle") - shift, 0.0)
        # the 0.5/N shift is exact, so the log error of (rate + shift) is relative to it
        u_rate = err("impacts_per_particle") * (rate + shift) / max(rate, shift)
        out.append(SurfaceImpacts(kind, SURFACE_NAMES[kind], rate, get("normal_speed_m_per_s"),
                                  rate * get("erosion_per_impact_J"), u_rate,
                                  err("normal_speed_m_per_s"),
                                  math.hypot(u_rate, err("erosion_per_impact_J"))))
    return out


__all__ = ["KIND", "SurfaceImpacts", "impacts", "OutOfDomain"]
