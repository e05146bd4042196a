r"""Erosion indicators of wall impacts: one function per model, one registry (like the drag laws).

Each model is ``indicator(m, vn, vt)`` of the particle mass ``m`` (kg) and the normal and
tangential impact speeds ``vn`` > 0, ``vt`` >= 0 (m/s) relative to the wall at first contact; it
uses only ``math``, so that the kernels compile the *same* function with numba and accumulate,
per wall, the sum over every impact (:mod:`fullmodels.dem.kernels.wall_contact`: every
registered model is tallied, nothing is capped). Adding a model is adding an entry here.

- ``finnie``: Finnie (1960), ductile erosion by cutting: the volume removed by one impact is
  :math:`Q = \frac{m V^2}{p \psi K} f(\alpha)` with :math:`f(\alpha) = \sin 2\alpha - 3\sin^2\alpha`
  for :math:`\tan\alpha \le K/6` and :math:`f(\alpha) = K\cos^2\alpha/6` above, α the impact angle
  from the surface, :math:`V^2 = v_n^2 + v_t^2`, and K = 2 (his value for the ratio of vertical to
  horizontal force on the particle); the indicator is :math:`m V^2 f(\alpha)` in J (divide by the
  target's flow pressure p and ψK to get a volume). f peaks at α ≈ 16.8°; a normal impact gives
  0 (cutting theory's known limit: ductile metals still erode at 90°, by deformation wear).
- ``normal-energy``: the normal kinetic energy :math:`\tfrac12 m v_n^2` (J), the quantity of the
  deformation-wear models (Bitter 1963) below their threshold velocity; a model-free indicator.

>>> round(finnie_indicator(1.0, 1.0, 3.0), 6)   # tan(alpha) = 1/3: both branches give 0.3 m V^2
3.0
>>> sorted(EROSION_MODELS)
['finnie', 'normal-energy']
"""
from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["ErosionModel", "EROSION_MODELS", "erosion_model_names"]

FINNIE_K = 2.0


def finnie_indicator(m, vn, vt):
    """m V^2 f(alpha) of Finnie (1960) with K = 2 (module docstring)."""
    if vt <= 0.0:     # normal incidence (or no motion): no cutting
        return 0.0
    v2 = vn * vn + vt * vt
    t = vn / vt                      # tan(alpha)
    s2 = t * t / (1.0 + t * t)       # sin^2(alpha)
    if t <= FINNIE_K / 6.0:
        f = 2.0 * t / (1.0 + t * t) - 3.0 * s2       # sin 2a = 2 tan a / (1 + tan^2 a)
    else:
        f = FINNIE_K * (1.0 - s2) / 6.0
    return m * v2 * f


def normal_energy_indicator(m, vn, vt):
    """Normal kinetic energy (1/2) m vn^2 of the impact."""
    return 0.5 * m * vn * vn


@dataclass(frozen=True)
class ErosionModel:
    name: str
    model_id: int
    indicator_fn: object
    unit: str
    citation: str


EROSION_MODELS = {
    "finnie": ErosionModel("finnie", 0, finnie_indicator, "J",
                           "Finnie (1960), Wear 3, 87 (ductile cutting, K = 2)"),
    "normal-energy": ErosionModel("normal-energy", 1, normal_energy_indicator, "J",
                                  "normal impact energy, as in Bitter (1963), Wear 6, 5"),
}


def erosion_model_names():
    """Registry names in the kernels' order (their ``model_id``)."""
    return [m.name for m in sorted(EROSION_MODELS.values(), key=lambda m: m.model_id)]
