"""Simulator benchmark: ``python -m hexlib.bench sim``.

Prints, for the robot on flat ground under each simulator profile (``authors``: the scene robot; ``robot``: the
micro walker), in one run and side by side:

* raw stepping — the same model with the same targets on one thread, without CPG or metrics (the limit for
  this model): ``mujoco.rollout`` of the micro body's precomputed controls; the scene robot's ``mujoco.batch``
  loop with its motors' law evaluated every 5 ms;
* one hexlib trial — :func:`hexlib.evaluate` (CPG, simulation, metrics), and its overhead over raw;
* :func:`hexlib.evaluate_batch` of a Sobol batch on one thread and on all cores;

then what a body costs: one 20 s trial of the authors' loop on the scene robot (``authors``) and on the micro
body (``authors-micro``), interleaved; and the scene robot's convergence check (:func:`convergence`): each
named gait's defaults walked 20 s at the scene's 5 ms step, at half of it and at a quarter, the change of the
forward distance (required ≤ 3%), of the heading change (required ≤ 5°) and of the drift between successive
steps, with the spread of each over starts moved by a micrometre (what the walk's own sensitivity allows any two
steps to agree on).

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

from hexlib.gaits import NAMED_GAITS, check_params, default_params, param_bounds
from hexlib.profiles import AUTHORS, AUTHORS_MICRO, PROFILES, resolve_profile
from hexlib.robot.bodies import body
from hexlib.robot.scene import as_scene, build_model
from hexlib.sim import _closed_loop, evaluate, evaluate_batch, initial_state, trial_controls, trials_on


def _timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def run(repeats: int = 30, batch: int = 64, gait: str = "tripod", duration: float = 1.0,
        profile: str = "authors") -> dict:
    """Measure one profile; returns wall times (s) per call and the step counts."""
    prof = resolve_profile(profile)
    model = build_model("flat", prof.contact, prof.body)
    params = check_params(gait, default_params(gait))
    controls, _ = trial_controls(gait, params, model, duration, prof)
    state0 = initial_state(model, prof)[None]
    data = mujoco.MjData(model)
    bounds = param_bounds(gait)
    sobol = qmc.scale(qmc.Sobol(len(bounds), seed=0).random(batch), bounds[:, 0], bounds[:, 1])
    n_cores = os.cpu_count() or 1

    if body(prof.body).closed_loop:
        raw = lambda: _closed_loop(model, controls, 1, prof)  # noqa: E731 — stepping and the law, nothing else
    else:
        raw = lambda: rollout.rollout(model, data, state0, controls)  # noqa: E731
    contenders = {
        "raw": raw,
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
        "profile": prof.name, "body": prof.body, "settle_s": body(prof.body).settle_s, "steps_per_trial": steps, "sim_s_per_trial": steps * model.opt.timestep, "batch": batch,
        "n_cores": n_cores, **{k: float(np.median(v)) for k, v in times.items()},
        **{k: float(np.median(v)) / batch for k, v in batch_times.items()},
    }


def report(r: dict) -> str:
    """The table of ``run``'s figures."""
    steps, sim_s = r["steps_per_trial"], r["sim_s_per_trial"]
    raw = "raw mujoco.rollout, 1 thread" if r["body"] == "micro" else "raw mujoco.batch + motor law, 1 thread"
    rows = [
        (raw, r["raw"]),
        ("hexlib.evaluate (one trial)", r["single"]),
        (f"evaluate_batch, 1 thread ({r['batch']} trials)", r["batch_1"]),
        (f"evaluate_batch, {r['n_cores']} threads ({r['batch']} trials)", r["batch_all"]),
    ]
    lines = [f"profile {r['profile']} ({r['body']} body): flat ground, tripod, {sim_s:.2f} s simulated per trial "
             f"({steps} steps of {1000 * sim_s / steps:.1f} ms: {r['settle_s']:g} s settle + walk)", "",
             f"{'':44s} {'ms/trial':>9s} {'steps/s':>10s} {'x real time':>12s}"]
    for name, t in rows:
        lines.append(f"{name:44s} {1000 * t:9.2f} {steps / t:10.0f} {sim_s / t:12.1f}")
    lines += ["",
              f"hexlib overhead per trial over raw stepping: {100 * (r['single'] / r['raw'] - 1):.1f}%  (required <= 10%)",
              f"one trial, real-time factor on one core:     {sim_s / r['single']:.1f}x  (required >= 30x)",
              f"batch throughput, {r['n_cores']} cores vs 1 core:           {r['batch_1'] / r['batch_all']:.2f}x  (required >= 1.7x on 2 cores)"]
    return "\n".join(lines)


def body_cost(repeats: int = 5, duration: float = 20.0, gait: str = "tripod") -> dict:
    """Wall time (s, median of interleaved repeats) of one ``duration`` trial of the authors' loop on each body."""
    contenders = {p.name: p for p in (AUTHORS, AUTHORS_MICRO)}
    params = default_params(gait)
    times = {k: [] for k in contenders}
    for prof in contenders.values():  # warm up: compiled models, initial states
        evaluate(gait, params, duration=0.1, profile=prof)
    for _ in tqdm(range(repeats), desc="body cost", leave=False):
        for name, prof in contenders.items():
            times[name].append(_timed(lambda: evaluate(gait, params, duration=duration, profile=prof)))
    return {"duration_s": duration, "gait": gait, **{k: float(np.median(v)) for k, v in times.items()}}


