"""The LBM packed-bed record: its radial velocity profile (the seed's Fig. 8) adds up to the run's flow rate."""

import math

import numpy as np
import pytest

from validation.backends import get_backend
from validation.study.instances import LBM_QUICK_BED_RESOLUTION, QUICK_BED


def annulus_areas(distance, radius):
    # radial_bins' annuli: [k w, (k + 1) w) from the wall, the last one ending on the axis
    width = 2.0 * distance[0]
    edges = np.append(width * np.arange(distance.size), radius)
    outer, inner = radius - edges[:-1], radius - edges[1:]
    return math.pi * (outer**2 - inner**2)


def test_lbm_bed_velocity_profile_adds_up_to_the_superficial_velocity(lbm_available):
    record = get_backend("lbm").run(QUICK_BED, LBM_QUICK_BED_RESOLUTION)
    # the bed's period-2 mode (-1.9e-3 here time-stepped, omega 1.5: docs/2026-12-17-lbm.md, "A
    # period-2 mode") is removed by the Anderson mixing the beds use: measured 2.6e-8
    # (tests/test_lbm_anderson.py has both sides)
    assert record["lbm_steady_solver"] == "anderson"
    assert record["lbm_target"] == "cpu"  # MPBED_LBM_TARGET unset
    assert record["lbm_wall_kernel"] == "numba"
    assert abs(record["lbm_step_alternation"]) < 1e-6
    # the lattice the resolution studies read: whole voxels along the slice, near the resolution asked for
    voxels = record["lattice_voxels_per_diameter"]
    assert voxels == record["voxels_per_diameter"]
    assert record["bed_length_dp"] * voxels == pytest.approx(round(record["bed_length_dp"] * voxels), abs=1e-9)
    assert abs(voxels / LBM_QUICK_BED_RESOLUTION - 1.0) < 0.5 / (record["bed_length_dp"] * LBM_QUICK_BED_RESOLUTION)
    dp = record["particle_diameter"]
    radius = 0.5 * QUICK_BED.diameter_ratio * dp
    distance = np.asarray(record["profile_velocity_wall_distance_dp"]) * dp
    area = annulus_areas(distance, radius)
    assert area.sum() == pytest.approx(math.pi * radius**2, rel=1e-12)
    # every fluid voxel lies inside the tube wall, so the annuli hold the whole flow rate:
    # an identity up to round-off (the voxel porosity is over the staircase tube's area,
    # not pi R^2, so its counterpart is not one)
    flow = np.sum(np.asarray(record["profile_velocity_ratio"]) * area)
    assert flow == pytest.approx(math.pi * radius**2, rel=1e-9)
    assert np.asarray(record["profile_voxel_porosity"])[0] > 0.6
    # next to the wall the porosity is highest and so is the flow (the seed's Fig. 8)
    ratio = np.asarray(record["profile_velocity_ratio"])
    assert ratio[:2].max() > 1.5 and ratio[2:].min() < 1.0
    assert np.isfinite(record["profile_porosity"]).all()


def test_the_lbm_target_variable_is_checked(monkeypatch):
    from validation.adapters.lbm import TARGET_VARIABLE, _execution

    monkeypatch.setenv(TARGET_VARIABLE, "GPU ")
    assert _execution()["target"] == "gpu"
    monkeypatch.setenv(TARGET_VARIABLE, "tpu")
    with pytest.raises(ValueError, match="MPBED_LBM_TARGET must be one of cpu, gpu, got 'tpu'"):
        _execution()
