"""One-way Lagrangian particle tracking with DEM (Hertz–Mindlin) contacts, as in the CFD-DEM studies
of Shi et al. (2025, spiral-vane pump) and Marijnissen & Rojek (2016, beater mill), one-way coupled.

Modules (see docs/dem.md):

- :mod:`~fullmodels.dem.drag` — drag-law registry (``Cd·Re`` form), no numba;
- :mod:`~fullmodels.dem.forces` — the other forces (pressure gradient, virtual mass, Saffman–Mei,
  Magnus, viscous torque, gravity, buoyancy) and frames;
- :mod:`~fullmodels.dem.fields` — analytic and gridded (trilinear) velocity fields, VTK/NPZ import;
- :mod:`~fullmodels.dem.contacts` — materials, walls, STL, Hertz–Mindlin references;
- :mod:`~fullmodels.dem.tracking` — :func:`~fullmodels.dem.tracking.track`, results;
- :mod:`~fullmodels.dem.kernels` — numba kernels, one module per concern (imported lazily by
  ``track``);
- :mod:`~fullmodels.dem.output`, :mod:`~fullmodels.dem.scenario` — writers, TOML scenarios;
- :mod:`~fullmodels.dem.model` — ``MODEL``, the :class:`~fullmodels.model_spec.ModelSpec` of a
  scenario run (campaign point: scenario tables -> ensemble statistics).

Importing this package imports nothing heavy; numba is loaded on the first ``track`` call.
"""


def __getattr__(name):
    # the spec without importing the scenario parser on every ``import fullmodels.dem``
    if name in ("MODEL", "MODEL_VERSION"):
        from . import model

        return getattr(model, name)
    raise AttributeError(f"module 'fullmodels.dem' has no attribute {name!r}")
