"""`partrom fullmodel electrokinetic`: a rigid or soft particle in the electrokinetic sorter (Zhou et al. 2016).

Standard library only at module level; the full model is imported inside ``run``.
"""

NAME = "electrokinetic"
HELP = "rigid or neo-Hookean particle in the converging-expanding electrokinetic sorter"
DESCRIPTION = HELP + """

The sorter of Zhou et al. (2016) as inferred in docs/electrokinetic.md: inlet width 200 um, a hump
of two quarter-circles (r1 rising, r2 falling) on the lower wall, two equal outlets. Laplace
potential (phi0 set so that the inlet channel field is --field), Stokes flow with Smoluchowski slip
(zeta_w = -60 mV, zeta_p = 20 mV), Maxwell-stress DEP, force- and torque-free particle.
With --shear-modulus the particle is an incompressible neo-Hookean disc in its quasi-static shape
under the Maxwell and fluid tractions (eqs. 12-14); without it, rigid (the stiff limit).
Point mode (--x/--y): velocity, DEP force and shape at one position, seconds. Trajectory mode
(default): re-meshed quasi-static path from the start position to the outlet plane, outlet and exit
position (from the lower outlet wall), about a minute (rigid) to two (soft) on one core.
Needs the optional gmsh (pip install gmsh) to mesh each position."""
EPILOG = """examples:
  partrom fullmodel electrokinetic --field 30kV/m --r1 60um --r2 120um --x=-30um --y 75um --json
      # rigid: velocity ~ (1.99, 1.13) mm/s above the rising arc (negative DEP lifts it)
  partrom fullmodel electrokinetic --shear-modulus 20Pa --field 30kV/m --x=-30um --y 75um
      # the soft particle there: Taylor deformation ~3 %, lifted ~2.5 % more slowly
  partrom fullmodel electrokinetic --shear-modulus 20Pa --field 30kV/m --plot traj.png --json
      # whole path (~86 positions): outlet and exit position; the plot shows |E| and the shapes"""


def add_args(p):
    p.add_argument("--field", required=True, help="electric field in the inlet channel, e.g. 30kV/m")
    p.add_argument("--shear-modulus", help="shear modulus of the neo-Hookean particle, e.g. 20Pa "
                        "(default: rigid)")
    p.add_argument("--r1", default="60um", help="radius of the rising quarter-circle (default 60um)")
    p.add_argument("--r2", default="120um", help="radius of the falling quarter-circle (default 120um)")
    p.add_argument("--particle-radius", default="10um", help="particle radius (default 10um)")
    p.add_argument("--x", help="point mode: particle centre x (hump top at x = 0; write --x=-30um)")
    p.add_argument("--y", help="point mode: particle centre y (inlet floor at y = 0)")
    p.add_argument("--start-x", default="-160um", help="trajectory start x (default -160um)")
    p.add_argument("--start-y", default="20um",
                   help="trajectory start y (default 20um: a 10 um gap to the lower wall)")
    p.add_argument("--stop-x", help="trajectory end x, where outlet and exit position are read "
                        "(default: 100um before the outlet plane)")
    p.add_argument("--step", default="10um", help="trajectory step length (default 10um)")
    p.add_argument("--mesh", default="25um", help="element size away from the particle (default 25um)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="PNG", help="trajectory mode: draw |E|, the walls, the path "
                        "and (soft) the particle's shape along it")
    p.add_argument("--vtk", metavar="VTU", help="write the fields for ParaView: around the particle "
                        "(point mode) or in the channel without it (trajectory mode)")