def body_cost_report(r: dict) -> str:
    lines = [f"one {r['duration_s']:g} s {r['gait']} trial of the authors' loop, 1 thread (median):"]
    for name, what in (("authors", "the scene robot (5 ms step, law in the loop)"),
                       ("authors-micro", "the micro body (1 ms step, open-loop rollout)")):
        lines.append(f"  {name:14s} {what:48s} {1000 * r[name]:8.0f} ms")
    lines.append(f"  scene robot / micro body: {r['authors'] / r['authors-micro']:.2f}x the time")
    return "\n".join(lines)


#: Issue 29's convergence criteria: halving the step changes the 20 s forward distance of each named gait's
#: defaults by at most 3% and its heading change by at most 5°.
CONVERGENCE_DISTANCE = 0.03
CONVERGENCE_HEADING_DEG = 5.0


def convergence(timesteps_s=(0.005, 0.0025, 0.00125), duration: float = 20.0, starts: int = 8,
                offset_m: float = 1e-6) -> list[dict]:
    """The scene robot's 20 s walks at each gait's defaults at each step: forward distance, drift and heading change
    (m, m, rad at the real scale) from the scene's own start, and their mean and sd over ``starts`` starts, the
    k-th moved by k·``offset_m`` (scene m) along x: flat ground is the same everywhere, so the spread is the walk's
    sensitivity to rounding, the agreement no step can improve on."""
    base = build_model("flat", None, "scene")
    out = []
    with tqdm(total=len(timesteps_s) * starts, desc="convergence (starts × steps)", leave=False) as bar:
        for dt in timesteps_s:
            runs = []
            model = copy.deepcopy(base)  # the cached model is shared
            model.opt.timestep = dt
            for k in range(starts):
                state0 = initial_state(model, AUTHORS).copy()
                state0[1] += k * offset_m  # full physics state: time, then qpos; the root k µm further along x
                runs.append([trials_on(model, g, default_params(g)[None], as_scene("flat"), duration, AUTHORS, 1,
                                       state0)[0] for g in NAMED_GAITS])
                bar.update()
            for j, g in enumerate(NAMED_GAITS):
                per = np.array([[r[j].dx_m, r[j].dy_m, r[j].heading_change_rad] for r in runs])
                out.append({"timestep_s": dt, "gait": g, "distance_m": per[0, 0], "drift_m": per[0, 1],
                            "heading_rad": per[0, 2], "mean": per.mean(axis=0), "sd": per.std(axis=0, ddof=1),
                            "starts": starts})
    return out


def convergence_report(rows: list[dict]) -> str:
    """Each gait at each pair of successive steps: the changes against the criteria, the spread over starts beside
    them."""
    steps = sorted({r["timestep_s"] for r in rows}, reverse=True)
    by = {(r["timestep_s"], r["gait"]): r for r in rows}
    n = rows[0]["starts"]
    out = []
    for coarse, fine in zip(steps, steps[1:]):
        lines = [f"scene robot, 20 s at each gait's defaults, step {1e3 * coarse:g} ms against {1e3 * fine:g} ms "
                 f"(real scale; sd: the larger of the two steps' over {n} starts moved by a micrometre):",
                 f"{'gait':9s} {'distance mm':>12s} {'change':>7s} {'sd':>6s} {'heading °':>13s} {'change':>7s} "
                 f"{'sd':>6s} {'drift mm':>12s} {'change':>7s} {'sd':>6s}"]
        verdicts = []
        for g in NAMED_GAITS:
            a, b = by[coarse, g], by[fine, g]
            dd = abs(b["distance_m"] / a["distance_m"] - 1)
            dh = np.degrees(abs(b["heading_rad"] - a["heading_rad"]))
            sd = np.maximum(a["sd"], b["sd"])
            lines.append(f"{g:9s} {1e3 * a['distance_m']:5.0f}→{1e3 * b['distance_m']:<5.0f} {100 * dd:6.1f}% "
                         f"{1e3 * sd[0]:6.1f} {np.degrees(a['heading_rad']):6.1f}→{np.degrees(b['heading_rad']):<6.1f} "
                         f"{dh:6.1f}° {np.degrees(sd[2]):6.1f} {1e3 * a['drift_m']:5.1f}→{1e3 * b['drift_m']:<6.1f} "
                         f"{1e3 * abs(b['drift_m'] - a['drift_m']):7.1f} {1e3 * sd[1]:6.1f}")
            verdicts.append((g, dd <= CONVERGENCE_DISTANCE, dh <= CONVERGENCE_HEADING_DEG))
        n_d, n_h = sum(v[1] for v in verdicts), sum(v[2] for v in verdicts)
        lines += [f"distance within {100 * CONVERGENCE_DISTANCE:g}%: {n_d} of {len(verdicts)} gaits  "
                  f"{'PASS' if n_d == len(verdicts) else 'FAIL'}",
                  f"heading within {CONVERGENCE_HEADING_DEG:g}°:   {n_h} of {len(verdicts)} gaits  "
                  f"{'PASS' if n_h == len(verdicts) else 'FAIL'}"
                  + ("" if n_h == len(verdicts) else f" ({', '.join(g for g, _, h in verdicts if not h)})")]
        out.append("\n".join(lines))
    return "\n\n".join(out)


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
    p.add_argument("--starts", type=int, default=8, help="starts of the convergence check's spread (default 8)")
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
    if args.profile in ("all", "authors"):
        print()
        print(body_cost_report(body_cost(repeats=max(3, args.repeats // 6))))
        print()
        print(convergence_report(convergence(starts=args.starts)))
    return 0
