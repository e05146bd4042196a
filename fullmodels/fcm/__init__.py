"""Force Coupling Method (Liu, Maxey & Karniadakis (2004), section 2) on the finite-element Stokes solver of :mod:`fullmodels.fem`.

Public API: :class:`FCMSystem` (``mobility``, ``resistance``), :class:`FCMResult`, :class:`LinearFlow`;
analytic references in :mod:`fullmodels.fcm.theory`.
"""
from .system import FCMResult, FCMSystem, LinearFlow, NodalFlow, MIN_SIGMA_OVER_H, STRESSLET_BASIS, WALL_RULES

__all__ = ["FCMSystem", "FCMResult", "LinearFlow", "NodalFlow", "MIN_SIGMA_OVER_H", "STRESSLET_BASIS", "WALL_RULES"]
