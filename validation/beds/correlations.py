r"""Packed-bed permeability correlations, in SI units.

The permeability :math:`k` of a packed bed of spheres, defined by Darcy's law
:math:`\Delta P / L = \mu u / k` with :math:`u` the superficial velocity
(the drag on an isolated sphere is in :mod:`validation.drag`).
Every correlation that :mod:`fluids.packed_bed` has is used through fluids
(:func:`permeability_fluids`), never re-implemented.  The wall-corrected
correlations compared by the seed paper (Navvab Kashani et al., eqs 3-10)
that fluids lacks are written here, one function each.

All the wall-corrected correlations are, in the Darcy (creeping-flow) limit,
of the Carman-Kozeny-Ergun form

.. math::
    k = \frac{\varepsilon^3 d_p^2}{K (1-\varepsilon)^2},

with a dimensionless viscous coefficient :math:`K` (150 for Ergun) that
depends on the porosity :math:`\varepsilon` and on the tube-to-particle
diameter ratio :math:`N = D/d_p`.  :func:`viscous_coefficient` turns a
permeability back into :math:`K`, which is the number to compare across
correlations.

The seed writes eqs (5)-(9) in the template
:math:`k = \varepsilon^3 d_p^2 / (A_w M^2 (1-\varepsilon)^2)` and then gives
:math:`A_w` as "coefficient / M^2", so that the product :math:`A_w M^2` is the
coefficient alone; the functions below use that coefficient directly and say
for each correlation whether it contains the Mehta-Hawley wall factor
:math:`M`.

Validity ranges are stated per function, as published; they are not enforced
(the micro-packed beds of the seed lie at Reynolds numbers far below most of
the fitted ranges, which is the point of comparing).  Input outside the
physical domain (porosity outside (0, 1), non-positive diameters, a tube not
wider than a particle) raises :class:`ValueError`.

Which forms are verified: the Mehta-Hawley, Reichelt, Eisfeld-Schnitzlein and
Foumeny forms are standard and given here as recalled from the originals and
the review of Eisfeld & Schnitzlein (2001); the Raichura, Cheng and
Di Felice-Gibilaro coefficients follow the seed's eqs (8), (8) and (10), which
could not be checked against the originals here (noted in each docstring).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import fluids.packed_bed

__all__ = [
    "wall_factor_mehta_hawley",
    "permeability_from_viscous_coefficient",
    "viscous_coefficient",
    "permeability_ergun",
    "permeability_mehta_hawley",
    "permeability_reichelt",
    "permeability_eisfeld_schnitzlein",
    "permeability_foumeny",
    "permeability_raichura",
    "permeability_cheng",
    "permeability_di_felice_gibilaro",
    "pressure_gradient_mehta_hawley",
    "pressure_gradient_reichelt",
    "pressure_gradient_eisfeld_schnitzlein",
    "pressure_gradient_foumeny",
    "permeability_fluids",
    "FLUIDS_DARCY_METHODS",
    "WALL_CORRELATIONS",
    "all_permeabilities",
    "bed_correlations",
    "correlation_column",
]


# ---------------------------------------------------------------- input checks


def _require_positive(name: str, value: float) -> float:
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return value


def _require_porosity(porosity: float) -> float:
    porosity = float(porosity)
    if not (math.isfinite(porosity) and 0.0 < porosity < 1.0):
        raise ValueError(f"porosity must lie in the open interval (0, 1), got {porosity!r}")
    return porosity


def _require_diameter_ratio(d_ratio: float) -> float:
    d_ratio = float(d_ratio)
    if not (math.isfinite(d_ratio) and d_ratio > 1.0):
        raise ValueError(
            f"d_ratio = D/dp (tube over particle diameter) must be finite and > 1, got {d_ratio!r}"
        )
    return d_ratio


def _bed(porosity: float, particle_diameter: float, tube_diameter: float):
    """Checked (porosity, particle diameter, D/dp)."""
    porosity = _require_porosity(porosity)
    particle_diameter = _require_positive("particle_diameter", particle_diameter)
    tube_diameter = _require_positive("tube_diameter", tube_diameter)
    d_ratio = _require_diameter_ratio(tube_diameter / particle_diameter)
    return porosity, particle_diameter, d_ratio


# ------------------------------------------------------ Darcy-form helpers


def wall_factor_mehta_hawley(porosity: float, d_ratio: float) -> float:
    r"""Wall factor :math:`M` of Mehta & Hawley (1969).

    .. math::
        M = 1 + \frac{2}{3 (1-\varepsilon)} \frac{d_p}{D}

    It is the ratio of the hydraulic radius of the unbounded bed to that of a
    bed whose wetted surface includes the tube wall.  Source: D. Mehta,
    M. C. Hawley (1969), Ind. Eng. Chem. Process Des. Dev. 8(2), 280-282;
    seed eq (4).  The same quantity is Reichelt's :math:`A_w`.

    Parameters: ``porosity`` in (0, 1); ``d_ratio`` :math:`= D/d_p > 1`.

    >>> round(wall_factor_mehta_hawley(0.4, 10.0), 6)
    1.111111
    """
    porosity = _require_porosity(porosity)
    d_ratio = _require_diameter_ratio(d_ratio)
    return 1.0 + 2.0 / (3.0 * (1.0 - porosity) * d_ratio)


def permeability_from_viscous_coefficient(
    porosity: float, particle_diameter: float, coefficient: float
) -> float:
    r"""Permeability of the Carman-Kozeny-Ergun form, [m^2].

    .. math::
        k = \frac{\varepsilon^3 d_p^2}{K (1-\varepsilon)^2}

    >>> round(permeability_from_viscous_coefficient(0.4, 1e-3, 150.0) * 1e9, 6)
    1.185185
    """
    porosity = _require_porosity(porosity)
    particle_diameter = _require_positive("particle_diameter", particle_diameter)
    coefficient = _require_positive("coefficient", coefficient)
    return porosity**3 * particle_diameter**2 / (coefficient * (1.0 - porosity) ** 2)


def viscous_coefficient(permeability: float, porosity: float, particle_diameter: float) -> float:
    r"""Viscous coefficient :math:`K` that a permeability corresponds to.

    .. math::
        K = \frac{\varepsilon^3 d_p^2}{k (1-\varepsilon)^2}

    The inverse of :func:`permeability_from_viscous_coefficient`; 150 for
    Ergun, 180 for Carman-Kozeny.

    >>> round(viscous_coefficient(permeability_ergun(0.4, 1e-3), 0.4, 1e-3), 3)
    150.0
    """
    permeability = _require_positive("permeability", permeability)
    porosity = _require_porosity(porosity)
    particle_diameter = _require_positive("particle_diameter", particle_diameter)
    return porosity**3 * particle_diameter**2 / (permeability * (1.0 - porosity) ** 2)


# ------------------------------------------------------------- through fluids

#: fluids.packed_bed methods that have a viscous (Darcy) term, i.e. a
#: pressure drop proportional to velocity as Re -> 0.  'Hicks' is left out:
#: its friction factor is 6.8 (1-eps)^1.2 Re^-0.2 / eps^3 (fitted for
#: 300 < Re < 60000), so its pressure drop goes as u^1.8 and it has no
#: permeability.
FLUIDS_DARCY_METHODS: tuple[str, ...] = tuple(
    name for name in fluids.packed_bed.packed_beds_correlations if name != "Hicks"
)

_FLUIDS_USES_TUBE = {
    name: uses_dt for name, (_, uses_dt) in fluids.packed_bed.packed_beds_correlations.items()
}


def permeability_fluids(
    method: str,
    porosity: float,
    particle_diameter: float,
    tube_diameter: float | None = None,
    density: float = 1000.0,
    viscosity: float = 1e-3,
    particle_reynolds: float = 1e-4,
) -> float:
    r"""Darcy-limit permeability of any :mod:`fluids.packed_bed` method, [m^2].

    The method's pressure drop :math:`\Delta P` over :math:`L = 1` m is
    evaluated by :func:`fluids.packed_bed.dP_packed_bed` at the superficial
    velocity :math:`u = Re_p \mu / (\rho d_p)` and

    .. math::
        k = \frac{\mu u L}{\Delta P}.

    Why :math:`Re_p = 10^{-4}` is the Darcy limit: in Ergun's equation the
    inertial term is :math:`1.75 Re_p / (150 (1-\varepsilon))` of the viscous
    one, :math:`2 \times 10^{-6}` at :math:`\varepsilon = 0.4`; for the
    methods whose correction grows as :math:`Re^{5/6}` or :math:`Re^{0.87}`
    (Harrison et al., Tallmadge, Kuo & Nydegger) it is below
    :math:`5 \times 10^{-5}`.  Two methods approach their Darcy limit slowly
    and keep a visible residue: Montillet, Akkari & Comiti
    (:math:`0.06 Re_p^{1/2}`, :math:`6 \times 10^{-4}`) and Idelchik
    (:math:`0.1 Re_l^{0.3}`, :math:`7 \times 10^{-3}`; its fitted range is
    :math:`Re_{Erg} > 10^{-3}` anyway).  The result does not depend on
    ``density`` and ``viscosity`` apart from that residue, since only
    :math:`Re_p` enters.

    Parameters
    ----------
    method : str
        A key of ``fluids.packed_bed.packed_beds_correlations`` other than
        'Hicks' (see :data:`FLUIDS_DARCY_METHODS`), e.g. 'Ergun',
        'Harrison, Brunner & Hecker'.
    porosity : float
        Bed porosity, (0, 1).
    particle_diameter : float
        Sphere diameter :math:`d_p`, [m].
    tube_diameter : float, optional
        Tube diameter :math:`D`, [m]; required by the three methods with a
        wall correction ('Harrison, Brunner & Hecker', 'Montillet, Akkari &
        Comiti', 'Guo, Sun, Zhang, Ding & Liu'), ignored by the others.
    density, viscosity : float
        Fluid density [kg/m^3] and dynamic viscosity [Pa s].
    particle_reynolds : float
        :math:`Re_p = \rho u d_p / \mu` at which the pressure drop is
        evaluated, in (0, 1e-2].

    >>> round(viscous_coefficient(permeability_fluids('Ergun', 0.4, 1e-3), 0.4, 1e-3), 3)
    150.0
    >>> k = permeability_fluids('Harrison, Brunner & Hecker', 0.4, 1e-3, 1e-2)
    >>> round(viscous_coefficient(k, 0.4, 1e-3), 1)
    141.6
    """
    if method not in _FLUIDS_USES_TUBE:
        raise ValueError(
            f"method must be one of {sorted(_FLUIDS_USES_TUBE)}, got {method!r}"
        )
    if method not in FLUIDS_DARCY_METHODS:
        raise ValueError(
            f"method {method!r} has no viscous (Darcy) term, so no permeability; "
            f"use one of {list(FLUIDS_DARCY_METHODS)}"
        )
    porosity = _require_porosity(porosity)
    particle_diameter = _require_positive("particle_diameter", particle_diameter)
    density = _require_positive("density", density)
    viscosity = _require_positive("viscosity", viscosity)
    particle_reynolds = _require_positive("particle_reynolds", particle_reynolds)
    if particle_reynolds > 1e-2:
        raise ValueError(
            f"particle_reynolds must be in (0, 1e-2] to be in the Darcy limit, got {particle_reynolds!r}"
        )
    uses_tube = _FLUIDS_USES_TUBE[method]
    if uses_tube:
        if tube_diameter is None:
            raise ValueError(f"method {method!r} needs tube_diameter")
        tube_diameter = _require_positive("tube_diameter", tube_diameter)
        _require_diameter_ratio(tube_diameter / particle_diameter)
    velocity = particle_reynolds * viscosity / (density * particle_diameter)
    length = 1.0
    pressure_drop = fluids.packed_bed.dP_packed_bed(
        dp=particle_diameter,
        voidage=porosity,
        vs=velocity,
        rho=density,
        mu=viscosity,
        L=length,
        Dt=tube_diameter if uses_tube else None,
        Method=method,
    )
    return viscosity * velocity * length / pressure_drop


def permeability_ergun(porosity: float, particle_diameter: float) -> float:
    r"""Ergun (1952) permeability, through :func:`fluids.packed_bed.Ergun`, [m^2].

    .. math::
        k = \frac{\varepsilon^3 d_p^2}{150 (1-\varepsilon)^2}

    Source: S. Ergun (1952), Chem. Eng. Prog. 48(2), 89-94; seed eq (2).
    Fitted to beds with :math:`1 < Re_p/(1-\varepsilon) < 2000`, no wall
    correction.  Obtained as the Darcy limit of fluids' Ergun pressure drop
    (:func:`permeability_fluids`), which leaves an inertial residue of
    :math:`2 \times 10^{-6}` relative.

    >>> round(permeability_ergun(0.4, 1e-3) * 1e9, 6)
    1.185183
    """
    return permeability_fluids("Ergun", porosity, particle_diameter)


# ---------------------------------------------- wall-corrected, not in fluids


def permeability_mehta_hawley(
    porosity: float, particle_diameter: float, tube_diameter: float
) -> float:
    r"""Mehta & Hawley (1969) wall-corrected Ergun permeability, [m^2].

    .. math::
        k = \frac{\varepsilon^3 d_p^2}{150 M^2 (1-\varepsilon)^2}, \qquad
        M = 1 + \frac{2 d_p}{3 D (1-\varepsilon)}

    The Darcy limit of their modified Ergun equation,
    :func:`pressure_gradient_mehta_hawley`.  Source: D. Mehta, M. C. Hawley
    (1969), Ind. Eng. Chem. Process Des. Dev. 8(2), 280-282; seed eqs (3)-(4).
    Their data (range recalled): :math:`7 < D/d_p < 91`,
    :math:`Re_p/(1-\varepsilon)` up to about 1000.

    >>> round(viscous_coefficient(permeability_mehta_hawley(0.4, 1e-3, 1e-2), 0.4, 1e-3), 1)
    185.2
    """
    porosity, particle_diameter, d_ratio = _bed(porosity, particle_diameter, tube_diameter)
    wall = wall_factor_mehta_hawley(porosity, d_ratio)
    return permeability_from_viscous_coefficient(porosity, particle_diameter, 150.0 * wall**2)


def pressure_gradient_mehta_hawley(
    superficial_velocity: float,
    porosity: float,
    particle_diameter: float,
    tube_diameter: float,
    viscosity: float,
    density: float,
) -> float:
    r"""Mehta & Hawley (1969) pressure gradient, [Pa/m].

    .. math::
        \frac{\Delta P}{L} = 150 M^2 \frac{(1-\varepsilon)^2}{\varepsilon^3}
        \frac{\mu u}{d_p^2} + 1.75 M \frac{1-\varepsilon}{\varepsilon^3}
        \frac{\rho u^2}{d_p}

    Ergun's equation with the hydraulic diameter corrected for the wall
    surface (factor :math:`M`, :func:`wall_factor_mehta_hawley`).  Source as
    :func:`permeability_mehta_hawley`.

    >>> round(pressure_gradient_mehta_hawley(1e-3, 0.4, 1e-3, 1e-2, 1e-3, 1e3), 1)
    1059.9
    """
    superficial_velocity = _require_positive("superficial_velocity", superficial_velocity)
    porosity, particle_diameter, d_ratio = _bed(porosity, particle_diameter, tube_diameter)
    viscosity = _require_positive("viscosity", viscosity)
    density = _require_positive("density", density)
    wall = wall_factor_mehta_hawley(porosity, d_ratio)
    viscous = 150.0 * wall**2 * (1.0 - porosity) ** 2 / porosity**3 * viscosity * superficial_velocity / particle_diameter**2
    inertial = 1.75 * wall * (1.0 - porosity) / porosity**3 * density * superficial_velocity**2 / particle_diameter
    return viscous + inertial


def _pressure_gradient_reichelt_form(
    superficial_velocity, porosity, particle_diameter, tube_diameter, viscosity, density,
    viscous_constant, k1, k2,
):
    r"""Reichelt's equation with the constants (K1, k1, k2) of one fit."""
    superficial_velocity = _require_positive("superficial_velocity", superficial_velocity)
    porosity, particle_diameter, d_ratio = _bed(porosity, particle_diameter, tube_diameter)
    viscosity = _require_positive("viscosity", viscosity)
    density = _require_positive("density", density)
    a_w = wall_factor_mehta_hawley(porosity, d_ratio)
    # B_w < 1 describes the looser packing near the wall (less form drag).
    b_w = (k1 / d_ratio**2 + k2) ** 2
    reynolds = density * superficial_velocity * particle_diameter / viscosity
    friction = (
        viscous_constant * a_w**2 / reynolds * (1.0 - porosity) ** 2 / porosity**3
        + a_w / b_w * (1.0 - porosity) / porosity**3
    )
    return friction * density * superficial_velocity**2 / particle_diameter


def pressure_gradient_reichelt(
    superficial_velocity: float,
    porosity: float,
    particle_diameter: float,
    tube_diameter: float,
    viscosity: float,
    density: float,
) -> float:
    r"""Reichelt (1972) pressure gradient for beds of spheres, [Pa/m].

    .. math::
        \psi = \frac{\Delta P}{L} \frac{d_p}{\rho u^2}
        = \frac{K_1 A_w^2}{Re_p} \frac{(1-\varepsilon)^2}{\varepsilon^3}
        + \frac{A_w}{B_w} \frac{1-\varepsilon}{\varepsilon^3}

    .. math::
        A_w = 1 + \frac{2}{3 (D/d_p)(1-\varepsilon)}, \qquad
        B_w = \left[k_1 \left(\frac{d_p}{D}\right)^2 + k_2\right]^2

    with, for spheres, :math:`K_1 = 150`, :math:`k_1 = 1.5`,
    :math:`k_2 = 0.88`, :math:`Re_p = \rho u d_p / \mu`.
    Source: W. Reichelt (1972), Chem. Ing. Tech. 44(18), 1068-1071, as
    restated by Eisfeld & Schnitzlein (2001).  Fitted for (range recalled)
    :math:`0.01 < Re_p < 550`, :math:`1.7 < D/d_p < 91`.

    >>> round(pressure_gradient_reichelt(1e-3, 0.4, 1e-3, 1e-2, 1e-3, 1e3), 1)
    1054.7
    """
    return _pressure_gradient_reichelt_form(
        superficial_velocity, porosity, particle_diameter, tube_diameter, viscosity, density,
        viscous_constant=150.0, k1=1.5, k2=0.88,
    )


def permeability_reichelt(porosity: float, particle_diameter: float, tube_diameter: float) -> float:
    r"""Reichelt (1972) permeability, the Darcy limit of :func:`pressure_gradient_reichelt`, [m^2].

    .. math::
        k = \frac{\varepsilon^3 d_p^2}{K_1 A_w^2 (1-\varepsilon)^2}, \qquad K_1 = 150

    Since :math:`A_w` equals Mehta & Hawley's :math:`M`, this coincides with
    :func:`permeability_mehta_hawley`; the two correlations differ only in
    their inertial term (:math:`A_w / B_w` against :math:`1.75 M`).  The seed's
    eq (5) leaves :math:`A_w` as a fitted parameter.
    Source and range as :func:`pressure_gradient_reichelt`.

    >>> round(viscous_coefficient(permeability_reichelt(0.4, 1e-3, 1e-2), 0.4, 1e-3), 1)
    185.2
    """
    porosity, particle_diameter, d_ratio = _bed(porosity, particle_diameter, tube_diameter)
    a_w = wall_factor_mehta_hawley(porosity, d_ratio)
    return permeability_from_viscous_coefficient(porosity, particle_diameter, 150.0 * a_w**2)


def pressure_gradient_eisfeld_schnitzlein(
    superficial_velocity: float,
    porosity: float,
    particle_diameter: float,
    tube_diameter: float,
    viscosity: float,
    density: float,
) -> float:
    r"""Eisfeld & Schnitzlein (2001) pressure gradient for beds of spheres, [Pa/m].

    Reichelt's equation (:func:`pressure_gradient_reichelt`) refitted to
    about 2300 data points; for spheres :math:`K_1 = 154`,
    :math:`k_1 = 1.15`, :math:`k_2 = 0.87`.
    Source: B. Eisfeld, K. Schnitzlein (2001), Chem. Eng. Sci. 56(14),
    4321-4329 (constants for spheres as recalled from their table of fitted
    constants).  Data for spheres (range recalled):
    :math:`0.01 < Re_p < 17635`, :math:`1.624 < D/d_p < 250`,
    :math:`0.330 < \varepsilon < 0.882`.

    >>> round(pressure_gradient_eisfeld_schnitzlein(1e-3, 0.4, 1e-3, 1e-2, 1e-3, 1e3), 1)
    1082.8
    """
    return _pressure_gradient_reichelt_form(
        superficial_velocity, porosity, particle_diameter, tube_diameter, viscosity, density,
        viscous_constant=154.0, k1=1.15, k2=0.87,
    )


def permeability_eisfeld_schnitzlein(
    porosity: float, particle_diameter: float, tube_diameter: float
) -> float:
    r"""Eisfeld & Schnitzlein (2001) permeability, [m^2].

    .. math::
        k = \frac{\varepsilon^3 d_p^2}{154 A_w^2 (1-\varepsilon)^2}

    Darcy limit of :func:`pressure_gradient_eisfeld_schnitzlein`
    (:math:`A_w` = :func:`wall_factor_mehta_hawley`).  The seed names the
    authors "Einfeld & Schnitzlein".

    >>> round(viscous_coefficient(permeability_eisfeld_schnitzlein(0.4, 1e-3, 1e-2), 0.4, 1e-3), 1)
    190.1
    """
    porosity, particle_diameter, d_ratio = _bed(porosity, particle_diameter, tube_diameter)
    a_w = wall_factor_mehta_hawley(porosity, d_ratio)
    return permeability_from_viscous_coefficient(porosity, particle_diameter, 154.0 * a_w**2)


def pressure_gradient_foumeny(
    superficial_velocity: float,
    porosity: float,
    particle_diameter: float,
    tube_diameter: float,
    viscosity: float,
    density: float,
) -> float:
    r"""Foumeny et al. (1993) pressure gradient, [Pa/m].

    .. math::
        \frac{\Delta P}{L} \frac{d_p}{\rho u^2} \frac{\varepsilon^3}{1-\varepsilon}
        = \frac{130}{Re_m} + \frac{D/d_p}{0.335\, D/d_p + 2.28},
        \qquad Re_m = \frac{\rho u d_p}{\mu (1-\varepsilon)}

    The wall enters only the inertial term; the viscous coefficient is 130
    at every :math:`D/d_p` (no :math:`M`).  Source: E. A. Foumeny,
    F. Benyahia, J. A. A. Castro, H. A. Moallemi, S. Roshani (1993),
    Int. J. Heat Mass Transfer 36(2), 536-540; seed eq (6) (which writes it as
    :math:`A_w = 130/M^2` in its template).  Fitted for (range recalled)
    :math:`5 < Re_m < 8500`, :math:`3 < D/d_p < 24`.

    >>> round(pressure_gradient_foumeny(1e-3, 0.4, 1e-3, 1e-2, 1e-3, 1e3), 1)
    747.9
    """
    superficial_velocity = _require_positive("superficial_velocity", superficial_velocity)
    porosity, particle_diameter, d_ratio = _bed(porosity, particle_diameter, tube_diameter)
    viscosity = _require_positive("viscosity", viscosity)
    density = _require_positive("density", density)
    reynolds_modified = density * superficial_velocity * particle_diameter / (viscosity * (1.0 - porosity))
    friction_modified = 130.0 / reynolds_modified + d_ratio / (0.335 * d_ratio + 2.28)
    return friction_modified * (1.0 - porosity) / porosity**3 * density * superficial_velocity**2 / particle_diameter


def permeability_foumeny(porosity: float, particle_diameter: float, tube_diameter: float) -> float:
    r"""Foumeny et al. (1993) permeability, Darcy limit of :func:`pressure_gradient_foumeny`, [m^2].

    .. math::
        k = \frac{\varepsilon^3 d_p^2}{130 (1-\varepsilon)^2}

    Independent of the tube diameter (checked here only to be > d_p); the
    seed pairs it with the mean-porosity correlation of its eq (7),
    :func:`validation.beds.porosity.mean_porosity_foumeny`.

    >>> round(viscous_coefficient(permeability_foumeny(0.4, 1e-3, 1e-2), 0.4, 1e-3), 1)
    130.0
    """
    porosity, particle_diameter, _ = _bed(porosity, particle_diameter, tube_diameter)
    return permeability_from_viscous_coefficient(porosity, particle_diameter, 130.0)


def permeability_raichura(porosity: float, particle_diameter: float, tube_diameter: float) -> float:
    r"""Raichura (1999) permeability, [m^2].

    .. math::
        k = \frac{\varepsilon^3 d_p^2}{K (1-\varepsilon)^2}, \qquad
        K = 103 \left(\frac{\varepsilon}{1-\varepsilon}\right)^2
        \left[6 (1-\varepsilon) + 80 \frac{d_p}{D}\right]

    Source: R. C. Raichura (1999), Exp. Heat Transfer 12(4), 309-327, in the
    form of the seed's first eq (8) (:math:`A_w M^2 = K`); not checked
    against the original here.  Fitted at :math:`30 < Re_p < 1700`,
    far above the Darcy regime, so its viscous coefficient is an
    extrapolation (531 at :math:`\varepsilon = 0.4`, :math:`D/d_p = 10`,
    3.5 times Ergun's).

    >>> round(viscous_coefficient(permeability_raichura(0.4, 1e-3, 1e-2), 0.4, 1e-3), 1)
    531.0
    """
    porosity, particle_diameter, d_ratio = _bed(porosity, particle_diameter, tube_diameter)
    coefficient = 103.0 * (porosity / (1.0 - porosity)) ** 2 * (6.0 * (1.0 - porosity) + 80.0 / d_ratio)
    return permeability_from_viscous_coefficient(porosity, particle_diameter, coefficient)


def permeability_cheng(porosity: float, particle_diameter: float, tube_diameter: float) -> float:
    r"""Cheng (2011) permeability, [m^2].

    .. math::
        k = \frac{\varepsilon^3 d_p^2}{\alpha (1-\varepsilon)^2}, \qquad
        \alpha = 185 + 17 \frac{\varepsilon}{1-\varepsilon}
        \left(\frac{D}{D - d_p}\right)^2

    :math:`\alpha` is the viscous coefficient of Cheng's Ergun-type equation,
    derived from a capillary model with the wall surface included.
    Source: N.-S. Cheng (2011), Powder Technol. 210(3), 261-266, in the form
    of the seed's second eq (8) (the seed writes :math:`A_w = \alpha / M^2`,
    so :math:`A_w M^2 = \alpha` and :math:`M` drops out); whether the
    original also multiplies :math:`\alpha` by :math:`M^2` could not be
    checked here (it would give :math:`K = 245.7` instead of 199.0 at
    :math:`\varepsilon = 0.4`, :math:`D/d_p = 10`).

    >>> round(viscous_coefficient(permeability_cheng(0.4, 1e-3, 1e-2), 0.4, 1e-3), 1)
    199.0
    """
    porosity, particle_diameter, d_ratio = _bed(porosity, particle_diameter, tube_diameter)
    coefficient = 185.0 + 17.0 * porosity / (1.0 - porosity) * (d_ratio / (d_ratio - 1.0)) ** 2
    return permeability_from_viscous_coefficient(porosity, particle_diameter, coefficient)


def permeability_di_felice_gibilaro(
    porosity: float, particle_diameter: float, tube_diameter: float
) -> float:
    r"""Di Felice & Gibilaro (2004) two-zone permeability, [m^2].

    .. math::
        k = \frac{\varepsilon^3 d_p^2}{150 (1-\varepsilon)^2}
        \left[2.06 - 1.06 \left(\frac{D/d_p - 1}{D/d_p}\right)^2\right]

    The bed is split into a core of diameter :math:`D - d_p` with Ergun's
    permeability and a wall annulus of width :math:`d_p/2` whose permeability
    is 2.06 times larger; the zones carry flow in parallel, so :math:`k` is
    the area-weighted mean, which is the bracket above
    (:math:`x = ((D - d_p)/D)^2` is the core's area fraction:
    :math:`x + 2.06 (1 - x)`).  Source: R. Di Felice, L. G. Gibilaro (2004),
    Chem. Eng. Sci. 59(14), 3037-3040; seed eq (10) (its coefficients, not
    checked against the original here).  Unlike the other wall
    corrections it raises :math:`k` above Ergun's.

    >>> round(viscous_coefficient(permeability_di_felice_gibilaro(0.4, 1e-3, 1e-2), 0.4, 1e-3), 1)
    124.9
    """
    porosity, particle_diameter, d_ratio = _bed(porosity, particle_diameter, tube_diameter)
    core_area_fraction = ((d_ratio - 1.0) / d_ratio) ** 2
    enhancement = 2.06 - 1.06 * core_area_fraction
    return enhancement * permeability_from_viscous_coefficient(porosity, particle_diameter, 150.0)


#: The wall-corrected correlations compared by the seed paper,
#: name -> f(porosity, particle_diameter, tube_diameter) -> permeability [m^2].
WALL_CORRELATIONS: dict[str, Callable[[float, float, float], float]] = {
    "Mehta & Hawley": permeability_mehta_hawley,
    "Reichelt": permeability_reichelt,
    "Eisfeld & Schnitzlein": permeability_eisfeld_schnitzlein,
    "Foumeny": permeability_foumeny,
    "Raichura": permeability_raichura,
    "Cheng": permeability_cheng,
    "Di Felice & Gibilaro": permeability_di_felice_gibilaro,
}


def all_permeabilities(porosity: float, particle_diameter: float, tube_diameter: float) -> dict[str, float]:
    r"""Permeability [m^2] of every correlation here, by name.

    The wall-corrected correlations of :data:`WALL_CORRELATIONS` and the
    Darcy limit of every method in :data:`FLUIDS_DARCY_METHODS` (keys
    prefixed ``'fluids: '``), all for the same bed.

    >>> ks = all_permeabilities(0.4, 1e-3, 1e-2)
    >>> len(ks), round(ks['Reichelt'] / ks['fluids: Ergun'], 4)
    (20, 0.81)
    """
    porosity, particle_diameter, _ = _bed(porosity, particle_diameter, tube_diameter)
    result = {name: f(porosity, particle_diameter, tube_diameter) for name, f in WALL_CORRELATIONS.items()}
    for method in FLUIDS_DARCY_METHODS:
        result[f"fluids: {method}"] = permeability_fluids(method, porosity, particle_diameter, tube_diameter)
    return result


def correlation_column(name: str) -> str:
    """The results-table column of a wall correlation's permeability [m^2].

    >>> correlation_column("Di Felice & Gibilaro"), correlation_column("Eisfeld & Schnitzlein")
    ('k_di_felice_gibilaro', 'k_eisfeld_schnitzlein')
    """
    return "k_" + "_".join(name.lower().replace("&", " ").replace("-", " ").split())


def bed_correlations(porosity: float, particle_diameter: float, tube_diameter: float) -> dict[str, float | None]:
    """Ergun's and every wall correlation's permeability [m^2], keyed by results-table column.

    ``ergun_permeability`` and :func:`correlation_column` of each name in
    :data:`WALL_CORRELATIONS`; a correlation outside its declared range gives None (no
    value, not a failed run).

    >>> values = bed_correlations(0.4, 1e-3, 1e-2)
    >>> round(values["k_reichelt"] / values["ergun_permeability"], 4)
    0.81
    """
    values: dict[str, float | None] = {"ergun_permeability": float(permeability_ergun(porosity, particle_diameter))}
    for name, function in WALL_CORRELATIONS.items():
        try:
            values[correlation_column(name)] = float(function(porosity, particle_diameter, tube_diameter))
        except ValueError:
            values[correlation_column(name)] = None
    return values
