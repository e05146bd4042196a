"""`partrom fullmodel pump` and `partrom fullmodel pump-sweep`: colloidal micro-pumps (seed 000 §3-4).

Standard library only at module level; the full model is imported inside ``run``.
"""
import json

_PUMP_HELP = "colloidal micro-pump (peristaltic bead chain or two-lobe gear), FCM on FEM Stokes"
_PUMP_DESCRIPTION = _PUMP_HELP + """

Solves the FCM resistance problem (prescribed bead velocities in x1, x2; torque-free beads) at
uniformly spaced phase points of the pump's symmetry window (T/2 peristaltic, T/4 gear) and reports
the mean flow rate Q/(a^3 w), Q in m^3/s and nl/h, the bead forces over 6 pi mu w a^2 (F1max, F2max),
the efficiency 6|Q|/|FV| (docs/pumps.md), and the beads' rotation rates at t = 0 over w.
Stokes flow is linear: Q/(a^3 w) does not depend on the frequency or viscosity."""
_PUMP_EPILOG = """examples:
  partrom fullmodel pump --design peristaltic --width 4um --frequency 1Hz --resolution medium --json
      # seed 000 §3: 24 x 6 x 4 µm channel, six 1.5 µm beads; the paper reports Q/(a^3 w) = -1.426,
      # i.e. about -0.11 nl/h at 1 Hz
  partrom fullmodel pump --design peristaltic --no-dipole --phases 8 --plot q.png
  partrom fullmodel pump --design gear --resolution medium --phases 8 --json
      # seed 000 §4 (reported +1.483); geometry inferred in docs/pumps.md (figure-8 cavity)
  partrom fullmodel pump --design gear --cavity none --json   # straight 19 x 11.4 x 4 µm channel"""

_SWEEP_HELP = "width sweep of a micro-pump (seed 000 figs. 7-8, 13)"
_SWEEP_EPILOG = """examples:
  partrom fullmodel pump-sweep --design peristaltic --widths 3.2um,4um,10um,20um --plot sweep.png"""

SUBCOMMANDS = {
    "pump": (_PUMP_HELP, _PUMP_DESCRIPTION, _PUMP_EPILOG),
    "pump-sweep": (_SWEEP_HELP, None, _SWEEP_EPILOG),
}

_RESOLUTIONS = ("coarse", "medium", "fine", "xfine")


def _common(p):
    p.add_argument("--design", choices=("peristaltic", "gear"), default="peristaltic",
                   help="pump design (default: peristaltic)")
    p.add_argument("--radius", default="1.5um", help="bead radius (default: 1.5um)")
    p.add_argument("--frequency", default="1Hz", help="pump frequency f = w/(2 pi) (default: 1Hz)")
    p.add_argument("--viscosity", default="1mPa.s", help="fluid viscosity (default: 1mPa.s)")
    p.add_argument("--no-dipole", action="store_true", help="monopoles only (no FCM stresslets)")
    p.add_argument("--wall-rule", choices=("truncate", "renormalise"), default="truncate",
                   help="FCM Gaussians overlapping a wall: truncated or renormalised inside the fluid")
    p.add_argument("--parasitic-x3", default="0", metavar="FRACTION",
                   help="peristaltic only: x3 oscillation amplitude as a fraction of A2 (seed: 0.1)")
    p.add_argument("--cavity", choices=("none", "figure8"), default="figure8",
                   help="gear only: lobed cavity (figure8, mapped mesh; default) or straight channel (none)")
    p.add_argument("--resolution", choices=_RESOLUTIONS, default="coarse",
                   help="mesh level (docs/pumps.md; default: coarse)")
    p.add_argument("--phases", default=None,
                   help="phase points over the symmetry window T/2 (peristaltic) or T/4 (gear); "
                        "default 16 / 8, i.e. 32 per period")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="PNG", help="write a figure")


def add_args(name, p):
    _common(p)
    if name == "pump":
        p.add_argument("--width", default="4um", help="channel width W in x3 (default: 4um)")
        p.add_argument("--vtk", metavar="VTU", help="write the flow field at t = 0 (VTU)")
    else:
        p.add_argument("--widths", default="3.2um,4um,10um,20um",
                       help="comma-separated channel widths (default: 3.2um,4um,10um,20um)")


