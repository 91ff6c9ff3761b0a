"""Are trials the same on every x86-64 CPU? ``python -m hexlib.bench sim --blas-check``.

Runs the same trials — flat ground and an incline, both profiles, named and free gaits, 1 s and 5 s —
in subprocesses, each under another OpenBLAS kernel (``OPENBLAS_CORETYPE``) or another numpy dispatch
level (``NPY_DISABLE_CPU_FEATURES`` turns its AVX2/AVX-512 loops off), and prints whether their results
are bit-identical to the default's. Forcing the kernels a different CPU would pick stands in for that
CPU. A short BO run is digested too: its GP fits go through LAPACK, so it may differ, and that is what
the claims' intervals are for.

It is a benchmark, not a test: tests and CI must not set ``OPENBLAS_CORETYPE``.
"""
from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys

import numpy as np

#: Subprocess environments: a name → the variables it sets. Kernels this CPU cannot run are skipped.
VARIANTS = {
    "default": {},
    "OpenBLAS SkylakeX": {"OPENBLAS_CORETYPE": "SkylakeX"},
    "OpenBLAS Haswell": {"OPENBLAS_CORETYPE": "Haswell"},
    "OpenBLAS Zen": {"OPENBLAS_CORETYPE": "Zen"},
    "OpenBLAS Sandybridge": {"OPENBLAS_CORETYPE": "Sandybridge"},
    "OpenBLAS Nehalem": {"OPENBLAS_CORETYPE": "Nehalem"},
    "OpenBLAS Prescott": {"OPENBLAS_CORETYPE": "Prescott"},
    "numpy without AVX-512 loops (X86_V4 off)": {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL"},
    "numpy baseline loops (X86_V3 off)": {"NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL"},
}
#: The variables a variant may set; a variant that does not set one runs with it unset.
KERNEL_VARIABLES = ("OPENBLAS_CORETYPE", "NPY_DISABLE_CPU_FEATURES")


def variant_environment(env: dict) -> dict:
    """This process's environment with a variant's kernel variables set and the others unset."""
    full = {**os.environ, **env}
    for key in KERNEL_VARIABLES:
        if key not in env:
            full.pop(key, None)
    return full


def trial_digest() -> dict:
    """SHA-256 digests of a fixed set of trials (every metric and trajectory, bit for bit), and of a BO run."""
    from hexlib.bo import BayesOpt
    from hexlib.gaits import param_bounds
    from hexlib.sim import evaluate_batch

    rng = np.random.default_rng(0)
    h = hashlib.sha256()
    cases = [("tripod", "flat", None, 1.0), ("ripple", "incline", 12.0, 1.0), ("four-two", "incline", 20.0, 5.0),
             ("free", "flat", None, 1.0), ("wave", "flat", None, 5.0)]
    n = 0
    for profile in ("authors", "robot"):
        for gait, scene, incline, duration in cases:
            b = param_bounds(gait)
            theta = rng.uniform(b[:, 0], b[:, 1], size=(3, len(b)))
            for t in evaluate_batch(gait, theta, scene=scene, incline_deg=incline, duration=duration, n_threads=1,
                                    profile=profile):
                for value in (t.speed_m_s, t.drift_m, t.heading_change_rad, t.energy_j, t.max_penetration_m):
                    h.update(np.float64(value).tobytes())
                for arr in (t.x_m, t.y_m, t.yaw_rad):
                    h.update(np.ascontiguousarray(arr).tobytes())
                n += 1
    opt = BayesOpt([[-5.0, 10.0], [0.0, 15.0]], n_initial=5, seed=0)
    for _ in range(15):
        x = opt.ask()
        opt.tell(x, float((x[1] - 5.1 / (4 * np.pi ** 2) * x[0] ** 2 + 5 / np.pi * x[0] - 6) ** 2
                          + 10 * (1 - 1 / (8 * np.pi)) * np.cos(x[0]) + 10))
    bo = hashlib.sha256(np.ascontiguousarray(opt.X_).tobytes() + np.ascontiguousarray(opt.Y_).tobytes())
    from hexlib.storage import machine

    return {"trials": h.hexdigest()[:16], "n_trials": n, "bo": bo.hexdigest()[:16], "machine": machine()}


def _child() -> None:
    print(json.dumps(trial_digest()))


def blas_check(variants: dict | None = None, timeout_s: float = 600.0) -> list[dict]:
    """Digest the trials in one subprocess per variant; a variant whose process fails is reported as skipped."""
    rows = []
    for name, env in (variants or VARIANTS).items():
        proc = subprocess.run([sys.executable, "-c", "from hexlib.bench.determinism import _child; _child()"],
                              env=variant_environment(env), capture_output=True, text=True, timeout=timeout_s)
        if proc.returncode:
            last = (proc.stderr.strip().splitlines() or ["exit status %d" % proc.returncode])[-1]
            rows.append({"variant": name, "skipped": last})
            continue
        rows.append({"variant": name, **json.loads(proc.stdout.strip().splitlines()[-1])})
    return rows


def blas_report(rows: list[dict]) -> str:
    """The table of :func:`blas_check`: each variant's digests, and whether they equal the default's."""
    ref = next((r for r in rows if "trials" in r), None)
    lines = [f"{ref['n_trials'] if ref else 0} trials (both profiles, flat and 12° / 20° inclines, named and free "
             f"gaits, 1 s and 5 s) and a 15-step BO run, each in its own process",
             f"{'variant':36s} {'BLAS kernel':12s} {'trials':18s} {'same':5s} {'BO run (LAPACK)':18s} {'same':5s}"]
    for r in rows:
        if "skipped" in r:
            lines.append(f"{r['variant']:36s} skipped: {r['skipped']}")
            continue
        kernel = (r["machine"]["blas"] or [{}])[0].get("architecture", "?")
        lines.append(f"{r['variant']:36s} {kernel:12s} {r['trials']:18s} {str(r['trials'] == ref['trials']):5s} "
                     f"{r['bo']:18s} {str(r['bo'] == ref['bo']):5s}")
    ran = [r for r in rows if "trials" in r]
    same = sum(r["trials"] == ref["trials"] for r in ran) if ref else 0
    lines.append(f"trials bit-identical in {same} of {len(ran)} variants"
                 + (f"; the BO run in {sum(r['bo'] == ref['bo'] for r in ran)} of {len(ran)}" if ref else ""))
    return "\n".join(lines)
