"""Whether a run is resolved: the measure, the threshold, the default that reaches it."""

import math

import pytest

from validation.adapters.sph import BED_RESOLVED_D_P_OVER_H
from validation.backends import BACKENDS, accuracy, seed_resolution
from validation.cases import CASES, PackedBed, PlanePoiseuille, SphereArray
from validation.cli import main
from validation.resolution import Resolution, Runner, accuracy_record


def test_the_default_reaches_the_threshold_and_one_less_does_not():
    rule = Resolution("d_p_over_h", lambda case: 1.0 / case.diameter_ratio, 15.38, "5 %", "a study")
    for ratio in (5.2, 7.5, 15.1):
        case = PackedBed(diameter_ratio=ratio)
        n = rule.resolution_for(case)
        assert rule.is_resolved(case, n) and not rule.is_resolved(case, n - 1)
    assert rule.resolution_for(PackedBed(diameter_ratio=5.2)) == 80.0  # the study bed's finest


def test_a_case_without_a_study_is_reported_as_unknown():
    record = accuracy_record(None, PlanePoiseuille(), 16)
    assert record["resolved"] is None and "no resolution study" in record["resolved_source"]
    with pytest.raises(ValueError, match="fallback_resolution"):
        Runner(lambda case, resolution: {})


@pytest.mark.parametrize("backend", sorted(BACKENDS))
def test_every_default_resolution_is_resolved_where_a_threshold_is_known(backend):
    for cls in BACKENDS[backend].cases:
        case = cls()
        default = BACKENDS[backend].default_resolution(case)
        fields = accuracy(BACKENDS[backend], case, default)
        assert fields["resolved"] in (True, None), (backend, cls.__name__, fields)
        if fields["resolved"]:
            assert fields["resolved_source"] and math.isfinite(fields["resolved_threshold"])


def test_the_seed_resolution_of_the_seed_cases_is_32_across():
    sph = BACKENDS["sph"]
    assert seed_resolution(sph, SphereArray()) == 32.0 and seed_resolution(sph, PackedBed()) == 32.0
    assert seed_resolution(BACKENDS["fem"], SphereArray()) is None
    assert accuracy(sph, PackedBed(diameter_ratio=7.5), 32)["resolved"] is False  # d_p = 4.3 h


def test_cli_says_on_stderr_when_a_run_is_not_resolved_and_accepts_seed(capsys, monkeypatch):
    sph = BACKENDS["sph"]
    seen = {}

    def fake_run(case, resolution):
        seen["resolution"] = resolution
        return {"permeability": 1e-12, **sph.accuracy(case, resolution)}

    monkeypatch.setattr(sph, "run", fake_run)
    assert main(["run", "packed-bed", "--backend", "sph", "--param", "diameter_ratio=7.5",
                 "--resolution", "seed", "--json", "--no-cache"]) == 0
    err = capsys.readouterr().err
    assert seen["resolution"] == 32.0
    would_be = sph.default_resolution(PackedBed(diameter_ratio=7.5))
    assert "not resolved" in err and f"--resolution {would_be:g} would be" in err
    assert main(["run", "sphere-array", "--backend", "fem", "--resolution", "seed"]) == 2
    assert "seed paper ran no sphere-array with fem" in capsys.readouterr().err


def test_list_says_what_each_default_is_and_why(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert out.count("default resolution, ") == sum(
        1 for cls in CASES.values() for backend in BACKENDS.values() if cls in backend.cases)
    assert f"d_p_over_h >= {BED_RESOLVED_D_P_OVER_H:g}" in out and "--resolution seed" in out
