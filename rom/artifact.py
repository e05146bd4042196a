"""Surrogate artifacts: JSON metadata + ``.npz`` arrays, checksummed, never pickled.

An artifact named ``NAME`` is the pair ``NAME.json`` + ``NAME.npz`` in one directory. The JSON
holds (keys are stable; new keys may be appended):

``format_version``  integer, :data:`FORMAT_VERSION` when written; a newer one is refused
``name``            artifact name, e.g. ``"migration"``, ``"pump-peristaltic"``
``kind``            evaluator family (``"migration_surface"``, ``"pump_correlation"``, ...)
``model``           name of the full model that produced the data (its ``ModelSpec.name``)
``model_version``   version string of that model
``domain``          ``{input: {"lo": float, "hi": float, "units": str, "log": bool}}``
``campaign_hash``   hash of the campaign records the fit used
``package_version`` partrom version that wrote it
``fit_errors``      ``{metric: float}`` holdout / cross-validation errors
``created``         ISO-8601 UTC creation time
``npz_sha256``      sha256 of the ``.npz`` file's bytes
``arrays``          ``{array name: [shape, dtype]}`` inventory (checked on load)
``params``          evaluator hyper-parameters (plain JSON)
``sha256``          sha256 of the canonical JSON of every other key (:func:`content_sha256`);
                    as that includes ``npz_sha256``, it covers every byte that decides an answer

Loading (:func:`load_artifact`) reads the JSON strictly (no ``NaN``/``Infinity``, no numbers
that overflow to infinity, no duplicate keys), verifies both checksums, validates the metadata
and the arrays against the kind's schema (:mod:`rom.artifact_schema`), opens the ``.npz`` with
``allow_pickle=False`` and raises :class:`~rom.errors.ArtifactError` (a ``ValueError``, one
sentence) on anything wrong. The artifact id users see is ``NAME@`` + the first 12 hex digits
of ``sha256``. The writer lives in :mod:`calibration.artifact_writer`.
"""
import hashlib
import json
import os
from pathlib import Path

from .errors import ArtifactError, ArtifactNotFound

# 2: the whole-content checksum ``sha256``; version 1 artifacts checked only the .npz and are
# refused (refit them from their campaign records: partrom calibrate NAME --out DIR --resume)
FORMAT_VERSION = 2
CONTENT_KEY = "sha256"
REQUIRED_KEYS = ("format_version", "name", "kind", "model", "model_version", "domain",
                 "campaign_hash", "package_version", "fit_errors", "created", "npz_sha256",
                 "arrays", "params", CONTENT_KEY)
SHIPPED_DIR = Path(__file__).resolve().parent / "artifacts"
# env override for the directory of default artifacts (tests, site installs)
ARTIFACT_DIR_ENV = "PARTROM_ARTIFACT_DIR"


