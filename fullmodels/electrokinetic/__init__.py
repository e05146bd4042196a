"""Thin-EDL electrokinetic particle motion in 2D / axisymmetric microchannels (Zhou et al. 2016):
geometry as data, gmsh meshes, scikit-fem P2/P1 potential and slip Stokes flow, Maxwell-stress DEP.

``MODEL`` (:mod:`.campaign_point`) is the :class:`~fullmodels.model_spec.ModelSpec` of one
particle path (campaign point: field and geometry -> outlet and exit position)."""


def __getattr__(name):
    # the spec without importing scikit-fem on every ``import fullmodels.electrokinetic``
    if name in ("MODEL", "MODEL_VERSION"):
        from . import campaign_point

        return getattr(campaign_point, name)
    raise AttributeError(f"module 'fullmodels.electrokinetic' has no attribute {name!r}")
