"""O(Re_p) inertial lift on a rigid sphere from Stokes fields by the reciprocal theorem
(Ho & Leal 1974; Hood, Lee & Roper 2015), with the FCM particle on the FEM Stokes solver.

Modules: :mod:`.flows` (undisturbed channel flows), :mod:`.reciprocal` (the volume integral),
:mod:`.channel` (the three Stokes problems and the lift at one position), :mod:`.slit` (plane
Poiseuille flow between two walls), :mod:`.duct` (the square duct: face-centred and diagonal
equilibria), :mod:`.equilibrium` (roots of the lift profile, a → 0 limit), :mod:`.campaign_point`
(``MODEL``: the duct lift as one campaign point of the ``inertial-lift`` campaign). Method, validity
and measurements: docs/inertia.md.
"""
from .campaign_point import MODEL, MODEL_VERSION, run_point
from .slit import SlitLift, slit_lift

__all__ = ["SlitLift", "slit_lift", "MODEL", "MODEL_VERSION", "run_point"]
