"""partrom drag: drag coefficient of a sphere from the registered drag laws (fullmodels.dem.drag)."""
NAME = "drag"
HELP = "drag coefficient Cd(Re) of a sphere from a registered drag law; --list shows the laws"
DESCRIPTION = HELP + """

Re = rho_f |u - v| d / mu (slip velocity, particle diameter); Cd = F / (1/2 rho_f |u - v|^2 pi d^2/4).
For the voidage laws (wen-yu, di-felice) Cd is the effective single-particle coefficient in a
suspension of the given voidage. A Re outside the law's range exits 2 naming the range."""
EPILOG = """examples:
  partrom drag --re 100                          # sphere-drag (seed 004 eq. 8): Cd = 1.10177
  partrom drag --re 100 --model schiller-naumann --json
  partrom drag --re 50 --model wen-yu --voidage 0.8
  partrom drag --list --json"""

DEFAULT_MODEL = "sphere-drag"


def add_args(p):
    p.add_argument("--re", type=float, metavar="RE", help="particle Reynolds number (>= 0)")
    p.add_argument("--model", default=DEFAULT_MODEL, metavar="NAME",
                   help=f"drag law (default: {DEFAULT_MODEL}); see --list")
    p.add_argument("--voidage", type=float, default=1.0,
                   help="fluid volume fraction for wen-yu / di-felice (default 1)")
    p.add_argument("--sphericity", type=float, default=1.0,
                   help="sphericity for haider-levenspiel (default 1)")
    p.add_argument("--list", action="store_true", help="list the drag laws with ranges and citations")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    import json

    from cli.errors import UsageError
    from fullmodels.dem import drag

    if args.list:
        laws = [drag.get_drag_law(n).describe() for n in drag.drag_law_names()]
        if args.json:
            print(json.dumps({"models": laws}))
        else:
            for d in laws:
                extra = "".join(f"; {k} in {r}" for k, r in d["parameters"])
                print(f"{d['model']:18s} {d['re_min']:g} <= Re <= {d['re_max']:g}{extra}\n"
                      f"{'':18s} {d['summary']}\n{'':18s} {d['citation']}")
        return 0
    if args.re is None:
        raise UsageError("--re is required (or use --list)")
    law = drag.get_drag_law(args.model)
    if args.re == 0.0:
        raise UsageError(f"Cd is infinite at --re 0 (Cd*Re -> {law.cdre(0.0):g}); "
                         f"accepted range for {law.name}: 0 < Re <= {law.re_max:g}")
    cd = law.cd(args.re, voidage=args.voidage, sphericity=args.sphericity)
    out = {"model": law.name, "re": args.re, "cd": cd}
    if law.uses_voidage:
        out["voidage"] = args.voidage
    if law.uses_sphericity:
        out["sphericity"] = args.sphericity
    if args.json:
        print(json.dumps(out))
    else:
        print(f"{law.name}: Re = {args.re:g}  Cd = {cd:.6g}")
    return 0
