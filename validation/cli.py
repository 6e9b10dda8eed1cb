"""Command line of the harness: ``python -m validation list|run|campaign``.

``list`` prints every case with its parameters (unit, allowed range, default) and the
backends that declare it, with the resolutions each takes here. ``run CASE --backend B
[--param NAME=VALUE ...] [--resolution N] [--json] [--cache DIR] [--no-cache]`` runs one
case through the cache and prints its quantities of interest, with the reference
values of the same case beside them (what the solvers print goes to stderr, so that
stdout is the record alone). ``campaign --tier quick|paper`` runs a tier through the
cache (``--scheduler ADDRESS`` sends it to a dask cluster) and writes the tidy table as
CSV, with ``campaign.log`` (one line per run, appended to) beside it.

A usage error (unknown case, backend or parameter; a parameter given twice; a value
out of range; a backend that does not declare the case or refuses its resolution or
its size; an output, cache, worker count or scheduler address that cannot be used)
prints one line on stderr and exits with status 2, before anything runs; a run that
fails prints one line and exits with status 1.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import sys
from collections.abc import Sequence
from typing import Any

from validation.preflight import UsageError

__all__ = ["main"]


class _Parser(argparse.ArgumentParser):
    # argparse prints the whole usage and exits; the contract here is one line.
    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(message)


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m validation", description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    commands.add_parser("list", help="list the cases, their parameters, units and ranges")

    run = commands.add_parser("run", help="run one case with one backend")
    run.add_argument("case", help="case name, see `list`")
    run.add_argument("--backend", required=True, help="sph, fem or lbm (see `list` for which runs each case)")
    run.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                     help="set a case parameter (SI units); repeatable")
    run.add_argument("--resolution", default=None,
                     help="backend resolution: a number, or 'seed' for the seed paper's (default: the "
                          "resolution the suite has measured to resolve the case, see `list`)")
    run.add_argument("--json", action="store_true", help="print one JSON record")
    run.add_argument("--cache", default=None, help="cache directory (default $MPBED_CACHE_DIR or ./cache)")
    run.add_argument("--no-cache", action="store_true", help="neither read nor write the cache")
    run.add_argument("--vtk", default=None, metavar="DIR",
                     help="write the run's fields (particles, mesh or voxels) to DIR as VTK for ParaView; "
                          "the run is made, not read from the cache")

    campaign = commands.add_parser("campaign", help="run a tier of the campaign through the cache")
    campaign.add_argument("--tier", default="quick", help="quick or paper")
    campaign.add_argument("--cache", default=None, help="cache directory (default $MPBED_CACHE_DIR or ./cache)")
    campaign.add_argument("--scheduler", default=None, metavar="ADDRESS",
                          help="dask.distributed scheduler address; default: local processes")
    campaign.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    campaign.add_argument("--threads-per-run", type=int, default=None, metavar="N",
                          help="numba threads of each run in its worker (default: 1; the campaign runs its runs "
                               "side by side)")
    campaign.add_argument("--out", default="results.csv", help="CSV file for the result table; campaign.log is "
                                                              "written beside it")
    return parser


def _parse_params(items: Sequence[str]) -> dict[str, str]:
    params: dict[str, str] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise UsageError(f"--param expects NAME=VALUE, got {item!r}")
        if name in params:  # which one was meant is not ours to guess
            raise UsageError(f"--param {name} given twice ({params[name]!r} and {value.strip()!r}); give it once")
        params[name] = value.strip()
    return params


def _json_safe(value: Any) -> Any:
    """JSON has no NaN or infinity: write them as null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    return value


def _list() -> int:
    from validation.backends import BACKENDS, supports
    from validation.cases import CASES, parameter_info

    for name, cls in CASES.items():
        backends = [b for b, backend in BACKENDS.items() if supports(backend, cls)]
        print(f"{name}  ({cls.__name__}; backends: {', '.join(backends) or 'none yet'})")
        print(f"    quantities: {', '.join(cls.quantities)}")
        print(f"    resolution: {_resolution_text(cls, backends)}")
        for backend_name in backends:
            print(f"    default resolution, {backend_name}: {_default_note(BACKENDS[backend_name], cls())}")
        for info in parameter_info(cls):
            default = repr(info.default) if info.type is str else f"{info.default:.6g}"
            unit = f"[{info.unit or '-'}]"
            print(f"    {info.name:<29} {unit:<11} {info.range_text():<44} default {default}")
            print(f"    {'':<29} {info.description}")
    return 0


