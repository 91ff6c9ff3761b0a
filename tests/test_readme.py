"""What a reader of the README and docs/ sees is what the committed results say, and every link resolves."""
import re
from pathlib import Path

import pytest

from hexlib.experiments import what_the_claims_depend_on as wcd
from hexlib.experiments.registry import REGISTRY
from hexlib.profiles import PROFILES
from hexlib.report import claims_blocks, stale_realisation
from hexlib.storage import load_json, module_fingerprint

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text()
DOCS = {p.name: p.read_text() for p in sorted((REPO / "docs").glob("*.md"))}
CLAIMS = load_json(REPO / "data" / "claims.json")
DECISIVE = REPO / "data" / "decisive" / "claims.json"
ABLATION = REPO / "data" / "ablation" / "results" / REGISTRY.cross_profile()[0].name / "summary.json"
#: What the claims files give each generated block (hexlib.report --fill-docs writes the same).
BLOCKS = claims_blocks(REPO)


def _block(text: str, name: str) -> str:
    found = re.search(rf"<!-- {name}:begin -->\n(.*?)\n?<!-- {name}:end -->", text, re.S)
    assert found, f"no {name} block"
    return found.group(1).strip("\n")


def test_the_readme_is_a_front_door():
    assert len(README) <= 25_000, len(README)


@pytest.mark.parametrize("name", ["README.md", *DOCS])
def test_every_relative_link_resolves(name):
    path = REPO / name if name == "README.md" else REPO / "docs" / name
    text = path.read_text()
    links = re.findall(r"\]\(([^)\s]+)\)", text) + re.findall(r'(?:src|href)="([^"]+)"', text)
    assert links or name != "README.md"
    for link in links:
        if re.match(r"[a-z]+://|mailto:|#", link):
            continue
        target = (path.parent / link.split("#")[0]).resolve()
        assert target.exists(), f"{name}: {link}"
        anchor = link.split("#")[1] if "#" in link else None
        if anchor and target.suffix == ".md":
            headings = {re.sub(r"[^\w\- ]", "", h.lower()).strip().replace(" ", "-")
                        for h in re.findall(r"^#+ (.+)$", target.read_text(), re.M)}
            assert anchor in headings, f"{name}: {link}"


def test_the_grid_is_the_committed_claims():
    assert CLAIMS["profiles"] == ["authors", "robot"] and CLAIMS["budget"] == "paper"
    assert _block(README, "grid") == BLOCKS[("README.md", "grid")]


def test_the_claims_in_full_are_the_committed_claims():
    assert _block(DOCS["reproduction.md"], "claims") == BLOCKS[("docs/reproduction.md", "claims")]
    assert _block(DOCS["reproduction.md"], "decisive") == BLOCKS[("docs/reproduction.md", "decisive")]


def test_every_number_the_readme_gives_for_a_claim_is_in_the_claims():
    """The sentence on each claim: its figures appear in that claim's committed measured texts."""
    measured = {c["number"]: " ".join(p.get("measured", "") + " " + str(p.get("statistic")) for p in c["profiles"].values())
                for c in CLAIMS["claims"]}
    if DECISIVE.exists():
        for c in load_json(DECISIVE)["claims"]:
            measured[c["number"]] += " " + " ".join(p.get("measured", "") for p in c["profiles"].values())
    bullets = re.findall(r"^- \*\*(\d)\b(.*?)(?=^- \*\*|\Z)", _block(README, "why"), re.S | re.M)
    assert [int(n) for n, _ in bullets] == [c["number"] for c in CLAIMS["claims"]]
    for n, text in bullets:  # the whole bullet, its continuation lines included
        for number in re.findall(r"(?<![\w.])\d+(?:\.\d+)?(?= ?(?:mm|%|°|of))", text):
            assert re.search(rf"(?<![\d.]){re.escape(number)}(?![\d])", measured[int(n)]), (n, number)


def test_the_ablation_table_and_findings_are_notebook_08s():
    summary = load_json(ABLATION)
    names = list(summary["variants"])
    rows = [line for line in _block(DOCS["reproduction.md"], "depends").splitlines()[2:]]
    assert _block(DOCS["reproduction.md"], "depends").splitlines()[0] == \
        "| claim | " + " | ".join(f"`{n}`" for n in names) + " |"
    for row in rows:
        cells = [c.strip() for c in row.strip().strip("|").split("|")]
        for name, cell in zip(names, cells[1:]):
            v = summary["variants"][name]["claims"][cells[0]]
            assert cell.startswith(wcd.MARKS[v["verdict"]]) and v["primary"] in cell, (cells[0], name)
    assert _block(DOCS["reproduction.md"], "findings") == summary["findings"]


