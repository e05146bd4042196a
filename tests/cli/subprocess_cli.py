"""Run ``partrom`` as a subprocess (``python -m cli.main``) from the repository root, one BLAS
thread; never a traceback on stderr."""
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def partrom(*args):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run([sys.executable, "-m", "cli.main", *args], capture_output=True, text=True,
                       cwd=ROOT, env=env, timeout=120)
    assert "Traceback" not in p.stderr, p.stderr
    return p