def sha256_file(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def canonical_json(obj):
    """The canonical bytes of a JSON value: sorted keys, no spaces, floats by ``repr`` (exact)."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=False,
                      allow_nan=False).encode("utf-8")


def content_sha256(meta):
    """sha256 of the canonical JSON of the metadata without its own ``sha256`` key."""
    return hashlib.sha256(canonical_json(
        {k: v for k, v in meta.items() if k != CONTENT_KEY})).hexdigest()


def _refuse_constant(name):
    raise ValueError(f"non-finite constant {name} (strict JSON has none)")


def _finite_float(text):
    v = float(text)
    if v in (float("inf"), float("-inf")):
        raise ValueError(f"number {text} overflows to infinity")
    return v


def _no_duplicates(pairs):
    seen = {}
    for k, v in pairs:
        if k in seen:
            raise ValueError(f"duplicate key {k!r}")
        seen[k] = v
    return seen


def strict_json_loads(text):
    """``json.loads`` that refuses what Python's json accepts beyond the standard: ``NaN``,
    ``Infinity``, numbers overflowing to infinity, duplicate keys (``ValueError``)."""
    return json.loads(text, parse_constant=_refuse_constant, parse_float=_finite_float,
                      object_pairs_hook=_no_duplicates)


def artifact_paths(path, name=None):
    """(json_path, npz_path) for ``path`` = ``X.json``, ``X.npz``, the stem ``X``, or a
    directory holding ``NAME.json`` (or exactly one ``*.json``)."""
    p = Path(path)
    if p.is_dir():
        if name is not None and (p / f"{name}.json").exists():
            stem = p / name
        else:
            cands = sorted(q for q in p.glob("*.json") if (q.with_suffix(".npz")).exists())
            if len(cands) != 1:
                raise ArtifactNotFound(
                    f"artifact directory {str(p)!r} must hold exactly one NAME.json + NAME.npz "
                    f"pair (found {len(cands)}); pass the .json path instead")
            stem = cands[0].with_suffix("")
    elif p.suffix in (".json", ".npz"):
        stem = p.with_suffix("")
    else:
        stem = p
    return stem.with_name(stem.name + ".json"), stem.with_name(stem.name + ".npz")


class Artifact:
    """A loaded artifact: ``meta`` (the JSON dict), ``arrays`` (name -> read-only ndarray),
    ``path`` (of the JSON). A plain class: dataclasses would cost CLI cold-start time."""

    def __init__(self, meta, arrays, path=""):
        self.meta, self.arrays, self.path = meta, arrays, path

    def __repr__(self):
        return f"Artifact({self.id!r}, kind={self.kind!r}, path={self.path!r})"

    def evaluator(self, key, build):
        """``build(self)`` once per artifact and key (an evaluator built from the arrays, e.g.
        the migration surface's dense coefficient table), then the same object."""
        cache = self.__dict__.setdefault("_evaluators", {})
        if key not in cache:
            cache[key] = build(self)
        return cache[key]

    @property
    def name(self):
        return self.meta["name"]

    @property
    def kind(self):
        return self.meta["kind"]

    @property
    def id(self):
        """Short identifier printed with every answer: ``NAME@<first 12 hex of the content
        sha256>`` (it changes with any byte of the JSON's content or of the arrays)."""
        return f"{self.meta['name']}@{self.meta[CONTENT_KEY][:12]}"

    @property
    def domain(self):
        return self.meta["domain"]

    @property
    def fit_errors(self):
        return self.meta["fit_errors"]

    @property
    def params(self):
        return self.meta.get("params", {})


def load_artifact(path, name=None, kind=None):
    """Load and verify an artifact (see the module docstring for the checks).

    ``name``/``kind``, when given, must match the metadata. Raises
    :class:`~rom.errors.ArtifactNotFound` if the files are missing and
    :class:`~rom.errors.ArtifactError` if they cannot be trusted.
    """
    import numpy as np

    from .artifact_schema import check_arrays, check_metadata

    json_path, npz_path = artifact_paths(path, name)
    if not json_path.exists() or not npz_path.exists():
        missing = [str(q) for q in (json_path, npz_path) if not q.exists()]
        raise ArtifactNotFound(f"artifact file(s) missing: {', '.join(missing)}")
    for q in (json_path, npz_path):
        if not q.is_file():
            raise ArtifactError(f"artifact file {str(q)!r} is not a regular file")
    where = repr(str(json_path))
    try:
        meta = strict_json_loads(json_path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, ValueError) as exc:  # JSONDecodeError is a ValueError
        raise ArtifactError(f"artifact metadata {where} is not valid JSON (read "
                            f"strictly: no NaN/Infinity, no duplicate keys; corrupt, truncated or "
                            f"hand-edited): {exc}") from None
    except OSError as exc:
        raise ArtifactError(f"artifact metadata {where} unreadable: {exc}") from None
    if not isinstance(meta, dict):
        raise ArtifactError(f"artifact metadata {where} is not a JSON object")
    version = meta.get("format_version")
    if not isinstance(version, int) or isinstance(version, bool):
        raise ArtifactError(f"artifact {where} has no integer format_version")
    if version > FORMAT_VERSION:
        raise ArtifactError(
            f"artifact {where} has format_version {version}, newer than this "
            f"partrom reads ({FORMAT_VERSION}); upgrade partrom or regenerate the artifact")
    if version < FORMAT_VERSION:
        raise ArtifactError(
            f"artifact {where} has format_version {version}, which has no whole-content "
            f"checksum; refit it from its campaign records (partrom calibrate NAME --out DIR "
            f"--resume)")
    missing = [k for k in REQUIRED_KEYS if k not in meta]
    if missing:
        raise ArtifactError(f"artifact {where} lacks metadata keys: {', '.join(missing)}")
    try:
        content = content_sha256(meta)
    except (TypeError, ValueError) as exc:
        raise ArtifactError(f"artifact metadata {where} is not plain JSON: {exc}") from None
    if content != meta[CONTENT_KEY]:
        raise ArtifactError(
            f"artifact {where} fails its content checksum (sha256 {content[:12]}..., metadata "
            f"says {str(meta[CONTENT_KEY])[:12]}...): edited, corrupt or replaced")
    check_metadata(meta, where)
    if name is not None and meta["name"] != name:
        raise ArtifactError(f"artifact {where} is named {meta['name']!r}, expected {name!r}")
    if kind is not None and meta["kind"] != kind:
        raise ArtifactError(f"artifact {where} is of kind {meta['kind']!r}, expected {kind!r}")
    try:
        digest = sha256_file(npz_path)
    except OSError as exc:
        raise ArtifactError(f"artifact arrays {str(npz_path)!r} unreadable: {exc}") from None
    if digest != meta["npz_sha256"]:
        raise ArtifactError(
            f"artifact arrays {str(npz_path)!r} fail the checksum (sha256 {digest[:12]}..., "
            f"metadata says {str(meta['npz_sha256'])[:12]}...): corrupt, truncated or replaced")
    arrays = {}
    try:
        with np.load(npz_path, allow_pickle=False) as z:
            for key in z.files:
                arrays[key] = z[key]
    except ValueError as exc:  # object arrays need pickle: refused
        raise ArtifactError(f"artifact arrays {str(npz_path)!r} refused: {exc}") from None
    except Exception as exc:  # zipfile.BadZipFile, OSError, EOFError...
        raise ArtifactError(f"artifact arrays {str(npz_path)!r} unreadable "
                            f"({type(exc).__name__}: {exc})") from None
    inventory = meta["arrays"]
    if set(inventory) != set(arrays):
        raise ArtifactError(f"artifact {str(npz_path)!r} arrays {sorted(arrays)} do not match the "
                            f"metadata inventory {sorted(inventory)}")
    for key, (shape, dtype) in inventory.items():
        a = arrays[key]
        if list(a.shape) != list(shape) or str(a.dtype) != dtype:
            raise ArtifactError(f"artifact array {key!r} has shape {a.shape} dtype {a.dtype}, "
                                f"metadata says {tuple(shape)} {dtype}")
        if a.dtype.kind == "O":
            raise ArtifactError(f"artifact array {key!r} is an object array; refused")
        a.setflags(write=False)
    check_arrays(meta, arrays, where)
    return Artifact(meta=meta, arrays=arrays, path=str(json_path))


def default_artifact_dir():
    return Path(os.environ.get(ARTIFACT_DIR_ENV) or SHIPPED_DIR)


def default_artifact(name, kind=None):
    """The shipped artifact ``NAME`` (``rom/artifacts/NAME.json`` + ``.npz``, or under
    ``$PARTROM_ARTIFACT_DIR``). Raises :class:`~rom.errors.ArtifactNotFound` with the command
    that regenerates it if there is none."""
    d = default_artifact_dir()
    if not (d / f"{name}.json").exists():
        raise ArtifactNotFound(
            f"no shipped artifact {name!r} yet; run partrom calibrate {name}")
    return load_artifact(d / f"{name}.json", name=name, kind=kind)


_CACHE = {}


def resolve_artifact(artifact, name, kind):
    """``artifact`` may be an :class:`Artifact`, a path, or ``None`` (the shipped default)."""
    if isinstance(artifact, Artifact):
        if artifact.kind != kind:
            raise ArtifactError(f"artifact {artifact.id} is of kind {artifact.kind!r}, expected {kind!r}")
        return artifact
    if artifact is None:
        json_path = default_artifact_dir() / f"{name}.json"
    else:
        json_path, _ = artifact_paths(artifact)
    npz_path = json_path.with_suffix(".npz")
    try:  # a cached artifact is reused only while neither of its files changed
        stamp = tuple((str(q.resolve()), q.stat().st_mtime_ns, q.stat().st_size)
                      for q in (json_path, npz_path))
    except OSError:
        stamp = None
    key = (name, kind, stamp)
    hit = _CACHE.get(key) if stamp is not None else None
    if hit is not None:
        return hit
    art = default_artifact(name, kind) if artifact is None else load_artifact(artifact, kind=kind)
    _CACHE[key] = art
    return art
