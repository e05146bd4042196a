"""Fuzzing with mostly valid argument vectors: a valid command line with one or two arguments
perturbed (a finite alternative, non-finite, huge, tiny, malformed or mis-unitted). Every
vector must give exit 0, 2 or 3, no traceback, one error line when it fails, and under --json
exactly one strict JSON object (non-finite constants refused). The vectors come from a seeded
``random.Random`` (stable across Python and test-library versions); each exit code is reached by
explicit examples, not by counting random ones.

Design queries run in-process on the shipped artifacts (milliseconds each); the other commands'
argument checks run in-process too, with perturbations that must be refused before anything is
computed (an alarm fails the test if a full model starts)."""
import random

import pytest

from cli import strict_json
from inprocess_cli import run_cli

NON_FINITE = ["nan", "inf", "-inf", "NaN", "Infinity", "-Infinity"]
HUGE = ["1e308", "1e300", "1e30", "-1e308"]
TINY = ["1e-320", "5e-324", "1e-300", "-1e-320"]
MALFORMED = ["abc", "", " ", "1,5", "0x10", "1e", "1..2", "--", "one"]
MISUNIT = {"length": ["2Hz", "1kPa", "3 m/s", "1 furlong", "5 mL/min"],
           "velocity": ["1um", "2Hz", "1 m/min/s"], "flow_rate": ["1cm/s", "10um", "1 uL"],
           "modulus": ["1um", "1mPa.s", "1 bar"], "viscosity": ["1kPa", "1cm/s", "1 Pa/s"],
           "frequency": ["2um", "1 s", "1 rad"], "dimensionless": ["0.3um", "1Hz", "0.1 kPa"]}


# every test of this module runs on one argument parser (tests/cli/conftest.py)
pytestmark = pytest.mark.usefixtures("one_parser")




def check(argv, allowed=(0, 2, 3), budget_s=None):
    """The properties every vector has; returns the exit code."""
    code, out, err = run_cli(argv, budget_s)
    assert code in allowed, (argv, code, err)
    assert "Traceback" not in err, (argv, err)
    errors = [ln for ln in err.splitlines() if ln.startswith("partrom: error:")]
    if code == 0:
        assert not errors, (argv, err)
    else:
        assert len(errors) == 1 and len(err.strip().splitlines()) == \
            1 + sum(ln.startswith("partrom: warning:") for ln in err.splitlines()), (argv, err)
    if "--json" in argv and "--help" not in argv:
        obj = strict_json.loads(out)  # exactly one JSON document, strict
        assert isinstance(obj, dict), (argv, out)
        assert out.strip().count("\n") == 0, (argv, out)
        if code:
            assert obj["exit_code"] == code
    return code


