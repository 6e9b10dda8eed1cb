"""Checks of what a command will need, made before its first run: folders, files, workers, addresses.

A campaign that can only fail at its end (an output folder that does not exist, a
cache it cannot write, a scheduler address that is not one) must fail at its start
instead, with one line naming the option. Each function returns the checked value or
raises ValueError; the command line turns that into exit status 2. A mistake found only
when the command starts (no scheduler answers at the address, the campaign refuses a run or
cannot write its cache) is a :class:`UsageError`, which the command lines report the same way.
"""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

__all__ = ["UsageError", "scheduler_address", "thread_count", "worker_count", "writable_directory", "writable_file"]


class UsageError(Exception):
    """A mistake in the command line: reported on one line, exit status 2."""


def _reason(error: OSError) -> str:
    return error.strerror or str(error)


def writable_directory(path: str | os.PathLike[str], what: str) -> Path:
    """``path`` as a folder this process can create files in (made if missing), else ValueError naming ``what``.

    Probed by creating and removing a file in it: permission bits say nothing to root,
    and a read-only or full file system only shows itself on a write.
    """
    folder = Path(path)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".probe-"):
            pass
    except OSError as error:
        raise ValueError(f"{what} {str(folder)!r} is not a writable folder: {_reason(error)}") from None
    return folder


def writable_file(path: str | os.PathLike[str], what: str) -> Path:
    """``path`` as a file this process can write, in a folder that exists, else ValueError naming ``what``.

    The folder is not created: a mistyped folder name is refused rather than made.
    """
    file = Path(path)
    if file.is_dir():
        raise ValueError(f"{what} {str(file)!r} is a folder, not a file")
    folder = file.parent
    if not folder.is_dir():
        raise ValueError(f"{what} {str(file)!r}: the folder {str(folder)!r} does not exist")
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".probe-"):
            pass
        if file.exists():
            with open(file, "a"):
                pass
    except OSError as error:
        raise ValueError(f"{what} {str(file)!r} cannot be written: {_reason(error)}") from None
    return file


def worker_count(value: int | None, what: str = "--workers") -> int | None:
    """None (the default: every core) or a positive integer, else ValueError naming ``what``."""
    if value is not None and not (isinstance(value, int) and value >= 1):
        raise ValueError(f"{what} must be a positive number of worker processes, got {value!r}")
    return value


def thread_count(value: int | None, what: str = "--threads-per-run") -> int | None:
    """None (the default) or a positive integer number of threads, else ValueError naming ``what``."""
    if value is not None and not (isinstance(value, int) and value >= 1):
        raise ValueError(f"{what} must be a positive number of threads, got {value!r}")
    return value


# scheme://host:port for the network transports, host:port (tcp) bare, and the
# in-process transport of a LocalCluster(processes=False), whose address is opaque
_NETWORK = re.compile(r"^(?:(?:tcp|tls|ucx|ws|wss)://)?(?:\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+):(\d{1,5})$")


def scheduler_address(address: str | None, what: str = "--scheduler") -> str | None:
    """None or a dask scheduler address (``tcp://host:8786``, ``host:8786``, ``inproc://...``), else ValueError.

    Only the form is checked here; whether a scheduler answers there is known on connecting.
    """
    if address is None or (address.startswith("inproc://") and len(address) > len("inproc://")):
        return address
    match = _NETWORK.match(address)
    if not match or not 0 < int(match.group(1)) < 65536:
        raise ValueError(f"{what} {address!r} is not a scheduler address; expected e.g. tcp://10.0.0.1:8786")
    return address
