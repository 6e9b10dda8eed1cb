"""Whether a backend's solver package can be imported here, and why not."""

from __future__ import annotations

import importlib

__all__ = ["missing_modules"]


def missing_modules(*modules: str) -> str | None:
    """Why the first of ``modules`` that fails to import cannot be used, or None if all import.

    >>> missing_modules("math") is None
    True
    >>> missing_modules("no_such_module_here").startswith("cannot import no_such_module_here")
    True
    """
    for module in modules:
        try:
            importlib.import_module(module)
        except Exception as error:  # a broken package is as unusable as a missing one
            return f"cannot import {module}: {type(error).__name__}: {error}"
    return None
