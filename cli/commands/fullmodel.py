"""partrom fullmodel: run one of the full physics models directly (no surrogate).

This module is only a dispatcher. Each full model contributes its own sub-subcommand(s) from a
module ``cli/fullmodel_<model>.py`` (for example ``cli/fullmodel_migration.py``,
``cli/fullmodel_pump.py``) that defines

    SUBCOMMANDS = {"name": (HELP, DESCRIPTION_or_None, EPILOG_or_None)}
    add_args(name, parser)      # fill the sub-subparser of ``name``
    run(name, args) -> int      # the handler

Like every CLI module they import only the standard library at module level; the full model is
imported inside ``run``. A model module that is not installed (yet) is simply absent from the
list of sub-subcommands.
"""
import argparse
import importlib
import pkgutil

NAME = "fullmodel"
HELP = "run a full physics model directly (slow; the data source of the surrogates)"
DESCRIPTION = HELP + """

Each model is a sub-subcommand; see `partrom fullmodel MODEL --help`."""
EPILOG = """examples:
  partrom fullmodel migration --beta 0.3 --ca 0.1 --y 0.2 --z 0.2 --json
      # quasi-steady lateral migration velocity (units of the mean velocity) of an elastic
      # particle of diameter 0.3 H at (y, z) = (0.2, 0.2) H in a square duct
  partrom fullmodel pump --help"""

_PREFIX = "fullmodel_"


def _model_modules():
    import cli

    names = sorted(m.name for m in pkgutil.iter_modules(cli.__path__) if m.name.startswith(_PREFIX))
    return [importlib.import_module(f"cli.{n}") for n in names]


def add_args(p):
    sub = p.add_subparsers(dest="fullmodel", metavar="MODEL", parser_class=type(p))
    for module in _model_modules():
        for name, (help_, description, epilog) in module.SUBCOMMANDS.items():
            q = sub.add_parser(
                name,
                help=help_,
                description=description or help_,
                epilog=epilog,
                formatter_class=argparse.RawDescriptionHelpFormatter,
            )
            module.add_args(name, q)
            q.set_defaults(_fullmodel_module=module)
    p.set_defaults(_fullmodel_parser=p)


def run(args):
    module = getattr(args, "_fullmodel_module", None)
    if module is None:
        args._fullmodel_parser.print_help()
        return 2
    return int(module.run(args.fullmodel, args) or 0)
