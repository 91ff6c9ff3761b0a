"""Kill a real experiment run part-way (SIGKILL), rerun it, and get the uninterrupted result bit for bit."""
import dataclasses
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np

from hexlib.budget import BUDGETS
from hexlib.experiments import bo_walk
from hexlib.storage import load_npz

TINY = dataclasses.replace(BUDGETS["smoke"], walk_reps=1, walk_iters=14, n_initial=4)
SCRIPT = textwrap.dedent("""
    import dataclasses, sys
    from hexlib.budget import BUDGETS
    from hexlib.experiments import bo_walk
    b = dataclasses.replace(BUDGETS["smoke"], walk_reps=1, walk_iters=14, n_initial=4)
    bo_walk.run(bo_walk.EXPERIMENT.context(b, seed=3, n_jobs=1, root=sys.argv[1]))
""")


def test_kill_and_rerun_gives_the_uninterrupted_result(tmp_path, monkeypatch):
    uninterrupted = bo_walk.run(bo_walk.EXPERIMENT.context(TINY, seed=3, n_jobs=1, root=tmp_path / "a"))
    root = tmp_path / "b"
    out = root / "results" / "authors" / bo_walk.NAME
    proc = subprocess.Popen([sys.executable, "-c", SCRIPT, str(root)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.time() + 120
        while time.time() < deadline:  # wait until a repetition is part-way through
            partial = list(out.glob("bo_*.partial.npz")) if out.exists() else []
            if partial and len(load_npz(partial[0])[1]["row_objective"]) >= 7:
                break
            time.sleep(0.05)
        else:
            raise AssertionError("the run never got part-way")
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert not (out / "summary.json").exists()  # it really was killed before the end
    done = {p.name: len(load_npz(p)[1]["row_objective"]) for p in out.glob("bo_*.partial.npz")}
    finished = len(list(out.glob("bo_*_rep00.npz")))
    calls = []
    real = bo_walk.evaluate
    monkeypatch.setattr(bo_walk, "evaluate", lambda *a, **k: calls.append(1) or real(*a, **k))
    resumed = bo_walk.run(bo_walk.EXPERIMENT.context(TINY, seed=3, n_jobs=1, root=root))
    # only the evaluations that were not checkpointed are simulated again
    assert len(calls) == 14 * (4 - finished) - sum(done.values())
    for method in bo_walk.METHODS:
        for field, arr in uninterrupted.data[method].items():
            assert np.array_equal(arr, resumed.data[method][field]), (method, field)
    assert not list(out.glob("*.partial.npz"))
