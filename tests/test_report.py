import json

import pytest

from hexlib.report import PAPER_CLAIMS, claims_markdown, collect_claims, compare, main, verdict_grid
from hexlib.storage import save_json


def _claim(number, verdict, stat, lo, hi, measured="m"):
    return {"number": number, "paper": "p", "notebook": "01_bo_walk", "verdict": verdict, "statistic": stat,
            "statistic_name": "ratio", "threshold": "≥ 1", "interval": [lo, hi], "level": 0.9,
            "interval_method": "percentile bootstrap", "n": 20, "unit": "", "measured": measured, "criteria": []}


def test_every_claim_has_a_cell_per_profile_and_missing_ones_are_marked(tmp_path):
    save_json(tmp_path / "authors" / "01_bo_walk" / "summary.json", {"budget": "paper", "trial_s": 20.0, "claims": [
        _claim(2, "fails", 0.8, 0.7, 0.9, "ripple first"), _claim(3, "holds", 1.2, 1.1, 1.3, "0.1|dy|")]})
    save_json(tmp_path / "robot" / "01_bo_walk" / "summary.json", {"budget": "paper", "trial_s": 1.0, "claims": [
        _claim(2, "undecided", 1.0, 0.9, 1.1, "wave first")]})
    claims = collect_claims(tmp_path)
    assert [c["number"] for c in claims] == list(PAPER_CLAIMS) and claims[1]["paper"] == PAPER_CLAIMS[2]
    cell = claims[1]["profiles"]["authors"]
    assert cell["measured"] == "ripple first" and cell["verdict"] == "fails" and cell["interval"] == [0.7, 0.9]
    assert cell["trial_s"] == 20.0 and cell["figure"] == "data/figures/authors/01_bo_walk_learning_curves.png"
    assert claims[1]["profiles"]["robot"]["verdict"] == "undecided"
    assert claims[0]["profiles"]["authors"]["verdict"] == "not measured"
    grid = verdict_grid(claims)
    assert grid.splitlines()[0] == "| # | the paper claims | `authors` | `robot` |"
    assert "| ❌ fails 0.80 [0.70, 0.90] | ❔ undecided 1.00 [0.90, 1.10] |" in grid
    assert "✅ holds 1.20 [1.10, 1.30]" in grid and "– not measured" in grid
    full = claims_markdown(claims)
    assert "**fails**. Decided by ratio: 0.80 [0.70, 0.90], rule ≥ 1 (n = 20, percentile bootstrap). ripple first" in full
    assert "0.1\\|dy\\|" in full


def test_a_budget_that_decides_some_notebooks_lists_the_others_as_not_rerun(tmp_path):
    # the decisive budget's folder still holds 06's summary from a run when claim 7 was undecided
    for notebook, number in (("01_bo_walk", 1), ("06_primitive_model", 7)):
        save_json(tmp_path / "authors" / notebook / "summary.json",
                  {"budget": "decisive", "claims": [{**_claim(number, "undecided", 1.0, 0.9, 1.1), "notebook": notebook}]})
    everything = {c["number"]: c["profiles"]["authors"] for c in collect_claims(tmp_path)}
    assert everything[1]["verdict"] == everything[7]["verdict"] == "undecided"
    some = {c["number"]: c["profiles"]["authors"] for c in collect_claims(tmp_path, decides={"authors": ["01_bo_walk"]})}
    assert some[1] == everything[1]
    assert some[7]["verdict"] == "not measured" and some[7]["measured"].startswith("not rerun at this budget")
    assert all(c["profiles"]["robot"]["verdict"] == "not measured"
               for c in collect_claims(tmp_path, decides={"authors": ["01_bo_walk"]}))


def test_a_summary_from_before_intervals_still_reads(tmp_path):
    save_json(tmp_path / "authors" / "01_bo_walk" / "summary.json", {"budget": "paper", "claims": [
        {"number": 1, "paper": "p", "measured": "old", "holds": False, "notebook": "01_bo_walk"}]})
    assert collect_claims(tmp_path)[0]["profiles"]["authors"]["verdict"] == "fails"


def test_a_corrupt_summary_is_reported_not_silently_unmeasured(tmp_path):
    (tmp_path / "authors" / "01_bo_walk").mkdir(parents=True)
    (tmp_path / "authors" / "01_bo_walk" / "summary.json").write_text('{"claims": [')
    with pytest.warns(UserWarning, match="01_bo_walk/summary.json is not valid JSON.*listed as not measured"):
        claims = collect_claims(tmp_path)
    assert claims[0]["profiles"]["authors"]["verdict"] == "not measured"


def _doc(*cells):
    return {"claims": [{"number": n, "paper": "p", "notebook": "nb", "profiles": {"authors": cell}}
                       for n, cell in enumerate(cells, 1)]}