def _plot(path, device, res, field_map):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(9, 3.8))
    pts, tri, mag = field_map
    cs = ax.tricontourf(pts[:, 0] * 1e6, pts[:, 1] * 1e6, tri, mag / 1e3, levels=20, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="|E| (kV/m)", shrink=0.8)
    for seg in device.loop():
        if hasattr(seg, "centre"):
            a0 = np.arctan2(seg.start[1] - seg.centre[1], seg.start[0] - seg.centre[0])
            a1 = np.arctan2(seg.end[1] - seg.centre[1], seg.end[0] - seg.centre[0])
            t = np.linspace(a0, a1, 40)
            xs, ys = seg.centre[0] + seg.radius * np.cos(t), seg.centre[1] + seg.radius * np.sin(t)
        else:
            xs, ys = [seg.start[0], seg.end[0]], [seg.start[1], seg.end[1]]
        ax.plot(np.asarray(xs) * 1e6, np.asarray(ys) * 1e6, "k" if seg.tag == "wall" else "w:", lw=1)
    c = np.asarray(res["centres_m"]) * 1e6
    label = res["particle"] + ("" if res["shear_modulus_Pa"] is None
                               else f" G = {res['shear_modulus_Pa']:.3g} Pa")
    ax.plot(c[:, 0], c[:, 1], "r.-", ms=3, lw=0.8, label=f"{label}, outlet {res['outlet']}")
    rp = res["particle_radius_m"] * 1e6
    th = np.linspace(0.0, 2 * np.pi, 73)
    surfaces = res.get("surfaces") or [None] * len(c)
    for k in range(0, len(c), max(1, len(c) // 8)):
        x, y = c[k, 0] + rp * np.cos(th), c[k, 1] + rp * np.sin(th)
        if surfaces[k] is not None:              # the deformed outline (displacement modes)
            modes = np.asarray(surfaces[k]).reshape(2, -1, 2) * 1e6
            m = np.arange(modes.shape[1])
            d = np.cos(np.outer(th, m)) @ modes[0] + np.sin(np.outer(th, m)) @ modes[1]
            x, y = x + d[:, 0], y + d[:, 1]
        ax.plot(x, y, "w-", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (um)")
    ax.set_ylabel("y (um)")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _field_map(device, phi0, h):
    """|E| at the vertices of the channel mesh without a particle (for the plot)."""
    import numpy as np

    from fullmodels.electrokinetic import flow, trajectory

    disc, phi = trajectory.channel_potential(device, phi0, h)
    g = flow.projected_gradient(disc, phi)
    mesh = disc.tagged.mesh
    nv = mesh.t.max() + 1
    gx, gy = g[disc.vector.nodal_dofs[0][:nv]], g[disc.vector.nodal_dofs[1][:nv]]
    return mesh.p[:, :nv].T, mesh.t.T, np.hypot(gx, gy), disc, phi


def run(args):
    from cli.errors import UsageError
    from cli.paths import output_file, plot_file
    from cli.units import check_parameter, parse_quantity

    if args.plot:
        args.plot = str(plot_file(args.plot))  # before the solve
    if args.vtk:
        args.vtk = str(output_file(args.vtk, "--vtk", (".vtu",)))
    field = parse_quantity(args.field, "field", "--field", positive=True)
    r1 = parse_quantity(args.r1, "length", "--r1", positive=True)
    r2 = parse_quantity(args.r2, "length", "--r2", positive=True)
    rp = parse_quantity(args.particle_radius, "length", "--particle-radius", positive=True)
    step = parse_quantity(args.step, "length", "--step", positive=True)
    h = parse_quantity(args.mesh, "length", "--mesh", positive=True)
    G = None if args.shear_modulus is None else parse_quantity(args.shear_modulus, "modulus",
                                                               "--shear-modulus", positive=True)
    from problems.electrokinetic import PARAMETERS

    checks = [("--field", "field", field), ("--r1", "r1", r1), ("--r2", "r2", r2),
              ("--particle-radius", "particle_radius", rp), ("--step", "step", step),
              ("--mesh", "mesh", h)]
    if G is not None:
        checks.append(("--shear-modulus", "shear_modulus", G))
    for flag, name, value in checks:
        check_parameter(PARAMETERS[name], value, flag)
    point = args.x is not None or args.y is not None
    if point and (args.x is None or args.y is None):
        raise UsageError("give both --x and --y (point mode), or neither (trajectory mode)")
    if args.plot and point:
        raise UsageError("--plot draws a trajectory; drop --x/--y")
    if point:
        centre = (parse_quantity(args.x, "length", "--x"), parse_quantity(args.y, "length", "--y"))
    else:
        centre = (parse_quantity(args.start_x, "length", "--start-x"),
                  parse_quantity(args.start_y, "length", "--start-y"))
    stop_x = None if args.stop_x is None else parse_quantity(args.stop_x, "length", "--stop-x")

    import time

    from fullmodels.electrokinetic import export, geometry, trajectory
    from fullmodels.electrokinetic.model import Electrokinetics

    device = geometry.SortingDevice(r1=r1, r2=r2)
    if not device.contains_disc(centre, rp):
        raise UsageError(f"--{'x/--y' if point else 'start-x/--start-y'} = ({centre[0]:.3g}, "
                         f"{centre[1]:.3g}) m puts the particle (radius {rp:.3g} m) on or outside "
                         "a wall; the centre must be more than one radius inside the channel")
    t0 = time.perf_counter()
    props = Electrokinetics()
    try:
        if point:
            phi0 = trajectory.inlet_potential(device, field, h)
            if G is None:
                state = trajectory.rigid_state_at(device, props, rp, centre, phi0, h, rp / 5)
                deformation = 0.0
            else:
                from fullmodels.electrokinetic.elastic_disc import NeoHookeanDisc

                soft = trajectory.soft_state_at(device, props, NeoHookeanDisc(rp, G), centre, phi0,
                                                h, rp / 5)
                state, deformation = soft.state, soft.deformation
            res = {"mode": "point", "x_m": centre[0], "y_m": centre[1],
                   "velocity_m_per_s": list(map(float, state.motion.velocity)),
                   "dep_force_N_per_m": list(map(float, state.dep[:2])),
                   "deformation": float(deformation), "elements": state.disc.tagged.n_elements}
            if args.vtk:
                export.write_vtu(args.vtk, state.disc, state.phi, state.motion.velocity_field,
                                 state.motion.pressure)
        else:
            from cli import progress

            with progress.bar(desc="electrokinetic path", unit="position") as bar:
                tr = trajectory.particle_trajectory(device, rp, centre, field, h=h,
                                                    h_particle=rp / 5, step=step, stop_x=stop_x,
                                                    shear_modulus=G,
                                                    progress=lambda x: bar.update(1))
            res = {"mode": "trajectory", "t_s": tr.t, "centres_m": tr.centres,
                   "velocities_m_per_s": tr.velocities, "outlet": tr.outlet,
                   "exit_position_m": tr.exit_position_m, "positions_solved": tr.solves,
                   "wall_contacts": tr.wall_contacts,
                   "deformation": tr.deformation or [0.0] * len(tr.t),
                   "surfaces": tr.surfaces or None}
            phi0 = tr.phi0
    except ImportError as exc:
        raise UsageError(f"fullmodel electrokinetic: {exc}") from exc
    except ValueError as exc:
        raise UsageError(f"fullmodel electrokinetic: {exc}") from exc
    res.update(particle="rigid" if G is None else "neo-Hookean", shear_modulus_Pa=G,
               field_V_per_m=field, r1_m=r1, r2_m=r2, particle_radius_m=rp,
               phi0_V=float(phi0), wall_time_s=time.perf_counter() - t0)
    if not point and (args.plot or args.vtk):
        fmap = _field_map(device, phi0, h)
        if args.vtk:
            export.write_vtu(args.vtk, fmap[3], fmap[4])
        if args.plot:
            _plot(args.plot, device, res, fmap[:3])
    if args.json:
        from cli import strict_json

        print(strict_json.dumps(res))
    elif point:
        u = res["velocity_m_per_s"]
        print(f"{res['particle']} particle at ({centre[0]*1e6:.1f}, {centre[1]*1e6:.1f}) um, "
              f"E = {field/1e3:.3g} kV/m (phi0 = {phi0:.3f} V): velocity ({u[0]*1e3:.4f}, "
              f"{u[1]*1e3:.4f}) mm/s, Taylor deformation {res['deformation']:.4f}; "
              f"{res['wall_time_s']:.1f} s")
    else:
        for t, c, d in zip(res["t_s"], res["centres_m"], res["deformation"]):
            print(f"  t={t*1e3:8.2f} ms  x={c[0]*1e6:8.2f} um  y={c[1]*1e6:7.2f} um  D={d:.4f}")
        print(f"outlet {res['outlet']}, exit position {res['exit_position_m']*1e6:.2f} um above the "
              f"lower outlet wall; {res['positions_solved']} positions, {res['wall_time_s']:.1f} s")
    return 0
