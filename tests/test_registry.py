"""Each fact once: every case has a reference and a backend, every declared pair a runner."""

import pytest

from validation.adapters import fem, lbm, sph
from validation.backends import BACKENDS, supports
from validation.cases import CASES
from validation.references import reference_values


@pytest.mark.parametrize("name", sorted(CASES))
def test_every_case_has_a_reference_and_a_backend(name):
    case = CASES[name]()
    values = reference_values(case)
    assert "missing" not in values, values.get("missing")
    assert any(supports(backend, case) for backend in BACKENDS.values()), f"no backend runs {name}"


@pytest.mark.parametrize(("name", "adapter"), [("sph", sph), ("fem", fem), ("lbm", lbm)])
def test_a_backend_declares_exactly_the_cases_of_its_runner_table(name, adapter):
    backend = BACKENDS[name]
    assert backend.cases == frozenset(adapter.RUNNERS)
    for case_class, runner in adapter.RUNNERS.items():
        assert callable(runner.run) and backend.default_resolution(case_class()) > 0
