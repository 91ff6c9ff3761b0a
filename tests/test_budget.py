import pytest

from hexlib.budget import BUDGETS, ablation_budget, resolve_budget


def test_a_budget_is_found_by_name_and_never_from_the_environment(monkeypatch):
    monkeypatch.setenv("HEXLIB_BUDGET", "smoke")  # read only at the boundary (tests/experiments/test_context.py)
    assert resolve_budget("paper").name == "paper" and resolve_budget(BUDGETS["smoke"]) is BUDGETS["smoke"]
    with pytest.raises(ValueError, match="budget must be one of paper, smoke, decisive; got 'huge'"):
        resolve_budget("huge")
    with pytest.raises(ValueError, match="budget must be one of"):
        resolve_budget(None)


def test_smoke_is_smaller_than_paper():
    assert BUDGETS["smoke"].video_seconds < BUDGETS["paper"].video_seconds


def test_smoke_shows_a_shorter_maze_video():
    assert BUDGETS["paper"].maze_video_primitives is None  # the whole plan
    assert BUDGETS["smoke"].maze_video_primitives == 2


def test_the_ablation_compares_the_recommendation_with_bo_between_the_training_inclines():
    from hexlib.budget import ABLATION
    from hexlib.experiments.incline_cbo import TRAIN_ANGLES_DEG

    both = set(ABLATION.incline_angles_deg) & set(ABLATION.incline_bo_angles_deg)
    assert any(min(TRAIN_ANGLES_DEG) <= a <= max(TRAIN_ANGLES_DEG) for a in both)
    assert any(not min(TRAIN_ANGLES_DEG) <= a <= max(TRAIN_ANGLES_DEG) for a in both)


def test_the_ablation_budgets_keep_their_results_apart_from_the_curriculum():
    from hexlib.experiments.paths import home, output_root

    for name in ("paper", "smoke"):
        b = resolve_budget(name)
        assert ablation_budget(b).name != name
        assert output_root(ablation_budget(b), home()) != output_root(b, home())
