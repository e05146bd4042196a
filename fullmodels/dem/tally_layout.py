"""Column layout of the per-wall impact tallies (numpy-free; the kernels in
:mod:`fullmodels.dem.kernels.tallies` write them, :class:`fullmodels.dem.tracking.TrackResult`
reads them): count; sum, sum of squares and maximum of the normal and of the tangential impact
speed; the summed impact energy; the largest normal contact force; one column per erosion model of
:data:`fullmodels.dem.erosion.EROSION_MODELS`, in their ``model_id`` order."""
from .erosion import EROSION_MODELS

T_COUNT, T_VN, T_VN2, T_VN_MAX, T_VT, T_VT2, T_VT_MAX, T_ENERGY, T_FORCE_MAX = range(9)
T_EROSION = 9
N_TALLY = T_EROSION + len(EROSION_MODELS)
SUM_COLUMNS = (T_COUNT, T_VN, T_VN2, T_VT, T_VT2, T_ENERGY) + tuple(range(T_EROSION, N_TALLY))
MAX_COLUMNS = (T_VN_MAX, T_VT_MAX, T_FORCE_MAX)