def test_a_recompute_is_judged_by_its_decided_verdicts_and_intervals(tmp_path, capsys):
    this = _doc(_claim(1, "holds", 1.2, 1.1, 1.3), _claim(2, "undecided", 1.0, 0.9, 1.1), _claim(3, "fails", 0.5, 0.4, 0.6))
    agree = _doc(_claim(1, "holds", 1.25, 1.15, 1.35), _claim(2, "holds", 1.2, 1.05, 1.3), _claim(3, "fails", 0.7, 0.6, 0.8))
    text, status = compare(this, agree)
    assert status == 0 and "no decided verdict contradicts" in text
    row = next(line for line in text.splitlines() if line.startswith("1 "))
    assert row.rstrip().endswith("yes / yes")  # 1.2 in [1.15, 1.35] and 1.25 in [1.1, 1.3]
    assert next(line for line in text.splitlines() if line.startswith("3 ")).rstrip().endswith("no / no")
    clash = _doc(_claim(1, "fails", 0.9, 0.8, 0.95), _claim(2, "fails", 0.5, 0.4, 0.6), _claim(3, "fails", 0.5, 0.4, 0.6))
    text, status = compare(this, clash)
    assert status == 1 and text.count("CONTRADICTS") == 1  # undecided against fails is no contradiction
    save_json(tmp_path / "a.json", this)
    save_json(tmp_path / "b.json", clash)
    assert main([str(tmp_path / "a.json"), "--compare", str(tmp_path / "b.json")]) == 1
    assert "CONTRADICTS" in capsys.readouterr().out
    assert main([str(tmp_path / "a.json"), "--compare", str(tmp_path / "a.json")]) == 0
    with pytest.raises(SystemExit) as stop:
        main([str(tmp_path / "missing.json")])
    assert stop.value.code == 2


def test_a_claim_decided_by_another_test_in_the_recompute_is_judged_on_the_same_test():
    mine = _claim(3, "holds", 0.53, 0.52, 0.72)
    mine.update(statistic_name="crossover", criteria=[{"name": "crossover", "statistic": 0.53, "interval": [0.52, 0.72]},
                                                      {"name": "share", "statistic": 0.92, "interval": [0.78, 0.99]}])
    theirs = _claim(3, "holds", 0.84, 0.73, 0.97)
    theirs.update(statistic_name="share", criteria=[{"name": "crossover", "statistic": 0.64, "interval": [0.60, 0.70]},
                                                    {"name": "share", "statistic": 0.84, "interval": [0.73, 0.97]}])
    text, _ = compare(_doc(mine), _doc(theirs))
    # 0.53 (crossover) is outside their crossover's [0.60, 0.70]; their 0.84 (share) is inside my share's [0.78, 0.99]
    assert next(line for line in text.splitlines() if line.startswith("1 ")).rstrip().endswith("no / yes")
    theirs["criteria"] = []
    text, _ = compare(_doc(mine), _doc(theirs))
    assert next(line for line in text.splitlines() if line.startswith("1 ")).rstrip().endswith("– / yes")


def test_fill_docs_rewrites_each_generated_block_from_the_claims_and_refuses_a_missing_marker(tmp_path):
    from hexlib.report import NO_DECISIVE, NO_RECOMPUTE, fill_docs

    save_json(tmp_path / "data" / "results" / "authors" / "01_bo_walk" / "summary.json",
              {"budget": "paper", "trial_s": 20.0, "claims": [_claim(1, "fails", 0.8, 0.7, 0.9)]})
    from hexlib.report import write_claims

    write_claims(tmp_path / "data", "paper")
    (tmp_path / "docs").mkdir()
    blocks = lambda *names: "".join(f"<!-- {n}:begin -->\nstale\n<!-- {n}:end -->\n" for n in names)
    (tmp_path / "README.md").write_text("# r\n" + blocks("grid"))
    (tmp_path / "docs" / "reproduction.md").write_text(blocks("claims", "decisive", "compare"))
    assert sorted(fill_docs(tmp_path)) == ["README.md: grid", "docs/reproduction.md: claims",
                                          "docs/reproduction.md: compare", "docs/reproduction.md: decisive"]
    text = (tmp_path / "docs" / "reproduction.md").read_text()
    assert "stale" not in text and NO_DECISIVE in text and NO_RECOMPUTE in text
    assert "❌ fails 0.80 [0.70, 0.90]" in (tmp_path / "README.md").read_text()
    assert fill_docs(tmp_path) == []  # a second pass changes nothing
    (tmp_path / "README.md").write_text("# r, no grid\n")
    with pytest.raises(ValueError, match="README.md must hold one '<!-- grid:begin -->'"):
        fill_docs(tmp_path)


def test_a_recompute_of_other_trial_lengths_is_marked_on_its_row():
    mine, theirs = _claim(1, "fails", 0.8, 0.7, 0.9), _claim(1, "fails", 0.6, 0.5, 0.7)
    mine["trial_s"], theirs["trial_s"] = 20.0, 1.0
    text, _ = compare(_doc(mine), _doc(theirs))
    assert next(line for line in text.splitlines() if line.startswith("1 ")).endswith("TRIALS DIFFER (20.0 s / 1.0 s)")
    theirs["trial_s"] = 20.0
    assert "TRIALS DIFFER" not in compare(_doc(mine), _doc(theirs))[0]


