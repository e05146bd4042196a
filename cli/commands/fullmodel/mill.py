"""`partrom fullmodel mill`: coal particles through the beater mill (Marijnissen & Rojek 2016), the
classification study of docs/machines.md.

Standard library only at module level; the full model is imported inside ``run``.
"""

NAME = "mill"
HELP = "particles through the beater mill and its classifier (DEM zone by zone): grade efficiency"
DESCRIPTION = HELP + """

The beater mill of Marijnissen & Rojek (2016; the dimensions we chose are in docs/machines.md):
coal particles injected at the inlet with the air's velocity and tracked with the DEM engine
(drag of the seed's eq. 8, gravity, impulse wall contacts with the housing and the flywheel's
swept cylinder) through the zonal air flow: the flywheel's Rankine swirl, the duct's plug flow and
the classifier's vortex round its outlet tube. For each size it prints the fraction escaped through
the outlet --t-end after injection (the seed's fig. 7 at 0.72 s) and where the particles are at
the seed's snapshot times 0.22-0.52 s and then (figs. 3-6),
the first-pass grade efficiency (the fraction that leaves on its first pass through the
classifier within --t-limit; the coarse fraction T = 1 - passed), the cut size d50 and the
sharpness d25/d75 (interpolated in log d between the given sizes; "undecided": still suspended in
the classifier or not yet there at --t-limit, counted coarse), and the anchors: the gravity
elutriation size of the classifier's up-flow and the equilibrium-orbit cut size at the outlet
tube (Barth 1956). Limits (docs/machines.md): no turbulence, so the cut is sharp and coarse
particles stay suspended in the vortex; a 2-D air flow uniform along the flywheel's axis."""
EPILOG = """examples:
  partrom fullmodel mill --sizes 1um,10um,100um --particles 40 --json
      # escaped at 0.72 s, first-pass grade efficiency, d50 between 10 and 100 um
  partrom fullmodel mill --sizes 30um,50um,60um,70um,100um --particles 100 --plot grade.png"""


def add_args(p):
    p.add_argument("--sizes", default="1um,10um,100um",
                   help="particle diameters, comma-separated (default 1um,10um,100um: the seed's)")
    p.add_argument("--particles", default="360", help="particles per size (default 360, the "
                                                      "seed's)")
    p.add_argument("--density", default="1550kg/m3", help="particle density (default 1550kg/m3, "
                                                          "the seed's coal)")
    p.add_argument("--rotor-speed", default="1000rpm", help="flywheel speed (default 1000rpm)")
    p.add_argument("--air-flow", default="5m3/s", help="air flow (default 5m3/s)")
    p.add_argument("--air-density", default="1.204kg/m3", help="air density (default 20 C)")
    p.add_argument("--air-viscosity", default="1.81e-5Pa.s", help="air viscosity (default 20 C)")
    p.add_argument("--t-end", default="0.72s", help="time after injection at which the escaped "
                                                     "fraction is counted (default 0.72s)")
    p.add_argument("--t-limit", default="5s", help="longest first pass through the classifier "
                                                    "(default 5s)")
    p.add_argument("--dt", default="5e-5s", help="flow step (default 5e-5s, the seed's)")
    p.add_argument("--contact", default="impulse", choices=("impulse", "linear-spring-dashpot"),
                   help="wall contact law (default impulse)")
    p.add_argument("--seed", default="0", help="random seed of the injection positions")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="PNG", help="grade efficiency and particle positions")
    p.add_argument("--vtk", metavar="VTP", help="the seed study's trajectories (every 10 ms, all "
                        "sizes; XML PolyData .vtp, or legacy .vtk) and the mill's walls")


FRAME_STEP = 0.01   # s: the --vtk paths' recording interval


def _sizes(text):
    from cli.errors import UsageError
    from cli.units import check_parameter, parse_quantity
    from problems.mill import PARAMETERS

    parts = [s for s in str(text).split(",") if s.strip()]
    if not parts:
        raise UsageError("--sizes needs at least one diameter, e.g. 1um,10um,100um")
    sizes = [check_parameter(PARAMETERS["size"], parse_quantity(s, "length", "--sizes",
                                                                 positive=True), "--sizes")
             for s in parts]
    if sorted(set(sizes)) != sizes:
        raise UsageError("--sizes must be increasing, without repeats")
    return sizes


