"""Elastic-particle lateral migration in a square duct (Villone 2019).

Public API: ``MODEL`` (the :class:`~fullmodels.model_spec.ModelSpec` campaigns run),
:func:`run_point` (one point of it), :func:`quasi_steady_velocity`,
:func:`focusing_length`,
``MODEL_VERSION`` (results version for calibration records; bump when results change),
:func:`trajectory`, :class:`~fullmodels.migration.particle.ElasticParticle`,
:class:`~fullmodels.migration.duct.SquareDuctFlow`. numba is imported by the kernels only.
"""
from .migration import (  # noqa: F401
    MODEL, MODEL_VERSION, WALLS, available_distance, focusing_length, quasi_steady_velocity, run_point, trajectory)
