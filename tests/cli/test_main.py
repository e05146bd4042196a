"""End-to-end tests of the design-query and calibration commands (focus, migration-velocity,
pump, calibrate, validate): subprocess runs with exit codes and JSON schemas, and hypothesis
fuzzing in-process (150 argument vectors per command, mostly malformed: exit code in {0, 1, 2, 3},
never a traceback; the mostly valid vectors, 1320 of them, are tests/cli/test_fuzz.py's). Artifacts come from the analytic toy campaigns (calibration.toy_models): these test
the CLI machinery, not the physics."""
import contextlib
import io
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import calibration.toy_models  # noqa: F401  (registers the toy campaigns in-process)
from cli import strict_json
from cli.main import main

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def arts(tmp_path_factory):
    from calibration.toy_models import build_toy_artifacts

    return build_toy_artifacts(tmp_path_factory.mktemp("cli-artifacts"))


@pytest.fixture(scope="module")
def empty_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("no-artifacts")


def run(args, env_extra=None, empty=None):
    env = {**os.environ, "OMP_NUM_THREADS": "1", "PARTROM_CAMPAIGN_PLUGINS": "calibration.toy_models",
           "PARTROM_BUILTIN_CAMPAIGNS": "0"}
    if empty is not None:
        env["PARTROM_ARTIFACT_DIR"] = str(empty)
    env.update(env_extra or {})
    p = subprocess.run([sys.executable, "-m", "cli.main", *args], capture_output=True, text=True,
                       env=env, cwd=REPO, timeout=120)
    assert "Traceback" not in p.stderr, p.stderr
    return p


# ------------------------------------------------------------------------- end to end
def test_focus_dimensionless_json(arts):
    p = run(["focus", "--beta", "0.3", "--ca", "0.1", "--json", "--artifact", str(arts["migration"])])
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    for k in ("beta", "ca", "L_focus_over_H", "L_focus_m", "uncertainty_rel", "law_0p29",
              "artifact"):
        assert k in out
    assert out["L_focus_m"] is None and out["beta"] == 0.3
    assert out["law_0p29"] == pytest.approx(0.29 / (0.3 ** 3 * 0.1))
    assert out["artifact"].startswith("toy-migration@")


def test_focus_dimensional_matches_dimensionless(arts):
    a = ["--artifact", str(arts["migration"]), "--json"]
    # a viscous medium (100 mPa.s): Re = 0.01, inside the inertialess regime
    dim = json.loads(run(["focus", "--height", "100um", "--diameter", "30um", "--shear-modulus",
                          "1kPa", "--viscosity", "100mPa.s", "--mean-velocity", "1cm/s",
                          *a]).stdout)
    assert dim["beta"] == pytest.approx(0.3) and dim["ca"] == pytest.approx(0.01)
    nodim = json.loads(run(["focus", "--beta", "0.3", "--ca", "0.01", *a]).stdout)
    assert dim["L_focus_m"] == pytest.approx(nodim["L_focus_over_H"] * 1e-4, rel=1e-9)
    assert dim["transit_time_s"] == pytest.approx(nodim["T_focus_over_H_per_u"] * 1e-4 / 1e-2)
    # the same through the flow rate: Q = u H^2 = 1e-2 * 1e-8 m^3/s = 6 uL/min
    q = json.loads(run(["focus", "--height", "100um", "--diameter", "30um", "--shear-modulus",
                        "1kPa", "--viscosity", "100mPa.s", "--flow-rate", "6uL/min", *a]).stdout)
    assert q["L_focus_m"] == pytest.approx(dim["L_focus_m"], rel=1e-9)


