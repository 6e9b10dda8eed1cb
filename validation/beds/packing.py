"""Random packings of equal spheres in a cylindrical tube, periodic along its axis.

The seed paper (Navvab Kashani et al.) used beds reconstructed from X-ray tomography.
We do not have those, so this module makes statistically similar beds and measures
them the same way:

- :class:`Packing`: sphere centres and radii in a tube of diameter ``tube_diameter``
  whose axis is the z axis (x = y = 0), periodic along z with period ``length``
  (centres have 0 <= z < length).  SI units (m).
- :func:`random_packing`: a jammed random packing of equal spheres for
  3 <= D/dp <= 20, seeded and reproducible.
- :func:`radial_porosity_profile`: porosity against distance from the wall (the seed's
  Figure 8), from the exact volume of each sphere inside coaxial cylinders.
- :func:`packing_from_csv`: bring your own bed (columns ``x,y,z,r`` in m).

The packings come from the event-driven Lubachevsky-Stillinger algorithm (Lubachevsky &
Stillinger 1990, J. Stat. Phys. 60, 561) of the ``spheropack`` package: exact (no overlaps,
a true curved wall), periodic along the tube axis. How its beds compare with the porosity
correlations and radial profiles, and what it costs, is in ``docs/2026-12-17-packing.md``
(measured with ``benchmarks/packing.py``).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np
import pandas as pd
from scipy.spatial import cKDTree

from validation.beds.porosity import mean_porosity_foumeny
from validation.cases import PACKED_BED_DIAMETER_RATIO_RANGE

__all__ = [
    "Packing",
    "random_packing",
    "radial_porosity_profile",
    "packing_from_csv",
    "DEFAULT_OVERLAP_TOLERANCE",
]

#: Largest allowed overlap (and protrusion through the wall) as a fraction of the mean
#: sphere diameter.  1e-4 dp is the target of collective-rearrangement packers
#: (Bezrukov, Bargiel & Stoyan 2002, Part. Part. Syst. Charact. 19, 111); it changes the
#: porosity by less than 1e-6 (the lens volume of two spheres overlapping by h is
#: ~ pi a h^2 / 2).
DEFAULT_OVERLAP_TOLERANCE = 1e-4

# Gauss-Legendre points per piece of the slice-area integral (see
# _volume_inside_cylinders); with the end-smoothing substitution 24 points reach a
# relative error of ~1e-14 against an adaptive 2D quadrature (tests/test_packing.py);
# 16 points give ~1e-10, 8 points ~1e-6.
_QUADRATURE_POINTS = 24


@dataclass(frozen=True, eq=False)
class Packing:
    """Spheres in a tube of diameter ``tube_diameter`` (axis x = y = 0), periodic in z.

    Parameters
    ----------
    centres : (n, 3) array [m]; 0 <= z < length.
    radii : (n,) array [m], positive.
    tube_diameter : float [m], inner diameter D of the tube.
    length : float [m], period along the axis.

    The arrays are copied and made read-only.  Construction checks shapes and signs only;
    call :meth:`validate` to check overlaps and the wall.
    """

    centres: np.ndarray
    radii: np.ndarray
    tube_diameter: float
    length: float

    def __post_init__(self):
        centres = np.array(self.centres, dtype=float)
        radii = np.array(self.radii, dtype=float)
        if centres.ndim != 2 or centres.shape[1] != 3:
            raise ValueError(f"centres must have shape (n, 3), got {centres.shape}")
        if radii.shape != (centres.shape[0],):
            raise ValueError(f"radii must have shape ({centres.shape[0]},), got {radii.shape}")
        if centres.shape[0] == 0:
            raise ValueError("a packing needs at least one sphere")
        if not np.all(np.isfinite(centres)):
            raise ValueError("centres must be finite")
        if not (np.all(np.isfinite(radii)) and np.all(radii > 0)):
            bad = int(np.flatnonzero(~(np.isfinite(radii) & (radii > 0)))[0])
            raise ValueError(f"radii must be positive and finite; sphere {bad} has r = {radii[bad]}")
        for name in ("tube_diameter", "length"):
            value = float(getattr(self, name))
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be positive and finite, got {value}")
            object.__setattr__(self, name, value)
        centres.setflags(write=False)
        radii.setflags(write=False)
        object.__setattr__(self, "centres", centres)
        object.__setattr__(self, "radii", radii)

    @property
    def n_spheres(self) -> int:
        return int(self.radii.shape[0])

    @property
    def mean_particle_diameter(self) -> float:
        """Arithmetic mean sphere diameter [m]."""
        return float(2.0 * self.radii.mean())

    @property
    def d_ratio(self) -> float:
        """Tube-to-particle diameter ratio D/dp (dp: mean sphere diameter)."""
        return self.tube_diameter / self.mean_particle_diameter

    @property
    def tube_volume(self) -> float:
        """Volume of the periodic tube segment, pi D^2 L / 4 [m^3]."""
        return 0.25 * math.pi * self.tube_diameter**2 * self.length

    def radial_offsets(self) -> np.ndarray:
        """Distance of each centre from the tube axis, sqrt(x^2 + y^2) [m]."""
        return np.hypot(self.centres[:, 0], self.centres[:, 1])

    def axis_clearance(self) -> float:
        """Radius of the widest coaxial cylinder that no sphere enters, min(offset - r) [m].

        Negative where a sphere crosses the axis (by that much).  A sphere at radial offset
        rho enters the coaxial cylinder of radius a iff rho - r < a, whatever its z, because
        the bed is periodic along the axis; so a positive clearance is a straight open channel
        along the whole bed (at D/dp = 5.8 the generator leaves one: docs/2026-12-17-lbm.md,
        "An open axial channel at D/dp = 5.8").

        >>> p = Packing([[2.0, 0.0, 0.0], [0.0, -1.5, 1.0]], [0.5, 0.5], tube_diameter=5.0, length=2.0)
        >>> p.axis_clearance()
        1.0
        """
        return float(np.min(self.radial_offsets() - self.radii))

    def solid_volume_inside(self, cylinder_radii) -> np.ndarray:
        """Volume of the spheres inside coaxial cylinders of the given radii [m^3].

        Periodic images along z are counted: each sphere contributes its whole z extent
        once (what leaves the segment at z = length enters at z = 0).  Overlapping
        volume (within the tolerance of :meth:`validate`) is counted twice.
        """
        cylinder_radii = np.ascontiguousarray(cylinder_radii, dtype=float)
        if np.any(cylinder_radii < 0):
            raise ValueError("cylinder_radii must be >= 0")
        nodes, weights = np.polynomial.legendre.leggauss(_QUADRATURE_POINTS)
        return _volume_inside_cylinders(
            np.ascontiguousarray(self.radial_offsets()),
            np.ascontiguousarray(self.radii),
            cylinder_radii,
            nodes,
            weights,
        )

    def porosity(self) -> float:
        """Void fraction of the tube segment, 1 - V_solid / (pi D^2 L / 4).

        V_solid is the volume of the spheres inside the tube (a part that sticks
        through the wall is not counted), periodic images along z counted.  Exact up to
        the quadrature error (~1e-14 relative) for non-overlapping spheres.

        >>> p = Packing([[0.0, 0.0, 0.0]], [0.5], tube_diameter=2.0, length=1.0)
        >>> round(p.porosity(), 12)  # 1 - (pi/6) / (pi * 2**2 / 4) = 5/6
        0.833333333333
        """
        solid = self.solid_volume_inside(np.array([0.5 * self.tube_diameter]))[0]
        return float(1.0 - solid / self.tube_volume)

    def validate(self, overlap_tolerance: float = DEFAULT_OVERLAP_TOLERANCE) -> None:
        """Raise ValueError naming the first sphere that breaks the geometry.

        Checks, with ``tol = overlap_tolerance * mean diameter``:

        - 0 <= z < length (the centre lies in the periodic segment);
        - the sphere stays inside the tube: sqrt(x^2 + y^2) + r <= D/2 + tol;
        - no pair overlaps by more than tol: |c_i - c_j| >= r_i + r_j - tol, with the
          periodic images along z (minimum image; a sphere may also touch its own image
          when length < 2 r).
        """
        if not (math.isfinite(overlap_tolerance) and 0 <= overlap_tolerance < 0.5):
            raise ValueError(f"overlap_tolerance must be in [0, 0.5), got {overlap_tolerance}")
        tol = overlap_tolerance * self.mean_particle_diameter
        z = self.centres[:, 2]
        outside_segment = np.flatnonzero((z < 0) | (z >= self.length))
        if outside_segment.size:
            i = int(outside_segment[0])
            raise ValueError(
                f"sphere {i}: z = {z[i]:.6g} m lies outside the periodic segment [0, {self.length:.6g}) m"
            )
        protrusion = self.radial_offsets() + self.radii - 0.5 * self.tube_diameter
        through_wall = np.flatnonzero(protrusion > tol)
        if through_wall.size:
            i = int(through_wall[np.argmax(protrusion[through_wall])])
            raise ValueError(
                f"sphere {i} at (x, y) = ({self.centres[i, 0]:.6g}, {self.centres[i, 1]:.6g}) m, "
                f"r = {self.radii[i]:.6g} m sticks through the tube wall by {protrusion[i]:.3g} m "
                f"(= {protrusion[i] / self.mean_particle_diameter:.3g} dp; "
                f"tolerance {overlap_tolerance:g} dp)"
            )
        i, j, overlap = _worst_overlap(self.centres, self.radii, self.length)
        if overlap > tol and i == j:
            raise ValueError(
                f"sphere {i} (r = {self.radii[i]:.6g} m) overlaps its own periodic image: "
                f"length = {self.length:.6g} m < its diameter"
            )
        if overlap > tol:
            raise ValueError(
                f"spheres {i} and {j} overlap by {overlap:.3g} m "
                f"(= {overlap / self.mean_particle_diameter:.3g} dp; tolerance {overlap_tolerance:g} dp)"
            )

    def max_overlap(self) -> float:
        """Largest pair overlap r_i + r_j - |c_i - c_j| [m], periodic in z (negative: the
        smallest gap); -inf if no two surfaces are closer than 0.1 max(r)."""
        return _worst_overlap(self.centres, self.radii, self.length)[2]

    def to_csv(self, path) -> None:
        """Write ``# tube_diameter_m``, ``# length_m`` comment lines, then columns x,y,z,r [m]."""
        path = Path(path)
        with path.open("w", newline="") as f:
            f.write(f"# tube_diameter_m = {self.tube_diameter!r}\n")
            f.write(f"# length_m = {self.length!r}\n")
            f.write("# tube axis x = y = 0, periodic along z in [0, length)\n")
            table = pd.DataFrame(
                {"x": self.centres[:, 0], "y": self.centres[:, 1], "z": self.centres[:, 2], "r": self.radii}
            )
            # repr-precision floats so that the round trip is exact
            table.to_csv(f, index=False, float_format="%.17g")

    @classmethod
    def from_csv(cls, path, tube_diameter: float | None = None, length: float | None = None) -> Packing:
        """Read a file written by :meth:`to_csv` (or any CSV with columns x,y,z,r in m).

        ``tube_diameter`` and ``length`` come from the ``# tube_diameter_m = ...`` and
        ``# length_m = ...`` comment lines, or from the arguments; if both are present
        they must agree.  Does not validate (see :func:`packing_from_csv`).
        """
        path = Path(path)
        header = {}
        with path.open() as f:
            for line in f:
                if not line.startswith("#"):
                    break
                match = re.match(r"#\s*(\w+)\s*=\s*(\S+)", line)
                if match:
                    header[match.group(1)] = match.group(2)
        given = {"tube_diameter": tube_diameter, "length": length}
        values = {}
        for name, value in given.items():
            in_file = header.get(f"{name}_m")
            if in_file is not None:
                in_file = float(in_file)
                if value is not None and not math.isclose(float(value), in_file, rel_tol=1e-12):
                    raise ValueError(f"{name} = {value} disagrees with {name}_m = {in_file} in {path}")
                values[name] = in_file
            elif value is None:
                raise ValueError(f"{path} has no '# {name}_m = ...' line; pass {name}=... [m]")
            else:
                values[name] = float(value)
        table = pd.read_csv(path, comment="#", skipinitialspace=True)
        missing = {"x", "y", "z", "r"} - set(table.columns)
        if missing:
            raise ValueError(f"{path} lacks column(s) {sorted(missing)}; expected x,y,z,r in m")
        numbers = table[["x", "y", "z", "r"]].apply(pd.to_numeric, errors="coerce").to_numpy(dtype=float)
        bad_rows = np.flatnonzero(~np.all(np.isfinite(numbers), axis=1))
        if bad_rows.size:
            row = int(bad_rows[0])
            raise ValueError(f"sphere {row} (data row {row + 1}) in {path} is not a finite number")
        return cls(numbers[:, :3], numbers[:, 3], values["tube_diameter"], values["length"])


