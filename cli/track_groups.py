"""Per-group results of ``partrom track``: the scenario's ``[[particles]]`` groups by name.

The tracker concatenates the groups in file order into one particle array; this module reads
the same TOML for each group's name (``name = "1 mm"``; default ``group N``) and particle count
(``len(positions)`` or ``n``, default 1), slices the result accordingly, and gives each group
its statistics, its text block and its colour and legend entry in the trajectory plot.
"""
import math


def groups_of(scenario_path, n_particles):
    """[(name, slice)] of the scenario's particle groups, in file order.

    Falls back to one group "all particles" if the counts do not add up to ``n_particles`` (a
    scenario format this module does not know): never a wrong attribution.
    """
    try:
        import tomllib
    except ImportError:  # Python 3.10
        import tomli as tomllib

    with open(scenario_path, "rb") as f:
        doc = tomllib.load(f)
    out, start = [], 0
    for i, g in enumerate(doc.get("particles") or []):
        if not isinstance(g, dict):
            break
        if "positions" in g:
            count = len(g["positions"])
        else:
            count = g.get("n", 1)
        if isinstance(count, bool) or not isinstance(count, int) or count < 0:
            break
        out.append((str(g.get("name", f"group {i + 1}")), slice(start, start + count)))
        start += count
    if start != n_particles or not out:
        return [("all particles", slice(0, n_particles))]
    return out


def _mean(values):
    vals = [v for v in values if v is not None and math.isfinite(v)]
    return sum(vals) / len(vals) if vals else None


def group_summaries(res, groups):
    """One dict per group: n_particles, exits, residence time (mean, min, max), impacts, the
    mean final velocity of the particles still inside, the largest particle Re."""
    import numpy as np

    from fullmodels.dem import statistics as stats

    per = res.particle_summary()
    inside = np.all(np.isfinite(res.positions[-1]), axis=1)
    out = []
    for name, sl in groups:
        recs = per[sl]
        idx = np.arange(res.n)[sl]
        exits = {}
        for r in recs:
            key = r["exit"] or "inside"
            exits[key] = exits.get(key, 0) + 1
        rt = [r["residence_time"] for r in recs]
        vin = res.final.v[idx[inside[idx]]]
        out.append({
            "name": name, "n_particles": len(recs), "exits": exits,
            "exit_fractions": stats.exit_fractions(exits, len(recs)),
            "diameter_m": _mean([r["diameter"] for r in recs]),
            "residence_time": {"mean": _mean(rt), "min": min(rt) if rt else None,
                               "max": max(rt) if rt else None,
                               "stderr": stats.mean_error(rt)["stderr"]},
            "impacts": int(sum(r["n_impacts"] for r in recs)),
            "impacts_per_particle": stats.mean_error([r["n_impacts"] for r in recs]),
            "final_mean_velocity": vin.mean(axis=0).tolist() if len(vin) else None,
            "re_max": max((r["re_max"] for r in recs), default=0.0),
        })
    return out


def format_groups(summaries):
    """Text lines: one block per group under its name."""
    from cli.commands.track import exits_text, with_error

    lines = []
    for g in summaries:
        rt = g["residence_time"]
        lines.append(f"  [{g['name']}] {g['n_particles']} particle"
                     f"{'s' if g['n_particles'] != 1 else ''}, exits: "
                     + exits_text(g["exit_fractions"]))
        if rt["mean"] is not None:
            lines.append(f"    residence time [s]: mean {with_error(rt['mean'], rt['stderr'])}  "
                         f"min {rt['min']:.4g}  max {rt['max']:.4g};  wall impacts {g['impacts']}")
        v = g["final_mean_velocity"]
        if v is not None:
            lines.append(f"    mean final velocity [m/s]: ({v[0]:.4g}, {v[1]:.4g}, {v[2]:.4g})")
        lines.append(f"    max particle Re {g['re_max']:.3g}")
    return lines


def plot_groups(res, groups, path, axes=(0, 2), max_particles=200):
    """Trajectories projected on ``axes`` (default x-z), one colour per group, legend by name,
    written to the PNG ``path``."""
    from pathlib import Path

    import matplotlib.pyplot as plt

    fig = group_figure(res, groups, axes, max_particles)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return Path(path)


def group_figure(res, groups, axes=(0, 2), max_particles=200):
    """The matplotlib figure of :func:`plot_groups` (Agg backend)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = "xyz"
    fig, ax = plt.subplots(figsize=(6, 5), dpi=100)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    stride = max(1, res.n // max_particles)
    for k, (name, sl) in enumerate(groups):
        c = colours[k % len(colours)]
        idx = list(range(res.n))[sl][::stride] or list(range(res.n))[sl][:1]
        for j, i in enumerate(idx):
            ax.plot(res.positions[:, i, axes[0]], res.positions[:, i, axes[1]], lw=0.9, color=c,
                    label=name if j == 0 else None)
    ax.set_xlabel(f"{names[axes[0]]} [m]")
    ax.set_ylabel(f"{names[axes[1]]} [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"{res.n} particles, t = {res.t_end:g} s")
    ax.legend(title="group", fontsize=8)
    fig.tight_layout()
    return fig
