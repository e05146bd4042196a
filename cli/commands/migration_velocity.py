"""partrom migration-velocity: the master migration surface at one cross-section position."""
from . import _design as D

NAME = "migration-velocity"
HELP = "lateral migration velocity (v_y, v_z) of a soft particle from the master surface"
DESCRIPTION = HELP + """

Lengths in units of the channel side H (cross-section [-1/2, 1/2]^2, centre at 0), velocities in
units of the mean velocity u = Q/H^2 (seed 003). The particle centre must lie in the available
region |y|, |z| <= (1 - beta)/2. --plot draws the surface over the cross-section with a few
trajectories (needs matplotlib)."""
EPILOG = """examples:
  partrom migration-velocity --beta 0.3 --ca 0.1 --y 0.2 --z 0.1
  partrom migration-velocity --beta 0.3 --ca 0.01 --y 0.25 --z 0.25 --json
  partrom migration-velocity --beta 0.3 --ca 0.1 --y 0.2 --z 0.1 --plot surface.png"""


def add_args(p):
    p.add_argument("--beta", metavar="B", required=True, help="confinement D/H, in (0, 1)")
    p.add_argument("--ca", metavar="C", required=True, help="elastic capillary number, > 0")
    p.add_argument("--y", metavar="Y", required=True, help="particle centre y, units of H")
    p.add_argument("--z", metavar="Z", required=True, help="particle centre z, units of H")
    p.add_argument("--plot", metavar="PNG", help="draw the surface and trajectories to this file")
    D.add_common(p, "migration artifact (NAME.json, default: the shipped 'migration')")


def run(args):
    import rom
    from ..errors import UsageError
    from ..units import parse_number

    beta = parse_number(args.beta, "--beta", 0.0, 1.0, lo_open=True, hi_open=True)
    ca = parse_number(args.ca, "--ca", 0.0, None, lo_open=True)
    d = 0.5 * (1.0 - beta)
    y = parse_number(args.y, "--y", -d, d)
    z = parse_number(args.z, "--z", -d, d)
    art = D.load(args, "migration", "migration_surface")
    try:
        r = D.call(args, rom.migration_velocity, y, z, beta, ca, artifact=art,
                   extrapolate=args.extrapolate)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    vy, vz = float(r.v_y), float(r.v_z)
    D.require_finite("the migration velocity", vy, vz)
    plot = None
    if args.plot:
        plot = _plot(args.plot, art, beta, ca, y, z)
    return D.emit(args, {"beta": beta, "ca": ca, "y": y, "z": z, "v_y": vy, "v_z": vz,
                         "uncertainty_rel": r.uncertainty_rel, "artifact": r.artifact,
                         "plot": plot},
                  [f"beta = {beta:.4g}, Ca_e = {ca:.4g}, (y, z) = ({y:.4g}, {z:.4g}) H",
                   f"v_y = {vy:.4g} u, v_z = {vz:.4g} u   "
                   f"(+/- {D.fmt(100 * r.uncertainty_rel, '%', 2)} of the local scale)",
                   f"artifact {r.artifact}"] + ([f"plot written to {plot}"] if plot else []))


def _plot(path, art, beta, ca, y0, z0):
    import numpy as np

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        from ..errors import UsageError
        raise UsageError("--plot needs matplotlib (pip install matplotlib)") from None
    from rom.migration import SurfaceModel, integrate_trajectory

    m = SurfaceModel.from_artifact(art)
    d = 0.5 * (1.0 - beta)
    g = np.linspace(-d, d, 81)
    Y, Z = np.meshgrid(g, g, indexing="ij")
    vy, vz = m.velocity(Y, Z, beta, ca)
    fig, ax = plt.subplots(figsize=(5.2, 4.5))
    pc = ax.pcolormesh(Y, Z, np.hypot(vy, vz), shading="auto")
    fig.colorbar(pc, ax=ax, label="|v| / u")
    s = slice(None, None, 8)
    ax.quiver(Y[s, s], Z[s, s], vy[s, s], vz[s, s], color="w", alpha=0.7)
    starts = [(y0, z0), (0.9 * d, 0.9 * d), (0.9 * d, 0.3 * d), (-0.5 * d, 0.85 * d)]
    for ys, zs in starts:
        try:
            _, ty, tz, _ = integrate_trajectory(lambda a, b: m.velocity(a, b, beta, ca), ys, zs,
                                                beta, ca, max_steps=4000, rtol=1e-5)
            ax.plot(ty, tz, "r-", lw=1)
            ax.plot(ty[:1], tz[:1], "ro", ms=3)
        except RuntimeError:
            pass
    ax.add_patch(plt.Rectangle((-0.5, -0.5), 1, 1, fill=False, lw=1.5))
    ax.set_aspect("equal")
    ax.set_xlim(-0.5, 0.5)
    ax.set_ylim(-0.5, 0.5)
    ax.set_xlabel("y / H")
    ax.set_ylabel("z / H")
    ax.set_title(f"beta = {beta:.3g}, Ca_e = {ca:.3g}   [{art.id}]", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return str(path)
