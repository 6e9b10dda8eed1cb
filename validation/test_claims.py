"""Each test is one scientific claim of the suite, evaluated on the campaign's results.

The claims, their references and the origin of each tolerance are defined once, in
:mod:`validation.study.claims` (machinery: :mod:`validation.claims`), and the report (``python -m reports.build``) shows the same
verdicts. A failure message gives the measured value, the reference, the tolerance and
where the tolerance comes from.
"""


def test_claim(claim, campaign_table):
    verdict = claim(campaign_table)
    assert verdict.passed is True, verdict.message() + f" [tolerance: {verdict.tolerance_source}]"
