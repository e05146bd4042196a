"""Inertial lift full model: cost of one lift-coefficient point and of the ``inertial-lift``
campaign.

1. One point of the campaign at the validated resolution (σ₁/h >= 0.84;
   fullmodels.inertia.campaign_point): the sphere at (0.13, 0.07) H, three Stokes problems (the
   FCM disturbance with the duct flow as background, two auxiliary unit forces) and the
   reciprocal integral. ``--beta`` selects the size (default 0.2: 16 cells per side, 24 x 16 x 16
   cells; 0.15 is the plan's most expensive, 20 cells). Target <= 60 s on 2 cores.
2. ``--campaign PLAN``: the campaign's wall time from its records (``--out DIR`` holding them:
   the sum of the points' own wall times and the first-to-last finishing span), without running
   anything.

    python bench/inertia.py [--beta B] [--json]
    python bench/inertia.py --campaign default --out campaigns/inertial-lift-default
"""
import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def one_point(beta):
    from fullmodels.inertia import MODEL

    t0 = time.perf_counter()
    r = MODEL.run({"beta": beta, "y": 0.13, "z": 0.07}, resolution="validated")
    return {"beta": beta, "wall_s": time.perf_counter() - t0, "cells": r["cells"],
            "sigma1_over_h": r["sigma1_over_h"], "stokes_solves": r["stokes_solves"],
            "c_L": [r["c_L_y"], r["c_L_z"]], "c_v": [r["c_v_y"], r["c_v_z"]]}


def campaign_cost(plan, out):
    import datetime as dt

    from calibration import registry
    from calibration.campaign import load_records

    spec = registry.get("inertial-lift")
    keys = set(registry.build_campaign(spec, plan).keys())
    recs = load_records(out, keys=keys, with_arrays=False)
    by_beta = {}
    for r in recs:
        by_beta.setdefault(r.params["beta"], []).append(float(r.outputs["wall_time_s"]))
    ends = sorted(dt.datetime.fromisoformat(r.meta["finished"].replace("Z", "+00:00"))
                  for r in recs)
    return {"plan": plan, "points": len(keys), "records": len(recs),
            "sum_point_wall_s": sum(sum(v) for v in by_beta.values()),
            "per_beta_mean_s": {str(b): sum(v) / len(v) for b, v in sorted(by_beta.items())},
            "finish_span_s": (ends[-1] - ends[0]).total_seconds() if ends else None}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--beta", type=float, default=0.2)
    ap.add_argument("--campaign", metavar="PLAN")
    ap.add_argument("--out", metavar="DIR")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    res = campaign_cost(a.campaign, a.out) if a.campaign else one_point(a.beta)
    if a.json:
        print(json.dumps(res))
    else:
        for k, v in res.items():
            print(f"{k}: {v}")


if __name__ == "__main__":
    main()
