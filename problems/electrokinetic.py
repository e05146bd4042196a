"""Deformability-based electrokinetic sorting in a converging-expanding channel (Zhou et al. 2016).

One definition of the sorter's inputs that the full model (``fullmodels.electrokinetic``), its
campaign and the CLI share: the parameter table of one particle path through the device (SI
units). The device geometry itself is data in :class:`fullmodels.electrokinetic.geometry.
SortingDevice` (docs/electrokinetic.md: the layout inferred from the paper's figures).
"""
from .parameters import Parameter, ParameterTable

CHANNEL_WIDTH = 200e-6   # m, inlet width w (Zhou et al. 2016, fig. 1)

PARAMETERS = ParameterTable(
    Parameter("field", "V/m", 0.0, None, "electric field in the inlet channel", lo_open=True),
    Parameter("r1", "m", 0.0, CHANNEL_WIDTH, "radius of the rising quarter-circle (below w)",
              lo_open=True, hi_open=True),
    Parameter("r2", "m", 0.0, None, "radius of the falling quarter-circle", lo_open=True),
    Parameter("particle_radius", "m", 0.0, CHANNEL_WIDTH / 4, "particle radius r_p",
              lo_open=True, hi_open=True),
    Parameter("shear_modulus", "Pa", 0.0, None, "shear modulus G of the neo-Hookean particle "
              "(absent: rigid)", lo_open=True),
    Parameter("start_x", "m", None, None, "path start, x (hump top at x = 0)"),
    Parameter("start_y", "m", 0.0, CHANNEL_WIDTH, "path start, y (inlet floor at y = 0)",
              lo_open=True, hi_open=True),
    Parameter("step", "m", 0.0, None, "path step length", lo_open=True),
    Parameter("mesh", "m", 0.0, None, "element size away from the particle", lo_open=True),
)