def test_focus_inverse_round_trip(arts):
    a = ["--height", "100um", "--diameter", "30um", "--viscosity", "100mPa.s",
         "--artifact", str(arts["migration"]), "--json"]
    inv = json.loads(run(["focus", "--target-length", "2cm", "--shear-modulus", "10kPa", *a]).stdout)
    u = inv["mean_velocity_min_m_per_s"]
    assert inv["regime"] in ("deformability", "mixed") and inv["reynolds_channel"] == \
        pytest.approx(1000 * u * 1e-4 / 0.1)        # the Re of the answer (toy surface)
    fwd = json.loads(run(["focus", "--shear-modulus", "10kPa", "--mean-velocity", repr(u), *a]).stdout)
    assert fwd["L_focus_m"] == pytest.approx(0.02, rel=1e-6)
    g = json.loads(run(["focus", "--target-length", "2cm", "--mean-velocity", repr(u),
                        "--solve-for", "shear-modulus", *a]).stdout)
    assert g["shear_modulus_max_Pa"] == pytest.approx(1e4, rel=1e-6)
    # a target no Ca in the domain reaches: exit 3
    p = run(["focus", "--target-length", "1um", "--shear-modulus", "10kPa", *a])
    assert p.returncode == 3 and "target" in json.loads(p.stdout)["error"]


def test_no_shipped_artifact_is_exit_1(empty_dir):
    p = run(["focus", "--beta", "0.3", "--ca", "0.1"], empty=empty_dir)
    assert p.returncode == 1
    assert p.stderr.strip() == ("partrom: error: no shipped artifact 'migration' yet; "
                                "run partrom calibrate migration")
    p = run(["pump", "--design", "gear", "--radius", "1.5um", "--frequency", "2Hz", "--width",
             "4um", "--json"], empty=empty_dir)
    assert p.returncode == 1 and json.loads(p.stdout)["exit_code"] == 1


