"""Run ``partrom`` in-process (cli.main.main) for the CLI tests: (exit code, stdout, stderr)."""
import contextlib
import io
import signal

from cli.main import main


class Computing(Exception):
    """A command ran past its time budget: it computed instead of refusing its arguments."""


def _alarm(signum, frame):
    raise Computing("the command computed instead of refusing its arguments")


def run_cli(argv, budget_s=None):
    """``main(argv)`` with stdout/stderr captured; ``budget_s`` fails a call that runs longer
    (SIGALRM). Never a traceback on stderr."""
    out, err = io.StringIO(), io.StringIO()
    old = None
    if budget_s:
        old = signal.signal(signal.SIGALRM, _alarm)
        signal.alarm(budget_s)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main([str(a) for a in argv])
            except SystemExit as exc:
                code = exc.code
    finally:
        if budget_s:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, old)
    assert "Traceback" not in err.getvalue(), err.getvalue()
    return (0 if code is None else code), out.getvalue(), err.getvalue()


HEAVY = ("numba", "sklearn", "scipy", "fullmodels", "calibration", "pyamg", "matplotlib")


def heavy_imports_of(*argvs):
    """The modules of :data:`HEAVY` loaded by running ``main(argv)`` for each of ``argvs`` in one
    fresh process (the design queries must load none of them)."""
    import subprocess
    import sys
    from pathlib import Path

    calls = "".join(f"    main({[str(a) for a in argv]!r})\n" for argv in argvs)
    code = ("import sys, io, contextlib\nfrom cli.main import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n" + calls +
            f"print([m for m in sys.modules if m.split('.')[0] in {HEAVY!r}])\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=Path(__file__).resolve().parents[2], timeout=120)
    assert out.returncode == 0, out.stderr
    return out.stdout.strip().splitlines()[-1]
