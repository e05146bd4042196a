"""partrom.rom: evaluate shipped surrogates and design equations.

Imports numpy only, so that CLI design queries start fast.
"""
from ._version import __version__

__all__ = ["__version__"]
