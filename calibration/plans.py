"""Sampling plans over declared parameter domains (scipy.stats.qmc; no hand-written samplers).

A :class:`Domain` is an ordered tuple of :class:`Dimension` (name, lo, hi, log-scaled or not,
units). Plans return a list of ``{name: float}`` dicts, deterministic for a given seed:

- :func:`sobol` -- scrambled Sobol' points (``scipy.stats.qmc.Sobol``), ``n`` rounded up to a
  power of two for balance unless ``exact=True``;
- :func:`latin_hypercube` -- ``scipy.stats.qmc.LatinHypercube`` (optionally optimised);
- :func:`grid` -- the full tensor grid with ``counts[name]`` nodes per dimension (geometric
  spacing on log dimensions);
- :func:`product` and :func:`where` combine and filter plans (e.g. a (β, Ca_e) grid times
  positions in the cross-section).

:class:`PlanSpec` names a plan declaratively (``PlanSpec("sobol", n=64, seed=1)``) for
campaign registries.
"""
import math
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Dimension:
    name: str
    lo: float
    hi: float
    log: bool = False
    units: str = "1"

    def __post_init__(self):
        if not (math.isfinite(self.lo) and math.isfinite(self.hi) and self.lo <= self.hi):
            raise ValueError(f"dimension {self.name!r}: need finite lo <= hi, got "
                             f"[{self.lo}, {self.hi}]")
        if self.log and self.lo <= 0:
            raise ValueError(f"dimension {self.name!r}: log scale needs lo > 0, got {self.lo}")

    def from_unit(self, u):
        """Map u in [0, 1] to the dimension (geometrically when ``log``); ends are exact."""
        if u <= 0.0:
            return self.lo
        if u >= 1.0:
            return self.hi
        if self.log:
            return math.exp(math.log(self.lo) + u * (math.log(self.hi) - math.log(self.lo)))
        return self.lo + u * (self.hi - self.lo)

    def to_json(self):
        return {"lo": self.lo, "hi": self.hi, "units": self.units, "log": self.log}


@dataclass(frozen=True)
class Domain:
    dims: tuple

    def __post_init__(self):
        names = [d.name for d in self.dims]
        if len(set(names)) != len(names):
            raise ValueError(f"duplicate dimension names in {names}")

    @classmethod
    def of(cls, *dims):
        return cls(tuple(dims))

    @property
    def names(self):
        return tuple(d.name for d in self.dims)

    def __getitem__(self, name):
        for d in self.dims:
            if d.name == name:
                return d
        raise KeyError(f"no dimension {name!r}; dimensions: {', '.join(self.names)}")

    def to_json(self):
        return {d.name: d.to_json() for d in self.dims}

    @classmethod
    def from_json(cls, obj):
        return cls(tuple(Dimension(k, float(v["lo"]), float(v["hi"]), bool(v.get("log", False)),
                                   v.get("units", "1")) for k, v in obj.items()))

    def contains(self, point, rtol=1e-12):
        for d in self.dims:
            x = point[d.name]
            tol = rtol * max(abs(d.lo), abs(d.hi), 1.0)
            if not (d.lo - tol <= x <= d.hi + tol):
                return False
        return True

    def scale(self, unit_points):
        """Rows of the unit hypercube -> list of point dicts."""
        return [{d.name: float(d.from_unit(float(u))) for d, u in zip(self.dims, row)}
                for row in unit_points]


def sobol(domain, n, seed=0, exact=False):
    """``n`` scrambled Sobol' points (rounded up to a power of two unless ``exact``)."""
    from scipy.stats import qmc

    if n < 1:
        raise ValueError(f"n = {n} must be >= 1")
    eng = qmc.Sobol(d=len(domain.dims), scramble=True, seed=seed)
    m = max(0, math.ceil(math.log2(n)))
    if exact and n != 2 ** m:
        import warnings
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # balance warning: the caller asked for exact n
            u = eng.random(n)
    else:
        u = eng.random_base2(m)
    return domain.scale(u)


def latin_hypercube(domain, n, seed=0, optimization=None):
    """``n`` Latin-hypercube points (``optimization`` as in scipy: None, "random-cd", "lloyd")."""
    from scipy.stats import qmc

    if n < 1:
        raise ValueError(f"n = {n} must be >= 1")
    eng = qmc.LatinHypercube(d=len(domain.dims), seed=seed, optimization=optimization)
    return domain.scale(eng.random(n))


def grid(domain, counts):
    """Full tensor grid; ``counts`` is an int (every dimension) or ``{name: int}``.

    A dimension with one node sits at its geometric (log) or arithmetic midpoint.
    """
    import itertools

    if isinstance(counts, int):
        counts = {d.name: counts for d in domain.dims}
    axes = []
    for d in domain.dims:
        c = int(counts[d.name])
        if c < 1:
            raise ValueError(f"grid count for {d.name!r} = {c} must be >= 1")
        us = [0.5] if c == 1 else [i / (c - 1) for i in range(c)]
        axes.append([float(d.from_unit(u)) for u in us])
    return [dict(zip(domain.names, vals)) for vals in itertools.product(*axes)]


def product(*plans):
    """Cartesian product of point lists with disjoint keys."""
    import itertools

    out = []
    for combo in itertools.product(*plans):
        merged = {}
        for p in combo:
            if set(p) & set(merged):
                raise ValueError(f"plans share keys {sorted(set(p) & set(merged))}")
            merged.update(p)
        out.append(merged)
    return out


def where(points, predicate):
    """Keep the points for which ``predicate(point)`` is true."""
    return [p for p in points if predicate(p)]


@dataclass(frozen=True)
class PlanSpec:
    """A declarative plan: ``kind`` in {"sobol", "lhs", "grid"} plus its arguments."""

    kind: str
    n: int = 0
    seed: int = 0
    counts: dict = field(default_factory=dict)

    def points(self, domain):
        if self.kind == "sobol":
            return sobol(domain, self.n, self.seed)
        if self.kind == "lhs":
            return latin_hypercube(domain, self.n, self.seed)
        if self.kind == "grid":
            return grid(domain, self.counts or self.n)
        raise ValueError(f"unknown plan kind {self.kind!r}; valid kinds: grid, lhs, sobol")