def _default_note(backend: Any, case: Any) -> str:
    """The backend's default resolution for ``case`` and why (the threshold it reaches, or none)."""
    from validation.backends import accuracy, seed_resolution

    resolution = backend.default_resolution(case)
    fields = accuracy(backend, case, resolution)
    seed = seed_resolution(backend, case)
    seed_text = f"; the seed's: {seed:g} (--resolution seed)" if seed is not None else ""
    if fields.get("resolved") is None:
        return f"{resolution:g} (no resolution study: not known to be resolved){seed_text}"
    measure = next(k for k in fields if not k.startswith("resolved"))
    return (f"{resolution:g} ({measure} >= {fields['resolved_threshold']:g} for the default case: within "
            f"{fields['resolved_accuracy']}; {fields['resolved_source']}){seed_text}")


def _resolution_text(cls: type, names: Sequence[str]) -> str:
    """Each backend's resolution range and default for the default case of ``cls``.

    For example ``sph 10 <= resolution <= 212 (default 32)``.

    The range is left out for a backend whose solver cannot be imported here (its
    limits come from the solver's parameters), so that ``list`` works without it.
    """
    from validation.backends import BACKENDS, resolution_range, unavailable_reason

    case = cls()
    parts = []
    for name in names:
        backend = BACKENDS[name]
        known = None if unavailable_reason(backend) else resolution_range(backend, case)
        span = "" if known is None else f"{known[0]:g} <= resolution <= {known[1]:g} "
        parts.append(f"{name} {span}(default {backend.default_resolution(case):g})")
    return "; ".join(parts) or "-"


def _run(args: argparse.Namespace) -> int:
    from validation.backends import check_run, get_backend, supports, unavailable_reason
    from validation.cases import case_from_params

    try:
        case = case_from_params(args.case, _parse_params(args.param))
        backend = get_backend(args.backend)
    except ValueError as error:
        raise UsageError(str(error)) from None
    if not supports(backend, case):
        runs = ", ".join(sorted(cls.cli_name for cls in backend.cases))
        raise UsageError(f"backend {backend.name!r} does not run case {case.cli_name!r}; it runs: {runs}")
    resolution = _resolution(args.resolution, backend, case)
    reason = unavailable_reason(backend)
    if reason:
        print(f"error: backend {backend.name!r} is not available: {reason}", file=sys.stderr)
        return 1
    try:
        check_run(backend, case, resolution)
        from validation.preflight import writable_directory

        if not args.no_cache and args.cache is not None:
            writable_directory(args.cache, "--cache")
        if args.vtk is not None:
            writable_directory(args.vtk, "--vtk")
    except ValueError as error:
        raise UsageError(str(error)) from None
    _warn_if_not_resolved(backend, case, resolution)
    if args.vtk is None:
        result, cached = _execute_run(backend, case, resolution, args.cache, not args.no_cache)
        written: list[str] = []
    else:
        from validation.adapters.fields import fields_to

        with fields_to(args.vtk) as files:
            result, cached = _execute_run(backend, case, resolution, args.cache, False)
        written = [str(path) for path in files]
        print(f"fields: {', '.join(written) or 'none (this backend writes no fields for this case)'}",
              file=sys.stderr)
    if result["status"] != "ok":
        print(f"error: {case.cli_name} with {backend.name} failed: {result['error']}", file=sys.stderr)
        return 1
    quantities = {k: v for k, v in result.items() if k not in ("status", "error")}
    record = {"case": case.cli_name, "backend": backend.name, "resolution": resolution,
              "parameters": case.parameters(), **quantities, "cached": cached, "reference": _references(case),
              "units": _units(quantities), **({"fields": written} if args.vtk is not None else {})}
    if args.json:
        print(json.dumps(_json_safe(record), sort_keys=False))
    else:
        units = record.pop("units")
        for key, value in record.items():
            unit = f" [{units[key]}]" if units.get(key) not in (None, "", "1") else ""
            print(f"{key:<24} {value}{unit}")
    return 0


def _units(quantities: dict[str, Any]) -> dict[str, str | None]:
    """The unit of each quantity of a record (None where undocumented)."""
    from validation.quantities import describe_column

    units: dict[str, str | None] = {}
    for key in quantities:
        try:
            units[key] = describe_column(key).unit
        except KeyError:
            units[key] = None
    return units


def _resolution(text: str | None, backend: Any, case: Any) -> float:
    """The resolution asked for: a positive number, ``seed``, or None for the backend's default."""
    from validation.backends import seed_resolution

    if text is None:
        return float(backend.default_resolution(case))
    if text.strip().lower() == "seed":
        seed = seed_resolution(backend, case)
        if seed is None:
            raise UsageError(f"--resolution seed: the seed paper ran no {case.cli_name} with {backend.name}; "
                             f"give a number")
        return float(seed)
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"--resolution must be a positive number or 'seed', got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise UsageError(f"--resolution must be a positive number or 'seed', got {text!r}")
    return value


