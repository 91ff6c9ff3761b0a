import pytest

from hexlib.report import PAPER_CLAIMS, claims_markdown, collect_claims
from hexlib.storage import save_json


def test_every_claim_has_a_column_per_profile_and_missing_ones_are_marked(tmp_path):
    save_json(tmp_path / "authors" / "01_bo_walk" / "summary.json", {"budget": "paper", "claims": [
        {"number": 2, "paper": "p", "measured": "ripple first", "holds": False, "notebook": "01_bo_walk"},
        {"number": 3, "paper": "q", "measured": "0.1|dy|", "holds": True, "notebook": "02_parego_fronts"}]})
    save_json(tmp_path / "robot" / "01_bo_walk" / "summary.json", {"budget": "paper", "claims": [
        {"number": 2, "paper": "p", "measured": "wave first", "holds": True, "notebook": "01_bo_walk"}]})
    claims = collect_claims(tmp_path)
    assert [c["number"] for c in claims] == list(PAPER_CLAIMS) and claims[1]["paper"] == PAPER_CLAIMS[2][0]
    assert claims[1]["profiles"]["authors"]["measured"] == "ripple first" and claims[1]["profiles"]["authors"]["holds"] is False
    assert claims[1]["profiles"]["robot"]["holds"] is True
    assert claims[0]["profiles"]["authors"]["holds"] is None and "not measured" in claims[0]["profiles"]["robot"]["measured"]
    assert claims[2]["profiles"]["robot"]["holds"] is None  # the robot's run measured no claim 3
    table = claims_markdown(claims)
    assert "the authors' experiment" in table.splitlines()[0] and "the physical robot" in table.splitlines()[0]
    assert "| **does not hold**: ripple first | **holds**: wave first |" in table
    assert "**holds**: 0.1\\|dy\\|" in table


def test_a_corrupt_summary_is_reported_not_silently_unmeasured(tmp_path):
    (tmp_path / "authors" / "01_bo_walk").mkdir(parents=True)
    (tmp_path / "authors" / "01_bo_walk" / "summary.json").write_text('{"claims": [')
    with pytest.warns(UserWarning, match="01_bo_walk/summary.json is not valid JSON.*listed as not measured"):
        claims = collect_claims(tmp_path)
    assert claims[0]["profiles"]["authors"]["holds"] is None