def packing_from_csv(
    path,
    tube_diameter: float | None = None,
    length: float | None = None,
    overlap_tolerance: float = DEFAULT_OVERLAP_TOLERANCE,
) -> Packing:
    """Load a bed (columns x,y,z,r in m, axis at x = y = 0, periodic in z) and validate it.

    The format, as :meth:`Packing.to_csv` writes it::

        # tube_diameter_m = 0.0002
        # length_m = 8.73e-05
        x,y,z,r
        1.2e-05,-3.4e-05,5.0e-06,1.923e-05
        ...

    (the comment lines may be replaced by the ``tube_diameter`` and ``length``
    arguments). Raises ValueError naming the sphere that overlaps another, sticks through
    the wall or lies outside 0 <= z < length; see :meth:`Packing.validate`. A
    :class:`validation.cases.PackedBed` reads its CSV with this function when it is made.
    """
    packing = Packing.from_csv(path, tube_diameter=tube_diameter, length=length)
    packing.validate(overlap_tolerance)
    return packing


#: Largest mean solid fraction :func:`random_packing` accepts as a target: the densest
#: jammed packing of equal spheres that LS gives in bulk (0.634-0.650 over growth rates
#: 0.3-0.001, by the documentation of ``spheropack.pack``).  A tube, with its looser wall
#: layer, jams below it; a target the tube cannot reach raises ValueError.
SOLID_FRACTION_MAX = 0.65

