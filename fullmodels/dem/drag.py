r"""Drag laws for a sphere (or near-sphere) in a fluid: one function per law, one registry.

Conventions (the same for every law, so that nobody need guess, a confusion reported for the ``fluids`` library in github.com/CalebBell/fluids/issues/76):

- slip velocity :math:`w = u - v` (fluid minus particle velocity at the particle centre);
- particle Reynolds number :math:`Re = \rho_f |w| d / \mu` with :math:`d` the particle diameter
  (volume-equivalent diameter for a non-sphere) and *no* voidage factor;
- drag coefficient :math:`C_d = F / (\tfrac12 \rho_f |w|^2 \, \pi d^2/4)`, i.e. projected area of the
  volume-equivalent sphere. For the voidage laws (``wen-yu``, ``di-felice``) :math:`C_d` is the
  *effective* single-particle coefficient that gives the force on one particle in the suspension,
  so the voidage factor is folded into it.

Every law is implemented as :math:`C_d Re` (OpenFOAM ``CdRe``), finite as :math:`Re \to 0`, and the
force is :math:`F = 3\pi\mu d\, (C_d Re/24)\, w` (Marijnissen & Rojek 2016 eq. 6 in per-particle form; the implicit
coefficient of OpenFOAM ``forceSuSp`` is :math:`S_p = 3\pi\mu d\, C_d Re/24`).

Each law function has the signature ``cdre(re, p)`` where ``p`` is the parameter vector built by
:meth:`DragLaw.params` (voidage, shape coefficients); the functions use only ``math`` so that
:mod:`fullmodels.dem.kernels` compiles the *same* functions with numba.

>>> round(cd("sphere-drag", 1000.0), 6)
0.424
>>> sorted(DRAG_LAWS)[:3]
['clift-grace-weber', 'di-felice', 'haider-levenspiel']
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["DragLaw", "DRAG_LAWS", "get_drag_law", "cd", "cdre", "drag_law_names"]


# --------------------------------------------------------------------------------------------
# the laws: cdre(re, p) -> Cd*Re. p[0] = voidage (1 for single-particle laws), p[1:5] = shape coeffs
# --------------------------------------------------------------------------------------------

def cdre_stokes(re, p):
    r"""Stokes drag, :math:`C_d = 24/Re`, so :math:`C_d Re = 24`.

    Range :math:`Re \le 0.3` (as in ``fluids.drag.Stokes``). Stokes, G. G. (1851) Trans. Camb.
    Phil. Soc. 9, 8.
    """
    return 24.0


def cdre_schiller_naumann(re, p):
    r"""Schiller–Naumann: :math:`C_d = \frac{24}{Re}(1 + 0.15 Re^{0.687})` for :math:`Re \le 1000`,
    :math:`C_d = 0.44` above (Newton regime, as OpenFOAM ``SchillerNaumannDragForce``).

    Range :math:`Re \le 2\times10^5` (subcritical; the fit itself was made for Re ≤ 800–1000).
    :math:`C_d` jumps from 0.438 to 0.44 at Re = 1000. Schiller, L. & Naumann, A. (1933)
    Z. Ver. Deut. Ing. 77, 318–320.
    """
    if re <= 1000.0:
        return 24.0 * (1.0 + 0.15 * re ** 0.687)
    return 0.44 * re


def cdre_sphere_drag(re, p):
    r"""Putnam / Amsden sphere drag, Marijnissen & Rojek (2016) eq. 8 (OpenFOAM ``sphereDrag``):
    :math:`C_d = \frac{24}{Re}(1 + Re^{2/3}/6)` for :math:`Re \le 1000`, :math:`C_d = 0.424` above.

    Continuous at Re = 1000. Range :math:`Re \le 2\times10^5` (subcritical). Putnam, A. (1961)
    ARS J. 31, 1467; Amsden, O'Rourke & Butler (1989) KIVA-II, LA-11560-MS;
    Marijnissen & Rojek (2016) J. Phys.: Conf. Ser. 760, 012017, eq. 8.
    """
    if re <= 1000.0:
        return 24.0 * (1.0 + re ** (2.0 / 3.0) / 6.0)
    return 0.424 * re


def cdre_morsi_alexander(re, p):
    r"""Morsi–Alexander piecewise fit :math:`C_d = a_1 + a_2/Re + a_3/Re^2` (8 ranges).

    ========== ====== ========= =========
    Re          a1     a2        a3
    ========== ====== ========= =========
    < 0.1       0      24        0
    0.1–1       3.69   22.73     0.0903
    1–10        1.222  29.1667   −3.8889
    10–100      0.6167 46.5      −116.67
    100–1e3     0.3644 98.33     −2778
    1e3–5e3     0.357  148.62    −4.75e4
    5e3–1e4     0.46   −490.546  5.787e5
    1e4–5e4     0.5191 −1662.5   5.4167e6
    ========== ====== ========= =========

    Range :math:`Re \le 5\times10^4` (the last fitted interval). Morsi, S. A. & Alexander, A. J.
    (1972) J. Fluid Mech. 55, 193–208, doi:10.1017/S0022112072001806.
    """
    if re < 0.1:
        return 24.0
    if re < 1.0:
        a1, a2, a3 = 3.69, 22.73, 0.0903
    elif re < 10.0:
        a1, a2, a3 = 1.222, 29.1667, -3.8889
    elif re < 100.0:
        a1, a2, a3 = 0.6167, 46.5, -116.67
    elif re < 1000.0:
        a1, a2, a3 = 0.3644, 98.33, -2778.0
    elif re < 5000.0:
        a1, a2, a3 = 0.357, 148.62, -4.75e4
    elif re < 10000.0:
        a1, a2, a3 = 0.46, -490.546, 57.87e4
    else:
        a1, a2, a3 = 0.5191, -1662.5, 5.4167e6
    return a1 * re + a2 + a3 / re


def cdre_haider_levenspiel(re, p):
    r"""Haider–Levenspiel: :math:`C_d = \frac{24}{Re}(1 + a Re^{b}) + \frac{c}{1 + d/Re}`.

    For a sphere (sphericity :math:`\phi = 1`) the sphere fit, HL 1989 eq. (10):
    a = 0.1806, b = 0.6459, c = 0.4251, d = 6880.95 (= ``fluids.drag.Haider_Levenspiel``).
    For :math:`\phi < 1` the general fit, HL 1989 eq. (11) (OpenFOAM ``nonSphereDrag``):
    :math:`a = e^{2.3288 - 6.4581\phi + 2.4486\phi^2}`, :math:`b = 0.0964 + 0.5565\phi`,
    :math:`c = e^{4.905 - 13.8944\phi + 18.4222\phi^2 - 10.2599\phi^3}`,
    :math:`d = e^{1.4681 + 12.2584\phi - 20.7322\phi^2 + 15.8855\phi^3}`; :math:`d` is the
    volume-equivalent diameter. Note eq. (11) at :math:`\phi = 1` differs from eq. (10) by up to
    ~10 % (Re ≈ 200–300), hence the sphere branch. Range :math:`Re \le 2.6\times10^5`,
    :math:`0.026 \le \phi \le 1`. Haider, A. & Levenspiel, O. (1989) Powder Technol. 58, 63–70,
    doi:10.1016/0032-5910(89)80008-7.
    """
    return 24.0 * (1.0 + p[1] * re ** p[2]) + p[3] * re / (1.0 + p[4] / re) if re > 0.0 else 24.0


def cdre_clift_grace_weber(re, p):
    r"""Clift, Grace & Weber standard drag curve (their Table 5.2, as ``fluids.drag.Clift``),
    :math:`w = \log_{10} Re`:

    - Re < 0.01: :math:`24/Re + 3/16`
    - 0.01–20: :math:`\frac{24}{Re}(1 + 0.1315 Re^{0.82 - 0.05w})`
    - 20–260: :math:`\frac{24}{Re}(1 + 0.1935 Re^{0.6305})`
    - 260–1500: :math:`\log_{10} C_d = 1.6435 - 1.1242w + 0.1558w^2`
    - 1500–1.2e4: :math:`\log_{10} C_d = -2.4571 + 2.5558w - 0.9295w^2 + 0.1049w^3`
    - 1.2e4–4.4e4: :math:`\log_{10} C_d = -1.9181 + 0.6370w - 0.0636w^2`
    - 4.4e4–3.38e5: :math:`\log_{10} C_d = -4.3390 + 1.5809w - 0.1546w^2`
    - 3.38e5–4e5: :math:`C_d = 29.78 - 5.3w`;  4e5–1e6: :math:`C_d = 0.19w - 0.49`

    Range :math:`Re \le 10^6` (includes the drag crisis). Clift, R., Grace, J. R. & Weber, M. E.
    (1978) Bubbles, Drops, and Particles, Academic Press, Table 5.2.
    """
    if re < 0.01:
        return 24.0 + 3.0 / 16.0 * re
    w = math.log10(re)
    if re < 20.0:
        return 24.0 * (1.0 + 0.1315 * re ** (0.82 - 0.05 * w))
    if re < 260.0:
        return 24.0 * (1.0 + 0.1935 * re ** 0.6305)
    if re < 1500.0:
        return re * 10.0 ** (1.6435 - 1.1242 * w + 0.1558 * w * w)
    if re < 12000.0:
        return re * 10.0 ** (-2.4571 + 2.5558 * w - 0.9295 * w * w + 0.1049 * w * w * w)
    if re < 44000.0:
        return re * 10.0 ** (-1.9181 + 0.6370 * w - 0.0636 * w * w)
    if re < 338000.0:
        return re * 10.0 ** (-4.3390 + 1.5809 * w - 0.1546 * w * w)
    if re < 400000.0:
        return re * (29.78 - 5.3 * w)
    return re * (0.19 * w - 0.49)


def cdre_wen_yu(re, p):
    r"""Wen–Yu drag on one particle in a suspension of voidage :math:`\varepsilon` (= p[0]), in the
    form of OpenFOAM ``WenYuDragForce``: :math:`S_p = \tfrac34 \frac{m}{\rho_p}
    \mu\, C_dRe_{SN}(\varepsilon Re)\, \varepsilon^{-2.65} / (\varepsilon d^2)`, i.e.

    .. math:: C_d Re = C_dRe_{SN}(\varepsilon Re)\, \varepsilon^{-3.65}

    with :math:`C_dRe_{SN}` the Schiller–Naumann law above (0.44 above εRe = 1000). The voidage
    factor relative to one isolated particle at the same slip is
    :math:`C_dRe_{SN}(\varepsilon Re)\varepsilon^{-3.65}/C_dRe_{SN}(Re)`. (Gidaspow's per-volume
    :math:`\beta` divided by the particle number density gives :math:`\varepsilon^{-2.65}`; the extra
    :math:`1/\varepsilon` is the share of the interphase pressure force that OpenFOAM includes in
    the drag so that a one-way model with a prescribed pressure field balances Richardson–Zaki
    settling, :math:`n = 4.65`.) Used by Shi et al. (2025) with local voidage.
    Range :math:`Re \le 2\times10^5`, :math:`0 < \varepsilon \le 1` (Gidaspow uses it for
    :math:`\varepsilon \ge 0.8`). Wen, C. Y. & Yu, Y. H. (1966) Chem. Eng. Prog. Symp. Ser. 62,
    100–111; Gidaspow, D. (1994) Multiphase Flow and Fluidization, Academic Press.
    """
    eps = p[0]
    rr = eps * re
    if rr <= 1000.0:
        c = 24.0 * (1.0 + 0.15 * rr ** 0.687)
    else:
        c = 0.44 * rr
    return c * eps ** -3.65


def cdre_di_felice(re, p):
    r"""Di Felice drag on one particle in a suspension of voidage :math:`\varepsilon` (= p[0]), as
    LIGGGHTS/CFDEM ``DiFeliceDrag``: :math:`F = \tfrac18 C_{d0}\rho_f\pi d^2 \varepsilon^{2-\chi}
    |w| w` with :math:`Re_\varepsilon = \varepsilon Re`, :math:`C_{d0} = (0.63 + 4.8/\sqrt{Re_\varepsilon})^2`
    (Dallavalle) and :math:`\chi = 3.7 - 0.65\exp(-(1.5 - \log_{10}Re_\varepsilon)^2/2)`. Hence

    .. math:: C_d Re = (0.63\sqrt{Re_\varepsilon} + 4.8)^2\, \varepsilon^{1-\chi}

    (→ 23.04 as Re → 0). The voidage factor relative to one isolated particle at the same slip is
    :math:`C_{d0}(\varepsilon Re)\varepsilon^{2-\chi}/C_{d0}(Re)`. Range :math:`Re \le 10^4`
    (Di Felice's data span :math:`10^{-2}`–:math:`10^4`), :math:`0 < \varepsilon \le 1`.
    Di Felice, R. (1994) Int. J. Multiphase Flow 20, 153–159, doi:10.1016/0301-9322(94)90011-6.
    """
    eps = p[0]
    rr = eps * re
    s = math.sqrt(rr)
    if rr > 0.0:
        t = 1.5 - math.log10(rr)
        chi = 3.7 - 0.65 * math.exp(-0.5 * t * t)
    else:
        chi = 3.7
    return (0.63 * s + 4.8) ** 2 * eps ** (1.0 - chi)


# --------------------------------------------------------------------------------------------
# registry
# --------------------------------------------------------------------------------------------

def _hl_coefficients(phi):
    if phi == 1.0:
        return 0.1806, 0.6459, 0.4251, 6880.95
    a = math.exp(2.3288 - 6.4581 * phi + 2.4486 * phi ** 2)
    b = 0.0964 + 0.5565 * phi
    c = math.exp(4.905 - 13.8944 * phi + 18.4222 * phi ** 2 - 10.2599 * phi ** 3)
    d = math.exp(1.4681 + 12.2584 * phi - 20.7322 * phi ** 2 + 15.8855 * phi ** 3)
    return a, b, c, d


@dataclass(frozen=True)
class DragLaw:
    """A registered drag law: ``cdre(re, p)`` plus its range, parameters and citation."""

    name: str
    law_id: int
    cdre_fn: object = field(repr=False)
    re_max: float
    citation: str
    summary: str
    uses_voidage: bool = False
    uses_sphericity: bool = False

    re_min = 0.0

    def params(self, voidage=1.0, sphericity=1.0):
        """Parameter vector ``p`` for ``cdre``: ``[voidage, a, b, c, d, 0, 0, 0]``; checks ranges."""
        voidage = float(voidage)
        sphericity = float(sphericity)
        if not (0.0 < voidage <= 1.0):
            raise ValueError(f"voidage must be in (0, 1], got {voidage}")
        if voidage != 1.0 and not self.uses_voidage:
            raise ValueError(f"drag law {self.name!r} takes no voidage (got {voidage}); "
                             f"laws with voidage: wen-yu, di-felice")
        if not (0.026 <= sphericity <= 1.0):
            raise ValueError(f"sphericity must be in [0.026, 1], got {sphericity}")
        if sphericity != 1.0 and not self.uses_sphericity:
            raise ValueError(f"drag law {self.name!r} takes no sphericity (got {sphericity}); "
                             f"use haider-levenspiel")
        a, b, c, d = _hl_coefficients(sphericity)
        return np.array([voidage, a, b, c, d, 0.0, 0.0, 0.0])

    def check_re(self, re):
        re = float(re)
        if not (math.isfinite(re) and self.re_min <= re <= self.re_max):
            raise ValueError(f"Re = {re:g} is outside the range of drag law {self.name!r}: "
                             f"{self.re_min:g} <= Re <= {self.re_max:g}")
        return re

    def cdre(self, re, voidage=1.0, sphericity=1.0):
        """:math:`C_d Re` at ``re`` (range-checked); finite at Re = 0."""
        return float(self.cdre_fn(self.check_re(re), self.params(voidage, sphericity)))

    def cd(self, re, voidage=1.0, sphericity=1.0):
        """:math:`C_d` at ``re`` (range-checked, Re > 0)."""
        re = self.check_re(re)
        if re <= 0.0:
            raise ValueError(f"Cd needs Re > 0 (got {re:g}); use cdre() for the Re -> 0 limit")
        return float(self.cdre_fn(re, self.params(voidage, sphericity))) / re

    def describe(self):
        return {"model": self.name, "re_min": self.re_min, "re_max": self.re_max,
                "summary": self.summary, "citation": self.citation,
                "parameters": ([["voidage", "(0, 1]"]] if self.uses_voidage else [])
                + ([["sphericity", "[0.026, 1]"]] if self.uses_sphericity else [])}


DRAG_LAWS: dict[str, DragLaw] = {}


def _register(name, fn, re_max, citation, summary, **kw):
    DRAG_LAWS[name] = DragLaw(name, len(DRAG_LAWS), fn, re_max, citation, summary, **kw)


_register("stokes", cdre_stokes, 0.3, "Stokes (1851) Trans. Camb. Phil. Soc. 9, 8",
          "Cd = 24/Re")
_register("schiller-naumann", cdre_schiller_naumann, 2e5,
          "Schiller & Naumann (1933) Z. Ver. Deut. Ing. 77, 318",
          "Cd = 24/Re (1 + 0.15 Re^0.687), Re <= 1000; 0.44 above")
_register("sphere-drag", cdre_sphere_drag, 2e5,
          "Putnam (1961) ARS J. 31, 1467; Amsden et al. (1989) LA-11560-MS; Marijnissen & Rojek (2016) eq. 8",
          "Cd = 24/Re (1 + Re^(2/3)/6), Re <= 1000; 0.424 above (OpenFOAM sphereDrag)")
_register("morsi-alexander", cdre_morsi_alexander, 5e4,
          "Morsi & Alexander (1972) J. Fluid Mech. 55, 193, doi:10.1017/S0022112072001806",
          "Cd = a1 + a2/Re + a3/Re^2, 8 piecewise ranges")
_register("haider-levenspiel", cdre_haider_levenspiel, 2.6e5,
          "Haider & Levenspiel (1989) Powder Technol. 58, 63, doi:10.1016/0032-5910(89)80008-7",
          "Cd = 24/Re (1 + a Re^b) + c/(1 + d/Re); sphere fit at sphericity 1, eq. 11 below",
          uses_sphericity=True)
_register("clift-grace-weber", cdre_clift_grace_weber, 1e6,
          "Clift, Grace & Weber (1978) Bubbles, Drops, and Particles, Table 5.2",
          "standard drag curve, 9 piecewise ranges")
_register("wen-yu", cdre_wen_yu, 2e5,
          "Wen & Yu (1966) Chem. Eng. Prog. Symp. Ser. 62, 100; OpenFOAM WenYuDragForce; Shi et al. (2025)",
          "CdRe = CdRe_SN(eps Re) eps^-3.65", uses_voidage=True)
_register("di-felice", cdre_di_felice, 1e4,
          "Di Felice (1994) Int. J. Multiphase Flow 20, 153, doi:10.1016/0301-9322(94)90011-6",
          "CdRe = (0.63 sqrt(eps Re) + 4.8)^2 eps^(1-chi)", uses_voidage=True)


def drag_law_names():
    return sorted(DRAG_LAWS)


def get_drag_law(name) -> DragLaw:
    """The registered law ``name``; an unknown name raises ``ValueError`` listing the valid ones."""
    try:
        return DRAG_LAWS[name]
    except KeyError:
        raise ValueError(f"unknown drag law {name!r}; valid drag laws are: "
                         f"{', '.join(drag_law_names())}") from None


def cd(name, re, voidage=1.0, sphericity=1.0):
    """Drag coefficient of law ``name`` at ``re`` (see the module conventions)."""
    return get_drag_law(name).cd(re, voidage, sphericity)


def cdre(name, re, voidage=1.0, sphericity=1.0):
    """:math:`C_d Re` of law ``name`` at ``re``; finite as Re -> 0."""
    return get_drag_law(name).cdre(re, voidage, sphericity)
