"""Named compute budgets: ``paper`` (the paper's budgets) and ``smoke`` (same code path, tiny numbers).

Each notebook takes its budget from its papermill parameter ``budget`` or, when that is None, from
the ``HEXLIB_BUDGET`` environment variable (default ``paper``). Experiment modules add their own
numbers to :class:`Budget` as they arrive; this is the one place they are defined.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

ENV_VAR = "HEXLIB_BUDGET"


@dataclass(frozen=True)
class Budget:
    """Sizes of every experiment under one name.

    Attributes:
        name: "paper" or "smoke".
        video_seconds: length of rendered gait videos (s).
        video_fps: frame rate of rendered videos.
    """

    name: str
    video_seconds: float
    video_fps: int


BUDGETS: dict[str, Budget] = {
    "paper": Budget("paper", video_seconds=2.0, video_fps=30),
    "smoke": Budget("smoke", video_seconds=0.5, video_fps=15),
}


def resolve_budget(budget: "str | Budget | None" = None) -> Budget:
    """The budget named by ``budget``, else by ``$HEXLIB_BUDGET``, else ``paper``.

    Raises:
        ValueError: an unknown name (the message lists the allowed ones).
    """
    if isinstance(budget, Budget):
        return budget
    name = budget if budget is not None else os.environ.get(ENV_VAR) or "paper"
    if name not in BUDGETS:
        source = "budget" if budget is not None else ENV_VAR
        raise ValueError(f"{source} must be one of {', '.join(BUDGETS)}; got {name!r}")
    return BUDGETS[name]
