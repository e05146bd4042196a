"""Sampling errors of the tracking rates (fullmodels.dem.statistics)."""
import math

import numpy as np
import pytest

from fullmodels.dem.statistics import binomial, exit_fractions, mean_error


def test_wilson_interval_against_tabulated_values():
    # Wilson (1927) score interval at 95 %; values as tabulated by Newcombe, Stat. Med. 17 (1998)
    # 857, table I (method 3): 0/20 -> 0-0.1611, 1/29 -> 0.0061-0.1718, 15/148 -> 0.0624-0.1605
    for (k, n), (lo, hi) in {(0, 20): (0.0, 0.1611), (1, 29): (0.0061, 0.1718),
                             (15, 148): (0.0624, 0.1605)}.items():
        b = binomial(k, n)
        assert b["ci95"] == pytest.approx([lo, hi], abs=1e-4), (k, n)
        assert b["stderr"] == pytest.approx(math.sqrt(k / n * (1 - k / n) / n))
    assert binomial(0, 0)["fraction"] is None
    with pytest.raises(ValueError, match="0 <= k <= n"):
        binomial(3, 2)


def test_mean_error_and_exit_fractions():
    rng = np.random.default_rng(0)
    x = rng.normal(2.0, 0.5, 400)
    m = mean_error(x)
    assert m["n"] == 400 and m["mean"] == pytest.approx(x.mean())
    assert m["stderr"] == pytest.approx(x.std(ddof=1) / 20.0)
    assert mean_error([0.05] * 7)["stderr"] == 0.0          # equal values, no rounding noise
    assert mean_error([1.0])["stderr"] is None and mean_error([])["mean"] is None
    f = exit_fractions({"outlet": 3, "inside": 1}, 4)
    assert list(f) == ["inside", "outlet"] and f["outlet"]["fraction"] == 0.75
    assert sum(v["fraction"] for v in f.values()) == 1.0
