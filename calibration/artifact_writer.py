"""Write surrogate artifacts in the format :mod:`rom.artifact` reads (atomically, never pickled)."""
import datetime as _dt
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from rom import __version__
from rom.artifact import (CONTENT_KEY, FORMAT_VERSION, artifact_paths, content_sha256,
                          sha256_file)
from rom.artifact_schema import check_arrays, check_metadata


def _current_umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _current_umask()
TMP_PREFIX = ".tmp-"


def stale_temp_files(folder):
    """The ``.tmp-PID-*`` files of ``folder`` whose writer process no longer exists (and any
    ``.tmp-*`` without a pid): leftovers of interrupted writes, never another run's write in
    progress."""
    out = []
    for q in Path(folder).glob(TMP_PREFIX + "*"):
        pid = q.name[len(TMP_PREFIX):].split("-", 1)[0]
        if pid.isdigit() and int(pid) > 0:
            try:
                os.kill(int(pid), 0)
                continue  # alive (or not ours to signal): its write may be in progress
            except ProcessLookupError:
                pass
            except PermissionError:
                continue
        out.append(q)
    return out


def atomic_write_bytes(path, write):
    """Call ``write(fileobj)`` on a temp file in ``path``'s directory, fsync, ``os.replace``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # the writer's pid in the name: a later run removes only the leftovers of dead processes
    fd, tmp = tempfile.mkstemp(prefix=f"{TMP_PREFIX}{os.getpid()}-{path.name}-", dir=path.parent)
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
    atomic_write_bytes(path, lambda f: f.write(data))


def _plain_arrays(arrays):
    """``arrays`` as numpy arrays; object arrays are refused (they would need pickle)."""
    clean = {}
    for k, a in arrays.items():
        a = np.asarray(a)
        if a.dtype.kind == "O":
            raise ValueError(f"array {k!r} has dtype object; artifacts hold plain arrays only")
        clean[k] = a
    return clean


# the date of every member of the .npz zip: np.savez stamps the current time, which would make
# two writes of the same arrays differ (a refit must reproduce a shipped artifact byte for byte)
ZIP_DATE = (1980, 1, 1, 0, 0, 0)


def _write_npz(f, arrays):
    """What ``np.savez`` writes (one ``NAME.npy`` member per array, stored), with fixed member
    dates and ``allow_pickle=False``."""
    import zipfile

    with zipfile.ZipFile(f, mode="w", compression=zipfile.ZIP_STORED, allowZip64=True) as zf:
        for name, a in arrays.items():
            info = zipfile.ZipInfo(f"{name}.npy", date_time=ZIP_DATE)
            info.external_attr = 0o600 << 16
            with zf.open(info, "w", force_zip64=True) as member:
                np.lib.format.write_array(member, np.asanyarray(a), allow_pickle=False)


def atomic_write_npz(path, arrays):
    """An ``.npz`` of plain numeric/bool/str arrays, the same bytes for the same arrays (fixed zip
    dates); object arrays are refused (no pickle)."""
    clean = _plain_arrays(arrays)
    atomic_write_bytes(path, lambda f: _write_npz(f, clean))
    return clean


def creation_time():
    """ISO-8601 UTC time stamped into artifacts: now, or ``$SOURCE_DATE_EPOCH`` when set (the
    reproducible-builds convention, https://reproducible-builds.org/specs/source-date-epoch/),
    so that a refit can reproduce a shipped artifact byte for byte."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch:
        try:
            t = _dt.datetime.fromtimestamp(int(epoch), _dt.timezone.utc)
        except (ValueError, OverflowError, OSError):
            raise ValueError(f"SOURCE_DATE_EPOCH = {epoch!r} is not a Unix time in seconds") \
                from None
    else:
        t = _dt.datetime.now(_dt.timezone.utc)
    return t.isoformat(timespec="seconds")


def seal(meta):
    """Set ``meta["sha256"]`` to the checksum of the rest of its content (in place)."""
    meta.pop(CONTENT_KEY, None)
    meta[CONTENT_KEY] = content_sha256(meta)
    return meta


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
    sha256 and the sha256 of its own canonical content (:func:`rom.artifact.content_sha256`),
    so a crash leaves either the old pair, or a new ``.npz`` whose checksum the old JSON
    refuses -- never a silently inconsistent artifact. The metadata and arrays are validated
    against the kind's schema (:mod:`rom.artifact_schema`) before anything is written, so the
    writer never produces an artifact the reader refuses. Returns the JSON path.

    ``domain`` maps each input to ``{"lo", "hi", "units", "log"}``; ``fit_errors`` maps metric
    names to floats; ``params`` holds evaluator hyper-parameters; ``extra`` is merged into the
    metadata (must not override the standard keys).
    """
    p = Path(path)
    if p.suffix == ".json":
        json_path, npz_path = artifact_paths(p)
    else:
        json_path, npz_path = p / f"{name}.json", p / f"{name}.npz"
    clean = _plain_arrays(arrays)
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
        "created": creation_time(),
        "npz_sha256": "0" * 64,  # set once the .npz is on disk
        "arrays": {k: [list(a.shape), str(a.dtype)] for k, a in clean.items()},
        "params": to_jsonable(params or {}),
        CONTENT_KEY: "0" * 64,
    }
    for k, v in (extra or {}).items():
        if k in meta:
            raise ValueError(f"extra metadata key {k!r} would override a standard key")
        meta[k] = to_jsonable(v)
    where = repr(str(json_path))
    check_metadata(meta, where)       # ArtifactError is a ValueError
    check_arrays(meta, clean, where)
    atomic_write_npz(npz_path, clean)
    meta["npz_sha256"] = sha256_file(npz_path)
    seal(meta)
    atomic_write_json(json_path, meta)
    return json_path