def _warn_if_not_resolved(backend: Any, case: Any, resolution: float) -> None:
    """One line on stderr when the suite has measured that this resolution does not resolve the case."""
    from validation.backends import accuracy

    if not callable(getattr(backend, "accuracy", None)):
        return  # a backend that keeps no resolution thresholds: nothing measured to tell
    fields = accuracy(backend, case, resolution)
    if fields.get("resolved") is False:
        measure = next((k for k in fields if not k.startswith("resolved")), "measure")
        print(f"note: {backend.name} at {resolution:g} is not resolved for this {case.cli_name} "
              f"({measure} = {fields[measure]:.3g} < {fields['resolved_threshold']:g}, where the answer is within "
              f"{fields['resolved_accuracy']}: {fields['resolved_source']}); --resolution "
              f"{fields['resolved_resolution']:g} would be", file=sys.stderr)
    elif fields.get("resolved") is None:
        print(f"note: {fields.get('resolved_source')} ({backend.name}, {case.cli_name}): whether "
              f"{resolution:g} resolves it is not known", file=sys.stderr)


def _execute_run(backend: Any, case: Any, resolution: float, cache_dir: str | None,
                 use_cache: bool) -> tuple[dict[str, Any], bool]:
    """The run through the cache (:func:`validation.campaign.cached_run`), stdout sent to stderr meanwhile."""
    from validation.adapters.progress import progress_bars
    from validation.campaign import cached_run

    with _stdout_to_stderr(), progress_bars():
        return cached_run(backend, case, resolution, cache_dir, use_cache)


@contextlib.contextmanager
def _stdout_to_stderr():
    """Send what is written to stdout, by Python or by C (gmsh writes to file descriptor 1), to stderr."""
    sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:  # no file descriptor 1 (a closed stdout): Python's stream only
        saved = None
    try:
        if saved is not None:
            os.dup2(2, 1)
        with contextlib.redirect_stdout(sys.stderr):
            yield
    finally:
        if saved is not None:
            os.dup2(saved, 1)
            os.close(saved)


def _references(case: Any) -> dict[str, Any]:
    from validation.references import reference_values

    try:
        return reference_values(case)
    except Exception as error:  # a missing reference must not hide a computed result
        return {"unavailable": f"{type(error).__name__}: {error}"}


def _campaign(args: argparse.Namespace) -> int:
    from pathlib import Path

    from validation.campaign import LOG_NAME, THREADS_PER_RUN, campaign_executor, campaign_log, run_campaign
    from validation.preflight import scheduler_address, thread_count, worker_count, writable_file
    from validation.study.tiers import tier_specs
    from validation.tables import write_results

    try:
        specs = tier_specs(args.tier)
        worker_count(args.workers)
        threads = THREADS_PER_RUN if args.threads_per_run is None else thread_count(args.threads_per_run)
        scheduler_address(args.scheduler)
        writable_file(args.out, "--out")
        log = writable_file(Path(args.out).parent / LOG_NAME, "the campaign log")
        # the cache is probed by run_campaign, and only if some run is not cached: a
        # read-only shared cache that holds every result serves a campaign
    except ValueError as error:
        raise UsageError(str(error)) from None
    with contextlib.ExitStack() as stack:
        try:
            stack.enter_context(campaign_log(log))
        except OSError as error:
            raise UsageError(f"the campaign log {str(log)!r} cannot be written: {error.strerror or error}") from None
        try:
            executor = stack.enter_context(campaign_executor(args.scheduler, args.workers))
        except (OSError, TimeoutError) as error:  # no scheduler answers at that address
            raise UsageError(f"--scheduler {args.scheduler}: cannot connect: {error}") from None
        try:
            table = run_campaign(specs, executor=executor, cache_dir=args.cache, threads_per_run=threads)
        except ValueError as error:  # a spec the campaign refuses before running anything
            raise UsageError(str(error)) from None
    try:
        _, series, dictionary = write_results(table, args.out)
    except OSError as error:  # it was writable a moment ago: keep the table somewhere
        import tempfile

        fd, fallback = tempfile.mkstemp(prefix="results-", suffix=".csv")
        with os.fdopen(fd, "w") as stream:
            table.to_csv(stream, index=False)
        print(f"error: cannot write --out {args.out!r}: {error.strerror or error}; the table is in {fallback}",
              file=sys.stderr)
        return 1
    counts = table["status"].value_counts().to_dict()
    print(f"{len(table)} runs ({', '.join(f'{n} {s}' for s, n in counts.items())}) -> {args.out} "
          f"(series: {series}; units and meanings: {dictionary}; log: {log})")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    try:
        args = _parser().parse_args(argv)
        if args.command == "list":
            return _list()
        if args.command == "run":
            return _run(args)
        return _campaign(args)
    except UsageError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
