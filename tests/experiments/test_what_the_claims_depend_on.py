import numpy as np
import pytest

from hexlib import sim
from hexlib.experiments import what_the_claims_depend_on as ex
from hexlib.experiments.common import Claim
from hexlib.gaits import NAMED_GAITS, check_params
from hexlib.profiles import AUTHORS, ROBOT, PROFILES


def test_the_variants_run_from_hexlib_0_1_to_the_authors_experiment():
    names = list(ex.VARIANTS)
    assert names[0] == "robot-0.1" and names[-3] == "authors"
    assert ex.VARIANTS["robot"] is ROBOT and ex.VARIANTS["authors"] is AUTHORS
    for name, prof in ex.VARIANTS.items():
        assert prof.name == name and (name in PROFILES or name not in ("robot", "authors"))
    # each "robot+part" differs from the robot in that one part only
    for name, fields in (("robot+hold", {"cpg_dt_s", "hold"}), ("robot+joint-law", {"joint_law"}),
                         ("robot+encode", {"mapping"})):
        diff = {k for k, v in ex.VARIANTS[name].as_dict().items() if v != ROBOT.as_dict()[k] and k != "name"}
        assert diff == fields, name


@pytest.mark.parametrize("gait", NAMED_GAITS)
def test_r_as_multipliers_alone_gives_the_robots_commands(gait):
    """Why the ablation does not switch it on alone: under the saturated mapping it changes nothing."""
    rng = np.random.default_rng(0)
    params = check_params(gait, np.column_stack([rng.uniform(1, 60, 8), rng.uniform(-np.pi, np.pi, 8),
                                                 rng.uniform(0, 1, (8, 2))]))
    multipliers = ROBOT.replace(name="robot+multipliers", amplitude="multiplier")
    a = sim.joint_commands(gait, params, 1000, 1e-3, ROBOT)
    b = sim.joint_commands(gait, params, 1000, 1e-3, multipliers)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
    # ... whereas with the authors' mapping it scales about the rest pose, not the middle of the stroke
    c = sim.joint_commands(gait, params, 1000, 1e-3, AUTHORS)
    d = sim.joint_commands(gait, params, 1000, 1e-3, ex.VARIANTS["authors-R-amplitudes"])
    assert not np.allclose(c, d)


def test_the_table_shows_every_claim_and_variant():
    claims = {n: Claim.of(n, f"measured {n}", n % 2 == 0) for n in ex.CLAIMS}
    variants = {name: ex.VariantResult(name, [], claims, {n: f"v{n}" for n in ex.CLAIMS}) for name in ("a", "b")}
    result = ex.AblationResult(variants, "ablation", 0, 1.0)
    table = ex.table_markdown(result)
    assert table.splitlines()[0] == "| claim | `a` | `b` |"
    assert "| 2 | **yes** — v2 | **yes** — v2 |" in table and "| 1 | no — v1 | no — v1 |" in table
    assert "Claim 5:" in ex.table_text(result)
