"""Fixtures shared by the CLI tests."""
import functools

import pytest


@pytest.fixture(scope="module")
def one_parser():
    """Build the argument parser once for the module: main() rebuilds it on every call, which is
    what a process does once, and what would dominate hundreds of in-process calls."""
    import cli.main

    original = cli.main.build_parser
    cli.main.build_parser = functools.lru_cache(maxsize=1)(original)
    yield
    cli.main.build_parser = original
