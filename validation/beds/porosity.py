r"""Porosity of beds of equal spheres in a cylindrical tube: mean and radial profile.

Mean (bed-averaged) porosity as a function of the tube-to-particle diameter
ratio :math:`N = D/d_p`:

* :func:`mean_porosity_foumeny` - the seed's eq (7),
* :func:`mean_porosity_benyahia_oneil` - through
  :func:`fluids.packed_bed.voidage_Benyahia_Oneil_spherical`,
* :func:`mean_porosity_dixon` - Dixon (1988), piecewise in :math:`d_p/D`.

Radial profile :math:`\varepsilon(x)` against the distance :math:`x` from the
tube wall (1 at the wall, damped oscillation to the bulk value over a few
particle diameters, seed Fig 8):

* :func:`radial_porosity_mueller` - Mueller (1992), a damped Bessel function,
* :func:`radial_porosity_de_klerk` - de Klerk (2003), a parabola near the
  wall joined to a damped cosine.

The forms are as recalled from the original papers (the sources could not be
opened here); each docstring says what was checked.  Published validity
ranges are stated, not enforced; physically impossible input raises
:class:`ValueError`.
"""

from __future__ import annotations

import math

import fluids.packed_bed
import numpy as np
import scipy.special

__all__ = [
    "mean_porosity_foumeny",
    "mean_porosity_benyahia_oneil",
    "mean_porosity_dixon",
    "radial_porosity_mueller",
    "radial_porosity_de_klerk",
]


def _require_ratio(d_ratio: float, lower: float = 1.0) -> float:
    d_ratio = float(d_ratio)
    if not (math.isfinite(d_ratio) and d_ratio > lower):
        raise ValueError(f"d_ratio = D/dp must be finite and > {lower:g}, got {d_ratio!r}")
    return d_ratio


def _require_positive(name: str, value: float) -> float:
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return value


def _require_porosity(name: str, value: float) -> float:
    value = float(value)
    if not (math.isfinite(value) and 0.0 < value < 1.0):
        raise ValueError(f"{name} must lie in the open interval (0, 1), got {value!r}")
    return value


def _require_distances(distance_from_wall, radius: float | None = None) -> np.ndarray:
    distance = np.asarray(distance_from_wall, dtype=float)
    if not np.all(np.isfinite(distance)) or np.any(distance < 0.0):
        raise ValueError("distance_from_wall must be finite and >= 0 [m]")
    if radius is not None and np.any(distance > radius * (1.0 + 1e-12)):
        raise ValueError(
            f"distance_from_wall must not exceed the tube radius {radius!r} m"
        )
    return distance


# ------------------------------------------------------------ mean porosity


def mean_porosity_foumeny(d_ratio: float) -> float:
    r"""Mean porosity of a bed of spheres, the seed's eq (7).

    .. math::
        \varepsilon = 0.383 + 0.25\, N^{-0.923}\, (0.723 N - 1)^{-1/2},
        \qquad N = D/d_p

    Tends to 0.383 for an unbounded bed.  Source: E. A. Foumeny,
    H. A. Moallemi, C. McGreavy, J. A. A. Castro (1991), Can. J. Chem. Eng.
    69, 1010-1015 (recalled; the seed cites it through Foumeny et al. 1993,
    its ref [46]).  Defined for :math:`N > 1/0.723 = 1.383`; fitted to beds
    with :math:`N` from about 1.5 to 50.

    >>> round(mean_porosity_foumeny(10.0), 4)
    0.395
    """
    d_ratio = _require_ratio(d_ratio, lower=1.0 / 0.723)
    return 0.383 + 0.25 * d_ratio**-0.923 / math.sqrt(0.723 * d_ratio - 1.0)