def test_what_the_trial_lengths_do_is_notebook_08s():
    assert _block(README, "trials") == BLOCKS[("README.md", "trials")]


def test_what_the_body_does_is_notebook_08s():
    assert _block(README, "body") == BLOCKS[("README.md", "body")]


def test_the_recompute_comparison_is_the_committed_one():
    assert _block(DOCS["reproduction.md"], "compare") == BLOCKS[("docs/reproduction.md", "compare")]


def test_the_verdicts_the_recompute_moves_are_the_ones_named():
    path = REPO / "data" / "recompute" / "claims.json"
    if not path.exists():
        return
    if stale_realisation(REPO / "data"):  # a realisation of other code: nothing it moves may be claimed
        assert "<!-- moved -->" not in DOCS["reproduction.md"] and "between decided and undecided" not in README
        return
    other = {c["number"]: c["profiles"] for c in load_json(path)["claims"]}
    moved = [f"`{p}` claim {c['number']}" for c in CLAIMS["claims"] for p in PROFILES
             if (c["profiles"][p]["verdict"] == "undecided") != (other[c["number"]][p]["verdict"] == "undecided")]
    named = re.search(r"<!-- moved -->(.*?)<!-- /moved -->", DOCS["reproduction.md"], re.S).group(1)
    assert sorted(moved) == sorted(re.split(r"\s+and\s+|,\s*", named.strip())), (moved, named)
    words = ["no", "one", "two", "three", "four", "five", "six", "seven", "eight"]
    assert f"moves {words[len(moved)]} between decided and undecided" in README


def test_every_figure_and_video_the_readme_shows_is_committed():
    paths = re.findall(r"\]\(((?:data|build)/[^)\s]+)\)", README) + re.findall(r'src="((?:data|build)/[^"]+)"', README)
    assert paths
    for path in paths:
        assert (REPO / path).is_file(), path


@pytest.mark.parametrize("profile", ["authors", "robot"])
def test_each_profile_has_its_committed_results_computed_by_this_code(profile):
    for e in REGISTRY.per_profile():
        folder = REPO / "data" / "results" / profile / e.name
        assert list(folder.glob("*.npz")), folder
        if not e.claims:  # notebook 00: landscapes only, no summary
            continue
        summary = load_json(folder / "summary.json")
        assert (summary["profile"], summary["budget"]) == (profile, "paper"), e.name
        code = module_fingerprint(e.task_module)
        assert summary["provenance"]["code"] == code, f"{e.name}: computed by other code; recompute it"
        assert summary["trial_s"] == getattr(PROFILES[profile].trials, e.trial), e.name  # the profile's own length


def test_data_holds_results_not_raw_dumps():
    """Every committed result file is small: a task names the data it ran on by digest, and metadata is
    compressed UTF-8 (the largest, notebook 06's cross-validation, holds 5000 × 3 × 3 numbers)."""
    big = {str(p.relative_to(REPO)): p.stat().st_size for p in (REPO / "data").rglob("*.npz") if p.stat().st_size > 500_000}
    assert not big, big


#: "20 s under `authors`", "**1 s**, the paper's text, under `robot`", "**5 s** trials under `authors`".
_STATED_LENGTH = re.compile(r"\*{0,2}(\d+(?:\.\d+)?) s\*{0,2}(?: trials)?(?:, [^,`]*,)? under `(authors|robot)`")


@pytest.mark.parametrize("experiment", [e for e in REGISTRY if e.trial], ids=lambda e: e.name)
def test_a_trial_length_a_notebook_states_is_its_profiles(experiment):
    """Prose that says how long a profile's trials are says what the profile walks (issue 30, item 4)."""
    import json

    cells = json.loads((REPO / "notebooks" / f"{experiment.name}.ipynb").read_text())["cells"]
    text = " ".join(" ".join(c["source"]) for c in cells if c["cell_type"] == "markdown").split()
    text = " ".join(text)  # a phrase may break across lines
    for seconds, profile in _STATED_LENGTH.findall(text):
        assert float(seconds) == getattr(PROFILES[profile].trials, experiment.trial), (experiment.name, seconds, profile)
    # A sentence that speaks of "a 1 s trial" where the profiles walk different lengths names each of them (the old
    # "a 1 s trial" above a table that reads 20 s did not); the explorer's trial is its own (explorer.explore: 1 s).
    lengths = {getattr(p.trials, experiment.trial) for p in PROFILES.values()}
    for sentence in re.split(r"(?<=[.:;])\s", text):
        stated = re.findall(r"\b(?:a|one|One) (\d+(?:\.\d+)?) s trial\b(?! on flat ground and shows)", sentence)
        named = {float(v) for v in re.findall(r"\b(\d+(?:\.\d+)?) s\b", sentence)}
        assert not stated or lengths <= named, (experiment.name, sentence)