def _plot(path, out, runs, geometry, times):
    """Passed fraction with the anchors (like seed fig. 7) and, per size, the particles' positions
    at the snapshot times (like seed figs. 3-6)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(1, 1 + len(runs), figsize=(4.2 * (1 + len(runs)), 4.4))
    ax = axes[0]
    ge = out["grade_efficiency"]
    d = [r["diameter_m"] * 1e6 for r in ge]
    ax.errorbar(d, [r["passed_fraction"] for r in ge], [r["stderr"] for r in ge], fmt="o-",
                label="first pass: passed 1 - T")
    ax.plot([r["diameter_m"] * 1e6 for r in out["sizes"]],
            [r["escaped_fraction"] for r in out["sizes"]], "s--",
            label=f"escaped by {out['t_end_s']:g} s (seed fig. 7)")
    for key, style, label in (("equilibrium_orbit_d50_m", ":", "equilibrium orbit"),
                              ("elutriation_d50_m", "-.", "elutriation")):
        ax.axvline(out[key] * 1e6, ls=style, color="0.4", label=label)
    ax.set_xscale("log")
    ax.set_ylim(-0.03, 1.05)
    ax.set_xlabel("particle diameter (um)")
    ax.set_ylabel("fraction")
    ax.legend(fontsize=7)
    for ax, run in zip(axes[1:], runs):
        for (x0, x1, z0, z1) in (geometry.box(z) for z in "GDRC"):
            ax.plot([x0, x1, x1, x0, x0], [z0, z0, z1, z1, z0], color="0.7", lw=0.8)
        ax.add_patch(plt.Circle(geometry.rotor_centre, geometry.rotor_radius, color="0.85"))
        ax.add_patch(plt.Circle(geometry.outlet_centre, geometry.outlet_radius, fill=False))
        colours = plt.cm.viridis(np.linspace(0, 1, len(times)))
        for t, c in zip(times, colours):
            pos = run.snapshots[t]
            ok = np.isfinite(pos[:, 0])
            ax.plot(pos[ok, 0], pos[ok, 2], "o", ms=1.5, color=c, ls="none", label=f"{t:g} s")
        ax.set_aspect("equal")
        ax.set_title(f"{run.diameter * 1e6:g} um", fontsize=9)
        ax.set_xlabel("x, depth (m)")
        ax.set_ylabel("z (m)")
        ax.legend(fontsize=6, loc="upper right", markerscale=3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def run(args):
    from cli.errors import UsageError
    from cli.paths import plot_file
    from cli.units import check_count, check_parameter, parse_quantity
    from problems.mill import PARAMETERS

    if args.plot:
        args.plot = str(plot_file(args.plot))  # before the run
    if args.vtk:
        from cli.paths import output_file

        args.vtk = str(output_file(args.vtk, "--vtk", (".vtp", ".vtk"), default_suffix=".vtp"))
    sizes = _sizes(args.sizes)
    kinds = {"density": "density", "rotor_speed": "frequency", "air_flow": "flow_rate",
             "air_density": "density", "air_viscosity": "viscosity", "t_end": "time",
             "t_limit": "time", "dt": "time"}
    values = {}
    for name, kind in kinds.items():
        flag = "--" + name.replace("_", "-")
        values[name] = check_parameter(PARAMETERS[name], parse_quantity(
            getattr(args, name), kind, flag, positive=True), flag)
    n = check_count(args.particles, PARAMETERS["particles"], "--particles")
    seed = check_count(args.seed, PARAMETERS["seed"], "--seed")
    for name in ("t_end", "t_limit"):
        steps = values[name] / values["dt"]
        if abs(steps - round(steps)) > 1e-9 * steps:
            raise UsageError(f"--{name.replace('_', '-')} must be a whole number of --dt steps")
    if values["density"] <= values["air_density"]:
        raise UsageError("--density must exceed --air-density (particles that rise in still air "
                         "are outside the model)")

    import time

    from fullmodels.machines.mill import study as S
    from fullmodels.machines.mill.airflow import MillAirFlow

    flow = MillAirFlow(air_flow=values["air_flow"], speed_rpm=values["rotor_speed"] * 60.0)
    common = dict(density=values["density"], air_density=values["air_density"],
                  air_viscosity=values["air_viscosity"], contact=args.contact, dt=values["dt"])
    t0 = time.perf_counter()
    runs = []
    snapshots = sorted({t for t in S.SEED_SNAPSHOTS if t < values["t_end"]} | {values["t_end"]})
    frame_step = None
    if args.vtk:  # 10 ms frames (or one per flow step when --dt is longer)
        frame_step = values["dt"] * max(1, round(FRAME_STEP / values["dt"]))
    seed_rows = S.size_fraction_study(flow, sizes=sizes, particles=n, seed=seed,
                                      t_end=values["t_end"], snapshot_times=tuple(snapshots),
                                      runs=runs, frame_step=frame_step, **common)
    ge = S.grade_efficiency(flow, sizes=sizes, particles=n, seed=seed,
                            t_limit=values["t_limit"], **common)
    d_orbit, r_o, u_r, u_t = S.equilibrium_orbit_d50(flow, values["density"],
                                                     values["air_density"],
                                                     values["air_viscosity"])
    upflow = flow.duct_velocity
    out = {"model": "mill", "sizes_m": sizes, "particles": n, "seed": seed,
           "density_kg_per_m3": values["density"], "rotor_speed_rpm": values["rotor_speed"] * 60,
           "tip_speed_m_per_s": flow.tip_speed, "air_flow_m3_per_s": values["air_flow"],
           "air_density_kg_per_m3": values["air_density"],
           "air_viscosity_Pa_s": values["air_viscosity"], "contact": args.contact,
           "dt_s": values["dt"], "t_end_s": values["t_end"], "t_limit_s": values["t_limit"],
           "sizes": seed_rows, "grade_efficiency": ge["rows"], "d50_m": ge["d50_m"],
           "sharpness": ge["sharpness"], "upflow_velocity_m_per_s": upflow,
           "elutriation_d50_m": S.elutriation_d50(upflow, values["density"],
                                                  values["air_density"],
                                                  values["air_viscosity"]),
           "classifier_radius_m": r_o, "classifier_swirl_velocity_m_per_s": u_t,
           "classifier_radial_velocity_m_per_s": u_r, "equilibrium_orbit_d50_m": d_orbit,
           "wall_time_s": time.perf_counter() - t0}
    if args.plot:
        _plot(args.plot, out, runs, flow.geometry, snapshots)
    if args.vtk:
        from fullmodels.dem.output import write_vtk

        frames = S.PathFrames(runs)
        write_vtk(frames, args.vtk, surfaces=flow.geometry.wall_surfaces())
        out["vtk"] = {"path": args.vtk, "frame_step_s": frame_step,
                      "frames": len(frames.times),
                      "first_particle": dict(zip((f"{d:g}" for d in sizes), frames.first)),
                      "surfaces": [name for name, _ in flow.geometry.wall_surfaces()]}
    if args.json:
        from cli import strict_json

        print(strict_json.dumps(out))
        return 0
    print(f"beater mill: {values['rotor_speed'] * 60:.0f} rpm (tip {flow.tip_speed:.1f} m/s), "
          f"{values['air_flow']:g} m3/s, {n} particles per size; {out['wall_time_s']:.1f} s")
    print("  d [um]  escaped by t_end  first pass: passed  rejected  undecided")
    for a, b in zip(seed_rows, ge["rows"]):
        print(f"  {a['diameter_m'] * 1e6:6.3g}  {a['escaped_fraction']:16.3f}  "
              f"{b['passed_fraction']:12.3f} +- {b['stderr']:.3f}  {b['rejected']:8d}  "
              f"{b['undecided']:9d}")
    d50 = "not bracketed" if ge["d50_m"] is None else f"{ge['d50_m'] * 1e6:.1f} um"
    print(f"  cut size d50 {d50}; sharpness d25/d75 {ge['sharpness']}")
    print(f"  anchors: equilibrium orbit at r = {r_o:g} m (u_theta {u_t:.2f}, u_r {u_r:.2f} "
          f"m/s): {d_orbit * 1e6:.1f} um; elutriation at the up-flow {upflow:.2f} m/s: "
          f"{out['elutriation_d50_m'] * 1e6:.0f} um")
    return 0