# --------------------------------------------------------------------------- design queries
# option -> (kind, plausible finite alternatives: valid, out of domain, or out of range)
DESIGN = {
    "focus": {
        "--beta": ("dimensionless", ["0.3", "0.1", "0.2", "0.05", "0.5", "0.99", "1", "0", "-0.3"]),
        "--ca": ("dimensionless", ["0.1", "0.01", "0.001", "1", "1e-6", "0", "-1"]),
        "--height": ("length", ["100um", "1e-4", "50 µm", "10um", "1m", "1nm"]),
        "--diameter": ("length", ["30um", "20um", "10 um", "200um", "0"]),
        "--shear-modulus": ("modulus", ["1kPa", "10Pa", "100 Pa", "1MPa", "1GPa"]),
        "--viscosity": ("viscosity", ["1mPa.s", "1 cP", "0.001", "1 Pa s", "1e3"]),
        "--mean-velocity": ("velocity", ["1cm/s", "1mm/s", "10 um/s", "1m/s", "100m/s"]),
        "--flow-rate": ("flow_rate", ["10uL/min", "1 mL/h", "100 nL/h", "1 L/min"]),
        "--target-length": ("length", ["2cm", "1m", "1um", "10 cm", "1km"]),
    },
    "migration-velocity": {
        "--beta": ("dimensionless", ["0.3", "0.1", "0.2", "0.5", "0.99", "1"]),
        "--ca": ("dimensionless", ["0.1", "0.01", "0.001", "2", "1e-5"]),
        "--y": ("dimensionless", ["0.1", "0.2", "-0.3", "0.34", "0.5", "0"]),
        "--z": ("dimensionless", ["0", "0.1", "-0.2", "0.3", "0.45"]),
    },
    "pump": {
        "--radius": ("length", ["1.5um", "1.5e-6", "1 um", "5um", "1m"]),
        "--frequency": ("frequency", ["2Hz", "2", "60 rpm", "1kHz", "1MHz"]),
        "--width": ("length", ["4um", "10um", "3.2 um", "20um", "100um", "1nm"]),
        "--height": ("length", ["6um", "9um", "2um"]),
        "--viscosity": ("viscosity", ["1mPa.s", "1cP", "10 Pa s"]),
    },
    "drag": {
        "--re": ("dimensionless", ["100", "0.1", "1e-3", "1e5", "3e5", "0"]),
        "--voidage": ("dimensionless", ["1", "0.8", "0.4", "0", "1.5"]),
        "--sphericity": ("dimensionless", ["1", "0.5", "0.01"]),
    },
}
# a viscous liquid: the flow stays inertialess (the inertia check would answer exit 3)
_DIM = [("--height", "100um"), ("--diameter", "30um"), ("--shear-modulus", "1kPa"),
        ("--viscosity", "100mPa.s")]
TEMPLATES = {
    "focus": [[("--beta", "0.3"), ("--ca", "0.1")], [("--beta", "0.2"), ("--ca", "0.01")],
              _DIM + [("--mean-velocity", "1cm/s")], _DIM + [("--flow-rate", "10uL/min")],
              _DIM + [("--target-length", "2cm")],
              [("--height", "100um"), ("--diameter", "30um"), ("--viscosity", "1mPa.s"),
               ("--mean-velocity", "1cm/s"), ("--target-length", "10cm"),
               ("--solve-for", "shear-modulus")]],
    "migration-velocity": [[("--beta", "0.3"), ("--ca", "0.1"), ("--y", "0.1"), ("--z", "0.1")],
                           [("--beta", "0.2"), ("--ca", "0.01"), ("--y", "-0.3"), ("--z", "0")],
                           [("--beta", "0.1"), ("--ca", "0.001"), ("--y", "0.4"), ("--z", "0.2")]],
    "pump": [[("--design", "peristaltic"), ("--radius", "1.5um"), ("--frequency", "2Hz"),
              ("--width", "4um")],
             [("--design", "gear"), ("--radius", "1.5um"), ("--frequency", "2Hz"),
              ("--width", "10um"), ("--height", "6um")],
             [("--design", "peristaltic"), ("--radius", "1.5um"), ("--frequency", "2Hz"),
              ("--optimize", "width")]],
    "drag": [[("--re", "100")], [("--re", "50"), ("--model", "schiller-naumann")],
             [("--re", "50"), ("--model", "wen-yu"), ("--voidage", "0.8")],
             [("--re", "500"), ("--model", "haider-levenspiel"), ("--sphericity", "0.8")]],
}
N_PER_COMMAND = 260  # 1040 design-query vectors in all


def perturb(rng, value_kind, pool):
    category = rng.choice(["finite", "finite", "non-finite", "huge", "tiny", "malformed",
                           "mis-unitted"])
    if category == "finite":
        return rng.choice(pool)
    if category == "mis-unitted":
        return rng.choice(MISUNIT[value_kind])
    return rng.choice({"non-finite": NON_FINITE, "huge": HUGE, "tiny": TINY,
                       "malformed": MALFORMED}[category])


