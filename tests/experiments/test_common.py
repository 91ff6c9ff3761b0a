import dataclasses

from hexlib.budget import BUDGETS
from hexlib.experiments.registry import REGISTRY
from hexlib.storage import load_npz

SMOKE = BUDGETS["smoke"]


def test_a_run_note_gives_short_times_and_the_budgets_own_folder():
    walk = REGISTRY["01_bo_walk"]
    note = walk.context(SMOKE, profile="authors").note(0.1312)
    assert note.startswith("0.13 s; results in build/smoke/results/authors/01_bo_walk/")
    assert walk.context("paper", profile="authors").note(142.3).startswith("142 s; results in data/results/authors/01_bo_walk/")


def test_summaries_come_from_the_tasks_and_loading_them_rewrites_nothing(tmp_path):
    import json

    from hexlib.experiments import parego_fronts
    from hexlib.storage import machine, module_fingerprint

    tiny = dataclasses.replace(SMOKE, parego_reps=1, parego_iters=5, n_initial=3)
    parego_fronts.run(parego_fronts.EXPERIMENT.context(tiny, seed=0, root=tmp_path))
    path = tmp_path / "results" / "authors" / parego_fronts.NAME / "summary.json"
    first, mtime = path.read_text(), path.stat().st_mtime_ns
    tasks = [load_npz(p)[0] for p in path.parent.glob("*_rep00.npz")]
    doc = json.loads(first)
    prov = doc["provenance"]
    assert prov["git_commits"] == sorted({m["provenance"]["git_commit"] for m in tasks})
    assert prov["compute_s"] == round(sum(m["wall_time_s"] for m in tasks), 1) and prov["budget"] == "smoke"
    assert prov["code"] == module_fingerprint("hexlib.experiments.mo_search") and prov["machine"] == machine()
    assert doc["trial_s"] == 1.0  # the paper's 1 s (the smoke budget caps any longer trial at 1 s)
    parego_fronts.run(parego_fronts.EXPERIMENT.context(tiny, seed=0, root=tmp_path))  # everything cached
    assert path.read_text() == first and path.stat().st_mtime_ns == mtime
