"""partrom separate: will particles of different stiffness leave the electrokinetic sorter through
different outlets (Zhou et al. 2016)? From the shipped exit-position surrogate."""
from . import _design as D

NAME = "separate"
HELP = "outlet and exit position of soft particles in the electrokinetic sorter (from its surrogate)"
DESCRIPTION = HELP + """

The converging-expanding sorter of Zhou et al. (2016) as inferred in docs/electrokinetic.md
(inlet width 200 um, a hump of quarter-circles r1 rising and r2 falling on the lower wall with
r1 + r2 = 180 um, two equal outlets), zeta_w = -60 mV, zeta_p = 20 mV, eps = 7.08e-10 F/m. Each
particle (an incompressible neo-Hookean disc of shear modulus G) starts 10 um above the lower
wall. The exit position is the centre's height above the lower outlet wall 100 um before the
outlet plane (the flow is uniform there);
the particle leaves through the upper outlet when it is above the dividing line
(w + r2 - r1)/2. Two or more moduli are separated when the softest and the stiffest leave
through different outlets; the margin is the smallest distance of an exit from the dividing
line. --solve-for field returns the weakest field in the calibrated range (10-50 kV/m) at which
every exit is at least max(--margin, 2 uncertainties) from the dividing line."""
EPILOG = """examples:
  partrom separate --shear-modulus 20Pa,200Pa --field 30kV/m --r1 60um --r2 120um
  partrom separate --shear-modulus 20Pa,200Pa --r1 40um --solve-for field --json
  partrom separate --shear-modulus 50Pa --field 20kV/m --r1 80um --particle-radius 8um"""


def add_args(p):
    p.add_argument("--shear-modulus", required=True, metavar="G[,G...]",
                   help="shear modulus of each particle, comma-separated, e.g. 20Pa,200Pa")
    p.add_argument("--field", help="electric field in the inlet channel, e.g. 30kV/m")
    p.add_argument("--r1", default="60um", help="radius of the rising quarter-circle (default 60um)")
    p.add_argument("--r2", help="radius of the falling quarter-circle (default and only calibrated "
                        "value: 180um - r1)")
    p.add_argument("--particle-radius", default="10um", help="particle radius (default 10um)")
    p.add_argument("--solve-for", choices=("field",),
                   help="return the weakest field that separates the moduli")
    p.add_argument("--margin", default="0um", help="with --solve-for field: the least distance of "
                        "every exit from the dividing line (default 0um; 2 uncertainties always)")
    D.add_common(p, "electrokinetic artifact (NAME.json, default: the shipped 'electrokinetic')")


def run(args):
    import rom
    from ..errors import UsageError
    from ..units import parse_quantity as q

    moduli = []
    for k, text in enumerate(args.shear_modulus.split(",")):
        if not text.strip():
            raise UsageError(f"--shear-modulus: empty entry {k + 1} in {args.shear_modulus!r}")
        moduli.append(q(text.strip(), "modulus", "--shear-modulus", positive=True))
    r1 = q(args.r1, "length", "--r1", positive=True)
    rp = q(args.particle_radius, "length", "--particle-radius", positive=True)
    margin = q(args.margin, "length", "--margin")
    if margin < 0:
        raise UsageError(f"--margin {args.margin} must be >= 0")
    if args.solve_for and args.field is not None:
        raise UsageError("--field cannot be combined with --solve-for field")
    if not args.solve_for and args.field is None:
        raise UsageError("missing --field (or use --solve-for field)")
    if args.solve_for and len(moduli) < 2:
        raise UsageError("--solve-for field needs at least two moduli to separate")
    if not r1 < 180e-6:
        raise UsageError(f"--r1 {args.r1} must be below r1 + r2 = 180 um (accepted: 0 < r1 < 180um)")
    r2 = 180e-6 - r1
    if args.r2 is not None:
        given = q(args.r2, "length", "--r2", positive=True)
        if abs(given - r2) > 1e-9:
            raise D.OutOfDomainError(
                f"--r2 {args.r2}: the surrogate is calibrated for r1 + r2 = 180 um only "
                f"(here r2 = {r2 * 1e6:.6g} um); other sums need `partrom fullmodel electrokinetic` "
                "(no extrapolation in r2: it is not an input of the surrogate)")
    art = D.load(args, "electrokinetic", "electrokinetic_exit")
    field = None
    if args.solve_for:
        field = D.call(args, rom.weakest_separating_field, moduli, r1, rp, artifact=art,
                       margin=margin)
    else:
        field = q(args.field, "field", "--field", positive=True)
    answers = None if field is None else [
        D.call(args, rom.exit_position, G, field, r1, rp, artifact=art,
               extrapolate=args.extrapolate) for G in moduli]
    sep, gap = (None, None) if answers is None else rom.separation(answers)
    from rom.electrokinetic import dividing_line

    line = dividing_line(r1) if answers is None else answers[0].dividing_line_m
    particles = [] if answers is None else [
        {"shear_modulus_Pa": a.shear_modulus_Pa, "outlet": a.outlet,
         "exit_position_m": a.exit_position_m, "uncertainty_m": a.uncertainty_m} for a in answers]
    lines = [f"sorter r1 = {D.fmt(r1, 'm')}, r2 = {D.fmt(r2, 'm')}, particle radius "
             f"{D.fmt(rp, 'm')}; dividing line {D.fmt(line, 'm')} above the lower outlet wall"]
    if args.solve_for:
        lines.append("no field in the calibrated range separates these moduli with that margin"
                     if field is None else f"weakest separating field: {D.fmt(field, 'V/m')}")
    for p in particles:
        lines.append(f"  G = {D.fmt(p['shear_modulus_Pa'], 'Pa')}: {p['outlet']} outlet, exit "
                     f"{D.fmt(p['exit_position_m'], 'm')} +/- {D.fmt(p['uncertainty_m'], 'm')}")
    if sep is not None:
        lines.append(f"separated, margin {D.fmt(gap, 'm')}" if sep else "not separated")
    lines.append(f"artifact {art.id}")
    return D.emit(args, {
        "particles": particles, "separated": sep, "margin_m": gap, "field_V_per_m": field,
        "solve_for": args.solve_for, "r1_m": r1, "r2_m": r2, "particle_radius_m": rp,
        "dividing_line_m": line, "artifact": art.id}, lines)
