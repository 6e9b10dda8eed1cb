"""The study of the seed paper: its named cases, the campaign tiers, and the claims.

:mod:`validation.study.instances` defines each case instance once; :mod:`validation.study.tiers`
runs them; :mod:`validation.study.claims` judges the results.
"""
