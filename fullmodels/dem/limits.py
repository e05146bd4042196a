"""Checks of the numbers of a tracking scenario (SI units) when it is parsed.

The accepted ranges are the rows of the scenario's parameter table,
:data:`problems.tracking.SCENARIO` (one definition, shared with the docs and any other
checker). Sizes that allocate memory (particle count, recorded steps) are bounded by the memory
they imply (:func:`check_memory`).
"""
import math

from problems.tracking import MAX_RUN_BYTES, row as _table_row


def section_of(where):
    """``"[[particles]] #2.box"`` -> ``"[[particles]]"``; a ``.material`` table -> ``"material"``."""
    if where.endswith(".material"):
        return "material"
    return where.split(" #")[0].split(".")[0]


def limit(where, key):
    """The :class:`~problems.parameters.Parameter` of ``key`` in the table at ``where``, or None."""
    return _table_row(section_of(where), key)


def describe(where, key):
    p = limit(where, key)
    u = "" if p.unit == "1" else f" {p.unit}"
    return f"{p.bounds_text()}{u} ({p.meaning})"


def check(where, key, values):
    """Raise ``ValueError`` (one line naming the table and key) unless every value is a finite
    number inside the key's range (keys without a row: finite only)."""
    row = limit(where, key)
    for v in values:
        if not math.isfinite(v):
            raise ValueError(f"scenario {where}: '{key}' must be finite, got {v!r}")
        if row is not None and not row.contains(v):
            raise ValueError(f"scenario {where}: '{key}' = {v!r} is outside the accepted range "
                             f"{describe(where, key)}")


def check_memory(n_particles, n_records, n_walls, max_impacts, record_spin=False, n_slots=None):
    """Refuse a run whose per-particle arrays would exceed :data:`MAX_RUN_BYTES` (``n_slots``:
    the walls' contact slots, one per wall unless a mesh has more)."""
    from .tally_layout import N_TALLY

    n_slots = n_walls if n_slots is None else n_slots
    # trajectories, the impact log, springs, normals and contact flags per slot, the per-wall
    # tallies, the rest
    per_particle = 8 * ((3 if record_spin else 2) * 3 * n_records + 5 * max_impacts
                        + 7 * n_slots + N_TALLY * n_walls + 40)
    need = float(n_particles) * per_particle
    if need > MAX_RUN_BYTES:
        raise ValueError(
            f"scenario [run]: {n_particles} particles x {n_records} recorded steps would need "
            f"{need / 1024 ** 3:.3g} GiB of trajectories and logs (at most "
            f"{MAX_RUN_BYTES / 1024 ** 3:g} GiB); raise 'record_every', shorten 't_end' or "
            f"track fewer particles")
