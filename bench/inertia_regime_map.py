"""The regime map of the combined model (README "Status"): channel Reynolds number against the
elastic capillary number at one confinement β, from the shipped artifacts (rom.attractors).

Colour: the regime (the largest lift/drift ratio on the focusing path: <= 0.1 deformability,
<= 1 mixed, > 1 inertial); hatched where the centre is unstable (the particle focuses off
the axis, at the face centres) — the boundary the coupled model predicts between centreline and
face-centre focusing. Lines: ratio = 0.1 and 1. Re above 1 is an extrapolation of the O(Re)
lift (docs/inertia.md).

    python bench/inertia_regime_map.py [--beta 0.2] [--out docs/regime-map.png] [--n 36]
"""
import argparse
import os
import sys
import warnings

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def regime_grid(beta, n, lift_artifact=None):
    import numpy as np

    from rom.attractors import attractors

    ca = np.geomspace(1e-3, 0.1, n)
    re = np.geomspace(0.01, 100.0, n)
    ratio = np.empty((n, n))
    off_axis = np.zeros((n, n), dtype=bool)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for i, r in enumerate(re):
            for j, c in enumerate(ca):
                a = attractors(beta, c, r, lift_artifact=lift_artifact)
                ratio[i, j] = a.inertia.inertial_to_deformability_ratio
                off_axis[i, j] = not a.fixed_points[0].stable
    return ca, re, ratio, off_axis


def figure(beta, ca, re, ratio, off_axis):
    import numpy as np

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    fig, ax = plt.subplots(figsize=(5.6, 4.9))
    band = np.digitize(ratio, [0.1, 1.0])
    cmap = ListedColormap(["#9ecae1", "#fdd0a2", "#fc9272"])
    ax.pcolormesh(ca, re, band, cmap=cmap, vmin=-0.5, vmax=2.5, shading="nearest")
    cs = ax.contour(ca, re, ratio, levels=[0.1, 1.0], colors="k", linewidths=1)
    ax.clabel(cs, fmt={0.1: "ratio 0.1", 1.0: "ratio 1"}, fontsize=7)
    ax.contourf(ca, re, off_axis.astype(float), levels=[0.5, 1.5], colors="none", hatches=["//"])
    ax.axhline(1.0, color="0.3", ls=":", lw=1)
    ax.text(ca[0] * 1.1, 1.15, "Re = 1: above, the O(Re) lift is extrapolated", fontsize=7)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("elastic capillary number Ca_e")
    ax.set_ylabel("channel Reynolds number Re")
    from matplotlib.patches import Patch

    ax.legend(handles=[Patch(color="#9ecae1", label="deformability (ratio <= 0.1)"),
                       Patch(color="#fdd0a2", label="mixed (0.1-1)"),
                       Patch(color="#fc9272", label="inertial (> 1)"),
                       Patch(facecolor="none", hatch="//", label="centre unstable: off-axis focusing")],
              loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=7)
    ax.set_title(f"drift + inertial lift, beta = {beta:g} (rom.attractors)", fontsize=9)
    fig.tight_layout()
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--beta", type=float, default=0.2)
    ap.add_argument("--n", type=int, default=36)
    ap.add_argument("--out", default="docs/regime-map.png")
    ap.add_argument("--lift-artifact", default=None)
    a = ap.parse_args()
    ca, re, ratio, off = regime_grid(a.beta, a.n, a.lift_artifact)
    fig = figure(a.beta, ca, re, ratio, off)
    fig.savefig(a.out, dpi=110)
    import numpy as np

    # the Re at which the centre turns unstable, per Ca_e (the centre-to-face boundary)
    edge = [float(re[np.argmax(off[:, j])]) if off[:, j].any() else None for j in range(len(ca))]
    print({"out": a.out, "ca": [float(ca[0]), float(ca[-1])],
           "re_centre_unstable_at_ca": dict(zip([f"{c:.3g}" for c in ca[::7]], edge[::7]))})


if __name__ == "__main__":
    main()
