"""Errors the CLI turns into exit codes; raised by command handlers, never shown as tracebacks."""


class UsageError(ValueError):
    """A bad argument: exit 2 with one line naming the argument and its accepted range."""

    exit_code = 2


class OutOfDomainError(ValueError):
    """A query outside a surrogate's validated domain: exit 3 unless --extrapolate."""

    exit_code = 3
