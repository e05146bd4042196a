"""The beater mill of Marijnissen & Rojek (2016): the parameter table of one classification study
(SI units) that the machine model (``fullmodels.machines.mill``) and the CLI share. The mill's
geometry itself is data in :class:`fullmodels.machines.mill.geometry.MillGeometry`."""
from .parameters import Parameter, ParameterTable

PARAMETERS = ParameterTable(
    Parameter("size", "m", 5e-7, 1e-3, "particle diameter (at most 1 mm: the drag law's Re range "
              "at the flywheel's speeds)"),
    Parameter("sizes", "m", 5e-7, 1e-3, "the particle diameters of one grade-efficiency curve "
              "(a list, increasing; each in the range of size)"),
    Parameter("density", "kg/m^3", 500.0, 8000.0, "particle density (1550: the seed's coal)"),
    Parameter("particles", "1", 1, 100000, "particles per size"),
    Parameter("rotor_speed", "Hz", 5.0, 30.0, "flywheel speed (300-1800 rpm)"),
    Parameter("air_flow", "m^3/s", 0.5, 30.0, "air flow through the mill"),
    Parameter("air_density", "kg/m^3", 0.1, 10.0, "air density"),
    Parameter("air_viscosity", "Pa s", 5e-6, 1e-4, "air viscosity"),
    Parameter("t_end", "s", 1e-3, 10.0, "time each size is tracked after injection (the seed's "
              "0.72 s)"),
    Parameter("t_limit", "s", 0.1, 30.0, "longest first pass through the classifier"),
    Parameter("dt", "s", 1e-6, 2e-4, "flow step"),
    Parameter("seed", "1", 0, 2 ** 63 - 1, "random seed of the injection positions"),
)
