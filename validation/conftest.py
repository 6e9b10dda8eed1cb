"""``pytest validation/``: the scientific claims, evaluated on a campaign tier.

The campaign of the chosen tier (``--tier quick``, the default, or ``--tier paper``) runs
once per session through the on-disk cache (``$MPBED_CACHE_DIR``, else ``cache/`` in the
working directory), so a rerun, or ``python -m reports.build`` after the tests, is instant.
"""

import os

import pytest


def pytest_addoption(parser):
    parser.addoption("--tier", action="store", default="quick", choices=("quick", "paper"),
                     help="campaign tier whose claims pytest validation/ checks (default: quick)")


@pytest.fixture(scope="session")
def tier(request):
    return request.config.getoption("--tier")


@pytest.fixture(scope="session")
def campaign_table(tier):
    from validation.campaign import campaign_executor, run_campaign
    from validation.study.tiers import tier_specs

    workers = int(os.environ.get("MPBED_WORKERS", "0")) or None

    with campaign_executor(max_workers=workers) as executor:
        return run_campaign(tier_specs(tier), executor=executor, progress=False)


def pytest_generate_tests(metafunc):
    if "claim" in metafunc.fixturenames:
        from validation.study.claims import claims_for_tier

        claims = claims_for_tier(metafunc.config.getoption("--tier"))
        metafunc.parametrize("claim", claims, ids=[c.__name__.removeprefix("claim_") for c in claims])
