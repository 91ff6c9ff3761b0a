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
is imported (Mesa on the CPU, the vendor driver on a GPU).
"""
import os

os.environ.setdefault("MUJOCO_GL", "egl")
if os.environ["MUJOCO_GL"] == "egl":
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

from hexlib.budget import BUDGETS, Budget, resolve_budget  # noqa: E402
from hexlib.gaits import ALL_GAITS, GAITS, NAMED_GAITS, default_params, param_bounds, param_names  # noqa: E402
from hexlib.profiles import DEFAULT_PROFILE, PROFILES, Profile, notebook_profile  # noqa: E402
from hexlib.sim import Trial, evaluate, evaluate_batch  # noqa: E402

__version__ = "0.1.0"

__all__ = [
    "ALL_GAITS", "BUDGETS", "Budget", "DEFAULT_PROFILE", "GAITS", "NAMED_GAITS", "PROFILES", "Profile", "Trial",
    "default_params", "evaluate", "notebook_profile",
    "evaluate_batch", "param_bounds", "param_names", "resolve_budget", "__version__",
]
