"""Write surrogate artifacts in the format :mod:`rom.artifact` reads (atomically, never pickled)."""
import datetime as _dt
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from rom._version import __version__
from rom.artifact import FORMAT_VERSION, artifact_paths, sha256_file


def _current_umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _current_umask()


def _atomic_write_bytes(path, write):
    """Call ``write(fileobj)`` on a temp file in ``path``'s directory, fsync, ``os.replace``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".tmp-{path.name}-", dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~_UMASK)  # mkstemp makes 0600; give the usual umask'ed mode
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    try:  # make the rename durable
        dfd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)
    except OSError:
        pass


def atomic_write_json(path, obj):
    data = (json.dumps(obj, indent=1, sort_keys=False, allow_nan=False) + "\n").encode("utf-8")
    _atomic_write_bytes(path, lambda f: f.write(data))


def atomic_write_npz(path, arrays):
    """``np.savez`` of plain numeric/bool/str arrays; object arrays are refused (no pickle)."""
    clean = {}
    for k, a in arrays.items():
        a = np.asarray(a)
        if a.dtype.kind == "O":
            raise ValueError(f"array {k!r} has dtype object; artifacts hold plain arrays only")
        clean[k] = a
    _atomic_write_bytes(path, lambda f: np.savez(f, **clean))
    return clean


def to_jsonable(x):
    """Plain JSON types from nested dicts, lists, numpy scalars and arrays."""
    if isinstance(x, dict):
        return {str(k): to_jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [to_jsonable(v) for v in x]
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    return x


def write_artifact(path, *, name, kind, model, model_version, domain, arrays, fit_errors,
                   campaign_hash, params=None, extra=None):
    """Write ``NAME.json`` + ``NAME.npz`` at ``path`` (a directory, or the ``.json`` path).

    The ``.npz`` is written first (temp file + fsync + ``os.replace``), then the JSON with its
    sha256, so a crash leaves either the old pair, or a new ``.npz`` whose checksum the old JSON
    refuses -- never a silently inconsistent artifact. Returns the JSON path.

    ``domain`` maps each input to ``{"lo", "hi", "units", "log"}``; ``fit_errors`` maps metric
    names to floats; ``params`` holds evaluator hyper-parameters; ``extra`` is merged into the
    metadata (must not override the standard keys).
    """
    p = Path(path)
    if p.suffix == ".json":
        json_path, npz_path = artifact_paths(p)
    else:
        json_path, npz_path = p / f"{name}.json", p / f"{name}.npz"
    for k, d in domain.items():
        lo, hi = float(d["lo"]), float(d["hi"])
        if not (np.isfinite(lo) and np.isfinite(hi) and lo <= hi):
            raise ValueError(f"domain[{k!r}] = [{lo}, {hi}] must be finite with lo <= hi")
    clean = atomic_write_npz(npz_path, arrays)
    meta = {
        "format_version": FORMAT_VERSION,
        "name": name,
        "kind": kind,
        "model": model,
        "model_version": str(model_version),
        "domain": {k: {"lo": float(d["lo"]), "hi": float(d["hi"]),
                       "units": d.get("units", "1"), "log": bool(d.get("log", False))}
                   for k, d in domain.items()},
        "campaign_hash": campaign_hash,
        "package_version": __version__,
        "fit_errors": {k: float(v) for k, v in fit_errors.items()},
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "npz_sha256": sha256_file(npz_path),
        "arrays": {k: [list(a.shape), str(a.dtype)] for k, a in clean.items()},
        "params": to_jsonable(params or {}),
    }
    for k, v in (extra or {}).items():
        if k in meta:
            raise ValueError(f"extra metadata key {k!r} would override a standard key")
        meta[k] = to_jsonable(v)
    atomic_write_json(json_path, meta)
    return json_path
