"""`partrom fullmodel spiral-pump`: particles through the three-stage spiral-vane pump (Shi et al.
2025), the DEM study of docs/machines.md.

Standard library only at module level; the full model is imported inside ``run``.
"""

NAME = "spiral-pump"
HELP = "particles through the three-stage spiral-vane pump (DEM among rotating blade rows)"
DESCRIPTION = HELP + """

The pump of Shi et al. (2025, Table 1; the lengths we chose are in docs/machines.md): rubber
particles injected at the inlet, tracked in the passage-mean flow of the three stages among the
rotating impeller blades, fixed guide vanes, hubs and casing (Hertz-Mindlin, seed Table 3), in
water with Wen-Yu drag, pressure-gradient and added-mass forces. Prints the particle swirl and
axial velocity along the axis (the curves of the seed's figs. 12-15) and, per surface, impacts per
particle, normal impact speeds, energy and peak force, and per row the particles' residence time
and the solids volume fraction it implies at 2 permille by mass (the outlet's particles). Limits (docs/machines.md): the passage-mean
flow does not turn round the blades, so small particles run into them where the flow has
incidence; the particle swirl stays near the fluid's ~10 m/s, below the seed's ~15 m/s.
Cost: ~0.3-1 CPU s per particle (the particles roll on the casing and are sub-stepped)."""
EPILOG = """examples:
  partrom fullmodel spiral-pump --particle-diameter 1mm --particles 40 --json
      # ~25 CPU s: swirl ~10.3 m/s through impeller 1, ~9.7 guide-vane impacts per particle
  partrom fullmodel spiral-pump --particle-diameter 1.75mm --particles 200 --plot fig12.png \\
      --vtk traj.vtp   # velocity along the axis like seed fig. 12; trajectories and blades"""


def add_args(p):
    from .._spiral_pump import add_operating_point

    add_operating_point(p)
    p.add_argument("--particles", default="200", help="particles tracked (default 200)")
    p.add_argument("--t-end", default="0.3s", help="simulated time (default 0.3s: the pump's "
                                                    "length at the mean axial speed, with margin)")
    p.add_argument("--dt", default="1e-4s", help="flow step (default 1e-4s)")
    p.add_argument("--seed", default="0", help="random seed of the injection positions")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="PNG", help="particle swirl and axial velocity along the axis")
    p.add_argument("--vtk", metavar="FILE", help="trajectories and blade surfaces for ParaView: "
                                                 "XML PolyData (.vtp) or legacy VTK (.vtk), by "
                                                 "the suffix")