def design_vectors(command, n, seed=0):
    rng = random.Random(f"{command}-{seed}")
    spec = DESIGN[command]
    out = []
    for _ in range(n):
        template = [list(p) for p in rng.choice(TEMPLATES[command])]
        perturbable = [i for i, (o, _) in enumerate(template) if o in spec]
        for i in rng.sample(perturbable, min(len(perturbable), rng.choice([1, 1, 2]))):
            opt = template[i][0]
            template[i][1] = perturb(rng, *spec[opt])
        argv = [command]
        for opt, v in template:
            argv += [f"{opt}={v}"] if rng.random() < 0.1 else [opt, v]
        if rng.random() < 0.6:
            argv.append("--json")
        if command != "drag" and rng.random() < 0.2:
            argv.append("--extrapolate")
        out.append(argv)
    return out


@pytest.mark.parametrize("command", sorted(DESIGN))
def test_fuzz_design_queries(command):
    codes = {}
    for argv in design_vectors(command, N_PER_COMMAND):
        code = check(argv)
        codes[code] = codes.get(code, 0) + 1
    print(command, codes)  # information only: the exit codes are asserted by examples below


# each exit code reached by explicit examples
EXAMPLES = [
    (0, ["focus", "--beta", "0.3", "--ca", "0.1", "--json"]),
    (0, ["focus", *sum(map(list, _DIM), []), "--mean-velocity", "1cm/s"]),
    (0, ["focus", *sum(map(list, _DIM), []), "--target-length", "2cm", "--json"]),
    (2, ["focus", "--beta", "1.5", "--ca", "0.1"]),
    (2, ["focus", "--beta", "0.3", "--ca", "nan", "--json"]),
    (2, ["focus", "--height", "1e308", "--diameter", "30um", "--shear-modulus", "1kPa",
         "--viscosity", "1mPa.s", "--flow-rate", "10uL/min"]),
    (2, ["focus", "--height", "100um", "--diameter", "30um", "--shear-modulus", "1e-320",
         "--viscosity", "1mPa.s", "--mean-velocity", "1cm/s"]),
    (3, ["focus", "--beta", "0.3", "--ca", "1", "--json"]),
    (3, ["focus", "--beta", "0.5", "--ca", "0.01"]),
    (0, ["migration-velocity", "--beta", "0.3", "--ca", "0.1", "--y", "0.2", "--z", "0.1"]),
    (2, ["migration-velocity", "--beta", "0.3", "--ca", "0.1", "--y", "0.4", "--z", "0.1"]),
    (2, ["migration-velocity", "--beta", "0.3", "--ca", "inf", "--y", "0.2", "--z", "0.1"]),
    (3, ["migration-velocity", "--beta", "0.3", "--ca", "2", "--y", "0.2", "--z", "0.1",
         "--json"]),
    (0, ["pump", "--design", "peristaltic", "--radius", "1.5um", "--frequency", "2Hz",
         "--width", "4um", "--json"]),
    (2, ["pump", "--design", "peristaltic", "--radius", "1.5um", "--frequency", "2 um",
         "--width", "4um"]),
    (2, ["pump", "--design", "peristaltic", "--radius", "1.5um", "--frequency", "1e308",
         "--width", "4um"]),
    (3, ["pump", "--design", "peristaltic", "--radius", "1.5um", "--frequency", "2Hz",
         "--width", "100um", "--json"]),
    (0, ["drag", "--re", "100", "--json"]),
    (2, ["drag", "--re", "1e-320", "--model", "schiller-naumann", "--json"]),
]


@pytest.mark.parametrize("code, argv", EXAMPLES, ids=[" ".join(a[:3]) + f"->{c}"
                                                      for c, a in EXAMPLES])
def test_each_exit_code_by_example(code, argv):
    assert check(argv) == code


def test_out_of_range_messages_name_the_argument_and_range():
    """Exit 2 names the argument and its accepted range, never an internal exception name."""
    for argv, needle in [
        (EXAMPLES[5][1], "--height"), (EXAMPLES[6][1], "--shear-modulus"),
        (EXAMPLES[15][1], "--frequency"),
    ]:
        code, out, err = run_cli(argv)
        assert code == 2 and needle in err and "Error" not in err, err


