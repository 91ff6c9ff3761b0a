import numpy as np
import pytest

from hexlib import sim
from hexlib.experiments import what_the_claims_depend_on as ex
from hexlib.experiments.claims import Claim, Criterion
from hexlib.experiments.context import Provenance
from hexlib.gaits import NAMED_GAITS, check_params
from hexlib.profiles import AUTHORS, PAPER_TRIALS, ROBOT, PROFILES


def test_the_variants_run_from_hexlib_0_1_to_the_authors_experiment():
    names = list(ex.VARIANTS)
    assert names[0] == "robot-0.1" and names[-5] == "authors-1s" and names[-2:] == ["authors-micro", "authors"]
    assert ex.VARIANTS["robot"] is ROBOT and ex.VARIANTS["authors"] is AUTHORS
    for name, prof in ex.VARIANTS.items():
        assert prof.name == name and (name in PROFILES or name not in ("robot", "authors"))
    # each "robot+part" differs from the robot in that one part only
    for name, fields in (("robot+hold", {"cpg_dt_s", "hold"}), ("robot+joint-law", {"joint_law"}),
                         ("robot+encode", {"mapping"})):
        diff = {k for k, v in ex.VARIANTS[name].as_dict().items() if v != ROBOT.as_dict()[k] and k != "name"}
        assert diff == fields, name
    # ... and every part's pair of variants differs in that part alone
    fields = {"the slope fix": {"contact"}, "the 20 Hz hold": {"cpg_dt_s", "hold"}, "V-REP's joint law": {"joint_law"},
              "encode()": {"mapping"}, "R as multipliers": {"amplitude"},
              "the slope fix, under the authors' loop": {"contact"}, "the authors' trial lengths": {"trials"},
              "the scene robot's body": {"body"}}
    for part, (a, b) in ex.PARTS.items():
        da, db = ex.VARIANTS[a].as_dict(), ex.VARIANTS[b].as_dict()
        diff = {k for k in da if da[k] != db[k] and k != "name"}
        assert diff == fields[part] if part in fields else len(diff) > 1, (part, diff)
    # every variant but the authors' own (on either body) walks the paper's 1 s trials
    assert all(v.trials == PAPER_TRIALS for n, v in ex.VARIANTS.items() if n not in ("authors", "authors-micro"))
    assert ex.VARIANTS["authors-micro"].trials == AUTHORS.trials and ex.VARIANTS["authors-micro"].body == "micro"
    assert AUTHORS.trials.walk_s == 20.0 and AUTHORS.trials.curve_s == 5.0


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


def _claims(low: float) -> dict:
    """Claims whose one test has the interval [low, low + 0.2] against a threshold of 1."""
    return {n: Claim.of(n, f"measured {n}", [Criterion(f"stat {n}", low + 0.1, (low, low + 0.2), (1.0, np.inf), 5, "m")])
            for n in ex.CLAIMS}


def test_the_table_shows_every_claim_and_variant_with_its_interval():
    variants = {"a": ex.VariantResult("a", [], _claims(1.1), {n: f"v{n}" for n in ex.CLAIMS}),
                "b": ex.VariantResult("b", [], _claims(0.5), {n: f"v{n}" for n in ex.CLAIMS})}
    result = ex.AblationResult(variants, Provenance(ex.NAME, "ablation", "variants", 0, None, 1.0))
    table = ex.table_markdown(result)
    assert table.splitlines()[0] == "| claim | `a` | `b` |"
    assert "| 2 | **holds** — v2; 1.20 [1.10, 1.30] | fails — v2; 0.60 [0.50, 0.70] |" in table  # as claims files
    assert "Claim 5:" in ex.table_text(result)


def test_a_part_changes_a_claim_only_where_the_intervals_separate(monkeypatch):
    monkeypatch.setattr(ex, "PARTS", {"the hold": ("a", "b"), "the law": ("a", "c")})
    variants = {"a": ex.VariantResult("a", [], _claims(1.1), {}), "b": ex.VariantResult("b", [], _claims(0.5), {}),
                "c": ex.VariantResult("c", [], _claims(1.2), {})}  # [1.2, 1.4] overlaps a's [1.1, 1.3]
    result = ex.AblationResult(variants, Provenance(ex.NAME, "ablation", "variants", 0, None, 1.0))
    deps = {(d["part"], d["claim"]): d["resolved"] for d in ex.dependences(result)}
    assert deps[("the hold", 1)] and not deps[("the law", 1)]
    text = ex.findings_markdown(result)
    assert "the hold moves it from 1.20 [1.10, 1.30] (`a`) to 0.60 [0.50, 0.70] (`b`)" in text
    assert "Not resolved at this budget: the law." in text