def test_a_realisation_of_other_code_is_named_stale_not_compared(tmp_path):
    from hexlib.report import claims_blocks, write_claims

    def summary(root, code):
        save_json(root / "results" / "authors" / "01_bo_walk" / "summary.json",
                  {"budget": "paper", "trial_s": 20.0, "claims": [_claim(1, "fails", 0.8, 0.7, 0.9)],
                   "provenance": {"code": code, "git_commits": ["8c7b3f0862f6"]}})
        write_claims(root, "paper")

    summary(tmp_path / "data", "aaaa")
    summary(tmp_path / "data" / "recompute", "aaaa")
    block = claims_blocks(tmp_path)[("docs/reproduction.md", "compare")]
    assert block.startswith("```") and "no decided verdict contradicts" in block
    summary(tmp_path / "data" / "recompute", "bbbb")
    block = claims_blocks(tmp_path)[("docs/reproduction.md", "compare")]
    assert "other code (commit 8c7b3f0" in block and "differs in 1 of 1 experiments: authors/01_bo_walk" in block
    assert "```" not in block


def test_notebook_08_is_current_when_its_variants_are_todays_and_their_runs_this_codes(tmp_path):
    from hexlib.experiments import what_the_claims_depend_on as wcd
    from hexlib.experiments.registry import REGISTRY
    from hexlib.report import ablation_current
    from hexlib.storage import module_fingerprint

    root = tmp_path / "ablation" / "results"
    save_json(root / wcd.NAME / "summary.json", {"variants": {v: {} for v in wcd.VARIANTS}})
    for v in wcd.VARIANTS:
        for e in wcd.EXPERIMENTS:
            if e.claims:  # the experiments that write a summary
                save_json(root / v / e.name / "summary.json", {"provenance": {"code": module_fingerprint(e.task_module)}})
    assert ablation_current(tmp_path)
    save_json(root / "robot" / "04_incline_cbo" / "summary.json", {"provenance": {"code": "0654a95630d07a95"}})
    assert not ablation_current(tmp_path)  # one run of older code
    save_json(root / "robot" / "04_incline_cbo" / "summary.json",
              {"provenance": {"code": module_fingerprint(REGISTRY["04_incline_cbo"].task_module)}})
    save_json(root / wcd.NAME / "summary.json", {"variants": {"authors-own-trials": {}, **{v: {} for v in wcd.VARIANTS}}})
    assert not ablation_current(tmp_path)  # a variant this code no longer builds


def _variant(walk_s: float, verdict: str, primary: str) -> dict:
    """One variant of notebook 08's summary, with claim 1 alone."""
    return {"profile": {"trials": {"walk_s": walk_s}},
            "claims": {"1": {"verdict": verdict, "primary": primary, "statistic_name": "ratio",
                             "notebook": "01_bo_walk"}}}


def test_the_trial_length_table_pairs_the_variants_that_differ_in_them_alone():
    from hexlib.report import TRIAL_PART, trial_lengths_markdown

    summary = {"variants": {"authors-1s": _variant(1.0, "fails", "0.78 [0.63, 0.94]"),
                            "authors": _variant(20.0, "undecided", "0.95 [0.90, 1.02]")},
               "dependences": [{"part": "the 20 Hz hold", "claim": 1, "without": "robot", "with": "robot+hold",
                                "resolved": True},
                               {"part": TRIAL_PART, "claim": 1, "without": "authors-1s", "with": "authors",
                                "resolved": True}]}
    lines = trial_lengths_markdown(summary).splitlines()
    assert lines[0] == "| claim | statistic | `authors-1s` | `authors` | |" and len(lines) == 3
    assert lines[2] == ("| 1 | ratio | fails 0.78 [0.63, 0.94] (1 s trials) | undecided 0.95 [0.90, 1.02] (20 s trials) "
                        "| **intervals apart** |")
    summary["dependences"] = summary["dependences"][:1]
    assert "do not hold the pair of variants that differ in the authors' trial lengths" in \
        trial_lengths_markdown(summary)


def test_the_body_table_pairs_the_variants_that_differ_in_the_body_alone():
    from hexlib.report import BODY_PART, TRIAL_PART, body_markdown

    summary = {"variants": {"authors-1s": _variant(1.0, "fails", "0.1 [0.0, 0.2]"),
                            "authors-micro": _variant(20.0, "fails", "0.78 [0.63, 0.94]"),
                            "authors": _variant(20.0, "undecided", "0.95 [0.80, 1.02]")},
               "dependences": [{"part": TRIAL_PART, "claim": 1, "without": "authors-1s", "with": "authors-micro",
                                "resolved": True},
                               {"part": BODY_PART, "claim": 1, "without": "authors-micro", "with": "authors",
                                "resolved": False}]}
    lines = body_markdown(summary).splitlines()
    assert lines[0] == "| claim | statistic | `authors-micro` | `authors` | |" and len(lines) == 3
    assert lines[2] == ("| 1 | ratio | fails 0.78 [0.63, 0.94] (20 s trials) | undecided 0.95 [0.80, 1.02] (20 s trials) "
                        "| intervals overlap |")
