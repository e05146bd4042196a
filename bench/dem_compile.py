"""First-run cost of ``partrom track``: each shipped example with an empty numba cache (cold: the
kernels compile) and again with the cache it left (warm), each a fresh process, against the
baseline ``python -c "import numba"`` measured in the same run.

Reports the wall and CPU time (user + sys of the child) of every run; the target is a cold first
run of each example of at most 15 s on 2 cores. The compile cost per kernel function (numba's
compile events, inclusive of the functions it calls) is printed with ``--profile EXAMPLE``.

    python bench/dem_compile.py [--json] [--profile examples/settling.toml]
"""
import argparse
import glob
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

_PROFILE = r"""
import sys, time
from numba.core import event
from cli.main import main

class Compiles(event.Listener):
    def __init__(self):
        self.start, self.rows = {}, []
    def on_start(self, e):
        self.start[id(e.data["dispatcher"]), str(e.data["args"])] = time.perf_counter()
    def on_end(self, e):
        key = id(e.data["dispatcher"]), str(e.data["args"])
        self.rows.append((time.perf_counter() - self.start[key],
                          e.data["dispatcher"].py_func.__qualname__))

rec = Compiles()
event.register("numba:compile", rec)
try:
    main(["track", sys.argv[1], "--no-write"])
except SystemExit:
    pass
for t, name in sorted(rec.rows, reverse=True)[:25]:
    print(f"{t:8.2f} s  {name}", file=sys.stderr)
"""


def _run(cmd, env):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, cwd=ROOT)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({p.returncode}): {p.stderr.decode()[-400:]}")
    return wall, cpu


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--profile", metavar="EXAMPLE", help="print the compile time per kernel "
                    "function of one cold run of this scenario instead")
    a = ap.parse_args(argv)
    env = {**os.environ, "PYTHONPATH": ROOT + os.pathsep + os.environ.get("PYTHONPATH", "")}
    if a.profile:
        cache = tempfile.mkdtemp(prefix="partrom-numba-cold-")
        try:
            subprocess.run([sys.executable, "-c", _PROFILE, a.profile], cwd=ROOT, check=True,
                           env={**env, "NUMBA_CACHE_DIR": cache})
        finally:
            shutil.rmtree(cache, ignore_errors=True)
        return
    base_wall, base_cpu = _run([sys.executable, "-c", "import numba"], env)
    rows = []
    for example in sorted(glob.glob(os.path.join(ROOT, "examples", "*.toml"))):
        cache = tempfile.mkdtemp(prefix="partrom-numba-cold-")
        try:
            cmd = [sys.executable, "-m", "cli.main", "track", example, "--no-write"]
            cenv = {**env, "NUMBA_CACHE_DIR": cache}
            cold = _run(cmd, cenv)
            warm = _run(cmd, cenv)
        finally:
            shutil.rmtree(cache, ignore_errors=True)
        rows.append({"example": os.path.relpath(example, ROOT), "cold_wall_s": cold[0],
                     "cold_cpu_s": cold[1], "warm_wall_s": warm[0], "warm_cpu_s": warm[1],
                     "cold_over_baseline": cold[0] / base_wall})
    out = {"baseline": "python -c 'import numba'", "baseline_wall_s": base_wall,
           "baseline_cpu_s": base_cpu, "load_average_1min": os.getloadavg()[0],
           "target_cold_wall_s": 15.0, "examples": rows}
    if a.json:
        print(json.dumps(out, indent=1))
        return
    print(f"baseline {out['baseline']}: {base_wall:.2f} s wall (load {out['load_average_1min']:.1f})")
    for r in rows:
        ok = "ok" if r["cold_wall_s"] <= 15.0 else "OVER 15 s"
        print(f"{r['example']}: cold {r['cold_wall_s']:.1f} s wall / {r['cold_cpu_s']:.1f} s CPU, "
              f"warm {r['warm_wall_s']:.1f} s ({r['cold_over_baseline']:.0f}x baseline) {ok}")


if __name__ == "__main__":
    main()
