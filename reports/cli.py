"""The ``mpbed`` console script: one command for the report and the harness.

``mpbed report [OPTIONS]`` is ``python -m reports.build [OPTIONS]``; every other command
(``mpbed list``, ``mpbed run ...``, ``mpbed campaign ...``, ``mpbed --help``) goes to
``python -m validation`` unchanged. It lives in ``reports/`` because only this package
may import both (imports go reports -> validation -> sph, reference).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

__all__ = ["main"]


def main(argv: Sequence[str] | None = None) -> int:
    """Dispatch ``argv`` (default ``sys.argv[1:]``) and return the exit status of the command run."""
    args = list(sys.argv[1:] if argv is None else argv)
    if args and args[0] == "report":
        from reports.build import main as report_main  # imported here: `mpbed list` needs no matplotlib

        return report_main(args[1:])
    from validation.cli import main as harness_main

    return harness_main(args)


if __name__ == "__main__":
    sys.exit(main())
