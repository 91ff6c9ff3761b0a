"""What a reader of the README sees is what the committed results say."""
import re
from pathlib import Path

import pytest

from hexlib.report import claims_markdown
from hexlib.storage import code_fingerprint, load_json

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text()


def _block(name: str) -> str:
    found = re.search(rf"<!-- {name}:begin -->\n(.*?)\n<!-- {name}:end -->", README, re.S)
    assert found, f"README has no {name} block"
    return found.group(1)


def test_the_claims_table_is_the_committed_claims():
    claims = load_json(REPO / "data" / "claims.json")
    assert claims["profiles"] == ["authors", "robot"]
    assert _block("claims") == claims_markdown(claims["claims"])


def test_every_figure_and_video_the_readme_shows_is_committed():
    paths = re.findall(r"\]\(((?:data|build)/[^)\s]+)\)", README)
    assert paths
    for path in paths:
        assert (REPO / path).is_file(), path


def test_the_ablation_table_says_what_notebook_08_measured():
    summary = load_json(REPO / "data" / "ablation" / "results" / "08_what_the_claims_depend_on" / "summary.json")
    variants = summary["variants"]
    rows = [line for line in _block("depends").splitlines() if line.startswith("| ") and not line.startswith("| claim")]
    header = [c.strip(" `") for c in _block("depends").splitlines()[0].strip("|").split("|")][1:]
    assert header == list(variants)
    assert [r.split("|")[1].strip() for r in rows] == list(summary["variants"][header[0]]["claims"])
    for row in rows:
        cells = [c.strip() for c in row.strip().strip("|").split("|")]
        claim = cells[0]
        for name, cell in zip(header, cells[1:]):
            verdict = variants[name]["claims"][claim]
            assert cell.startswith("**yes**" if verdict["holds"] else "no"), (claim, name)
            assert verdict["value"].replace("|", "\\|") in cell, (claim, name)


@pytest.mark.parametrize("profile", ["authors", "robot"])
def test_each_profile_has_its_committed_results_computed_by_this_code(profile):
    for nb in ("00_robot_and_cpg", "01_bo_walk", "02_parego_fronts", "03_free_gait", "04_incline_cbo",
               "05_curving_cbo", "06_primitive_model", "07_maze"):
        folder = REPO / "data" / "results" / profile / nb
        assert list(folder.glob("*.npz")), folder
        if nb == "00_robot_and_cpg":  # landscapes only: no summary
            continue
        summary = load_json(folder / "summary.json")
        assert (summary["profile"], summary["budget"]) == (profile, "paper"), nb
        assert summary["provenance"]["code"] == code_fingerprint(), f"{nb}: computed by other code; recompute it"


def test_the_recompute_table_says_what_the_two_realisations_found():
    """README's "how firm" table: each cell's verdicts and figures are the committed claims' and the recomputed ones'."""
    committed = {c["number"]: c["profiles"] for c in load_json(REPO / "data" / "claims.json")["claims"]}
    again = {c["number"]: c["profiles"] for c in load_json(REPO / "data" / "recompute" / "claims.json")["claims"]}
    word = {"holds": True, "no": False, "does not hold": False}
    rows = [r for r in _block("recompute").splitlines() if re.match(r"\| \d ", r)]
    assert [int(r.split("|")[1]) for r in rows] == sorted(committed)
    for row in rows:
        cells = [c.strip() for c in row.strip().strip("|").split("|")]
        n = int(cells[0])
        for profile, cell in zip(("authors", "robot"), cells[2:]):
            figures, verdicts = cell.replace("−", "-").rsplit(": ", 1)
            before, after = (w.strip(" *") for w in verdicts.split("→"))
            holds = committed[n][profile]["holds"], again[n][profile]["holds"]
            assert (word[before], word[after]) == holds, (n, profile)
            assert verdicts.startswith("**") == (holds[0] != holds[1]), (n, profile)  # bold: the verdict changed
            parts = figures.split("→")  # "old → new", or one text for both
            old_figs, new_figs = parts[0], parts[-1]
            for text, measured in ((old_figs, committed[n][profile]["measured"]),
                                   (new_figs, again[n][profile]["measured"])):
                for number in re.findall(r"[+-]?\d+(?:\.\d+)?", text):
                    assert re.search(rf"(?<![\d.]){re.escape(number)}(?![\d])", measured.replace("−", "-")), \
                        (n, profile, number)
