"""rom.artifact + calibration.artifact_writer: round trip and refusal of untrustworthy files."""
import json
import zipfile

import numpy as np
import pytest

from calibration.artifact_writer import seal, write_artifact
from rom.artifact import FORMAT_VERSION, load_artifact, default_artifact
from rom.errors import ArtifactError, ArtifactNotFound


def _write(tmp_path, **kw):
    arrays = kw.pop("arrays", {"coef": np.arange(12.0).reshape(3, 4), "idx": np.array([1, 3, 5])})
    return write_artifact(
        tmp_path, name="toy", kind="test_kind", model="toy-migration",
        model_version="1", domain={"beta": {"lo": 0.05, "hi": 0.4, "units": "1", "log": True}},
        arrays=arrays, fit_errors={"holdout_nrmse": 0.01}, campaign_hash="abc",
        params={"degree": 3}, **kw)


def test_round_trip(tmp_path):
    jp = _write(tmp_path)
    art = load_artifact(jp)
    assert art.meta["format_version"] == FORMAT_VERSION
    assert art.name == "toy" and art.kind == "test_kind"
    np.testing.assert_array_equal(art.arrays["coef"], np.arange(12.0).reshape(3, 4))
    assert art.arrays["idx"].dtype.kind == "i"
    assert art.fit_errors == {"holdout_nrmse": 0.01}
    assert art.domain["beta"] == {"lo": 0.05, "hi": 0.4, "units": "1", "log": True}
    assert art.id.startswith("toy@") and len(art.id) == 4 + 12
    # the other spellings of the same artifact
    for p in (tmp_path, tmp_path / "toy", tmp_path / "toy.npz"):
        assert load_artifact(p).id == art.id
    # no temp files left behind
    assert sorted(q.name for q in tmp_path.iterdir()) == ["toy.json", "toy.npz"]
    with pytest.raises(ValueError):  # arrays are read-only
        art.arrays["coef"][0, 0] = 1.0


def test_corrupted_byte_refused(tmp_path):
    jp = _write(tmp_path)
    npz = tmp_path / "toy.npz"
    data = bytearray(npz.read_bytes())
    data[len(data) // 2] ^= 0xFF
    npz.write_bytes(bytes(data))
    with pytest.raises(ArtifactError, match="checksum"):
        load_artifact(jp)


def test_truncated_npz_refused(tmp_path):
    jp = _write(tmp_path)
    npz = tmp_path / "toy.npz"
    npz.write_bytes(npz.read_bytes()[:-40])
    with pytest.raises(ArtifactError, match="checksum"):
        load_artifact(jp)


def test_truncated_json_refused(tmp_path):
    jp = _write(tmp_path)
    jp.write_text(jp.read_text()[:50])
    with pytest.raises(ArtifactError, match="not valid JSON"):
        load_artifact(jp)


def test_newer_format_refused(tmp_path):
    jp = _write(tmp_path)
    meta = json.loads(jp.read_text())
    meta["format_version"] = FORMAT_VERSION + 1
    jp.write_text(json.dumps(meta))
    with pytest.raises(ArtifactError, match="newer than this partrom reads"):
        load_artifact(jp)


def test_missing_key_refused(tmp_path):
    jp = _write(tmp_path)
    meta = json.loads(jp.read_text())
    del meta["domain"]
    jp.write_text(json.dumps(meta))
    with pytest.raises(ArtifactError, match="lacks metadata keys: domain"):
        load_artifact(jp)


def test_pickled_object_array_refused(tmp_path):
    """Even with a matching checksum, an object array (which needs pickle) is refused."""
    from rom.artifact import sha256_file
    jp = _write(tmp_path)
    npz = tmp_path / "toy.npz"
    np.savez(npz, coef=np.array([{"evil": 1}, None], dtype=object), idx=np.array([1, 3, 5]))
    meta = json.loads(jp.read_text())
    meta["npz_sha256"] = sha256_file(npz)
    jp.write_text(json.dumps(seal(meta)))
    with pytest.raises(ArtifactError, match="refused"):
        load_artifact(jp)


def test_writer_refuses_object_arrays(tmp_path):
    with pytest.raises(ValueError, match="dtype object"):
        _write(tmp_path, arrays={"x": np.array([None, 1], dtype=object)})


def test_not_a_zip_refused(tmp_path):
    from rom.artifact import sha256_file
    jp = _write(tmp_path)
    npz = tmp_path / "toy.npz"
    npz.write_bytes(b"not a zip at all")
    meta = json.loads(jp.read_text())
    meta["npz_sha256"] = sha256_file(npz)
    jp.write_text(json.dumps(seal(meta)))
    with pytest.raises(ArtifactError, match="refused|unreadable"):
        load_artifact(jp)


def test_inventory_mismatch_refused(tmp_path):
    from rom.artifact import sha256_file
    jp = _write(tmp_path)
    npz = tmp_path / "toy.npz"
    np.savez(npz, coef=np.zeros(3), idx=np.array([1, 3, 5]))
    meta = json.loads(jp.read_text())
    meta["npz_sha256"] = sha256_file(npz)
    jp.write_text(json.dumps(seal(meta)))
    with pytest.raises(ArtifactError, match="shape"):
        load_artifact(jp)


def test_missing_files_and_default(tmp_path, monkeypatch):
    with pytest.raises(ArtifactNotFound):
        load_artifact(tmp_path / "nothing.json")
    monkeypatch.setenv("PARTROM_ARTIFACT_DIR", str(tmp_path))
    with pytest.raises(ArtifactNotFound, match="no shipped artifact 'migration' yet; "
                                               "run partrom calibrate migration"):
        default_artifact("migration")
    assert issubclass(ArtifactError, ValueError)
    assert zipfile  # noqa


def test_files_get_umask_mode(tmp_path):
    import os
    _write(tmp_path)
    mask = os.umask(0)
    os.umask(mask)
    for name in ("toy.json", "toy.npz"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o666 & ~mask
