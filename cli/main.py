"""Entry point of the ``partrom`` command.

Subcommands are the modules of :mod:`cli.commands`, all with one protocol (see its docstring). ``main`` turns the
errors of partrom into exit codes: 2 for bad arguments (:class:`cli.errors.UsageError`, or any
``ValueError`` raised while checking input), 3 for out-of-domain queries, 1 for other failures;
never a traceback.
"""
import argparse
import json
import sys

from . import commands
from .errors import OutOfDomainError, UsageError


# Whether the argument vector being parsed asks for JSON: argparse reports usage errors before
# ``args.json`` exists, and in-process callers pass their own argv, not sys.argv.
_json_requested = False


class _Parser(argparse.ArgumentParser):
    """argparse exits 2 on bad usage already; make its message one line and JSON-aware."""

    def error(self, message):
        _fail(2, message, json_mode=_json_requested)


def _fail(code, message, json_mode=False, payload=None):
    message = " ".join(str(message).split())
    if json_mode:
        print(json.dumps({"error": message, "exit_code": code, **(payload or {})}))
    print(f"partrom: error: {message}", file=sys.stderr)
    sys.exit(code)


_DESCRIPTION = """Design equations and surrogates for particle-laden flows, validated against full
solvers. Unit strings ('30um', '2Hz', '1mPa.s', '10uL/min', '1.2g/cm3') or SI numbers.

commands (partrom COMMAND --help for each, with worked examples):
{commands}"""

_EPILOG = """examples:
  partrom focus --height 50um --diameter 10um --shear-modulus 1kPa --viscosity 50mPa.s \\
                --density 1.2g/cm3 --flow-rate 10uL/min
      # channel length that focuses 10 um cells of 1 kPa in a viscous medium (milliseconds)
  partrom verify duct-poiseuille --json
      # one verification case of the full models against its analytic reference

exit codes: 0 success, 1 failure (or a verification case failed), 2 bad argument (one line
naming it and its accepted range), 3 outside a surrogate's validated domain or the model's
physical regime (--extrapolate answers anyway, with a warning on stderr), 130 interrupted,
141 output pipe closed early (e.g. | head).

docs: README.md (quick start, usage, validation, status) and docs/*.md (architecture, models,
surrogates, references) in the source tree; --json prints one JSON object with stable keys."""


def build_parser():
    from rom import __version__

    modules = commands.command_modules(commands)
    width = max(len(m.NAME) for m in modules) + 2
    listing = "\n".join(f"  {m.NAME:<{width}}{m.HELP}" for m in modules)
    parser = _Parser(
        prog="partrom",
        usage="partrom [-h] [--version] COMMAND ...",
        description=_DESCRIPTION.format(commands=listing),
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"partrom {__version__}")
    sub = commands.add_commands(parser, commands, "command")
    sub.help = argparse.SUPPRESS  # listed one line each in the description; argparse's wraps
    return parser


def _quiet_broken_pipe():
    """The reader of our stdout went away (``| head``): stop quietly, no traceback."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())   # the interpreter's final flush goes nowhere
    except (OSError, ValueError):
        pass
    return 141                                   # 128 + SIGPIPE, as a shell reports it


def main(argv=None):
    try:
        code = _main(argv)
        sys.stdout.flush()
        return code
    except BrokenPipeError:
        return _quiet_broken_pipe()


def _main(argv=None):
    global _json_requested
    argv = sys.argv[1:] if argv is None else list(argv)
    _json_requested = "--json" in argv
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    json_mode = bool(getattr(args, "json", False))
    try:
        return int(args._run(args) or 0)
    except BrokenPipeError:
        raise
    except (UsageError, OutOfDomainError) as exc:
        _fail(exc.exit_code, exc, json_mode, getattr(exc, "payload", None))
    except ValueError as exc:
        # partrom's solvers raise ValueError naming the bad value and its accepted range.
        _fail(2, exc, json_mode)
    except KeyboardInterrupt:
        _fail(130, "interrupted", json_mode)
    except Exception as exc:  # a failure of ours: one line, never a traceback
        _fail(1, f"{type(exc).__name__}: {exc}", json_mode)


if __name__ == "__main__":
    sys.exit(main())
