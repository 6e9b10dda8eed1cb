"""The LBM array record: the drag is the mean over the solid's places on the lattice, and says so."""

import numpy as np
import pytest

from validation.adapters.lbm import ARRAY_LATTICE_POSITIONS
from validation.backends import get_backend
from validation.cases import CylinderArray
from validation.references import reference_values


def test_lbm_cylinder_array_record_is_the_mean_over_lattice_positions(lbm_available):
    case = CylinderArray(solid_fraction=0.2)
    record = get_backend("lbm").run(case, 8)
    each = np.asarray(record["F_over_mu_U_positions"])
    assert record["lattice_positions"] == ARRAY_LATTICE_POSITIONS == each.size
    assert abs(record["lbm_step_alternation"]) < 1e-8  # no period-2 mode in an ordered array
    assert record["F_over_mu_U"] == pytest.approx(each.mean(), rel=1e-14)
    assert record["F_over_mu_U_standard_error"] == pytest.approx(each.std(ddof=1) / np.sqrt(each.size), rel=1e-12)
    # the lattice has a whole number of cells per side: round(8 L / d) = 16 for c = 0.2 (L / d = 1.98)
    assert record["lattice_voxels_per_diameter"] == pytest.approx(16 * (4 * 0.2 / np.pi) ** 0.5, rel=1e-12)
    assert record["permeability"] == pytest.approx(case.cell_length**2 / record["F_over_mu_U"], rel=1e-12)
    # Bouzidi walls approach every array table from below (docs/2026-12-17-lbm.md, "The array
    # tables"); at 8 voxels per diameter the mean is 3.2 % under Sangani & Acrivos' 51.53, and the
    # lower bound is about three times that
    assert 0.9 * reference_values(case)["F_over_mu_U"] < record["F_over_mu_U"] < reference_values(case)["F_over_mu_U"]