# --------------------------------------------------------------------------- other commands
# a valid command line each, and per option the kind of value it takes: every perturbation below
# is invalid for that kind, so each vector must be refused (exit 2) before any full model starts
OTHER = {
    "fullmodel pump": ([("--design", "peristaltic"), ("--width", "4um"), ("--radius", "1.5um"),
                        ("--frequency", "1Hz"), ("--viscosity", "1mPa.s"), ("--phases", "2"),
                        ("--parasitic-x3", "0.1")],
                       {"--width": "length", "--radius": "length", "--frequency": "frequency",
                        "--viscosity": "viscosity", "--phases": "count",
                        "--parasitic-x3": "dimensionless"}),
    "fullmodel pump-sweep": ([("--design", "gear"), ("--widths", "4um,10um"), ("--phases", "2")],
                             {"--widths": "length", "--phases": "count"}),
    "fullmodel migration": ([("--beta", "0.3"), ("--ca", "0.1"), ("--y", "0.2"), ("--z", "0.1"),
                             ("--dt", "0.02"), ("--t-window", "1")],
                            {"--beta": "dimensionless", "--ca": "dimensionless",
                             "--y": "dimensionless", "--z": "dimensionless",
                             "--dt": "dimensionless", "--t-window": "dimensionless"}),
    "drag": ([("--re", "100"), ("--model", "wen-yu"), ("--voidage", "0.8")],
             {"--re": "dimensionless", "--voidage": "dimensionless"}),
    "calibrate": ([("--plan", "quick"), ("--workers", "0")], {"--workers": "count"}),
    "track": ([("--threads", "1"), ("--no-write", None)], {"--threads": "count"}),
    "validate": ([("--holdout", "1"), ("--workers", "0"), ("--seed", "0")],
                 {"--holdout": "count", "--workers": "count", "--seed": "count"}),
}
POSITIONAL = {"calibrate": ["migration"], "validate": ["migration"],
              "track": [str(__import__("pathlib").Path(__file__).resolve().parents[2]
                            / "examples" / "settling.toml")]}
INVALID = {"length": NON_FINITE + MALFORMED + ["1e308", "-5um", "0", "1e-320"] + MISUNIT["length"],
           "frequency": NON_FINITE + MALFORMED + ["1e308", "0", "-2Hz", "1e-320"] + MISUNIT["frequency"],
           "viscosity": NON_FINITE + MALFORMED + ["1e308", "0", "-1mPa.s"] + MISUNIT["viscosity"],
           "dimensionless": NON_FINITE + MALFORMED + ["1e308", "-1e308"] + MISUNIT["dimensionless"],
           "count": NON_FINITE + MALFORMED + ["1e12", "100000000000", "-1", "2.5", "1e3"]}
N_OTHER = 40  # per command


def other_vectors(command, n, seed=0):
    rng = random.Random(f"{command}-{seed}")
    template, kinds = OTHER[command]
    out = []
    for _ in range(n):
        argv = command.split() + list(POSITIONAL.get(command, []))
        opt = rng.choice(sorted(kinds))
        bad = rng.choice(INVALID[kinds[opt]])
        if kinds[opt] == "count" and command in ("calibrate", "validate") and bad == "1e3":
            bad = "x"  # 1000 workers is a valid count
        for o, v in template:
            argv += [o] if v is None else [o, bad if o == opt else v]
        if rng.random() < 0.5:
            argv.append("--json")
        out.append((argv, opt))
    return out


@pytest.mark.parametrize("command", sorted(OTHER))
def test_fuzz_other_commands_refuse_bad_arguments_before_computing(command, tmp_path,
                                                                   monkeypatch):
    monkeypatch.chdir(tmp_path)  # calibrate/validate --out defaults, if any, stay here
    for argv, opt in other_vectors(command, N_OTHER):
        if command in ("calibrate", "validate"):
            argv = argv + (["--out", str(tmp_path / "run")] if command == "calibrate" else [])
        code, out, err = run_cli(argv, budget_s=20)
        assert code == 2, (argv, code, err)
        assert "Traceback" not in err and len(err.strip().splitlines()) == 1, (argv, err)
        if "--json" in argv:
            assert strict_json.loads(out)["exit_code"] == 2
