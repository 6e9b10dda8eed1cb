r"""Drag on an isolated sphere: Stokes' law and the Clift, Grace & Weber (1978) correlation.

SI units; :math:`Re = \rho U d / \mu` with :math:`d` the sphere diameter and
:math:`U` the velocity far from it. The Clift correlation is evaluated by
:func:`fluids.drag.Clift`, never re-implemented.
"""

from __future__ import annotations

import math

import fluids.drag

__all__ = ["clift_drag_coefficient", "stokes_drag_coefficient"]


def _require_positive(name: str, value: float) -> float:
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return value


def stokes_drag_coefficient(re: float) -> float:
    r"""Drag coefficient of a sphere in creeping flow, Stokes' law.

    .. math::
        C_D = \frac{24}{Re}, \qquad Re = \frac{\rho U d}{\mu}

    Equivalent to :math:`F = 3 \pi \mu d U` with
    :math:`C_D = F / (\tfrac12 \rho U^2 \tfrac{\pi}{4} d^2)`.
    Source: G. G. Stokes (1851), Trans. Camb. Phil. Soc. 9, 8-106.
    Valid for :math:`Re \ll 1` (the first inertial correction, Oseen's,
    is :math:`1 + 3 Re / 16`).

    >>> stokes_drag_coefficient(0.01)
    2400.0
    """
    re = _require_positive("re", re)
    return 24.0 / re


def clift_drag_coefficient(re: float) -> float:
    r"""Drag coefficient of an isolated smooth sphere, Clift, Grace & Weber.

    Evaluated by :func:`fluids.drag.Clift`; for :math:`0.01 < Re \le 20`

    .. math::
        C_D = \frac{24}{Re}\left(1 + 0.1315\, Re^{0.82 - 0.05 \log_{10} Re}\right),

    and :math:`C_D = 24/Re + 3/16` below :math:`Re = 0.01`.
    Source: R. Clift, J. R. Grace, M. E. Weber (1978), *Bubbles, Drops, and
    Particles*, Academic Press, Table 5.2.  Valid for :math:`Re \le 10^6`.
    The piecewise fit jumps slightly at :math:`Re = 0.01` (2400.19 below,
    2404.56 above) and at :math:`Re = 20`.

    >>> round(clift_drag_coefficient(1.0), 3)
    27.156
    """
    re = _require_positive("re", re)
    if re > 1e6:
        raise ValueError(f"re must be <= 1e6 (range of the Clift correlation), got {re!r}")
    return float(fluids.drag.Clift(re))
