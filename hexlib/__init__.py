"""hexlib — learning locomotion primitives for a micro-hexapod, reproducibly.

The open companion to Yang et al., "Learning Locomotion Primitives from Contextual Bayesian
Optimization" (NIPS 2017 workshop): a MuJoCo model of the six-legged silicon micro walker, the
authors' CPG of 12 coupled phase oscillators, and the Bayesian optimisers of the paper.

    >>> import hexlib
    >>> trial = hexlib.evaluate("tripod")                 # default parameters, 1 s on flat ground
    >>> trial.speed_m_s > 0
    True
    >>> trials = hexlib.evaluate_batch("ripple", [[30, 1.57, 1, 1], [40, 1.2, 0.8, 1]])
    >>> hexlib.evaluate("tripod", profile="robot").profile   # the physical robot instead of the authors' experiment
    'robot'

Rendering is headless: unless the user chose a backend, ``MUJOCO_GL=egl`` is set before MuJoCo
is imported (Mesa on the CPU, the vendor driver on a GPU). The names above are imported on first
use, so ``import hexlib.bo`` (the optimisers alone) loads neither MuJoCo nor the simulator.
"""
import os

os.environ.setdefault("MUJOCO_GL", "egl")
if os.environ["MUJOCO_GL"] == "egl":
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

import importlib  # noqa: E402
import importlib.util  # noqa: E402

__version__ = "0.1.0"

#: Public names -> the module that defines them. They are imported on first use (PEP 562), so
#: ``import hexlib.bo`` loads the optimisers without MuJoCo or any simulator code.
_LAZY = {
    **dict.fromkeys(("BUDGETS", "Budget", "resolve_budget"), "hexlib.budget"),
    **dict.fromkeys(("ALL_GAITS", "GAITS", "NAMED_GAITS", "default_params", "param_bounds", "param_names"),
                    "hexlib.gaits"),
    **dict.fromkeys(("DEFAULT_PROFILE", "PROFILES", "Profile"), "hexlib.profiles"),
    **dict.fromkeys(("Trial", "evaluate", "evaluate_batch"), "hexlib.sim"),
}

__all__ = [
    "ALL_GAITS", "BUDGETS", "Budget", "DEFAULT_PROFILE", "GAITS", "NAMED_GAITS", "PROFILES", "Profile", "Trial",
    "default_params", "evaluate",
    "evaluate_batch", "param_bounds", "param_names", "resolve_budget", "__version__",
]


def __getattr__(name: str):
    """Import a public name, or a submodule such as ``hexlib.sim``, on first access."""
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    if not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
