"""The packed-bed domain: packings, porosity, permeability correlations, Darcy fits, radial profiles.

Nothing here runs a solver or knows a backend: these are the facts about beds that every
backend's bed run and the study share.
"""
