"""``run --vtk DIR`` writes the run's fields where ParaView (meshio) reads them back."""

import json

import meshio
import pytest

from validation.adapters.fields import fields_to, save_fields, saved_fields
from validation.cli import main


class _Result:
    def __init__(self):
        self.paths = []

    def write_vtk(self, path):
        self.paths.append(path)
        open(path, "w").close()


def test_fields_are_written_only_inside_a_fields_block(tmp_path):
    result = _Result()
    assert save_fields(result, "outside") is None and result.paths == []
    with fields_to(tmp_path / "f") as files:
        path = save_fields(result, "inside")
        assert saved_fields() == [path]
    assert files == [tmp_path / "f" / "inside.vtu"] and path.exists()
    assert save_fields(result, "after") is None


@pytest.mark.parametrize(("case", "backend", "resolution", "points"),
                         [("pipe", "fem", "2", "velocity"), ("plane-poiseuille", "sph", "10", "velocity")])
def test_run_writes_its_fields_for_paraview(tmp_path, capsys, case, backend, resolution, points):
    assert main(["run", case, "--backend", backend, "--resolution", resolution, "--json",
                 "--vtk", str(tmp_path / "vtk"), "--cache", str(tmp_path / "cache")]) == 0
    record = json.loads(capsys.readouterr().out)
    (path,) = record["fields"]
    mesh = meshio.read(path)
    assert len(mesh.points) > 0 and points in mesh.point_data
