"""Colloidal micro-pumps (Liu, Maxey & Karniadakis (2004), sections 3-4): prescribed bead kinematics + FCM resistance problems on FEM Stokes.

Public API: ``MODEL`` (the :class:`~fullmodels.model_spec.ModelSpec` campaigns run),
:func:`run_point` (params dict -> result record), :func:`run_pump` (same, with private
fields such as the t = 0 field), :mod:`.kinematics` (``PeristalticKinematics``, ``GearKinematics``).
See docs/pumps.md.
"""
from .kinematics import GearKinematics, PeristalticKinematics, make_kinematics
from .model import MODEL, MODEL_VERSION, RESOLUTIONS, run_point, run_pump, sweep_widths

__all__ = ["MODEL", "MODEL_VERSION", "run_point", "run_pump", "sweep_widths", "RESOLUTIONS", "PeristalticKinematics",
           "GearKinematics", "make_kinematics"]
