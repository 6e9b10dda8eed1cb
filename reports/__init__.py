"""HTML and PDF reports built from the campaign's result table."""

import importlib.metadata

try:  # the installed distribution's version; a bare source tree has none
    __version__ = importlib.metadata.version("mpbed-vv")
except importlib.metadata.PackageNotFoundError:
    __version__ = "0+unknown"