@pytest.mark.parametrize("argv,code,needle", [
    (["focus", "--beta", "1.2", "--ca", "0.1"], 2, "--beta"),
    (["focus", "--beta", "nan", "--ca", "0.1"], 2, "not finite"),
    (["focus", "--beta", "0.3"], 2, "missing --ca"),
    (["focus", "--height", "100um", "--diameter", "120um", "--shear-modulus", "1kPa",
      "--viscosity", "1mPa.s", "--mean-velocity", "1cm/s"], 2, "beta = D/H"),
    (["focus", "--height", "100 furlongs", "--diameter", "30um", "--shear-modulus", "1kPa",
      "--viscosity", "1mPa.s", "--mean-velocity", "1cm/s"], 2, "unknown length unit"),
    (["focus", "--height=-100um", "--diameter", "30um", "--shear-modulus", "1kPa",
      "--viscosity", "1mPa.s", "--mean-velocity", "1cm/s"], 2, "must be positive"),
    (["focus", "--height", "100um", "--diameter", "30um", "--shear-modulus", "1kPa",
      "--viscosity", "1mPa.s"], 2, "exactly one of --mean-velocity"),
    (["focus", "--beta", "0.3", "--ca", "0.1", "--height", "1mm"], 2, "cannot be combined"),
    (["focus", "--bogus"], 2, "unrecognized"),
    (["focus", "--beta", "0.5", "--ca", "0.01"], 3, "outside the validated domain"),
    (["focus", "--beta", "0.2", "--ca", "5"], 3, "ca = 5"),
    (["migration-velocity", "--beta", "0.2", "--ca", "0.01", "--y", "0.45", "--z", "0"], 2, "--y"),
    (["pump", "--design", "peristaltic", "--radius", "1.5um", "--frequency", "2Hz",
      "--width", "100um"], 3, "width_over_a"),
    (["pump", "--design", "peristaltic", "--radius", "1.5um", "--frequency", "2 furlongs",
      "--width", "4um"], 2, "--frequency"),
    (["pump", "--design", "rotary", "--radius", "1.5um", "--frequency", "2Hz", "--width", "4um"],
     2, "invalid choice"),
    (["pump", "--design", "peristaltic", "--radius", "1.5um", "--frequency", "2Hz",
      "--width", "4um", "--height", "9um"], 3, "height/radius"),
])
def test_errors_one_line_and_json(arts, argv, code, needle):
    art = arts["pump"] if argv[0] == "pump" else arts["migration"]
    p = run([*argv, "--artifact", str(art)])
    assert p.returncode == code, (p.returncode, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("partrom: error:") and needle in lines[0], lines
    if code != 2 or "unrecognized" not in needle and "invalid choice" not in needle:
        pj = run([*argv, "--artifact", str(art), "--json"])
        assert pj.returncode == code
        assert json.loads(pj.stdout)["exit_code"] == code


def test_extrapolate_warns_and_answers(arts):
    p = run(["focus", "--beta", "0.5", "--ca", "0.01", "--extrapolate", "--json",
             "--artifact", str(arts["migration"])])
    assert p.returncode == 0
    assert "partrom: warning: extrapolating" in p.stderr
    out = json.loads(p.stdout)
    assert out["extrapolated"] is True and out["L_focus_over_H"] > 0


def test_migration_velocity_json_and_plot(arts, tmp_path):
    png = tmp_path / "s.png"
    p = run(["migration-velocity", "--beta", "0.3", "--ca", "0.1", "--y", "0.2", "--z", "0.1",
             "--json", "--plot", str(png), "--artifact", str(arts["migration"])])
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert {"v_y", "v_z", "artifact"} <= set(out) and out["v_y"] < 0 and out["v_z"] < 0
    assert png.stat().st_size > 1000


def test_pump_json(arts):
    p = run(["pump", "--design", "peristaltic", "--radius", "1.5um", "--frequency", "2Hz",
             "--width", "4um", "--height", "6um", "--json", "--artifact", str(arts["pump"])])
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    for k in ("design", "Q_over_a3omega", "Q_m3_per_s", "Q_nl_per_h", "efficiency", "artifact"):
        assert k in out
    assert out["Q_nl_per_h"] == pytest.approx(out["Q_m3_per_s"] * 3.6e15)
    o = json.loads(run(["pump", "--design", "peristaltic", "--radius", "1.5um", "--frequency",
                        "2Hz", "--optimize", "width", "--json", "--artifact",
                        str(arts["pump"])]).stdout)
    assert o["optimized"] is True and o["width_over_a"] == pytest.approx(6.7, rel=0.03)


def test_calibrate_then_query_then_validate(tmp_path):
    out = tmp_path / "camp"
    p = run(["calibrate", "toy-pump", "--plan", "quick", "--out", str(out), "--workers", "2",
             "--json"])
    assert p.returncode == 0, p.stderr
    summ = json.loads(p.stdout)
    assert summ["ran"] == 12 and summ["failed"] == 0 and summ["artifact"]
    again = json.loads(run(["calibrate", "toy-pump", "--out", str(out), "--resume",
                            "--json"]).stdout)
    assert again["ran"] == 0 and again["skipped"] == 12
    assert run(["calibrate", "toy-pump", "--out", str(out)]).returncode == 2  # needs --resume
    q = run(["pump", "--design", "peristaltic", "--radius", "1.5um", "--frequency", "2Hz",
             "--width", "4um", "--artifact", summ["artifact"], "--json"])
    assert q.returncode == 0
    v = run(["validate", "toy-pump", "--artifact", summ["artifact"], "--holdout", "3",
             "--seed", "2", "--json"])
    assert v.returncode == 0, v.stderr
    rep = json.loads(v.stdout)
    assert {"name", "points", "max_rel_error", "rms_rel_error"} <= set(rep)
    assert len(rep["points"]) == 3
    assert set(rep["points"][0]) == {"parameters", "full", "surrogate", "rel_error"}
    assert rep["passed"] is True


def test_calibrate_unknown_campaigns(empty_dir):
    off = {"PARTROM_BUILTIN_CAMPAIGNS": "0"}  # never start a real full model here
    p = run(["calibrate", "migration", "--out", "unused"], env_extra=off)
    assert p.returncode == 2 and "unknown campaign 'migration'" in p.stderr
    p = run(["calibrate", "nonsense", "--out", "unused"], env_extra=off)
    assert p.returncode == 2 and "valid names" in p.stderr
    p = run(["validate", "pump-gear"], env_extra=off)
    assert p.returncode == 2 and "unknown campaign 'pump-gear'" in p.stderr
    p = run(["validate", "toy-pump"], env_extra=off, empty=empty_dir)
    assert p.returncode == 1 and "no shipped artifact 'toy-pump' yet" in p.stderr


def _refuse_to_fit(records, out, spec, **hyper):
    raise ValueError("the fitted surface does not bring a particle to the centre")


def test_calibrate_fit_failure_exits_1_and_keeps_records(tmp_path):
    """A fit that fails is not a usage error: exit 1, one line, records kept for --resume."""
    from calibration import registry

    toy = registry.get("toy-pump")
    registry.register(registry.CampaignSpec(
        name="toy-unfittable", model=toy.model, domain=toy.domain, plans=toy.plans,
        fitter=_refuse_to_fit, surrogate=toy.surrogate,
        holdout=toy.holdout, compare=toy.compare, artifact_name="toy-unfittable",
        description="TEST ONLY: a fitter that refuses"), replace=True)
    out = tmp_path / "camp"
    buf, ebuf = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(ebuf), \
            pytest.raises(SystemExit) as exc:
        main(["calibrate", "toy-unfittable", "--out", str(out), "--workers", "0", "--json"])
    assert exc.value.code == 1 and "Traceback" not in ebuf.getvalue()
    assert len(ebuf.getvalue().strip().splitlines()) == 1
    err = json.loads(buf.getvalue())
    assert "fit of 12 records" in err["error"] and "--resume" in err["error"]
    assert len(list((out / "records").glob("*.json"))) == 12


@pytest.mark.parametrize("cmd", ["focus", "migration-velocity", "pump", "calibrate", "validate"])
def test_help_has_worked_example(cmd):
    p = run([cmd, "--help"])
    assert p.returncode == 0 and "examples:" in p.stdout and f"partrom {cmd}" in p.stdout


def test_seed_worked_examples_next_to_law():
    """Villone (2019) after eq. 15 (H = 100 µm): β = 0.3, Ca_e = 0.1 -> about 1 cm by the law;
    β = 0.1, Ca_e = 0.001 -> about 29 m. Printed next to the shipped surrogate's value."""
    from rom.artifact import default_artifact_dir

    assert (default_artifact_dir() / "migration.json").exists(), "the migration artifact ships"
    for beta, ca, law_m in ((0.3, 0.1, 0.0107), (0.1, 0.001, 29.0)):
        p = run(["focus", "--beta", str(beta), "--ca", str(ca), "--json"])
        out = json.loads(p.stdout)
        assert out["law_0p29"] * 1e-4 == pytest.approx(law_m, rel=0.01)
        print(f"beta={beta} Ca={ca}: partrom L = {out['L_focus_over_H'] * 1e-4:.4g} m "
              f"(+/- {100 * out['uncertainty_rel']:.2g} %), law 0.29/(b^3 Ca) = {law_m} m")


# ------------------------------------------------------------------------- fuzzing
_JUNK = ["nan", "inf", "-inf", "1e308", "abc", "", " ", "0x10", "1,5", "3 furlongs", "-1", "0",
         "µm", "--nope", "1e-308"]


def _vector(spec, flags=(), positionals=(), templates=()):
    """Argument vectors built from valid ``templates`` (lists of (option, value)) mutated at
    random -- values swapped for others of the option's pool ({option: [values]}, plausible and
    broken) or for junk, options dropped or added, ``--opt=value`` spelling, flags toggled, a
    positional, stray tokens -- so that the answers, not only the parser, are exercised."""
    options = sorted(spec)

    def mutate(pair):
        opt, v = pair
        pool = st.sampled_from(spec.get(opt, [v]) + _JUNK[:4])
        kept = st.just([opt, v])
        return st.one_of(kept, kept, kept, kept, kept, kept, pool.map(lambda x: [opt, x]),
                         st.just([f"{opt}={v}"]), st.just([]))

    def build(template):
        parts = [mutate(pr) for pr in template]
        extra = st.lists(st.sampled_from(options).flatmap(
            lambda o: st.sampled_from(spec[o] + _JUNK).map(lambda x: [o, x])), max_size=1)
        flg = st.lists(st.sampled_from(list(flags) or ["--json"]), max_size=2, unique=True)
        return st.tuples(st.tuples(*parts) if parts else st.just(()), extra, flg)

    template = st.sampled_from(list(templates) or [[]])
    head = st.sampled_from([[p] for p in positionals] + [[]]) if positionals else st.just([])
    stray = st.lists(st.sampled_from(_JUNK), max_size=1).filter(lambda x: True)
    body = template.flatmap(build).map(lambda t: [x for g in t[0] for x in g]
                                       + [x for g in t[1] for x in g] + list(t[2]))
    return st.tuples(head, body, st.one_of(st.just([]), st.just([]), st.just([]), stray)).map(
        lambda t: t[0] + t[1] + t[2])


def _run_inprocess(argv, counter=None):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code
    code = 0 if code is None else code
    assert code in (0, 1, 2, 3), (argv, code, err.getvalue())
    assert "Traceback" not in err.getvalue(), (argv, err.getvalue())
    if code != 0 and "--help" not in argv and "-h" not in argv:
        assert err.getvalue().strip(), argv
    if code == 0 and "--json" in argv and "--help" not in argv and "-h" not in argv:
        strict_json.loads(out.getvalue())  # one strict JSON object
    if counter is not None:
        counter[code] = counter.get(code, 0) + 1
    return code


# 150 per command (was 500) to keep the default suite within its time budget; the larger, mostly
# valid set is tests/cli/test_fuzz.py's
FUZZ = settings(max_examples=150, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

_L = ["100um", "0.0001", "1mm", "30 um", "10um", "-5um"]
_FOCUS = {"--beta": ["0.3", "0.1", "0.2", "0.5", "0.99", "1", "0"],
          "--ca": ["0.1", "0.01", "0.001", "1", "1e-6"],
          "--height": ["100um", "1e-4", "50 µm", "10um"], "--diameter": ["30um", "20um", "200um"],
          "--shear-modulus": ["1kPa", "10Pa", "100 Pa", "1MPa"],
          "--viscosity": ["1mPa.s", "1 cP", "0.001", "1 Pa s", "100mPa.s"],
          "--density": ["1000kg/m3", "1.2g/cm3", "0", "-1", "1 kg/m3"],
          "--re": ["0.01", "0", "50", "-1", "nan"],
          "--mean-velocity": ["1cm/s", "1mm/s", "10 um/s", "1m/s"],
          "--flow-rate": ["10uL/min", "1 mL/h", "100 nL/h"],
          "--target-length": ["2cm", "1m", "1um", "10 cm"],
          "--solve-for": ["mean-velocity", "shear-modulus", "both"]}
_FOCUS_FLAGS = ("--json", "--extrapolate")
_MIG = {"--beta": ["0.3", "0.1", "0.2", "0.5"], "--ca": ["0.1", "0.01", "0.001", "2"],
        "--re": ["0.01", "50", "-1"],
        "--y": ["0.1", "0.2", "-0.3", "0.34", "0.5", "0"],
        "--z": ["0", "0.1", "-0.2", "0.3", "0.45"]}
_PUMP = {"--design": ["peristaltic", "peristaltic", "gear"],
         "--radius": ["1.5um", "1.5e-6", "1 um", "5um"],
         "--frequency": ["2Hz", "2", "60 rpm", "1kHz"],
         "--width": ["4um", "10um", "3.2 um", "20um", "100um"],
         "--height": ["6um", "9um", "2um"], "--viscosity": ["1mPa.s", "1cP"],
         "--optimize": ["width", "height"]}
_DIM = [("--height", "100um"), ("--diameter", "30um"), ("--shear-modulus", "1kPa"),
        ("--viscosity", "100mPa.s")]
_FOCUS_T = [[("--beta", "0.3"), ("--ca", "0.1")], [("--beta", "0.2"), ("--ca", "0.01")],
            _DIM + [("--mean-velocity", "1cm/s")], _DIM + [("--flow-rate", "10uL/min")],
            _DIM + [("--target-length", "2cm")],
            _DIM[:2] + _DIM[3:] + [("--mean-velocity", "1cm/s"), ("--target-length", "10cm"),
                                   ("--solve-for", "shear-modulus")]]
_MIG_T = [[("--beta", "0.3"), ("--ca", "0.1"), ("--y", "0.1"), ("--z", "0.1")],
          [("--beta", "0.2"), ("--ca", "0.01"), ("--y", "-0.3"), ("--z", "0")],
          [("--beta", "0.5"), ("--ca", "0.01"), ("--y", "0.1"), ("--z", "0")]]
_PUMP_T = [[("--design", "peristaltic"), ("--radius", "1.5um"), ("--frequency", "2Hz"),
            ("--width", "4um")],
           [("--design", "peristaltic"), ("--radius", "1.5um"), ("--frequency", "2Hz"),
            ("--optimize", "width"), ("--height", "6um")]]


def _art(argv, good, bad):
    """Point --artifact at the good artifact mostly, sometimes at a wrong/missing one."""
    return argv + ["--artifact", str(good if len(argv) % 4 else bad)]


@FUZZ
@pytest.mark.usefixtures("one_parser")
@given(argv=_vector(_FOCUS, _FOCUS_FLAGS, templates=_FOCUS_T))
def test_fuzz_focus(arts, tmp_path, argv):
    _run_inprocess(["focus", *_art(argv, arts["migration"], tmp_path / "none.json")])


@FUZZ
@pytest.mark.usefixtures("one_parser")
@given(argv=_vector(_MIG, _FOCUS_FLAGS, templates=_MIG_T))
def test_fuzz_migration_velocity(arts, tmp_path, argv):
    _run_inprocess(["migration-velocity", *_art(argv, arts["migration"], arts["pump"])])


@FUZZ
@pytest.mark.usefixtures("one_parser")
@given(argv=_vector(_PUMP, _FOCUS_FLAGS, templates=_PUMP_T))
def test_fuzz_pump(arts, tmp_path, argv):
    _run_inprocess(["pump", *_art(argv, arts["pump"], arts["migration"])])


@FUZZ
@pytest.mark.usefixtures("one_parser")
@given(argv=_vector({"--plan": ["quick", "default", "full"], "--out": ["a", "b", "c"],
                     "--workers": ["0", "0", "-2", "x"], "--dask-local": ["0", "x"],
                     "--scheduler": ["not-an-address"]}, ("--resume", "--json"),
                    positionals=("toy-pump", "toy-pump", "toy-pumpx", "nonsense"),
                    templates=[[("--plan", "quick"), ("--out", "a"), ("--workers", "0")]]))
def test_fuzz_calibrate(tmp_path, argv):
    # --out under tmp_path only; no real dask cluster (its values are refused before starting)
    argv = [str(tmp_path / x) if i and argv[i - 1] == "--out" else
            (f"--out={tmp_path / x.split('=', 1)[1]}" if x.startswith("--out=") else x)
            for i, x in enumerate(argv)]
    argv = [x for i, x in enumerate(argv) if not (x == "--scheduler" or x.startswith("--scheduler=")
                                                   or (i and argv[i - 1] == "--scheduler"))]
    _run_inprocess(["calibrate", *argv])


@FUZZ
@pytest.mark.usefixtures("one_parser")
@given(argv=_vector({"--holdout": ["1", "2", "0", "-1", "x"], "--seed": ["0", "3", "-1"],
                     "--workers": ["0", "x"]}, ("--json",),
                    positionals=("toy-pump", "toy-pump", "toy-migrationx", "nonsense"),
                    templates=[[("--holdout", "1"), ("--workers", "0")]]))
def test_fuzz_validate(arts, tmp_path, argv):
    _run_inprocess(["validate", *_art(argv, arts["pump"], tmp_path / "none.json")])


# Each exit code is reached by explicit examples (tests/cli/test_fuzz.py), not by counting the
# random draws above: those differ between hypothesis versions, even derandomized.


def test_usage_error_is_json_when_argv_asks_for_it_in_process(capsys):
    """main(argv) decides JSON from its own argv, not from sys.argv."""
    import json

    import pytest

    from cli.main import main

    with pytest.raises(SystemExit) as exc:
        main(["verify", "--level", "nonsense", "--json"])
    assert exc.value.code == 2
    out = json.loads(capsys.readouterr().out)
    assert out["exit_code"] == 2 and "--level" in out["error"]
