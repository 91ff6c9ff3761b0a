import dataclasses

import numpy as np

from hexlib.budget import BUDGETS
from hexlib.experiments import free_gait
from hexlib.gaits import GAITS

TINY = dataclasses.replace(BUDGETS["smoke"], walk_reps=1, walk_iters=4, parego_reps=1, parego_iters=4,
                           free_reps=1, free_iters=6, n_initial=3)


def test_free_gait_run_compares_with_the_named_gaits(tmp_path):
    r = free_gait.run(free_gait.EXPERIMENT.context(TINY, seed=0, root=tmp_path))
    assert r.data["X"].shape == (1, 6, 8)
    assert set(r.named_best) == set(GAITS)
    fastest = r.fastest()
    s, _, _ = r.points()
    assert fastest["speed_m_s"] == s.max()
    claim = free_gait.claims(r)[0]
    named = max(np.median(v) for v in r.named_reps.values())
    gain = np.median(r.rep_fastest()) / named - 1
    assert np.isclose(claim.criteria[0].statistic, gain) and claim.verdict == "undecided"  # one repetition: no interval
    assert (tmp_path / "results" / "authors" / free_gait.NAME / "summary.json").exists()


def test_leg_phase_distance_is_zero_for_the_gait_itself_under_any_shift():
    g = np.asarray(GAITS["ripple"].leg_phases)
    assert free_gait.leg_phase_distance((g + 1.3) % (2 * np.pi), "ripple") < 1e-12
    assert free_gait.leg_phase_distance(g, "tripod") > 0.5
