"""The README's worked example of a backend runs, and plugs into a campaign."""

import pathlib
import re

README = pathlib.Path(__file__).resolve().parents[1] / "README.md"


def test_readme_backend_example_runs_in_a_campaign(tmp_path):
    text = README.read_text()
    block = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    namespace = {}
    exec(compile(block, "README.md", "exec"), namespace)
    from concurrent.futures import ThreadPoolExecutor

    from validation.backends import BACKENDS
    from validation.campaign import RunSpec, run_campaign
    from validation.cases import PlanePoiseuille

    try:
        # defined by exec, the class does not pickle: run it in a thread, as the README says
        with ThreadPoolExecutor(1) as pool:
            table = run_campaign([RunSpec(PlanePoiseuille(), "exact", 1.0)], executor=pool,
                                 cache_dir=tmp_path, progress=False)
    finally:
        BACKENDS.pop("exact", None)
    row = table.iloc[0]
    assert row["status"] == "ok", row.get("error")
    # at t = 1 s = H^2 / nu the flow rate is within 1e-4 of the steady F H^3 / (12 nu)
    case = PlanePoiseuille()
    steady = case.body_force * case.channel_height ** 3 / (12 * case.kinematic_viscosity)
    assert abs(row["flow_rate"] / steady - 1) < 1e-4