def _quantity(text, kind, name):
    from cli.units import parse_quantity

    return parse_quantity(text, kind, name)


def _params(args):
    from cli.errors import UsageError
    from cli.units import parse_number

    phases = None
    if args.phases is not None:
        try:
            phases = int(args.phases)
        except ValueError:
            raise UsageError(f"--phases: {args.phases!r} is not an integer; give an integer >= 1") from None
        if phases < 1:
            raise UsageError(f"--phases: {phases} out of range; give an integer >= 1")
    par = parse_number(args.parasitic_x3, "--parasitic-x3", lo=0.0, hi=1.0, hi_open=True)
    if par and args.design != "peristaltic":
        raise UsageError("--parasitic-x3 applies to --design peristaltic only")
    p = {
        "design": args.design,
        "radius": _quantity(args.radius, "length", "--radius"),
        "frequency": _quantity(args.frequency, "frequency", "--frequency"),
        "viscosity": _quantity(args.viscosity, "viscosity", "--viscosity"),
        "dipole": not args.no_dipole,
        "wall_rule": args.wall_rule,
        "parasitic_x3": par,
        "resolution": args.resolution,
        "phases": phases,
    }
    if args.design == "gear":
        p["cavity"] = args.cavity
    for key in ("radius", "frequency", "viscosity"):
        if not p[key] > 0:
            raise UsageError(f"--{key}: {p[key]!r} out of range; must be > 0")
    return p


_SUMMARY = ("design", "width_m", "Q_over_a3omega", "Q_m3_per_s", "Q_nl_per_h", "F1max", "F2max",
            "efficiency", "omega_t0", "Q_t0_over_a3omega", "velocity_tracking_error", "resolution",
            "cells", "n_dofs", "phases", "dipole", "wall_rule", "wall_time_s")


def _print_record(rec):
    for k in _SUMMARY:
        v = rec.get(k)
        if isinstance(v, float):
            v = f"{v:.6g}"
        elif isinstance(v, list) and v and isinstance(v[0], float):
            v = "[" + ", ".join(f"{x:.4f}" for x in v) + "]"
        print(f"{k:26s} {v}")


def run(name, args):
    from cli.errors import UsageError

    params = _params(args)
    if name == "pump":
        from fullmodels.pumps.model import run_pump
        from fullmodels.pumps.plots import plot_record, write_vtk

        params["width"] = _quantity(args.width, "length", "--width")
        params["keep_field"] = bool(args.vtk)
        rec = run_pump(params)
        if args.plot:
            plot_record(rec, args.plot)
        if args.vtk:
            write_vtk(rec, args.vtk)
        rec = {k: v for k, v in rec.items() if not k.startswith("_")}
        if args.json:
            print(json.dumps(rec))
        else:
            _print_record(rec)
        return 0
    from fullmodels.pumps.model import sweep_widths
    from fullmodels.pumps.plots import plot_sweep

    widths = [s for s in args.widths.split(",") if s.strip()]
    if not widths:
        raise UsageError("--widths: give a comma-separated list of lengths, e.g. 3.2um,4um,10um")
    recs = sweep_widths(params, [_quantity(s, "length", "--widths") for s in widths])
    if args.plot:
        plot_sweep(recs, args.plot)
    if args.json:
        keys = ("width_m", "Q_over_a3omega", "Q_nl_per_h", "F1max", "F2max", "efficiency",
                "efficiency_power", "wall_time_s")
        print(json.dumps({"design": args.design, "resolution": args.resolution,
                          "sweep": [{k: r[k] for k in keys} for r in recs]}))
    else:
        print(f"{'W_um':>6s} {'Q/(a3w)':>10s} {'Q_nl/h':>9s} {'F1max':>7s} {'F2max':>7s} {'eff':>7s}")
        for r in recs:
            print(f"{r['width_m'] * 1e6:6.2f} {r['Q_over_a3omega']:10.4f} {r['Q_nl_per_h']:9.4f} "
                  f"{r['F1max']:7.3f} {r['F2max']:7.3f} {r['efficiency']:7.4f}")
    return 0
