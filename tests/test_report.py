from hexlib.report import PAPER_CLAIMS, claims_markdown, collect_claims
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
