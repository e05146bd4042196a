"""Finite-element layer: Q2/Q1 hexahedral meshes, assembly, Taylor-Hood Stokes solver, fields.

Modules: :mod:`.q2` (reference bases, quadrature), :mod:`.mesh` (:class:`BoxMesh`),
:mod:`.assembly` (tensor and element assembly, loads), :mod:`.amg` (block V-cycle),
:mod:`.krylov` (FGMRES), :mod:`.stokes` (:class:`StokesSolver`), :mod:`.fields`
(point values, gradients, flux, averages), :mod:`.export` (VTU). Contract: docs/architecture.md.
"""
from .mesh import BoxMesh
from .stokes import StokesSolution, StokesSolver

__all__ = ["BoxMesh", "StokesSolver", "StokesSolution"]
