"""Sources a user can follow: no file of the repository cites the project's private material
(the source papers by their folder number, the spec's sections, an issue number, a path outside the
repository) instead of author, year and equation or figure (docs/references.md lists them).

The kept campaign records are data, not text a user reads, and are not scanned."""
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("bench", "calibration", "cli", "docs", "examples", "fullmodels", "problems", "rom",
           "tests")
TOP = ("README.md", "pyproject.toml")
SUFFIXES = {".py", ".md", ".toml", ".txt", ".cfg"}
PRIVATE = re.compile("|".join([
    r"\bseeds? ?0{2}\d", r"\bSPEC ?" + "\u00a7", r"SPEC\.md", r"\.\./shared", r"\bshared/notes",
    r"\b[Ii]ssue " + r"\d+\b(?!\s*(?:of|in) )", r"\([Ii]ssue ?\d",
]))


def _files():
    for name in TOP:
        yield ROOT / name
    for folder in FOLDERS:
        for path in sorted((ROOT / folder).rglob("*")):
            if path.suffix in SUFFIXES and path.is_file() and "__pycache__" not in path.parts \
                    and path != Path(__file__).resolve():  # its own examples below
                yield path


def test_no_private_references():
    bad = []
    for path in _files():
        for n, line in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
            if PRIVATE.search(line):
                bad.append(f"{path.relative_to(ROOT)}:{n}: {line.strip()[:100]}")
    assert not bad, "cite by author, year and equation instead:\n" + "\n".join(bad[:20])


@pytest.mark.parametrize("text", ["seed 003 eq. 15", "(SPEC \u00a73)", "../shared/notes/x.md",
                                  "(issue 4)", "target of issue 7"])
def test_the_pattern_catches_what_it_should(text):
    assert PRIVATE.search(text)
