"""The store of generated packings: one packing per case for all its runs, to the bit, and only its own."""

from __future__ import annotations

import concurrent.futures
import json
import logging

import numpy as np
import pytest

import validation.beds.geometry as geometry
from validation.beds.store import PACKING_GENERATOR_MODULES, packing_identity, packings_stored_in
from validation.cache import modules_version, packing_directory
from validation.campaign import RunSpec, cached_run, run_campaign
from validation.cases import PackedBed

# a small jammed bed: D/d_p = 3.2 over 1.2 d_p packs in well under a second
CASE = PackedBed(diameter_ratio=3.2, length_in_particle_diameters=1.2)


@pytest.fixture
def generations(monkeypatch):
    """Counts the packings case_packing generates (instead of reading them)."""
    calls = []
    generate = geometry.random_packing

    def counted(*args, **kwargs):
        calls.append(kwargs.get("seed"))
        return generate(*args, **kwargs)

    monkeypatch.setattr(geometry, "random_packing", counted)
    return calls


def _same(a, b):
    return (np.array_equal(a.centres, b.centres) and np.array_equal(a.radii, b.radii)
            and a.tube_diameter == b.tube_diameter and a.length == b.length)


def test_a_stored_packing_is_the_generated_one_to_the_bit_and_is_not_generated_again(tmp_path, generations):
    generated, _ = geometry.case_packing(CASE)
    with packings_stored_in(tmp_path):
        first, _ = geometry.case_packing(CASE)
        second, note = geometry.case_packing(CASE)
    assert generations == [0, 0], "the first stored call generates, the second reads"
    assert _same(first, generated) and _same(second, generated)
    assert note == "generated bed, length 1.2 dp (seed 0)"
    assert len(list(tmp_path.glob("*.json"))) == 1


def test_another_seed_is_another_packing_and_nothing_is_stored_outside_the_store(tmp_path, generations):
    with packings_stored_in(tmp_path):
        a, _ = geometry.case_packing(CASE)
        b, _ = geometry.case_packing(PackedBed(diameter_ratio=3.2, length_in_particle_diameters=1.2, packing_seed=1))
    geometry.case_packing(CASE)
    assert generations == [0, 1, 0]
    assert not _same(a, b)
    assert len(list(tmp_path.glob("*.json"))) == 2


def test_a_file_of_another_identity_under_the_key_is_not_read(tmp_path, generations):
    with packings_stored_in(tmp_path):
        reference, _ = geometry.case_packing(CASE)
    (path,) = tmp_path.glob("*.json")
    stored = json.loads(path.read_text())
    stored["identity"]["arguments"]["seed"] = 7
    stored["result"]["x"] = [0.0] * len(stored["result"]["x"])
    path.write_text(json.dumps(stored))
    with packings_stored_in(tmp_path):
        again, _ = geometry.case_packing(CASE)
    assert generations == [0, 0] and _same(again, reference)


def test_a_truncated_file_is_generated_again(tmp_path, generations):
    with packings_stored_in(tmp_path):
        reference, _ = geometry.case_packing(CASE)
    (path,) = tmp_path.glob("*.json")
    path.write_text(path.read_text()[:100])
    with packings_stored_in(tmp_path):
        again, _ = geometry.case_packing(CASE)
    assert generations == [0, 0] and _same(again, reference)


def test_an_unwritable_store_costs_the_write_only(tmp_path, generations, caplog):
    blocked = tmp_path / "a-file"
    blocked.write_text("not a directory")
    with caplog.at_level(logging.WARNING, logger="validation.beds.store"), packings_stored_in(blocked):
        packing, _ = geometry.case_packing(CASE)
    assert _same(packing, geometry.case_packing(CASE)[0])
    assert "cannot store the packing" in caplog.text


def test_the_identity_carries_the_generators_code_version():
    identity = packing_identity("random_packing", {"seed": 3})
    assert identity["code_version"] == modules_version(PACKING_GENERATOR_MODULES)
    assert modules_version(PACKING_GENERATOR_MODULES) != modules_version(["validation.beds.porosity"])


class PackingBackend:
    """Packs the case and answers its sphere count: what a bed backend does before it discretises."""

    name = "packer"
    cases = frozenset({PackedBed})

    def default_resolution(self, case):
        return 1.0

    def run(self, case, resolution):
        packing, _ = geometry.case_packing(case)
        return {"n_spheres": len(packing.radii), "iterations": 1}


def test_a_campaign_packs_each_case_once_for_all_resolutions(tmp_path, generations):
    specs = [RunSpec(CASE, "packer", res) for res in (1.0, 2.0, 3.0)]
    with concurrent.futures.ThreadPoolExecutor(max_workers=1) as pool:
        table = run_campaign(specs, executor=pool, cache_dir=tmp_path, progress=False,
                             backends={"packer": PackingBackend()}, version="test-1")
    assert (table["status"] == "ok").all() and len(set(table["n_spheres"])) == 1
    assert generations == [0], "the three resolutions of one case pack it once"
    assert len(list(packing_directory(tmp_path).glob("*.json"))) == 1


def test_cached_run_stores_packings_only_when_it_uses_the_cache(tmp_path, generations):
    backend = PackingBackend()
    cached_run(backend, CASE, 1.0, cache_dir=tmp_path, version="test-1")
    cached_run(backend, CASE, 2.0, cache_dir=tmp_path, version="test-1")
    assert generations == [0]
    cached_run(backend, CASE, 3.0, cache_dir=tmp_path / "other", use_cache=False, version="test-1")
    assert generations == [0, 0] and not (tmp_path / "other").exists()
