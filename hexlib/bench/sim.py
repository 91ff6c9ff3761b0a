"""Simulator benchmark: ``python -m hexlib.bench sim``.

Prints, for the robot on flat ground under each simulator profile (``authors`` and ``robot``), in
one run and side by side:

* raw stepping — ``mujoco.rollout`` of the same model with the same controls on one thread (the
  limit for this model: no CPG, no metrics);
* one hexlib trial — :func:`hexlib.evaluate` (CPG, rollout, metrics), and its overhead over raw;
* :func:`hexlib.evaluate_batch` of a Sobol batch on one thread and on all cores.

``--blas-check`` prints instead whether trials are bit-identical under other OpenBLAS kernels and numpy
dispatch levels (:mod:`hexlib.bench.determinism`). ``--creep`` prints instead why the timestep does not cure the creep of hexlib 0.1.0's contact: a
standing tripod (R = 0) on 25° under that contact, at the 1 ms step and at half of it — how far its
chassis travels in a 1 s trial, and the rollout's wall time.

Each figure is simulated steps per second and the real-time factor (simulated / wall time).
Timings interleave the contenders and keep the median of the repeats, so a busy machine slows
all of them alike.
"""
from __future__ import annotations

import argparse
import copy
import os
import time

import mujoco
import numpy as np
from mujoco import rollout
from scipy.stats import qmc
from tqdm.auto import tqdm

from hexlib.gaits import check_params, default_params, param_bounds
from hexlib.profiles import PROFILES, resolve_profile
from hexlib.robot.scene import build_model
from hexlib.sim import evaluate, evaluate_batch, initial_state, trial_controls