def mean_porosity_benyahia_oneil(d_ratio: float) -> float:
    r"""Mean porosity of a bed of spheres, Benyahia & O'Neill (2005), through fluids.

    .. math::
        \varepsilon = 0.390 + \frac{1.740}{(N + 1.140)^2}, \qquad N = D/d_p

    Evaluated by :func:`fluids.packed_bed.voidage_Benyahia_Oneil_spherical`.
    Source: F. Benyahia, K. E. O'Neill (2005), Part. Sci. Technol. 23(2),
    169-177.  Valid for :math:`1.5 < N < 50` (average error 1.5 %).

    >>> round(mean_porosity_benyahia_oneil(50.0), 7)
    0.3906653
    """
    d_ratio = _require_ratio(d_ratio)
    # fluids takes the two diameters; only their ratio enters.
    return float(fluids.packed_bed.voidage_Benyahia_Oneil_spherical(Dp=1.0, Dt=d_ratio))


def mean_porosity_dixon(d_ratio: float) -> float:
    r"""Mean porosity of a bed of spheres, Dixon (1988).

    With :math:`y = d_p / D`:

    .. math::
        \varepsilon =
        \begin{cases}
        0.4 + 0.05\, y + 0.412\, y^2, & y \le 0.5 \\
        0.528 + 2.464\, (y - 0.5), & 0.5 < y \le 0.536 \\
        1 - 0.667\, y^3 (2y - 1)^{-1/2}, & 0.536 < y < 1
        \end{cases}

    Source: A. G. Dixon (1988), Can. J. Chem. Eng. 66(5), 705-708, "Correlations
    for wall and particle shape effects on fixed bed bulk voidage" (recalled;
    the three pieces join continuously at 0.5 and, to 5.1e-4 (within the
    rounding of the coefficients), at 0.536, which supports them).  Valid for :math:`1 < N = D/d_p < \infty`.

    >>> round(mean_porosity_dixon(10.0), 5)
    0.40912
    """
    d_ratio = _require_ratio(d_ratio)
    y = 1.0 / d_ratio
    if y <= 0.5:
        return 0.4 + 0.05 * y + 0.412 * y * y
    if y <= 0.536:
        return 0.528 + 2.464 * (y - 0.5)
    return 1.0 - 0.667 * y**3 / math.sqrt(2.0 * y - 1.0)


# ---------------------------------------------------------- radial profiles


def radial_porosity_mueller(
    distance_from_wall,
    particle_diameter: float,
    tube_diameter: float,
    bulk_porosity: float | None = None,
):
    r"""Radial porosity profile of Mueller (1992).

    .. math::
        \varepsilon(x) = \varepsilon_b + (1 - \varepsilon_b)\, J_0(a x^*)\, e^{-b x^*},
        \qquad x^* = x / d_p

    with :math:`x` the distance from the tube wall, :math:`J_0` the Bessel
    function of the first kind of order zero, :math:`N = D/d_p` and

    .. math::
        a = \begin{cases} 7.45 - 3.15/N, & 2.02 \le N \le 13 \\
                          7.45 - 11.25/N, & N > 13 \end{cases},
        \qquad b = 0.315 - 0.725/N, \qquad
        \varepsilon_b = 0.365 + 0.220/N.

    Source: G. E. Mueller (1992), Powder Technol. 72(3), 269-275, "Radial void
    fraction distributions in randomly packed fixed beds of uniformly sized
    spheres in cylindrical containers" (coefficients recalled; the abstract's
    range :math:`N \ge 2.02` was checked).  The fit for :math:`a` jumps at
    :math:`N = 13` (7.21 to 6.58), as published.  Valid for :math:`N \ge 2.02`,
    :math:`0 \le x \le D/2`.

    Parameters
    ----------
    distance_from_wall : float or array_like
        Distance from the tube wall, :math:`0 \le x \le D/2`, [m].
    particle_diameter, tube_diameter : float
        Sphere and tube diameters, [m]; :math:`D/d_p \ge 2.02`.
    bulk_porosity : float, optional
        :math:`\varepsilon_b`; Mueller's fit :math:`0.365 + 0.220/N` if not
        given (for instance, pass a measured bed porosity).

    Returns
    -------
    float or numpy.ndarray
        Local porosity, same shape as ``distance_from_wall``.

    >>> round(float(radial_porosity_mueller(0.0, 1e-3, 15.1e-3)), 12)
    1.0

    On the axis of the seed's D/dp = 15.1 bed the oscillation has not quite
    died out (bulk value 0.3797):

    >>> round(float(radial_porosity_mueller(7.55e-3, 1e-3, 15.1e-3)), 4)
    0.388
    """
    particle_diameter = _require_positive("particle_diameter", particle_diameter)
    tube_diameter = _require_positive("tube_diameter", tube_diameter)
    d_ratio = tube_diameter / particle_diameter
    if not d_ratio >= 2.02:
        raise ValueError(
            f"tube_diameter / particle_diameter must be >= 2.02 (Mueller 1992 range), got {d_ratio!r}"
        )
    distance = _require_distances(distance_from_wall, radius=0.5 * tube_diameter)
    if bulk_porosity is None:
        bulk_porosity = 0.365 + 0.220 / d_ratio
    bulk_porosity = _require_porosity("bulk_porosity", bulk_porosity)
    a = 7.45 - (3.15 if d_ratio <= 13.0 else 11.25) / d_ratio
    b = 0.315 - 0.725 / d_ratio
    x = distance / particle_diameter
    result = bulk_porosity + (1.0 - bulk_porosity) * scipy.special.j0(a * x) * np.exp(-b * x)
    return result if result.ndim else float(result)


