"""The docstring examples of the numpy-only layers run in the default suite.

Every module of ``problems`` and ``rom``, and the numpy-free helpers of ``fullmodels`` in
``EXTRA_MODULES``, is run through :mod:`doctest`; the modules listed in ``MUST_HAVE_EXAMPLES``
must contain at least one example (so a deleted example is noticed). The drag registry keeps its
own doctest test (tests/fullmodels/dem/test_drag.py).
"""
import doctest
import importlib
import pkgutil

import pytest

PACKAGES = ("problems", "rom")
EXTRA_MODULES = ("fullmodels.model_spec", "fullmodels.dem.statistics", "fullmodels.dem.erosion")
MUST_HAVE_EXAMPLES = {"problems.duct", "problems.migration", "problems.parameters", "rom.laws",
                      *EXTRA_MODULES}


def _modules():
    out = []
    for pkg in PACKAGES:
        mod = importlib.import_module(pkg)
        out.append(pkg)
        out += [f"{pkg}.{m.name}" for m in pkgutil.iter_modules(mod.__path__)]
    return sorted(out + list(EXTRA_MODULES))


@pytest.mark.parametrize("name", _modules())
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples of {name} failed"
    if name in MUST_HAVE_EXAMPLES:
        assert result.attempted > 0, f"{name} lost its examples"
