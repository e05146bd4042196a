"""Top-level `partrom --help` (one line per command, examples, exit codes, docs) and a closed
output pipe (`| head`) ending quietly."""
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _run(*args, **kw):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    return subprocess.run([sys.executable, "-m", "cli.main", *args], capture_output=True,
                          text=True, cwd=ROOT, env=env, timeout=120, **kw)


def test_top_level_help_lists_each_command_on_one_line():
    from cli.main import build_parser

    r = _run("--help")
    assert r.returncode == 0
    out = r.stdout
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    for name in sub.choices:
        lines = [ln for ln in out.splitlines() if ln.startswith(f"  {name} ")]
        assert len(lines) == 1, (name, lines)
        helptext = sub.choices[name].description.split("\n")[0]
        assert lines[0].split(None, 1)[1].strip() in helptext
    assert out.count("  partrom ") >= 2                              # two worked examples
    for code in ("0 success", "2 bad argument", "3 outside"):
        assert code in out
    assert "README.md" in out and "docs/" in out


def test_closed_pipe_ends_quietly():
    """A reader that goes away (`partrom drag --list --json | head -c 10`) gives no traceback."""
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.Popen([sys.executable, "-c",
                          "import sys, time; time.sleep(1.0); from cli.main import main; "
                          "sys.exit(main(['drag', '--list', '--json']))"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT, env=env)
    p.stdout.close()                                   # the reader is gone before we write
    err = p.stderr.read().decode()
    p.wait(timeout=120)
    p.stderr.close()
    assert "Traceback" not in err and "BrokenPipeError" not in err, err
    assert p.returncode == 141


def test_calibrate_and_validate_help_list_every_registered_campaign():
    from calibration import registry
    from cli.commands import _campaigns, calibrate, validate

    # other tests of the same process register the stand-ins of calibration.toy_models
    shipped = {n for n in registry.names() if not n.startswith("toy-")}
    assert set(_campaigns.CAMPAIGNS) == shipped
    assert _campaigns.LISTED in calibrate.DESCRIPTION
    for command in (calibrate, validate):
        import argparse

        parser = argparse.ArgumentParser()
        command.add_args(parser)
        assert _campaigns.LISTED in " ".join(parser.format_help().split())
