"""Cold-start wall time of design queries vs ``python -c "import numpy"``.

Measures, interleaved and repeated (median of --repeat runs, each a fresh process):

- baseline: ``python -c "import numpy"``
- ``partrom --help``
- ``partrom focus --beta 0.3 --ca 0.1 --json`` with the shipped artifact (exit 1 and flagged
  when there is none yet)
- the same with ``--artifact`` pointing at a toy artifact (calibration.toy_models, built in a temp
  dir), so the full query path is timed even before a shipped artifact exists
- ``partrom pump ... --artifact TOY``

and checks that the query path imports neither numba, scikit-learn, scipy nor the full models.
Target: ratio (query / baseline) <= 2.5.

    python bench/cli.py [--repeat 15] [--json]
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def _cmd_partrom():
    exe = shutil.which("partrom") or os.path.join(os.path.dirname(sys.executable), "partrom")
    return [exe] if os.path.exists(exe) else [sys.executable, "-m", "cli.main"]


def _time(cmd, env):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    return time.perf_counter() - t0, p.returncode


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    tmp = tempfile.mkdtemp(prefix="partrom-bench-cli-")
    from calibration.toy_models import build_toy_artifacts

    arts = build_toy_artifacts(tmp)
    pr = _cmd_partrom()
    cases = {
        "baseline: python -c 'import numpy'": [sys.executable, "-c", "import numpy"],
        "partrom --help": pr + ["--help"],
        "partrom focus --beta 0.3 --ca 0.1 --json (shipped artifact)":
            pr + ["focus", "--beta", "0.3", "--ca", "0.1", "--json"],
        "partrom focus --beta 0.3 --ca 0.1 --json --artifact TOY":
            pr + ["focus", "--beta", "0.3", "--ca", "0.1", "--json", "--artifact",
                  str(arts["migration"])],
        "partrom focus (dimensional, units) --artifact TOY":
            pr + ["focus", "--height", "100um", "--diameter", "30um", "--shear-modulus", "10Pa",
                  "--viscosity", "1mPa.s", "--mean-velocity", "1cm/s", "--json", "--artifact",
                  str(arts["migration"])],
        "partrom pump ... --artifact TOY":
            pr + ["pump", "--design", "peristaltic", "--radius", "1.5um", "--frequency", "2Hz",
                  "--width", "4um", "--json", "--artifact", str(arts["pump"])],
    }
    times = {k: [] for k in cases}
    codes = {}
    for k, cmd in cases.items():  # warm the OS caches once
        _time(cmd, env)
    for _ in range(a.repeat):
        for k, cmd in cases.items():
            dt, rc = _time(cmd, env)
            times[k].append(dt)
            codes[k] = rc
    base = statistics.median(times["baseline: python -c 'import numpy'"])
    probe = ("import sys\nfrom cli.main import main\ntry:\n    main(['focus','--beta','0.3','--ca',"
             f"'0.1','--json','--artifact',{str(arts['migration'])!r}])\nexcept SystemExit:\n    pass\n"
             "print(sorted({m.split('.')[0] for m in sys.modules if m.split('.')[0] in "
             "('numba','sklearn','scipy','fullmodels','calibration','matplotlib','pyamg')}))")
    heavy = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                           env=env).stdout.strip().splitlines()[-1]
    rows = []
    for k in cases:
        med = statistics.median(times[k])
        rows.append({"case": k, "median_s": med, "min_s": min(times[k]),
                     "ratio_to_numpy": med / base, "exit_code": codes[k]})
    result = {"repeat": a.repeat, "python": sys.version.split()[0], "cpus": os.cpu_count(),
              "rows": rows, "heavy_modules_on_query_path": heavy, "target_ratio": 2.5}
    if a.json:
        print(json.dumps(result, indent=1))
    else:
        print(f"cold start, median of {a.repeat} runs (python {result['python']}, "
              f"{result['cpus']} cpus)")
        for r in rows:
            flag = ""
            if r["exit_code"] != 0:
                flag = f"  [exit {r['exit_code']}" + (": no shipped artifact yet]"
                                                      if "shipped" in r["case"] else "]")
            print(f"  {r['median_s'] * 1e3:7.1f} ms (min {r['min_s'] * 1e3:6.1f})  "
                  f"x{r['ratio_to_numpy']:.2f}  {r['case']}{flag}")
        print(f"heavy modules imported by the focus query: {heavy}  (target: [])")
        print(f"target: query / numpy <= {result['target_ratio']}")
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