def radial_porosity_de_klerk(distance_from_wall, particle_diameter: float, bulk_porosity: float):
    r"""Radial porosity profile of de Klerk (2003).

    With :math:`z = x / d_p` the distance from the wall in particle diameters:

    .. math::
        \varepsilon(z) =
        \begin{cases}
        2.14 z^2 - 2.53 z + 1, & z \le 0.637 \\
        \varepsilon_b + 0.29\, e^{-0.6 z} \cos\left(2.3 \pi (z - 0.16)\right)
        + 0.15\, e^{-0.9 z}, & z > 0.637
        \end{cases}

    Source: A. de Klerk (2003), AIChE J. 49(8), 2022-2029, "Voidage variation
    in packed beds at small column to particle diameter ratio" (recalled).
    The near-wall parabola has its minimum 0.252 at :math:`z = 0.591`; the two
    pieces meet continuously only for :math:`\varepsilon_b \approx 0.361`
    (for :math:`\varepsilon_b = 0.4` the profile jumps by 0.039 at
    :math:`z = 0.637`), as published.  De Klerk fitted beds with
    :math:`D/d_p` down to about 1.5 and recommends it for all ratios.

    Parameters
    ----------
    distance_from_wall : float or array_like
        Distance from the wall, >= 0, [m].
    particle_diameter : float
        Sphere diameter, [m].
    bulk_porosity : float
        :math:`\varepsilon_b`, the porosity far from the wall, (0, 1).

    >>> round(float(radial_porosity_de_klerk(0.0, 1e-3, 0.4)), 12)
    1.0
    >>> round(float(radial_porosity_de_klerk(0.5e-3, 1e-3, 0.4)), 4)
    0.27
    """
    particle_diameter = _require_positive("particle_diameter", particle_diameter)
    bulk_porosity = _require_porosity("bulk_porosity", bulk_porosity)
    z = _require_distances(distance_from_wall) / particle_diameter
    near_wall = 2.14 * z**2 - 2.53 * z + 1.0
    core = (
        bulk_porosity
        + 0.29 * np.exp(-0.6 * z) * np.cos(2.3 * np.pi * (z - 0.16))
        + 0.15 * np.exp(-0.9 * z)
    )
    result = np.where(z <= 0.637, near_wall, core)
    return result if result.ndim else float(result)
