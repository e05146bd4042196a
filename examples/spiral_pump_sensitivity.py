"""Sensitivity of the spiral-vane pump's particle statistics to the two geometry items Shi et al.
(2025) do not give: the blade thickness (chosen 3 mm; 2 and 4 mm) and the guide-vane hub profile
(chosen linear 98.6 -> 88.4 mm; the fall over the vane's first half, ``early``, or its second half,
``late``). One run per geometry: 1 mm rubber particles, 40 particles, seed 1, 30 m3/h, 3000 rpm,
the defaults of ``track_particles`` otherwise. Prints per geometry the particle swirl over the second
half of impeller 1, impacts per particle and mean normal impact speed per surface kind and the peak
contact force, each with its standard error (docs/machines.md, "Sensitivity to the chosen
geometry").

Run: ``OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 python examples/spiral_pump_sensitivity.py [--json]
[--only NAME]`` (~30 CPU s per geometry).
"""
import argparse
import dataclasses
import json
import time

from fullmodels.machines import spiral_pump as S

BASE = S.SpiralPumpGeometry()
GEOMETRIES = {
    "chosen (t = 3 mm, linear hub)": BASE,
    "t = 2 mm": dataclasses.replace(BASE, blade_thickness=2e-3),
    "t = 4 mm": dataclasses.replace(BASE, blade_thickness=4e-3),
    "hub falls early": dataclasses.replace(BASE, guide_hub_profile="early"),
    "hub falls late": dataclasses.replace(BASE, guide_hub_profile="late"),
}


def study(geometry, diameter=1e-3, particles=40, seed=1):
    flow = S.PassageFlow(geometry=geometry)
    c = time.process_time()
    res = S.track_particles(flow, diameter=diameter, particles=particles, seed=seed, threads=1)
    cpu = time.process_time() - c
    swirl, swirl_se = S.impeller_swirl_second_half(res, geometry)
    kinds = S.surface_kind_statistics(res)
    out = {"swirl_m_per_s": swirl, "swirl_stderr_m_per_s": swirl_se, "cpu_s": cpu,
           "outlet": sum(res.exit_surface(i) == "outlet" for i in range(res.n)), "surfaces": {}}
    for k, s in kinds.items():
        out["surfaces"][k] = {"impacts_per_particle": s["impacts_per_particle"]["mean"],
                              "impacts_per_particle_stderr": s["impacts_per_particle"]["stderr"],
                              "v_n_m_per_s": s["v_n"]["mean"], "v_n_stderr": s["v_n"]["stderr"],
                              "peak_force_N": s["peak_force_N"]}
    return out


def _f(x, spec):
    return "-" if x is None else format(x, spec)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--only", choices=list(GEOMETRIES), action="append")
    args = ap.parse_args(argv)
    rows = {}
    for name, g in GEOMETRIES.items():
        if args.only and name not in args.only:
            continue
        rows[name] = study(g)
        r = rows[name]
        if not args.json:
            print(f"{name}: swirl {r['swirl_m_per_s']:.2f} +- {r['swirl_stderr_m_per_s']:.2f} m/s, "
                  f"{r['outlet']}/40 through the outlet, {r['cpu_s']:.1f} CPU s")
            for k, s in r["surfaces"].items():
                print(f"  {k:8s} {_f(s['impacts_per_particle'], '6.2f')} +- "
                      f"{_f(s['impacts_per_particle_stderr'], '.2f')} impacts/particle, v_n "
                      f"{_f(s['v_n_m_per_s'], '.3f')} +- {_f(s['v_n_stderr'], '.3f')} m/s, peak "
                      f"{_f(s['peak_force_N'], '.3g')} N", flush=True)
    if args.json:
        print(json.dumps(rows))
    return rows


if __name__ == "__main__":
    main()
