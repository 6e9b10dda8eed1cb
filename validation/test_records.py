"""The campaign's records are self-describing: every column has a unit and a meaning.

Not a scientific claim but what makes the claims' numbers readable: a quantity a backend
returns without an entry in :data:`validation.quantities.QUANTITIES` would reach the CSV,
the report and the CLI with no unit. Evaluated on the same campaign table as the claims.
"""

from validation.quantities import describe_column


def test_every_column_of_the_campaign_is_documented(campaign_table):
    undocumented = []
    for column in campaign_table.columns:
        try:
            describe_column(column)
        except KeyError:
            undocumented.append(column)
    assert not undocumented, f"columns without a unit in validation.quantities: {undocumented}"