#: Reduced pressure above which a Lubachevsky-Stillinger run counts as jammed (see
#: :func:`random_packing`): at 1e12 the solid fraction is within about 1e-12 of jamming.
JAMMED_REDUCED_PRESSURE = 1e12


def random_packing(
    d_ratio: float,
    particle_diameter: float,
    length: float,
    seed: int,
    growth_rate: float = 0.02,
    solid_fraction: float | None = None,
) -> Packing:
    """Random packing of equal spheres in a tube periodic along its axis: jammed, or at a solid fraction.

    Parameters
    ----------
    d_ratio : tube-to-particle diameter ratio D/dp, 3 <= d_ratio <= 20 (the range of the
        micro-packed-bed study, where the correlations it is checked against apply).
    particle_diameter : dp [m], > 0.
    length : period along the axis [m], length > particle_diameter (a sphere must not
        meet its own periodic image).  The sphere count, about
        (1 - eps) * 1.5 (D/dp)^2 (L/dp), is capped at 20000 (~15 min, extrapolated as
        N log N from 2100 spheres in ~70 s).
    seed : integer >= 0; the same seed gives the same packing.
    growth_rate : dimensionless growth rate of the Lubachevsky-Stillinger run
        (spheropack's Gamma, 1e-3 <= growth_rate <= 1).  With the quasi-static jamming
        finish used here it changes little: core porosities 0.355-0.365 for 0.02, 0.3
        and 1 (measured, D/dp = 10.4, L = 10 dp, two seeds each).
    solid_fraction : None (default) for a jammed packing.  A number in
        (0, :data:`SOLID_FRACTION_MAX`] asks instead for the sphere count nearest that
        mean solid fraction, grown by LS to diameter dp and stopped there, unjammed: a
        hard-sphere configuration at a density below the tube's jamming one, for
        studies of how the packing's structure depends on its density.  A value above
        what the tube jams at raises ValueError.

    Method
    ------
    1. Pack ``n0`` points (n0 from the Foumeny porosity, seed eq 7) in the tube of
       diameter D/dp and length L/dp (units of dp) with LS until jammed; this gives
       the jamming solid fraction phi_J of that tube.
    2. n = floor(0.995 phi_J V_tube / V_sphere) new random points are packed again with
       LS until jammed, at sphere diameter d_J.  The 0.5 % margin covers the
       run-to-run scatter of phi_J (about +-0.3 % for ~1000 spheres, measured), so
       d_J >= 1 almost always; the spheres are then shrunk about their centres to
       diameter 1, which leaves gaps of (d_J - 1) dp, 0.03-0.5 % dp, up to 2 % dp below
       100 spheres (measured; the packing is just below jamming), and keeps them apart
       and off the wall.  If d_J < 1, n is lowered by 0.5 % and the run repeated, up
       to 5 times.
    3. Scale to ``particle_diameter`` and move the axis to x = y = 0.

    With ``solid_fraction``: ``n = round(solid_fraction * V_tube / V_sphere)`` points
    grown by LS to diameter dp (spheropack's radius target); steps 1-2 are skipped.

    The result has no overlaps (LS is event-driven and exact) and every sphere inside
    the wall.
    """
    import spheropack  # imported here: only this function needs it

    low, high = PACKED_BED_DIAMETER_RATIO_RANGE
    if not (math.isfinite(d_ratio) and low <= d_ratio <= high):
        raise ValueError(f"d_ratio must be in [{low:g}, {high:g}], got {d_ratio}")
    if not (math.isfinite(particle_diameter) and particle_diameter > 0):
        raise ValueError(f"particle_diameter must be positive [m], got {particle_diameter}")
    if not (math.isfinite(length) and length > particle_diameter):
        raise ValueError(f"length must exceed particle_diameter = {particle_diameter} m, got {length}")
    if not (isinstance(seed, (int, np.integer)) and seed >= 0):
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    if not (math.isfinite(growth_rate) and 1e-3 <= growth_rate <= 1.0):
        raise ValueError(f"growth_rate must be in [1e-3, 1], got {growth_rate}")
    if solid_fraction is not None and not (math.isfinite(solid_fraction) and 0.0 < solid_fraction <= SOLID_FRACTION_MAX):
        raise ValueError(f"solid_fraction must be None or in (0, {SOLID_FRACTION_MAX}], got {solid_fraction}")

    length_in_dp = length / particle_diameter
    container = spheropack.Cylinder(diameter=d_ratio, length=length_in_dp)
    sphere_volume = math.pi / 6.0
    # the first run only needs a sphere count near jamming: take it from seed eq 7
    n_first = max(1, int((1.0 - mean_porosity_foumeny(d_ratio)) * container.volume / sphere_volume))
    if n_first > 20000:
        raise ValueError(
            f"about {n_first} spheres: d_ratio**2 * length / particle_diameter is too large "
            "(at most 20000 spheres)"
        )
    seeds = np.random.SeedSequence(int(seed)).generate_state(7, dtype=np.uint64)
    # spheropack's default quasi-static jamming finish.  Its cheaper variant
    # (Jammed(relax_windows=2, step=0.5)) halves the time at growth_rate = 0.02 but ran
    # for more than 500 s without jamming at growth_rate = 0.3 (measured), so it is not used.
    # A run of equal spheres jams after 3000-4100 collisions per sphere (measured at
    # D/dp = 5.2 and 10.4, growth rates 0.02 and 1); ten times that bounds the run time
    # should a run fail to jam (spheropack then raises PackingError, strict=True).
    jamming = [spheropack.stop.Jammed(), spheropack.stop.Collisions(per_particle=4e4)]

    def pack_until_jammed(**run):
        try:
            return spheropack.pack(**run, radii=0.5, container=container, density="max", growth_rate=growth_rate,
                                   stop=jamming, strict=True)
        except spheropack.PackingError as error:
            # The reduced pressure of hard spheres diverges as the packing jams (as
            # 1 / (phi_J - phi)); a run stopped by the collision cap at a pressure above
            # JAMMED_REDUCED_PRESSURE is jammed in substance, though spheropack's Jammed
            # test, which watches the pressure settle, did not say so (met at D/dp = 5.2,
            # L = 3.05 d_p, seed 0: status 'collisions', reduced pressure 8.7e15).
            partial = error.packing
            if partial.status == "collisions" and partial.reduced_pressure > JAMMED_REDUCED_PRESSURE:
                return partial
            raise

    if solid_fraction is None:
        jammed = pack_until_jammed(n=n_first, seed=int(seeds[0]))
        n = int(math.floor(0.995 * jammed.density * container.volume / sphere_volume))
        for attempt in range(1, 7):
            run = pack_until_jammed(n=n, seed=int(seeds[attempt]))
            if float(np.min(run.radii)) >= 0.5:
                break
            n = int(n * 0.995)
        else:
            raise RuntimeError(
                f"no packing of D/dp = {d_ratio}, L/dp = {length_in_dp} reached diameter dp after 6 runs"
            )
    else:
        n = max(1, round(solid_fraction * container.volume / sphere_volume))
        try:
            # spheropack's default stop for a radius target, Pressure(1e6), ends the run
            # if the spheres jam first; strict=True makes that an error
            run = spheropack.pack(n=n, radii=0.5, container=container, growth_rate=growth_rate,
                                  seed=int(seeds[0]), strict=True)
        except spheropack.PackingError as error:
            raise ValueError(
                f"solid_fraction = {solid_fraction}: this tube (D/dp = {d_ratio}, L/dp = {length_in_dp:g}) "
                f"jammed at {error.packing.density:.4f} before reaching it"
            ) from error
    centres = np.array(run.positions, dtype=float)
    centres[:, 0] -= 0.5 * d_ratio
    centres[:, 1] -= 0.5 * d_ratio
    centres *= particle_diameter
    tube_length = length_in_dp * particle_diameter
    # spheropack keeps positions in [0, L); the rescaling can round one onto L itself
    centres[:, 2] = np.mod(centres[:, 2], tube_length)
    centres[centres[:, 2] >= tube_length, 2] = 0.0
    radii = np.full(n, 0.5 * particle_diameter)  # jammed runs: shrunk from d_J / 2 >= dp / 2
    return Packing(centres, radii, d_ratio * particle_diameter, tube_length)


