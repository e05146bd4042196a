"""The beater mill of Marijnissen & Rojek (2016): geometry as zones (:mod:`.geometry`), a zonal
air-flow model (:mod:`.airflow`, with the potential correction of :mod:`.potential`), particle
tracking zone by zone with the DEM engine (:mod:`.tracking`) and the classification study
(:mod:`.study`). ``MODEL`` (:mod:`.campaign_point`) is the
:class:`~fullmodels.model_spec.ModelSpec` of one grade-efficiency curve (campaign point: rotor
speed, air flow, sizes, particles, seed -> counts passed per size, d50)."""


def __getattr__(name):
    # the spec without importing the DEM engine (numba) on every ``import fullmodels.machines.mill``
    if name in ("MODEL", "MODEL_VERSION"):
        from . import campaign_point

        return getattr(campaign_point, name)
    raise AttributeError(f"module 'fullmodels.machines.mill' has no attribute {name!r}")
