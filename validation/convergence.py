r"""Observed order of accuracy, Richardson extrapolation and the grid convergence index.

A quantity :math:`f` computed at grid spacings :math:`h_1 < h_2 < h_3`
(index 1 = finest) is assumed to behave as :math:`f(h) = f_0 + C h^p`.
The procedure is that of Celik et al. (2008), which formalises Roache's
(1994, 1998) grid convergence index (GCI):

.. math::
    r_{21} = h_2/h_1, \quad r_{32} = h_3/h_2, \quad
    \varepsilon_{21} = f_2 - f_1, \quad \varepsilon_{32} = f_3 - f_2,

the observed order :math:`p` solves (Celik et al. eqs 3-5, with
:math:`s = 1` for monotonic convergence)

.. math::
    p \ln r_{21} = \ln\left|\frac{\varepsilon_{32}}{\varepsilon_{21}}\right|
    + \ln\frac{r_{21}^p - s}{r_{32}^p - s},

the Richardson-extrapolated value is
:math:`f_{ext} = (r_{21}^p f_1 - f_2)/(r_{21}^p - 1)` (eq 6), and the
fine-grid GCI (eq 9, relative) is

.. math::
    GCI_{fine} = \frac{F_s \left|(f_1 - f_2)/f_1\right|}{r_{21}^p - 1},

with the safety factor :math:`F_s = 1.25` for studies of three or more grids
and 3 for two grids with an assumed order (Roache 1998).

Convergence is classified by the ratio :math:`R = \varepsilon_{21}/\varepsilon_{32}`
(Stern et al. 2001): monotonic for :math:`0 < R < 1`, oscillatory for
:math:`-1 < R < 0`, divergent for :math:`|R| > 1` (for unequal refinement
ratios the monotonic bound is adjusted, see :func:`classify_convergence`).  Only monotonic
convergence yields an order here.  For oscillatory convergence Celik et al.
still evaluate the formula with :math:`s = -1`, but the number it returns
is not the order of a power law that the data follow; following Stern et al.
(2001) an oscillating study instead reports the uncertainty
:math:`U = \tfrac12 (f_{max} - f_{min})` of the three solutions and no order,
no extrapolated value and no GCI.

Spacing, not count: every function takes the representative grid spacing
:math:`h` (any consistent unit; only ratios enter).  For a resolution given
as a number of cells or particles, :func:`spacing_from_counts` turns
:math:`N` into :math:`h = N^{-1/d}` (Celik et al. eq 1 with unit volume);
for "particles across a length" use ``dimension=1``.

References
----------
I. B. Celik, U. Ghia, P. J. Roache, C. J. Freitas, H. Coleman, P. E. Raad
(2008), "Procedure for estimation and reporting of uncertainty due to
discretization in CFD applications", J. Fluids Eng. 130(7), 078001.

P. J. Roache (1998), *Verification and Validation in Computational Science
and Engineering*, Hermosa; P. J. Roache (1994), J. Fluids Eng. 116, 405-413.

F. Stern, R. V. Wilson, H. W. Coleman, E. G. Paterson (2001), "Comprehensive
approach to verification and validation of CFD simulations - Part 1",
J. Fluids Eng. 123(4), 793-802.

L. Eca, M. Hoekstra (2014), "A procedure for the estimation of the numerical
uncertainty of CFD calculations based on grid refinement studies", J. Comput.
Phys. 262, 104-130 (:func:`least_squares_uncertainty`: four or more grids whose
values scatter about a power law).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
import scipy.optimize

__all__ = [
    "NotMonotonicError",
    "ConvergenceStudy",
    "spacing_from_counts",
    "classify_convergence",
    "observed_order",
    "richardson_extrapolate",
    "grid_convergence_index",
    "convergence_study",
    "fit_order_loglog",
    "LeastSquaresStudy",
    "least_squares_uncertainty",
]

#: Roache's safety factors: three or more grids (observed order), two grids.
SAFETY_FACTOR_THREE_GRIDS = 1.25
SAFETY_FACTOR_TWO_GRIDS = 3.0

# Bracket for the observed order.  Orders outside it are not credible for
# a discretisation and are reported as an error rather than returned.
_ORDER_BRACKET = (1e-6, 50.0)


class NotMonotonicError(ValueError):
    """The solutions do not converge monotonically, so no order is defined.

    ``convergence_type`` says what they do instead (see
    :func:`classify_convergence`).
    """

    def __init__(self, message: str, convergence_type: str):
        super().__init__(message)
        self.convergence_type = convergence_type


# ------------------------------------------------------------------ helpers


def _sorted_fine_first(spacings, values, minimum: int):
    """Spacings and values as float arrays sorted by spacing, finest first."""
    h = np.asarray(spacings, dtype=float).ravel()
    f = np.asarray(values, dtype=float).ravel()
    if h.size != f.size:
        raise ValueError(
            f"spacings and values must have the same length, got {h.size} and {f.size}"
        )
    if h.size < minimum:
        raise ValueError(f"need at least {minimum} spacings and values, got {h.size}")
    if not np.all(np.isfinite(h)) or np.any(h <= 0.0):
        raise ValueError("spacings must be finite and > 0 (grid spacing h, not a count)")
    if not np.all(np.isfinite(f)):
        raise ValueError("values must be finite")
    order = np.argsort(h)
    h, f = h[order], f[order]
    if np.any(np.diff(h) <= 0.0):
        raise ValueError("spacings must be distinct")
    return h, f


def spacing_from_counts(counts, dimension: int):
    r"""Representative spacing :math:`h = N^{-1/d}` from cell or particle counts.

    Celik et al. (2008) eq (1), :math:`h = [\frac1N \sum \Delta V_i]^{1/d}`,
    for a domain of unit volume; only ratios of :math:`h` matter.  Use
    ``dimension=1`` for a count of particles or cells across one length.

    >>> spacing_from_counts([4500, 8000, 18000], 2).round(6)
    array([0.014907, 0.01118 , 0.007454])
    """
    n = np.asarray(counts, dtype=float)
    if dimension not in (1, 2, 3):
        raise ValueError(f"dimension must be 1, 2 or 3, got {dimension!r}")
    if not np.all(np.isfinite(n)) or np.any(n <= 0.0):
        raise ValueError("counts must be finite and > 0")
    return n ** (-1.0 / dimension)


def classify_convergence(spacings, values) -> tuple[str, float]:
    r"""Type of convergence of three solutions and the ratio :math:`R`.

    ``spacings`` and ``values`` hold three grids in any order.  With
    :math:`R = arepsilon_{21}/arepsilon_{32} = (f_2 - f_1)/(f_3 - f_2)`
    (Stern et al. 2001):

    ============================  =============================================
    ``'monotonic'``               :math:`R > 0` and the observed order
                                  :math:`p > 0`
    ``'monotonic divergence'``    :math:`R > 0` and :math:`p \le 0`
    ``'oscillatory'``             :math:`-1 < R < 0`
    ``'oscillatory divergence'``  :math:`R \le -1`
    ``'grid independent'``        all three equal
    ``'indeterminate'``           :math:`f_1 = f_2
e f_3` (:math:`R = 0`)
    ============================  =============================================

    For a constant refinement ratio :math:`p > 0` is Stern's :math:`R < 1`;
    for unequal ratios the bound is
    :math:`arepsilon_{32}/arepsilon_{21} > \ln r_{32} / \ln r_{21}`, the
    value of the right side of the order equation as :math:`p 	o 0`, since
    :math:`f = f_0 + C h^p` with unequal ratios can have :math:`R \ge 1`.

    >>> classify_convergence([0.1, 0.2, 0.4], [1.0, 1.5, 3.5])
    ('monotonic', 0.25)
    >>> classify_convergence([0.1, 0.2, 0.4], [1.0, 0.9, 1.3])[0]
    'oscillatory'
    """
    h, f = _sorted_fine_first(spacings, values, minimum=3)
    if h.size != 3:
        raise ValueError(f"classify_convergence takes exactly 3 grids, got {h.size}")
    return _classify_sorted(h, f)


def _classify_sorted(h, f) -> tuple[str, float]:
    f1, f2, f3 = (float(v) for v in f)
    e21, e32 = f2 - f1, f3 - f2
    if e21 == 0.0 and e32 == 0.0:
        return "grid independent", math.nan
    if e32 == 0.0:
        # Coarse pair equal, fine pair not: the change grows without bound.
        return "monotonic divergence", math.inf
    ratio = e21 / e32
    if ratio == 0.0:
        return "indeterminate", 0.0
    if ratio > 0.0:
        order_is_positive = e32 / e21 > math.log(h[2] / h[1]) / math.log(h[1] / h[0])
        return ("monotonic" if order_is_positive else "monotonic divergence"), ratio
    return ("oscillatory" if ratio > -1.0 else "oscillatory divergence"), ratio


def _order_from_sorted(h, f) -> float:
    """Observed order from three spacings/values already sorted finest first."""
    kind, _ = _classify_sorted(h, f)
    if kind != "monotonic":
        raise NotMonotonicError(
            f"no observed order: the values {tuple(f)} show {kind}, not monotonic convergence",
            kind,
        )
    r21, r32 = h[1] / h[0], h[2] / h[1]
    target = math.log((f[2] - f[1]) / (f[1] - f[0]))  # > 0 for monotonic convergence
    ln21, ln32 = math.log(r21), math.log(r32)
    if math.isclose(r21, r32, rel_tol=1e-12):
        order = target / ln21
    else:
        # Celik's eq (3)-(5) for s = 1, written as F(p) = 0 with
        # F(p) = p ln r21 + ln((r32^p - 1)/(r21^p - 1)) - ln(e32/e21).
        # A bracketing root finder is used instead of Celik's fixed-point
        # iteration, which need not converge when r21 and r32 differ much.
        def residual(p):
            return p * ln21 + math.log(math.expm1(p * ln32) / math.expm1(p * ln21)) - target

        low, high = _ORDER_BRACKET
        f_low, f_high = residual(low), residual(high)
        if f_low > 0.0 or f_high < 0.0:
            raise ValueError(
                f"observed order outside ({low:g}, {high:g}] for spacings {tuple(h)} "
                f"and values {tuple(f)}"
            )
        order = scipy.optimize.brentq(residual, low, high, xtol=1e-14, rtol=1e-14)
    low, high = _ORDER_BRACKET
    if not low <= order <= high:
        raise ValueError(
            f"observed order {order:g} outside ({low:g}, {high:g}] for spacings {tuple(h)} "
            f"and values {tuple(f)}"
        )
    return float(order)


# ---------------------------------------------------------------- public API


def observed_order(h, f) -> float:
    r"""Observed order of accuracy :math:`p` from exactly three grids.

    Solves Celik et al. (2008) eqs (3)-(5) (see the module docstring) for
    constant or varying refinement ratio; ``h`` and ``f`` may be given in any
    order.  Raises :class:`NotMonotonicError` unless the convergence is
    monotonic (oscillating or diverging solutions have no order) and
    :class:`ValueError` for an order outside (0, 50].

    Celik et al. (2008) Table 1, first column (N = 18000, 8000, 4500 cells
    in 2D): :math:`p = 1.53`.

    >>> h = spacing_from_counts([18000, 8000, 4500], 2)
    >>> round(observed_order(h, [6.063, 5.972, 5.863]), 2)
    1.53
    """
    h, f = _sorted_fine_first(h, f, minimum=3)
    if h.size != 3:
        raise ValueError(f"observed_order takes exactly 3 grids, got {h.size}; use convergence_study")
    return _order_from_sorted(h, f)


def richardson_extrapolate(h, f, order: float) -> float:
    r"""Richardson extrapolation from the two finest grids, Celik et al. eq (6).

    .. math::
        f_{ext} = \frac{r_{21}^p f_1 - f_2}{r_{21}^p - 1}

    ``h`` and ``f`` hold two or more grids in any order; the two finest are
    used.

    >>> richardson_extrapolate([0.1, 0.2], [1.01, 1.04], order=2.0)
    1.0
    """
    h, f = _sorted_fine_first(h, f, minimum=2)
    order = float(order)
    if not (math.isfinite(order) and order > 0.0):
        raise ValueError(f"order must be finite and > 0, got {order!r}")
    growth = (h[1] / h[0]) ** order
    return float((growth * f[0] - f[1]) / (growth - 1.0))


def grid_convergence_index(h, f, order: float | None = None, safety_factor: float | None = None) -> float:
    r"""Relative fine-grid convergence index of Roache, Celik et al. eq (9).

    .. math::
        GCI_{fine} = \frac{F_s\, |(f_1 - f_2)/f_1|}{r_{21}^p - 1}

    The band :math:`f_1 (1 \pm GCI_{fine})` is Roache's estimate of where the
    exact solution lies (about 95 % confidence for :math:`F_s = 1.25`).

    Parameters
    ----------
    h, f : array_like
        Spacings and values in any order.  With ``order=None`` exactly three
        grids are needed and :math:`p` is the observed order.
    order : float, optional
        An assumed (formal) order; then two grids suffice.
    safety_factor : float, optional
        :math:`F_s`; default 1.25 when the order is observed from three
        grids and 3.0 when it is assumed (Roache 1998).

    >>> h = spacing_from_counts([18000, 8000, 4500], 2)
    >>> round(100 * grid_convergence_index(h, [6.063, 5.972, 5.863]), 1)
    2.2
    """
    if order is None:
        hs, fs = _sorted_fine_first(h, f, minimum=3)
        if hs.size != 3:
            raise ValueError("with order=None grid_convergence_index takes exactly 3 grids")
        order = _order_from_sorted(hs, fs)
        default_safety = SAFETY_FACTOR_THREE_GRIDS
    else:
        hs, fs = _sorted_fine_first(h, f, minimum=2)
        order = float(order)
        if not (math.isfinite(order) and order > 0.0):
            raise ValueError(f"order must be finite and > 0, got {order!r}")
        default_safety = SAFETY_FACTOR_TWO_GRIDS
    safety = default_safety if safety_factor is None else float(safety_factor)
    if not (math.isfinite(safety) and safety >= 1.0):
        raise ValueError(f"safety_factor must be finite and >= 1, got {safety_factor!r}")
    if fs[0] == 0.0:
        raise ValueError("the finest value is 0, so a relative GCI is undefined")
    return float(safety * abs((fs[0] - fs[1]) / fs[0]) / ((hs[1] / hs[0]) ** order - 1.0))


@dataclass(frozen=True)
class ConvergenceStudy:
    r"""Result of :func:`convergence_study`; the three finest grids set the numbers.

    Attributes
    ----------
    spacings, values : tuple of float
        Grid spacings (ascending, finest first) and the values on them.
    convergence_type : str
        See :func:`classify_convergence` (finest three grids).
    convergence_ratio : float
        :math:`R = \varepsilon_{21}/\varepsilon_{32}`.
    observed_order : float
        :math:`p`; NaN unless monotonic.
    extrapolated : float
        Richardson-extrapolated value; NaN unless monotonic (equal to the
        common value if grid independent).
    gci_fine, gci_coarse : float
        Relative GCI of the finest and of the next pair, :math:`GCI_{21}` and
        :math:`GCI_{32}`; NaN unless monotonic.
    safety_factor : float
        :math:`F_s` used.
    asymptotic_ratio : float
        :math:`GCI_{32} / (r_{21}^p\, GCI_{21})`; close to 1 when the grids are
        in the asymptotic range (Roache 1998).  For data that follow
        :math:`f_0 + C h^p` exactly it equals :math:`f_1/f_2`.
    uncertainty : float
        Absolute discretisation uncertainty of the finest value:
        :math:`GCI_{fine} |f_1|` (monotonic), :math:`\tfrac12 (f_{max}-f_{min})`
        of the finest three (oscillatory, Stern et al. 2001), 0 (grid
        independent), infinity (divergent), NaN (indeterminate).
    triplet_orders : tuple of float
        Observed order of each consecutive triplet of grids, finest first
        (NaN where that triplet is not monotonic); shows whether :math:`p`
        settles as the grid is refined.
    reference : float or None
        Reference value given to :func:`convergence_study`, if any.
    """

    spacings: tuple[float, ...]
    values: tuple[float, ...]
    convergence_type: str
    convergence_ratio: float
    observed_order: float
    extrapolated: float
    gci_fine: float
    gci_coarse: float
    safety_factor: float
    asymptotic_ratio: float
    uncertainty: float
    triplet_orders: tuple[float, ...] = field(default=())
    reference: float | None = None

    @property
    def resolutions(self) -> tuple[float, ...]:
        """The grid spacings :math:`h`, finest first (an alias of :attr:`spacings`).

        Spacings, not counts: see :func:`spacing_from_counts`.
        """
        return self.spacings

    @property
    def finest_value(self) -> float:
        """Value on the finest grid."""
        return self.values[0]

    @property
    def refinement_ratios(self) -> tuple[float, ...]:
        """:math:`h_{i+1}/h_i`, finest first."""
        return tuple(b / a for a, b in zip(self.spacings[:-1], self.spacings[1:]))

    def compare(self, reference: float) -> dict:
        """Finest and extrapolated values against a reference value.

        Returns a dict with the reference, the finest and extrapolated values,
        their errors (value minus reference) and relative errors (NaN for a
        zero reference), the discretisation ``uncertainty``, and
        ``within_uncertainty`` (``|finest - reference| <= uncertainty``) and
        ``extrapolated_within_uncertainty`` (same for the extrapolated value;
        False when it is NaN).  A difference outside the band is a modelling
        or reference discrepancy, not a discretisation error.
        """
        reference = float(reference)
        if not math.isfinite(reference):
            raise ValueError(f"reference must be finite, got {reference!r}")
        finest_error = self.finest_value - reference
        extrapolated_error = self.extrapolated - reference

        def relative(error):
            return error / abs(reference) if reference != 0.0 else math.nan

        # NaN comparisons are False, so an undefined uncertainty never passes.
        return {
            "reference": reference,
            "convergence_type": self.convergence_type,
            "finest_value": self.finest_value,
            "finest_error": finest_error,
            "finest_relative_error": relative(finest_error),
            "extrapolated": self.extrapolated,
            "extrapolated_error": extrapolated_error,
            "extrapolated_relative_error": relative(extrapolated_error),
            "uncertainty": self.uncertainty,
            "within_uncertainty": bool(abs(finest_error) <= self.uncertainty),
            "extrapolated_within_uncertainty": bool(abs(extrapolated_error) <= self.uncertainty),
        }

    @property
    def comparison(self) -> dict | None:
        """:meth:`compare` against :attr:`reference`, or None if none was given."""
        return None if self.reference is None else self.compare(self.reference)


def convergence_study(
    spacings,
    values,
    reference: float | None = None,
    safety_factor: float = SAFETY_FACTOR_THREE_GRIDS,
) -> ConvergenceStudy:
    r"""Observed order, Richardson extrapolation and GCI from three or more grids.

    ``spacings`` are grid spacings :math:`h` (use :func:`spacing_from_counts`
    for counts), in any order.  The three finest grids give the order, the
    extrapolated value and the GCI (Celik et al. 2008); with more grids,
    :attr:`ConvergenceStudy.triplet_orders` gives the order of every
    consecutive triplet.

    >>> study = convergence_study([0.1, 0.2, 0.4], [1.01, 1.04, 1.16], reference=1.0)
    >>> study.convergence_type, round(study.observed_order, 12), round(study.extrapolated, 12)
    ('monotonic', 2.0, 1.0)
    >>> study.comparison["within_uncertainty"]
    True
    """
    h, f = _sorted_fine_first(spacings, values, minimum=3)
    safety = float(safety_factor)
    if not (math.isfinite(safety) and safety >= 1.0):
        raise ValueError(f"safety_factor must be finite and >= 1, got {safety_factor!r}")
    if reference is not None:
        reference = float(reference)
        if not math.isfinite(reference):
            raise ValueError(f"reference must be finite, got {reference!r}")

    triplet_orders = []
    for i in range(h.size - 2):
        try:
            triplet_orders.append(_order_from_sorted(h[i : i + 3], f[i : i + 3]))
        except ValueError:  # includes NotMonotonicError
            triplet_orders.append(math.nan)

    h3, f3 = h[:3], f[:3]
    kind, ratio = _classify_sorted(h3, f3)
    nan = math.nan
    order = extrapolated = gci_fine = gci_coarse = asymptotic = nan
    if kind == "monotonic":
        order = _order_from_sorted(h3, f3)
        r21, r32 = h3[1] / h3[0], h3[2] / h3[1]
        extrapolated = richardson_extrapolate(h3[:2], f3[:2], order)
        if f3[0] != 0.0 and f3[1] != 0.0:
            gci_fine = safety * abs((f3[0] - f3[1]) / f3[0]) / (r21**order - 1.0)
            gci_coarse = safety * abs((f3[1] - f3[2]) / f3[1]) / (r32**order - 1.0)
            asymptotic = gci_coarse / (r21**order * gci_fine)
        # Absolute band; defined even when f1 = 0 (relative GCI is not).
        uncertainty = safety * abs(f3[0] - f3[1]) / (r21**order - 1.0)
    elif kind == "oscillatory":
        uncertainty = 0.5 * float(f3.max() - f3.min())
    elif kind == "grid independent":
        extrapolated, gci_fine, gci_coarse, uncertainty = float(f3[0]), 0.0, 0.0, 0.0
    elif kind == "indeterminate":
        uncertainty = nan
    else:  # divergence
        uncertainty = math.inf

    return ConvergenceStudy(
        spacings=tuple(float(x) for x in h),
        values=tuple(float(x) for x in f),
        convergence_type=kind,
        convergence_ratio=float(ratio),
        observed_order=float(order),
        extrapolated=float(extrapolated),
        gci_fine=float(gci_fine),
        gci_coarse=float(gci_coarse),
        safety_factor=safety,
        asymptotic_ratio=float(asymptotic),
        uncertainty=float(uncertainty),
        triplet_orders=tuple(triplet_orders),
        reference=reference,
    )


def fit_order_loglog(h, errors) -> tuple[float, float]:
    r"""Least-squares fit of :math:`|e| = C h^p` on log-log axes.

    For error-against-spacing plots when the exact value is known:
    :math:`\ln|e| = \ln C + p \ln h` fitted by :func:`numpy.polyfit`.
    Returns ``(order, prefactor)`` = :math:`(p, C)`.  Errors must be non-zero;
    their sign is ignored.

    >>> order, prefactor = fit_order_loglog([0.1, 0.05, 0.025], [0.02, 0.005, 0.00125])
    >>> round(order, 12), round(prefactor, 12)
    (2.0, 2.0)
    """
    hs = np.asarray(h, dtype=float).ravel()
    es = np.abs(np.asarray(errors, dtype=float).ravel())
    if hs.size != es.size:
        raise ValueError(f"h and errors must have the same length, got {hs.size} and {es.size}")
    if hs.size < 2:
        raise ValueError(f"need at least 2 points, got {hs.size}")
    if not np.all(np.isfinite(hs)) or np.any(hs <= 0.0):
        raise ValueError("h must be finite and > 0")
    if np.unique(hs).size != hs.size:
        raise ValueError("h must be distinct")
    if not np.all(np.isfinite(es)) or np.any(es == 0.0):
        raise ValueError("errors must be finite and non-zero")
    slope, intercept = np.polyfit(np.log(hs), np.log(es), 1)
    return float(slope), float(math.exp(intercept))


@dataclass(frozen=True)
class LeastSquaresStudy:
    """Result of :func:`least_squares_uncertainty` (values in the unit of the data).

    ``fit``: "power" (order fitted), "p=1", "p=2" or "p=1+2" (orders fixed); ``order``
    the fitted or fixed p (1 for "p=1+2", its leading term); ``weighted`` whether the
    kept fit is the weighted one;
    ``extrapolated`` phi_0; ``finest`` phi_1 and ``fitted_finest`` the fit at h_1;
    ``sigma`` the standard deviation of the fit; ``data_range`` Delta phi;
    ``safety_factor`` F_s; ``uncertainty`` U (absolute) and ``relative_uncertainty``
    U / |phi_1|.
    """

    fit: str
    order: float
    extrapolated: float
    finest: float
    fitted_finest: float
    sigma: float
    data_range: float
    safety_factor: float
    uncertainty: float
    relative_uncertainty: float
    weighted: bool = False


def _fit_sigma(f, fitted, weights, parameters):
    # Eca & Hoekstra's standard deviation of a fit with weights summing to 1: the
    # unweighted one (w_i = 1/n) is the usual sqrt(sum r^2 / (n - m))
    n = f.size
    return float(np.sqrt(np.sum(n * weights * (f - fitted) ** 2) / (n - parameters)))


def _fixed_order_fit(h, f, orders, weights=None):
    """phi_0 + sum_j alpha_j h^orders[j] by (weighted) linear least squares: coefficients, fitted values."""
    design = np.column_stack([np.ones_like(h), *(h**order for order in orders)])
    root = np.ones_like(h) if weights is None else np.sqrt(weights)
    coefficients, *_ = np.linalg.lstsq(design * root[:, None], f * root, rcond=None)
    return coefficients, design @ coefficients


def _power_fit(h, f, weights):
    """phi_0 + alpha h^p by least squares with ``weights``: (phi_0, p, fitted), or None."""

    def power(x, phi0, alpha, p):
        return phi0 + alpha * x**p

    # started from the better fixed-order fit (p = 2 on a tie), on h / h_1 so that alpha is
    # of the size of the error
    start_order, (start, _) = min(((order, _fixed_order_fit(h, f, (order,), weights)) for order in (2.0, 1.0)),
                                  key=lambda pair: np.sum(weights * (f - pair[1][1]) ** 2))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", scipy.optimize.OptimizeWarning)  # exact data: no covariance
            (phi0, alpha, p), _ = scipy.optimize.curve_fit(
                power, h / h[0], f, p0=(start[0], start[1] * h[0] ** start_order, start_order),
                sigma=1.0 / np.sqrt(weights), maxfev=20000)
    except (RuntimeError, ValueError):
        return None
    fitted = power(h / h[0], phi0, alpha, p)
    return (float(phi0), float(p), fitted) if np.all(np.isfinite(fitted)) else None


def least_squares_uncertainty(h, f, weighted: bool = True) -> LeastSquaresStudy:
    r"""Numerical uncertainty from four or more grids by least squares, after Eca & Hoekstra (2014).

    Where the values scatter about a power law (a voxelised wall moves the solution
    irregularly from one grid to the next), three grids give an order that is the
    scatter's, and the GCI says little.  Eca & Hoekstra fit
    :math:`\phi_i = \phi_0 + \alpha h_i^p` to all the grids by least squares and
    widen the estimate by the fit's scatter.  Their procedure:

    1. Each fit twice, by plain least squares and with their weights
       :math:`w_i = (1/h_i) / \sum_j (1/h_j)` (minimising :math:`\sum w_i (\phi_i -
       \phi_{fit}(h_i))^2`, so that the fine grids count more); of the two the one of
       smaller standard deviation :math:`\sigma` is kept.
    2. Fit :math:`\phi_0, \alpha, p`.  With :math:`0.5 \le p < 2.1` keep it,
       :math:`F_s = 1.25`.  Otherwise :math:`F_s = 3` and the fit of smallest standard
       deviation among the fixed-order ones: :math:`\phi_0 + \alpha h^2` and
       :math:`\phi_0 + \alpha h` for :math:`p \ge 2.1`; these and
       :math:`\phi_0 + \alpha_1 h + \alpha_2 h^2` (``fit`` "p=1+2", ``order`` 1, its
       leading term) for :math:`p < 0.5`, where two error terms of different order may
       both matter.  Where no power law can be fitted at all, the :math:`p < 0.5` set.
       (A series that turns, as the half-way bed permeabilities at 24-48 voxels per d_p
       do, is fitted as a step, p far above 2.1, not as a low order.)
    3. :math:`\sigma = \sqrt{\sum n w_i (\phi_i - \phi_{fit}(h_i))^2 / (n - m)}`
       (:math:`m` fitted parameters; :math:`w_i = 1/n` without weights),
       :math:`\Delta\phi = (\phi_{max} - \phi_{min}) / (n - 1)`,
       :math:`\delta = |\phi_1 - \phi_0|`.
    4. :math:`U = F_s \delta + \sigma + |\phi_1 - \phi_{fit}(h_1)|` when
       :math:`\sigma < \Delta\phi`, else
       :math:`U = 3 (\sigma / \Delta\phi) (\delta + \sigma + |\phi_1 - \phi_{fit}(h_1)|)`.

    ``weighted=False`` makes the plain fits only (the suite's procedure until
    2026-12-18; docs/2026-12-17-lbm.md, "The weighted fits").  The h + h^2 fit joined
    the p < 0.5 set later that day (docs/2026-12-17-lbm.md, "The last of Eca &
    Hoekstra's fits").

    >>> study = least_squares_uncertainty([0.1, 0.125, 0.15, 0.2], [1.005, 1.0078125, 1.01125, 1.02])
    >>> study.fit, round(study.order, 6), round(study.extrapolated, 9), round(study.uncertainty, 9)
    ('power', 2.0, 1.0, 0.00625)
    """
    hs, fs = _sorted_fine_first(h, f, minimum=4)
    n = hs.size
    weight_sets = [(False, np.full(n, 1.0 / n))]
    if weighted:
        weight_sets.append((True, (1.0 / hs) / np.sum(1.0 / hs)))
    # (sigma, weighted, fit, order, phi0, fitted); min() keeps the first of equal sigmas,
    # the plain fit, so that exact data give what the plain procedure gives
    free = []
    for is_weighted, weights in weight_sets:
        power = _power_fit(hs, fs, weights)
        if power is not None:
            phi0, p, fitted = power
            free.append((_fit_sigma(fs, fitted, weights, 3), is_weighted, "power", p, phi0, fitted))
    kept = min(free, key=lambda candidate: candidate[0]) if free else None
    if kept is not None and 0.5 <= kept[3] < 2.1:
        safety = 1.25
    else:
        # listed so that min() keeps, of equal sigmas, p = 2 (the methods' order) before p = 1,
        # both before the three-parameter fit, and the plain fit before the weighted
        orders: list[tuple[float, ...]] = [(2.0,), (1.0,)]
        if kept is None or kept[3] < 0.5:
            orders.append((1.0, 2.0))
        fixed = []
        for terms in orders:
            for is_weighted, weights in weight_sets:
                coefficients, fitted = _fixed_order_fit(hs, fs, terms, weights)
                fixed.append((_fit_sigma(fs, fitted, weights, 1 + len(terms)), is_weighted,
                              "p=" + "+".join(f"{order:g}" for order in terms), terms[0],
                              float(coefficients[0]), fitted))
        kept = min(fixed, key=lambda candidate: candidate[0])
        safety = 3.0
    sigma, is_weighted, fit, order, phi0, fitted = kept
    data_range = float((fs.max() - fs.min()) / (n - 1))
    delta = abs(float(fs[0]) - float(phi0))
    misfit = abs(float(fs[0]) - float(fitted[0]))
    if sigma < data_range:
        uncertainty = safety * delta + sigma + misfit
    else:
        uncertainty = 3.0 * (sigma / data_range if data_range > 0 else math.inf) * (delta + sigma + misfit)
    return LeastSquaresStudy(fit=fit, order=float(order), extrapolated=float(phi0), finest=float(fs[0]),
                             fitted_finest=float(fitted[0]), sigma=float(sigma), data_range=data_range,
                             safety_factor=safety, uncertainty=float(uncertainty),
                             relative_uncertainty=float(uncertainty / abs(fs[0])) if fs[0] else math.inf,
                             weighted=bool(is_weighted))
