"""The seed's sweeps (Zhou et al. 2016, figs. 4-8) as one documented command.

    OMP_NUM_THREADS=1 python -m fullmodels.electrokinetic.seed_sweeps [--workers 2] [--json OUT]

runs the soft particle (r_p = 10 um, starting with a 10 um gap above the lower wall, 100 um
upstream of the hump's foot: the start of the fig. 4 pair in the validation step and of the
``electrokinetic`` campaign) through the sorter for

- ``moduli``: six shear moduli from 20 to 200 Pa, log-spaced (the paper's "six different
  moduli" between its 20 and 200 Pa particles), at E = 30 kV/m, (r1, r2) = (60, 120) um;
- ``field``: E = 10, 20, 30, 40 kV/m (fig. 7: the text quotes 20/30/40 kV/m in one place and
  30/20/10 in another, so both sets are run) for G = 20 and 200 Pa at (60, 120) um;
- ``hump``: (r1, r2) = (90, 90), (80, 100), (40, 140), (30, 150) um (fig. 8) for G = 20 and 200
  Pa at 30 kV/m;

and prints one row per run (outlet, exit position above the lower outlet wall, largest Taylor
deformation, wall time) and, per pair, whether the two moduli leave through different outlets.
Recorded output: docs/electrokinetic.md, "Seed sweeps". Each run is one
:func:`~fullmodels.electrokinetic.campaign_point.run_point` (about a minute on an idle core).
"""
import argparse
import json
import math
import sys
from concurrent.futures import ProcessPoolExecutor

GAP, UPSTREAM, RADIUS = 10e-6, 100e-6, 10e-6
MODULI = tuple(round(20.0 * 10 ** (k / 5), 1) for k in range(6))       # 20 ... 200 Pa
FIELDS = (10e3, 20e3, 30e3, 40e3)
HUMPS = ((90e-6, 90e-6), (80e-6, 100e-6), (40e-6, 140e-6), (30e-6, 150e-6))
PAIR = (20.0, 200.0)


def runs():
    """``(sweep, G, E, r1, r2)`` of every run; the seed pair's runs are listed once."""
    out = [("moduli", G, 30e3, 60e-6, 120e-6) for G in MODULI]
    out += [("field", G, E, 60e-6, 120e-6) for E in FIELDS for G in PAIR if E != 30e3]
    out += [("hump", G, 30e3, r1, r2) for r1, r2 in HUMPS for G in PAIR]
    return out


def _one(run):
    from .campaign_point import run_point

    sweep, G, E, r1, r2 = run
    row = {"sweep": sweep, "shear_modulus_Pa": G, "field_V_per_m": E, "r1_m": r1, "r2_m": r2}
    try:
        r = run_point({"field": E, "r1": r1, "r2": r2, "particle_radius": RADIUS,
                       "shear_modulus": G, "start_x": -r1 - UPSTREAM, "start_y": RADIUS + GAP})
    except RuntimeError as exc:         # a run the model cannot finish is a row, not the end
        return {**row, "outlet": "failed", "exit_position_m": math.nan,
                "max_deformation": math.nan, "wall_time_s": math.nan, "error": str(exc)}
    print(f"{sweep} G={G:g} Pa E={E / 1e3:g} kV/m r1={r1 * 1e6:g} um: {r['outlet']} "
          f"{r['exit_position_m'] * 1e6:.1f} um", file=sys.stderr, flush=True)
    return {**row, "outlet": r["outlet"], "exit_position_m": r["exit_position_m"],
            "max_deformation": r["max_deformation"], "wall_time_s": r["wall_time_s"]}


def pairs(rows):
    """Per (E, r1, r2) with both moduli of the pair: their outlets and whether they separate."""
    key = {(r["field_V_per_m"], r["r1_m"], r["r2_m"], r["shear_modulus_Pa"]): r for r in rows}
    out = []
    for E, r1, r2 in sorted({(r["field_V_per_m"], r["r1_m"], r["r2_m"]) for r in rows}):
        soft, stiff = key.get((E, r1, r2, PAIR[0])), key.get((E, r1, r2, PAIR[1]))
        if soft and stiff and "failed" not in (soft["outlet"], stiff["outlet"]):
            out.append({"field_V_per_m": E, "r1_m": r1, "r2_m": r2, "outlets": [soft["outlet"],
                        stiff["outlet"]], "separated": soft["outlet"] != stiff["outlet"],
                        "exit_difference_m": stiff["exit_position_m"] - soft["exit_position_m"]})
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--json", metavar="OUT", help="also write the rows and pairs as JSON")
    a = ap.parse_args(argv)
    todo = runs()
    if a.workers > 1:
        with ProcessPoolExecutor(a.workers) as pool:
            rows = list(pool.map(_one, todo))
    else:
        rows = [_one(r) for r in todo]
    print("| sweep | G (Pa) | E (kV/m) | r1, r2 (um) | outlet | exit (um) | max D | wall (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['sweep']} | {r['shear_modulus_Pa']:g} | {r['field_V_per_m'] / 1e3:g} | "
              f"{r['r1_m'] * 1e6:g}, {r['r2_m'] * 1e6:g} | {r['outlet']} | "
              f"{r['exit_position_m'] * 1e6:.1f} | {r['max_deformation']:.3f} | "
              f"{r['wall_time_s']:.0f} |")
    print("\n| E (kV/m) | r1, r2 (um) | outlets 20 / 200 Pa | separated | exit 200 - 20 Pa (um) |")
    print("|---|---|---|---|---|")
    for p in pairs(rows):
        print(f"| {p['field_V_per_m'] / 1e3:g} | {p['r1_m'] * 1e6:g}, {p['r2_m'] * 1e6:g} | "
              f"{' / '.join(p['outlets'])} | {'yes' if p['separated'] else 'no'} | "
              f"{p['exit_difference_m'] * 1e6:+.1f} |")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"rows": rows, "pairs": pairs(rows)}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
