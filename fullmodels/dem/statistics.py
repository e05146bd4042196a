"""Errors of the rates a tracking run reports: its particles are a sample (random start positions
drawn from the scenario's seed), so every fraction and mean carries a sampling error.

- a fraction k/n (particles leaving through a surface): :func:`binomial`, the binomial standard
  error sqrt(p(1 - p)/n) and the Wilson (1927) score interval at 95 %, which stays inside [0, 1]
  and is not empty when k = 0 or k = n (where the standard error is 0);
- a mean over particles or impacts: :func:`mean_error`, the standard error s/sqrt(n) (s the sample
  standard deviation, n - 1 in its denominator).

>>> b = binomial(0, 10)
>>> b["fraction"], b["stderr"], [round(x, 4) for x in b["ci95"]]
(0.0, 0.0, [0.0, 0.2775])
>>> round(mean_error([1.0, 2.0, 3.0])["stderr"], 12)
0.57735026919
"""
import math

Z95 = 1.959963984540054   # standard normal quantile of 0.975


def binomial(k, n):
    """{"count", "fraction", "stderr", "ci95": [lo, hi]} of k successes in n trials (Wilson 1927,
    J. Am. Stat. Assoc. 22, 209, eq. for the score interval); n = 0 gives None for the numbers."""
    k, n = int(k), int(n)
    if not 0 <= k <= n:
        raise ValueError(f"binomial: need 0 <= k <= n, got k = {k}, n = {n}")
    if n == 0:
        return {"count": 0, "fraction": None, "stderr": None, "ci95": None}
    p = k / n
    z2 = Z95 * Z95
    denom = 1.0 + z2 / n
    centre = (p + z2 / (2 * n)) / denom
    half = Z95 * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / denom
    return {"count": k, "fraction": p, "stderr": math.sqrt(p * (1 - p) / n),
            "ci95": [max(0.0, centre - half), min(1.0, centre + half)]}


def mean_error(values):
    """{"mean", "stderr", "n"} of the finite ``values`` (stderr None below two values)."""
    vals = [float(v) for v in values if v is not None and math.isfinite(v)]
    n = len(vals)
    if n == 0:
        return {"mean": None, "stderr": None, "n": 0}
    m = sum(vals) / n
    if n < 2:
        return {"mean": m, "stderr": None, "n": n}
    if max(vals) - min(vals) <= 1e-12 * abs(m):
        return {"mean": m, "stderr": 0.0, "n": n}   # equal values: no spread, not rounding noise
    var = sum((v - m) ** 2 for v in vals) / (n - 1)
    return {"mean": m, "stderr": math.sqrt(var / n), "n": n}


def exit_fractions(exits, n):
    """{surface: :func:`binomial`} of an ``exits`` count table ({surface: count}) of n particles."""
    return {name: binomial(k, n) for name, k in sorted(exits.items())}
