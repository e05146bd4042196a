"""One module per subcommand.

Each module defines ``NAME`` (the subcommand), ``HELP`` (one line), ``add_args(parser)`` and
``run(args) -> int``. Modules import only the standard library at module level; heavy imports
(numpy, the full models) go inside ``run`` so that ``partrom --help`` and design queries stay fast.
"""
