"""Exceptions of the surrogate layer (standard library only; `cli` maps them to exit codes)."""


class OutOfDomain(ValueError):
    """A query outside the domain an artifact was calibrated and validated on.

    The CLI turns it into exit 3. Pass ``extrapolate=True`` to evaluate anyway (an
    :class:`ExtrapolationWarning` is issued instead).
    """


class ExtrapolationWarning(UserWarning):
    """Issued when ``extrapolate=True`` lets a query outside the validated domain through."""


class ArtifactError(ValueError):
    """An artifact that cannot be trusted: corrupt, truncated, checksum mismatch, newer format,
    pickled arrays, or metadata that does not match what the caller needs."""


class ArtifactNotFound(ArtifactError, FileNotFoundError):
    """No artifact at the given path, or no shipped default artifact of that name yet."""
