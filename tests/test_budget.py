import pytest

from hexlib.budget import BUDGETS, ablation_budget, resolve_budget


def test_parameter_wins_over_environment(monkeypatch):
    monkeypatch.setenv("HEXLIB_BUDGET", "smoke")
    assert resolve_budget("paper").name == "paper"
    assert resolve_budget(None).name == "smoke"
    monkeypatch.delenv("HEXLIB_BUDGET")
    assert resolve_budget(None).name == "paper"


def test_unknown_budgets_are_rejected(monkeypatch):
    with pytest.raises(ValueError, match="budget must be one of paper, smoke"):
        resolve_budget("huge")
    monkeypatch.setenv("HEXLIB_BUDGET", "tiny")
    with pytest.raises(ValueError, match="HEXLIB_BUDGET must be one of"):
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
    from hexlib.experiments.paths import output_root

    for name in ("paper", "smoke"):
        assert ablation_budget(name).name != name
        assert output_root(ablation_budget(name)) != output_root(resolve_budget(name))
