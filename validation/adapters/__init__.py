"""The backends: one module per solver, the only code of ``validation`` that imports ``sph`` or ``reference``.

Each adapter module defines a backend class (``name``, ``cases``, ``default_resolution``,
``run``) whose ``cases`` come from its table of runners; :func:`validation.backends.builtin_backends`
registers them. This package's ``__init__`` imports nothing, so that a run's cache key
(:func:`validation.cache.code_version`) holds only the adapter it runs.
"""