def _plot(path, profile, geometry, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 3.8))
    for name, kind, stage, z0, z1 in geometry.regions():
        if kind == "impeller":
            ax.axvspan(z0 * 1e3, z1 * 1e3, color="0.92", lw=0)
        ax.text(0.5 * (z0 + z1) * 1e3, 0.98, name, transform=ax.get_xaxis_transform(),
                ha="center", va="top", fontsize=7)
    for key, label, style in (("circumferential_velocity_m_per_s", "circumferential Vc", "r.-"),
                              ("axial_velocity_m_per_s", "axial Vz", "b.-")):
        rows = [r for r in profile if r[key] is not None]
        ax.plot([r["axial_position_m"] * 1e3 for r in rows], [r[key] for r in rows], style,
                label=label)
    ax.set_xlabel("axial position (mm); impellers shaded")
    ax.set_ylabel("particle mean velocity (m/s)")
    ax.set_title(title, fontsize=9)
    ax.legend(loc="center right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def run(args):
    from cli.errors import UsageError
    from cli.paths import output_file, plot_file
    from cli.units import check_count
    from problems.spiral_pump import PARAMETERS

    from .._spiral_pump import operating_point

    if args.plot:
        args.plot = str(plot_file(args.plot))  # before the run
    if args.vtk:
        args.vtk = str(output_file(args.vtk, "--vtk", (".vtp", ".vtk"), default_suffix=".vtp"))
    values = operating_point(args, (("t_end", "time"), ("dt", "time")))
    n = check_count(args.particles, PARAMETERS["particles"], "--particles")
    seed = check_count(args.seed, PARAMETERS["seed"], "--seed")
    steps = values["t_end"] / values["dt"]
    if abs(steps - round(steps)) > 1e-9 * steps:
        raise UsageError(f"--t-end {args.t_end} must be a whole number of --dt {args.dt} steps")

    import time

    from fullmodels.machines import spiral_pump as S

    flow = S.PassageFlow(flow_rate=values["flow_rate"], speed=values["speed"] * 60.0)
    t0 = time.perf_counter()
    res = S.track_particles(flow, diameter=values["particle_diameter"],
                            density=values["density"], particles=n, seed=seed,
                            dt=values["dt"], t_end=values["t_end"])
    profile = S.axial_profile(res, flow.geometry)
    regions = S.region_volume_fractions(res, flow, density=values["density"])
    exits = {}
    for i in range(res.n):
        name = res.exit_surface(i) or "inside"
        exits[name] = exits.get(name, 0) + 1
    surfaces = [{"name": k, **v} for k, v in res.surface_tallies().items()]
    out = {"model": "spiral-pump", "particle_diameter_m": values["particle_diameter"],
           "density_kg_per_m3": values["density"], "particles": n, "seed": seed,
           "speed_rpm": values["speed"] * 60.0, "flow_rate_m3_per_s": values["flow_rate"],
           "t_end_s": values["t_end"], "dt_s": values["dt"],
           "euler_head_m": sum(flow.euler_head()), "exits": exits,
           "exit_fractions": res.ensemble()["exit_fractions"], "profile": profile,
           "regions": regions,
           "surfaces": surfaces, "wall_time_s": time.perf_counter() - t0}
    title = (f"{values['particle_diameter'] * 1e3:g} mm, {n} particles, "
             f"{values['speed'] * 60:.0f} rpm, {values['flow_rate'] * 3600:g} m3/h")
    if args.plot:
        _plot(args.plot, profile, flow.geometry, title)
    if args.vtk:
        from fullmodels.dem.output import write_vtk

        blades = [(w.name, w.unfolded()) for w in S.walls(flow) if w.name.endswith("blades")]
        write_vtk(res, args.vtk, surfaces=blades)
    if args.json:
        from cli import strict_json

        print(strict_json.dumps(out))
        return 0
    print(f"spiral-vane pump: {title}; Euler head {out['euler_head_m']:.1f} m; "
          f"{out['wall_time_s']:.1f} s")
    print("  exits: " + ", ".join(f"{k} {v}/{n}" for k, v in exits.items()))
    print("  region       z [mm]  swirl Vc [m/s]  axial Vz [m/s]")
    for r in profile:
        vc, vz = r["circumferential_velocity_m_per_s"], r["axial_velocity_m_per_s"]
        print(f"  {r['region']:11s} {r['axial_position_m'] * 1e3:7.1f}  "
              f"{'-' if vc is None else f'{vc:14.2f}'}  {'-' if vz is None else f'{vz:14.2f}'}")
    for r in regions:
        if r["volume_fraction"] is not None:
            print(f"  {r['region']:11s} residence {r['residence_time_s'] * 1e3:6.1f} ms (fluid "
                  f"{r['fluid_residence_time_s'] * 1e3:5.1f} ms), solids volume fraction "
                  f"{r['volume_fraction'] * 1e3:.3g} permille at 2 permille by mass")
    for s in surfaces:
        if s["impacts"]:
            ipp = s["impacts_per_particle"]
            print(f"  [{s['name']}] {ipp['mean']:.2f} +- {ipp['stderr']:.2f} impacts per "
                  f"particle, v_n mean {s['v_n']['mean']:.3g} m/s, peak force "
                  f"{s['peak_force_N']:.3g} N")
    return 0
