import pytest

from hexlib.report import PAPER_CLAIMS, claims_markdown, collect_claims, write_report
from hexlib.storage import save_json


def test_every_claim_is_listed_and_missing_ones_are_marked(tmp_path):
    save_json(tmp_path / "01_bo_walk" / "summary.json", {"budget": "paper", "claims": [
        {"number": 2, "paper": "p", "measured": "ripple first", "holds": False, "notebook": "01_bo_walk"},
        {"number": 3, "paper": "q", "measured": "0.1|dy|", "holds": True, "notebook": "02_parego_fronts"}]})
    claims = collect_claims(tmp_path)
    assert [c["number"] for c in claims] == list(PAPER_CLAIMS)
    assert claims[1]["measured"] == "ripple first" and claims[1]["holds"] is False
    assert claims[0]["holds"] is None and "not measured" in claims[0]["measured"]
    table = claims_markdown(claims)
    assert "| 2 | p | ripple first | no |" in table and "| 3 | q | 0.1\\|dy\\| | yes |" in table


def test_a_corrupt_summary_is_reported_not_silently_unmeasured(tmp_path):
    (tmp_path / "01_bo_walk").mkdir()
    (tmp_path / "01_bo_walk" / "summary.json").write_text('{"claims": [')
    with pytest.warns(UserWarning, match="01_bo_walk/summary.json is not valid JSON.*listed as not measured"):
        claims = collect_claims(tmp_path)
    assert claims[0]["holds"] is None


def test_the_index_shows_the_budget_the_profile_and_notebooks_not_run(tmp_path):
    notebooks = [{"name": "00_a", "path": None, "status": "not run in this invocation", "seconds": None, "error": None},
                 {"name": "01_b", "path": None, "status": "failed", "seconds": 3.2, "error": "RuntimeError: x"}]
    index = write_report(tmp_path, notebooks, collect_claims(tmp_path), budget="smoke", profile="calibrated")
    text = index.read_text()
    assert "budget <b>smoke</b>, profile <b>calibrated</b>" in text
    assert "<i>not run in this invocation</i>" in text and "<b>failed</b>: RuntimeError: x" in text
    assert "profile" not in write_report(tmp_path, notebooks, [], budget="paper").read_text()
