"""Packaging: versions, the `mpbed` console script, the declared dependency floors."""

from __future__ import annotations

import importlib
import importlib.metadata
import pathlib
import re
import tomllib

import pytest

import reports
import reports.build
import reports.cli

ROOT = pathlib.Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
# validation/ is left out: its __init__ was not to be edited while its modules moved (see CHANGELOG)
PACKAGES = ("sph", "reference", "validation", "reports")


def _installed_version() -> str:
    try:
        return importlib.metadata.version("mpbed-vv")
    except importlib.metadata.PackageNotFoundError:
        return "0+unknown"


@pytest.mark.parametrize("name", PACKAGES)
def test_each_package_reports_the_distribution_version(name):
    assert importlib.import_module(name).__version__ == _installed_version()


@pytest.mark.parametrize("name", PACKAGES)
def test_version_falls_back_without_installed_metadata(name, monkeypatch):
    module = importlib.import_module(name)

    def missing(distribution):
        raise importlib.metadata.PackageNotFoundError(distribution)

    monkeypatch.setattr(importlib.metadata, "version", missing)
    try:
        assert importlib.reload(module).__version__ == "0+unknown"
    finally:
        monkeypatch.undo()
        importlib.reload(module)
    assert module.__version__ == _installed_version()


def test_console_script_points_at_the_dispatcher():
    target = PROJECT["scripts"]["mpbed"]
    module, _, function = target.partition(":")
    assert getattr(importlib.import_module(module), function) is reports.cli.main


def test_mpbed_report_goes_to_the_report_builder(monkeypatch):
    seen = []
    monkeypatch.setattr(reports.build, "main", lambda argv: seen.append(list(argv)) or 7)
    assert reports.cli.main(["report", "--tier", "paper", "--out", "x"]) == 7
    assert seen == [["--tier", "paper", "--out", "x"]]


def test_mpbed_report_help_is_the_report_builders(capsys):
    with pytest.raises(SystemExit) as exit_:
        reports.cli.main(["report", "--help"])
    assert exit_.value.code == 0
    assert "--tier" in capsys.readouterr().out


def test_other_commands_go_to_the_harness(capsys):
    assert reports.cli.main(["list"]) == 0
    assert "sphere-array" in capsys.readouterr().out
    assert reports.cli.main(["no-such-command"]) == 2  # the harness's one-line usage error
    assert capsys.readouterr().err.startswith("error:")


def test_every_dependency_declares_a_floor_for_ci_floors():
    # .ci/floors pins each `>=` floor; a requirement without one would go untested there
    requirements = PROJECT["dependencies"] + [r for extra in PROJECT["optional-dependencies"].values() for r in extra]
    without = [r for r in requirements if not re.search(r">=\s*\d", r)]
    assert not without, without


def test_citation_file_names_this_version_and_the_seed_paper():
    text = (ROOT / "CITATION.cff").read_text()
    assert text.startswith("cff-version: 1.2.0\n")
    assert re.search(r"^version: (\S+)$", text, re.M).group(1) == PROJECT["version"]
    assert "Explicit numerical simulation-based study of the hydrodynamics of micro-packed beds" in text
