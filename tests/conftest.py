"""Test-suite root: pytest puts this directory on sys.path, so test modules can import the
shared helpers next to it (``readme_table``)."""


def pytest_xdist_auto_num_workers(config):
    """``-n auto`` (pyproject's addopts): one worker per core, at most 4 (each worker holds its
    own compiled kernels, ~1 GB)."""
    import os

    return max(1, min(len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                      else (os.cpu_count() or 1), 4))
