"""Named compute budgets: ``paper`` (the paper's budgets), ``decisive`` (the paper's with twice the
repetitions, for verdicts the paper's budget cannot decide) and ``smoke`` (same code path, tiny numbers).

Each notebook takes its budget from its papermill parameter ``budget`` or, when that is None, from
the ``HEXLIB_BUDGET`` environment variable (default ``paper``): :func:`hexlib.experiments.context.resolve`
reads it, at the boundary. Experiment modules add their own numbers to :class:`Budget` as they arrive;
this is the one place they are defined.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass


@dataclass(frozen=True)
class Budget:
    """Sizes of every experiment under one name.

    Attributes:
        name: "paper" or "smoke" (or notebook 08's "ablation" and "ablation-smoke").
        video_seconds: length of rendered gait videos (s).
        video_fps: frame rate of rendered videos.
        landscape_points: 00 — trials per sweep of the speed landscapes (over ω, then over X).
        n_initial: Sobol points before BO's model takes over (the paper's code: 10).
        walk_reps, walk_iters: 01 — BO repetitions per gait and evaluations per repetition.
        parego_reps, parego_iters: 02 — ParEGO repetitions per gait and evaluations each.
        free_reps, free_iters: 03 — free-gait ParEGO repetitions and evaluations each.
        incline_reps: 04 — repetitions of training and of each transfer run.
        incline_train_iters: 04 — evaluations of cBO training (over the three training inclines).
        incline_transfer_iters: 04 — evaluations on each new incline, cBO and BO alike.
        incline_angles_deg: 04 — where the recommendation is evaluated (Fig. 5).
        incline_bo_angles_deg: 04 — where BO alone is run for comparison.
        curve_reps, curve_iters: 05 — cBO repetitions and evaluations (over the five targets).
        curve_reach_samples: 05 — random θ sampled to measure how far the robot reaches per direction.
        n_shooting: 06/07 — θ sampled by the shooting method and the planner's library (paper: 10,000).
        model_fit_points: 06/07 — evaluations the primitive model's hyperparameters are fitted on.
        n_mazes: 07 — generated mazes for the open- vs closed-loop success rates.
        plan_candidates: 07 — candidate sequences the planner scores at every step (paper: 10,000).
        maze_video_primitives: 07 — primitives of the plan shown in the maze video (None: the whole plan).
        max_trial_s: the longest trial (s) any experiment walks at this budget (None: each profile's own
            lengths, :class:`hexlib.profiles.TrialLengths`); the smoke budgets cap trials at 1 s.
        committed: results at this budget are committed under ``data/`` (paper, ablation, decisive);
            the others go to ``build/<name>/``.
        reuses: a budget whose finished tasks this one loads where they are the same task (same key,
            configuration, seed and code): ``decisive`` adds repetitions to ``paper``'s.
    """

    name: str
    video_seconds: float
    video_fps: int
    landscape_points: int
    n_initial: int
    walk_reps: int
    walk_iters: int
    parego_reps: int
    parego_iters: int
    free_reps: int
    free_iters: int
    incline_reps: int
    incline_train_iters: int
    incline_transfer_iters: int
    incline_angles_deg: tuple[float, ...]
    incline_bo_angles_deg: tuple[float, ...]
    curve_reps: int
    curve_iters: int
    curve_reach_samples: int
    n_shooting: int
    model_fit_points: int
    n_mazes: int
    plan_candidates: int
    maze_video_primitives: int | None
    max_trial_s: float | None = None
    committed: bool = False
    reuses: str | None = None


BUDGETS: dict[str, Budget] = {
    # The paper: 20 x 50 per gait (Fig. 2), 50 ParEGO iterations per gait (Fig. 3, we repeat 5x);
    # free gaits: not stated (the original code allowed 1250), we use 3 x 300 (notebook 03 says why).
    "paper": Budget("paper", video_seconds=2.0, video_fps=30, landscape_points=24, n_initial=10, walk_reps=20, walk_iters=50,
                    parego_reps=5, parego_iters=50, free_reps=3, free_iters=300,
                    incline_reps=10, incline_train_iters=50, incline_transfer_iters=30,
                    incline_angles_deg=tuple(float(a) for a in range(26)), incline_bo_angles_deg=(0.0, 7.0, 12.0, 20.0, 25.0),
                    curve_reps=10, curve_iters=250, curve_reach_samples=2048,
                    n_shooting=10_000, model_fit_points=600, n_mazes=20, plan_candidates=10_000,
                    maze_video_primitives=None, committed=True),
    "smoke": Budget("smoke", video_seconds=0.5, video_fps=15, landscape_points=6, n_initial=4, walk_reps=2, walk_iters=8,
                    parego_reps=1, parego_iters=8, free_reps=1, free_iters=10,
                    incline_reps=2, incline_train_iters=12, incline_transfer_iters=6,
                    incline_angles_deg=(0.0, 12.0, 20.0, 25.0), incline_bo_angles_deg=(12.0, 20.0),
                    curve_reps=1, curve_iters=15, curve_reach_samples=128,
                    n_shooting=1000, model_fit_points=100, n_mazes=2, plan_candidates=1000,
                    maze_video_primitives=2, max_trial_s=1.0),
}
#: Enough repetitions to decide (issue 21): the paper's budget with every repetition count doubled, once,
#: fixed here before any of its results existed. It reruns only the notebooks whose claims are undecided at
#: the paper budget (``reproduce --budget decisive``), reuses the paper's repetitions, and is reported beside
#: the paper's verdicts, never in their place.
BUDGETS["decisive"] = dataclasses.replace(
    BUDGETS["paper"], name="decisive", walk_reps=40, parego_reps=10, free_reps=6, incline_reps=20, curve_reps=20,
    reuses="paper")


#: Notebook 08 runs experiments 01–04 once per simulator variant; at the paper budget it uses these
#: smaller numbers (stated in the notebook): 5 × 30 BO evaluations per gait, 2 × 30 ParEGO, 2 × 150
#: free-gait (two, so that claim 4 has an interval), and 4 repetitions of a 30-evaluation incline training
#: (20 on each new incline). The
#: recommendation is evaluated where BO alone runs (0°, 12° between the training inclines, 20°, 25°), so
#: claim 5's interpolation and generalisation are both measured, and on a 5° grid.
ABLATION = dataclasses.replace(
    BUDGETS["paper"], name="ablation", walk_reps=5, walk_iters=30, parego_reps=2, parego_iters=30, free_reps=2,
    free_iters=150, incline_reps=4, incline_train_iters=30, incline_transfer_iters=20,
    incline_angles_deg=(0.0, 5.0, 10.0, 12.0, 15.0, 20.0, 25.0), incline_bo_angles_deg=(0.0, 12.0, 20.0, 25.0))


#: ... and at the smoke budget, the smallest numbers that run every code path, under a name of their own so
#: that their results (``build/ablation-smoke/``) never replace the smoke curriculum's (``build/smoke/``).
ABLATION_SMOKE = dataclasses.replace(
    BUDGETS["smoke"], name="ablation-smoke", walk_reps=1, walk_iters=6, parego_iters=6, free_iters=8, incline_reps=1, incline_train_iters=8,
    incline_transfer_iters=4, incline_angles_deg=(0.0, 12.0, 20.0), incline_bo_angles_deg=(12.0,), landscape_points=4,
    committed=False)


def ablation_budget(b: Budget) -> Budget:
    """Notebook 08's budget for a run at ``b``: :data:`ABLATION` for paper, :data:`ABLATION_SMOKE` for smoke."""
    return ABLATION if b.name == "paper" else ABLATION_SMOKE if b.name == "smoke" else b


def resolve_budget(budget: "str | Budget" = "paper") -> Budget:
    """The budget named ``budget``, or ``budget`` itself.

    Raises:
        ValueError: an unknown name (the message lists the allowed ones).
    """
    if isinstance(budget, Budget):
        return budget
    if budget not in BUDGETS:
        raise ValueError(f"budget must be one of {', '.join(BUDGETS)}; got {budget!r}")
    return BUDGETS[budget]