def radial_porosity_profile(
    packing: Packing, n_bins: int | None = None, bin_width: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Porosity of coaxial annuli against distance from the wall (the seed's Figure 8).

    The annuli are bounded by distances from the wall w_k = k * bin_width (the last one
    ends on the axis, w = D/2, and may be narrower).  Give either ``n_bins`` (then
    bin_width = D / (2 n_bins)) or ``bin_width`` [m].  The porosity of annulus k is

        eps_k = 1 - [V(R - w_k) - V(R - w_{k+1})] / [pi ((R - w_k)^2 - (R - w_{k+1})^2) L],

    with V(rho) the volume of all spheres inside the cylinder of radius rho
    (:meth:`Packing.solid_volume_inside`: each sphere's slice areas, circle-circle lens
    areas, integrated along z by Gauss-Legendre quadrature split at the kinks; exact up
    to ~1e-14 relative, no sampling).  Its area-weighted mean is
    :meth:`Packing.porosity` exactly.

    Returns
    -------
    distance_from_wall : (m,) array [m], centres of the annuli.
    porosity : (m,) array, porosity of each annulus.
    """
    radius = 0.5 * packing.tube_diameter
    if (n_bins is None) == (bin_width is None):
        raise ValueError("give exactly one of n_bins and bin_width")
    if n_bins is not None:
        if not (isinstance(n_bins, (int, np.integer)) and n_bins >= 1):
            raise ValueError(f"n_bins must be an integer >= 1, got {n_bins!r}")
        wall_distance_edges = np.linspace(0.0, radius, int(n_bins) + 1)
    else:
        if not (math.isfinite(bin_width) and 0 < bin_width <= radius):
            raise ValueError(f"bin_width must be in (0, D/2 = {radius}] m, got {bin_width}")
        wall_distance_edges = np.arange(0.0, radius, bin_width)
        if radius - wall_distance_edges[-1] < 1e-9 * radius:  # do not leave a sliver bin
            wall_distance_edges = wall_distance_edges[:-1]
        wall_distance_edges = np.append(wall_distance_edges, radius)
    cylinder_radii = radius - wall_distance_edges
    solid = packing.solid_volume_inside(cylinder_radii)
    annulus_volume = math.pi * (cylinder_radii[:-1] ** 2 - cylinder_radii[1:] ** 2) * packing.length
    porosity = 1.0 - (solid[:-1] - solid[1:]) / annulus_volume
    distance_from_wall = 0.5 * (wall_distance_edges[:-1] + wall_distance_edges[1:])
    return distance_from_wall, porosity


def _worst_overlap(centres: np.ndarray, radii: np.ndarray, length: float) -> tuple[int, int, float]:
    """(i, j, overlap) of the pair with the largest r_i + r_j - distance, periodic in z.

    A k-d tree over the centres and their images at z -/+ length finds the candidate
    pairs (scipy's periodic ``boxsize`` needs every axis periodic, the tube is not).
    """
    n = radii.shape[0]
    shifts = np.array([0.0, -length, length])
    images = np.concatenate([centres + [0.0, 0.0, s] for s in shifts])
    owner = np.tile(np.arange(n), 3)
    tree = cKDTree(images)
    pairs = tree.query_pairs(2.1 * radii.max(), output_type="ndarray")
    if pairs.size == 0:
        return -1, -1, -np.inf
    i, j = owner[pairs[:, 0]], owner[pairs[:, 1]]
    # keep each pair once: at least one member an original, and not a sphere with itself
    # at zero shift (impossible here: the tree holds distinct points)
    keep = (pairs[:, 0] < n) | (pairs[:, 1] < n)
    i, j, pairs = i[keep], j[keep], pairs[keep]
    if i.size == 0:
        return -1, -1, -np.inf
    distance = np.linalg.norm(images[pairs[:, 0]] - images[pairs[:, 1]], axis=1)
    overlap = radii[i] + radii[j] - distance
    worst = int(np.argmax(overlap))
    a, b = sorted((int(i[worst]), int(j[worst])))
    return a, b, float(overlap[worst])


@numba.njit(cache=True)
def _lens_area(circle_radius, disk_radius, offset):
    """Area of the intersection of a circle of radius R at the origin and a disk of
    radius rho centred at distance s (Weisstein, "Circle-Circle Intersection",
    MathWorld):

        A = rho^2 acos((s^2 + rho^2 - R^2) / (2 s rho)) + R^2 acos((s^2 + R^2 - rho^2) / (2 s R))
            - sqrt((-s + rho + R)(s + rho - R)(s - rho + R)(s + rho + R)) / 2.
    """
    big_r, rho, s = circle_radius, disk_radius, offset
    if rho <= 0.0 or big_r <= 0.0 or s >= big_r + rho:
        return 0.0
    if s <= abs(big_r - rho):
        small = min(big_r, rho)
        return math.pi * small * small
    # the acos arguments are in [-1, 1] in exact arithmetic; clamp the rounding only
    c1 = min(1.0, max(-1.0, (s * s + rho * rho - big_r * big_r) / (2.0 * s * rho)))
    c2 = min(1.0, max(-1.0, (s * s + big_r * big_r - rho * rho) / (2.0 * s * big_r)))
    kite = (-s + rho + big_r) * (s + rho - big_r) * (s - rho + big_r) * (s + rho + big_r)
    return rho * rho * math.acos(c1) + big_r * big_r * math.acos(c2) - 0.5 * math.sqrt(max(0.0, kite))


@numba.njit(cache=True)
def _volume_inside_cylinders(offsets, radii, cylinder_radii, nodes, weights):
    """Sum over spheres of the volume inside each coaxial cylinder of radius R_k.

    For a sphere of radius a centred at distance s from the axis,

        V(R) = 2 * integral_0^a A_lens(R, sqrt(a^2 - z^2), s) dz,

    A_lens being the circle-disk intersection of the slice at height z.  The
    integrand has kinks where the slice radius equals |R - s| or R + s (the slice
    touches the circle from inside or outside); the integral is split there and each
    piece done by Gauss-Legendre quadrature.
    """
    volume = np.zeros(cylinder_radii.shape[0])
    breaks = np.empty(4)
    for i in range(offsets.shape[0]):
        s = offsets[i]
        a = radii[i]
        full = 4.0 / 3.0 * math.pi * a**3
        for k in range(cylinder_radii.shape[0]):
            big_r = cylinder_radii[k]
            if big_r >= s + a:
                volume[k] += full
                continue
            if big_r <= s - a:
                continue
            m = 0
            breaks[m] = 0.0
            m += 1
            for c in (abs(big_r - s), big_r + s):
                if c < a:
                    breaks[m] = math.sqrt(a * a - c * c)
                    m += 1
            breaks[m] = a
            m += 1
            breaks[:m].sort()
            total = 0.0
            for p in range(m - 1):
                z0 = breaks[p]
                z1 = breaks[p + 1]
                if z1 <= z0:
                    continue
                # z = z0 + (z1 - z0)(3u^2 - 2u^3), u in [0, 1]: dz/du = 6 u (1 - u) vanishes at
                # both ends, which smooths the (z - z_kink)^(3/2) tangency behaviour of
                # the lens area and the sqrt end of the slice radius at z = a, so that
                # Gauss-Legendre converges fast
                for q in range(nodes.shape[0]):
                    u = 0.5 * (nodes[q] + 1.0)
                    z = z0 + (z1 - z0) * u * u * (3.0 - 2.0 * u)
                    jacobian = (z1 - z0) * 6.0 * u * (1.0 - u)
                    slice_radius = math.sqrt(max(0.0, a * a - z * z))
                    total += 0.5 * weights[q] * jacobian * _lens_area(big_r, slice_radius, s)
            volume[k] += 2.0 * total
    return volume