def _timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def run(repeats: int = 30, batch: int = 64, gait: str = "tripod", duration: float = 1.0,
        profile: str = "authors") -> dict:
    """Measure one profile; returns wall times (s) per call and the step counts."""
    prof = resolve_profile(profile)
    model = build_model("flat", prof.contact)
    params = check_params(gait, default_params(gait))
    controls, _ = trial_controls(gait, params, model, duration, prof)
    state0 = initial_state(model, prof)[None]
    data = mujoco.MjData(model)
    bounds = param_bounds(gait)
    sobol = qmc.scale(qmc.Sobol(len(bounds), seed=0).random(batch), bounds[:, 0], bounds[:, 1])
    n_cores = os.cpu_count() or 1

    contenders = {
        "raw": lambda: rollout.rollout(model, data, state0, controls),
        "single": lambda: evaluate(gait, params[0], duration=duration, profile=prof),
    }
    times = {k: [] for k in contenders}
    for fn in contenders.values():  # warm up caches, thread pools and compiled models
        fn()
    for _ in tqdm(range(repeats), desc=f"{prof.name}: single trials", leave=False):
        for name, fn in contenders.items():
            times[name].append(_timed(fn))
    batch_times = {"batch_1": [], "batch_all": []}
    for _ in tqdm(range(max(3, repeats // 10)), desc=f"{prof.name}: batches", leave=False):
        batch_times["batch_1"].append(_timed(lambda: evaluate_batch(gait, sobol, duration=duration, n_threads=1,
                                                                    profile=prof)))
        batch_times["batch_all"].append(_timed(lambda: evaluate_batch(gait, sobol, duration=duration, profile=prof)))
    steps = controls.shape[1]
    return {
        "profile": prof.name, "steps_per_trial": steps, "sim_s_per_trial": steps * model.opt.timestep, "batch": batch,
        "n_cores": n_cores, **{k: float(np.median(v)) for k, v in times.items()},
        **{k: float(np.median(v)) / batch for k, v in batch_times.items()},
    }


def report(r: dict) -> str:
    """The table of ``run``'s figures."""
    steps, sim_s = r["steps_per_trial"], r["sim_s_per_trial"]
    rows = [
        ("raw mujoco.rollout, 1 thread", r["raw"]),
        ("hexlib.evaluate (one trial)", r["single"]),
        (f"evaluate_batch, 1 thread ({r['batch']} trials)", r["batch_1"]),
        (f"evaluate_batch, {r['n_cores']} threads ({r['batch']} trials)", r["batch_all"]),
    ]
    lines = [f"profile {r['profile']}: flat ground, tripod, {sim_s:.2f} s simulated per trial ({steps} steps of "
             f"{1000 * sim_s / steps:.1f} ms: 0.1 s settle + walk)", "",
             f"{'':44s} {'ms/trial':>9s} {'steps/s':>10s} {'x real time':>12s}"]
    for name, t in rows:
        lines.append(f"{name:44s} {1000 * t:9.2f} {steps / t:10.0f} {sim_s / t:12.1f}")
    lines += ["",
              f"hexlib overhead per trial over raw stepping: {100 * (r['single'] / r['raw'] - 1):.1f}%  (required <= 10%)",
              f"one trial, real-time factor on one core:     {sim_s / r['single']:.1f}x  (required >= 30x)",
              f"batch throughput, {r['n_cores']} cores vs 1 core:           {r['batch_1'] / r['batch_all']:.2f}x  (required >= 1.7x on 2 cores)"]
    return "\n".join(lines)


def creep(timesteps_s=(0.001, 0.0005), incline_deg: float = 25.0) -> list[dict]:
    """Chassis travel (m) of a standing tripod under hexlib 0.1.0's contact, and rollout time (s), per timestep."""
    from hexlib.profiles import LEGACY_CONTACT
    from hexlib.robot.scene import Scene

    prof = resolve_profile("robot").replace(contact=LEGACY_CONTACT)
    params = check_params("tripod", [30.0, np.pi / 2, 0.0, 0.0])
    out = []
    for dt in timesteps_s:
        model = copy.deepcopy(build_model(Scene("incline", incline_deg), prof.contact))  # the cached one is shared
        model.opt.timestep = dt
        controls, n_settle = trial_controls("tripod", params, model, 1.0, prof)
        state0 = initial_state(model, prof)[None]
        data = mujoco.MjData(model)
        state, _ = rollout.rollout(model, data, state0, controls)  # also the warm-up of the timing
        seconds = _timed(lambda: rollout.rollout(model, data, state0, controls))
        xy = state[0, :, 1:3]  # full-physics state: time, then the free joint's position first
        out.append({"timestep_s": dt, "incline_deg": incline_deg, "rollout_s": seconds,
                    "travel_m": float(np.linalg.norm(xy[-1] - xy[n_settle]))})
    return out


def creep_report(rows: list[dict]) -> str:
    lines = [f"standing tripod (R = 0) on {rows[0]['incline_deg']:g}° with hexlib 0.1.0's contact, 1 s trial"]
    lines += [f"  timestep {1e3 * r['timestep_s']:.1f} ms: chassis travels {1e3 * r['travel_m']:.2f} mm, "
              f"rollout {1e3 * r['rollout_s']:.0f} ms" for r in rows]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m hexlib.bench sim", description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=30, help="timed repeats of each single trial (default 30)")
    p.add_argument("--batch", type=int, default=64, help="trials per batch (default 64)")
    p.add_argument("--profile", default="all", choices=("all", *PROFILES), help="profile(s) to measure (default all)")
    p.add_argument("--creep", action="store_true", help="the old contact's creep at 1 ms and 0.5 ms instead")
    p.add_argument("--blas-check", action="store_true",
                   help="whether trials are bit-identical under other OpenBLAS kernels and numpy dispatch levels")
    args = p.parse_args(argv)
    if args.blas_check:
        from hexlib.bench.determinism import blas_check, blas_report

        print(blas_report(blas_check()))
        return 0
    if args.creep:
        print(creep_report(creep()))
        return 0
    names = tuple(PROFILES) if args.profile == "all" else (args.profile,)
    print("\n\n".join(report(run(repeats=args.repeats, batch=args.batch, profile=name)) for name in names))
    return 0
