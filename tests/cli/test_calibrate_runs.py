"""One campaign per output folder, and interrupts that stop everything but keep everything
finished: `partrom calibrate` on the cheap toy pump campaign (calibration.toy_models: 12 points), whose points
sleep PARTROM_TOY_POINT_SECONDS each so that a run can be caught mid-way."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from calibration.folder_lock import FolderLocked, folder_lock

REPO = Path(__file__).resolve().parents[2]


def _n_points():
    import calibration.toy_models  # noqa: F401  (registers the toy campaigns)
    from calibration import registry

    c = registry.build_campaign(registry.get("toy-pump"), "quick")
    return len(set(c.keys()))


N_POINTS = _n_points()


def env(seconds):
    return {**os.environ, "PYTHONPATH": str(REPO), "OMP_NUM_THREADS": "1",
            "PARTROM_CAMPAIGN_PLUGINS": "calibration.toy_models", "PARTROM_BUILTIN_CAMPAIGNS": "0",
            "PARTROM_TOY_POINT_SECONDS": str(seconds)}


def calibrate(out, *extra, seconds=0.0, popen=False, timeout=180):
    argv = [sys.executable, "-m", "cli.main", "calibrate", "toy-pump", "--plan", "quick",
            "--out", str(out), *extra]
    if popen:
        return subprocess.Popen(argv, env=env(seconds), cwd=REPO, start_new_session=True,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    p = subprocess.run(argv, env=env(seconds), cwd=REPO, capture_output=True, text=True,
                       timeout=timeout)
    assert "Traceback" not in p.stderr, p.stderr
    return p


def records(out):
    rdir = Path(out) / "records"
    return sorted(p.stem for p in rdir.glob("[0-9a-f]*.json")) if rdir.exists() else []


def wait_for_records(proc, out, n, timeout=60):
    t0 = time.time()
    while len(records(out)) < n:
        if proc.poll() is not None:
            pytest.fail(f"run ended early: {proc.stderr.read()}")
        if time.time() - t0 > timeout:
            pytest.fail("no progress")
        time.sleep(0.02)


def group_processes(pgid):
    """Live (non-zombie) processes of process group ``pgid``."""
    out = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            stat = (d / "stat").read_text()
        except OSError:
            continue
        fields = stat.rsplit(")", 1)[1].split()
        if fields[0] != "Z" and int(fields[2]) == pgid:
            out.append(int(d.name))
    return out


# ----------------------------------------------------------------------------- item: one run per folder
def test_second_run_on_a_locked_folder_is_refused(tmp_path):
    with folder_lock(tmp_path / "run"):
        # a run that waited for the lock instead of refusing would hang into the timeout
        p = calibrate(tmp_path / "run", "--resume", "--json", timeout=60)
    assert p.returncode == 1, p.stderr
    line, = p.stderr.strip().splitlines()
    assert "locked" in line and str(os.getpid()) in line
    assert json.loads(p.stdout)["exit_code"] == 1
    assert records(tmp_path / "run") == []


def test_two_runs_at_once_one_is_refused(tmp_path):
    """Two `calibrate --resume` started together: one computes, the other is refused at once."""
    out = tmp_path / "run"
    a = calibrate(out, "--resume", "--workers", "0", seconds=0.2, popen=True)
    b = calibrate(out, "--resume", "--workers", "0", seconds=0.2, popen=True)
    (oa, ea), (ob, eb) = a.communicate(timeout=180), b.communicate(timeout=180)
    codes = sorted([a.returncode, b.returncode])
    assert codes == [0, 1], (ea, eb)
    refused_err = ea if a.returncode == 1 else eb
    assert "locked" in refused_err and "Traceback" not in ea + eb
    assert len(records(out)) == N_POINTS


def test_a_refused_run_leaves_no_folder(tmp_path):
    p = subprocess.run([sys.executable, "-m", "cli.main", "calibrate", "nonsense", "--out",
                        str(tmp_path / "new")], env=env(0), cwd=REPO, capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 2 and "unknown campaign" in p.stderr
    assert not (tmp_path / "new").exists()


def test_lock_dies_with_its_process(tmp_path):
    out = tmp_path / "run"
    code = ("import sys, time; from calibration.folder_lock import folder_lock\n"
            f"with folder_lock({str(out)!r}):\n print('held', flush=True); time.sleep(60)")
    holder = subprocess.Popen([sys.executable, "-c", code], env=env(0), stdout=subprocess.PIPE,
                              text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(FolderLocked, match="locked by another run"):
            with folder_lock(out):
                pass
    finally:
        holder.kill()
        holder.wait()
    with folder_lock(out):  # no stale lock after SIGKILL
        pass


def test_live_writers_temp_files_are_kept(tmp_path):
    """Start-up removes the temp files of dead writers only."""
    from calibration.campaign import Campaign, run_campaign

    sleeper = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        rdir = tmp_path / "records"
        rdir.mkdir()
        live = rdir / f".tmp-{sleeper.pid}-abc.json-x1"
        live.write_text("{in progress")
        dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                              capture_output=True, text=True).stdout.strip()
        stale = rdir / f".tmp-{dead}-abc.json-x2"
        stale.write_text("{left by a killed run")
        from calibration.toy_models import TOY_MIGRATION

        c = Campaign("toy", TOY_MIGRATION, [{"beta": 0.2, "ca": 0.01, "y": 0.1, "z": 0.0}])
        assert run_campaign(c, tmp_path, workers=0, resume=True).complete
        assert live.exists() and not stale.exists()
    finally:
        sleeper.kill()
        sleeper.wait()


def test_unreachable_scheduler_leaves_nothing_that_refuses_the_next_run(tmp_path):
    pytest.importorskip("distributed")
    out = tmp_path / "run"
    e = {**env(0), "DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT": "1s"}
    p = subprocess.run([sys.executable, "-m", "cli.main", "calibrate", "toy-pump", "--out",
                        str(out), "--scheduler", "tcp://127.0.0.1:9"], env=e, cwd=REPO,
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 1 and "Traceback" not in p.stderr, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1
    assert not (out / "campaign.json").exists()
    q = subprocess.run([sys.executable, "-m", "cli.main", "calibrate", "toy-pump", "--out",
                        str(out), "--workers", "0"], env=e, cwd=REPO, capture_output=True,
                       text=True, timeout=120)
    assert q.returncode == 0, q.stderr


# ----------------------------------------------------------------------------- item: interrupts
@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_interrupt_saves_finished_then_resume_computes_only_the_missing(tmp_path, sig, code):
    out = tmp_path / "run"
    proc = calibrate(out, "--workers", "2", seconds=0.5, popen=True)
    try:
        wait_for_records(proc, out, 4)
        os.killpg(proc.pid, sig)  # as a terminal's Ctrl-C does: the whole process group
        t0 = time.time()
        _, err = proc.communicate(timeout=15)
        stopped_after = time.time() - t0
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == code, err
    assert stopped_after < 5, stopped_after
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "interrupted by" in lines[0] and "--resume" in lines[0], err
    saved = records(out)
    assert 4 <= len(saved) < N_POINTS
    time.sleep(1.0)  # nothing keeps computing after the exit
    assert records(out) == saved and group_processes(proc.pid) == []
    r = calibrate(out, "--workers", "2", "--resume", "--json")
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    assert summary["skipped"] == len(saved) and summary["ran"] == N_POINTS - len(saved)


def test_sigkill_of_the_coordinator_leaves_no_worker(tmp_path):
    out = tmp_path / "run"
    proc = calibrate(out, "--workers", "2", seconds=0.5, popen=True)
    try:
        wait_for_records(proc, out, 2)
        assert len(group_processes(proc.pid)) >= 3  # coordinator + 2 workers
        os.kill(proc.pid, signal.SIGKILL)  # the coordinator only
        proc.wait(timeout=10)
        t0 = time.time()
        while group_processes(proc.pid) and time.time() - t0 < 10:
            time.sleep(0.1)
        left = group_processes(proc.pid)
    finally:
        for pid in group_processes(proc.pid):
            os.kill(pid, signal.SIGKILL)
    assert left == [], f"processes left behind: {left}"
