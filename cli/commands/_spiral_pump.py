"""The spiral-vane pump's operating point from the command line (``partrom impacts`` and
``partrom fullmodel spiral-pump``): unit strings to SI, each checked against its row of
:data:`problems.spiral_pump.PARAMETERS` (exit 2 naming the flag and the accepted range).
Standard library only at module level."""


def add_operating_point(p):
    """The four options of the operating point (defaults: the seed's rubber at the design point)."""
    p.add_argument("--particle-diameter", required=True, help="particle diameter, e.g. 1mm")
    p.add_argument("--density", default="1400kg/m3",
                   help="particle density (default 1400kg/m3, the seed's rubber)")
    p.add_argument("--speed", default="3000rpm", help="rotor speed (default 3000rpm)")
    p.add_argument("--flow-rate", default="30m3/h", help="flow rate (default 30m3/h)")


def operating_point(args, extra=()):
    """{particle_diameter [m], density [kg/m^3], speed [Hz], flow_rate [m^3/s]} and the
    ``extra`` ((name, quantity kind) of further options, e.g. ("t_end", "time"))."""
    from problems.spiral_pump import PARAMETERS

    from ..units import check_parameter, parse_quantity

    kinds = (("particle_diameter", "length"), ("density", "density"), ("speed", "frequency"),
             ("flow_rate", "flow_rate"), *extra)
    values = {}
    for name, kind in kinds:
        flag = "--" + name.replace("_", "-")
        values[name] = parse_quantity(getattr(args, name), kind, flag, positive=True)
    for name, value in values.items():
        check_parameter(PARAMETERS[name], value, "--" + name.replace("_", "-"))
    return values
