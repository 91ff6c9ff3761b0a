import pytest

from hexlib.bench.sim import report, run


@pytest.mark.parametrize("profile, raw", [("robot", "raw mujoco.rollout"), ("authors", "raw mujoco.batch + motor law")])
def test_the_benchmark_prints_every_contender_side_by_side(profile, raw):
    text = report(run(repeats=1, batch=2, profile=profile))
    for row in (raw, "hexlib.evaluate", "evaluate_batch, 1 thread", "overhead", "real-time"):
        assert row in text


def test_the_body_cost_compares_the_authors_loop_on_both_bodies_in_one_run():
    from hexlib.bench.sim import body_cost, body_cost_report

    r = body_cost(repeats=1, duration=0.5)
    assert r["authors"] > 0 and r["authors-micro"] > 0
    assert "scene robot / micro body" in body_cost_report(r)


def test_the_convergence_check_compares_successive_steps_with_its_criteria():
    from hexlib.bench.sim import convergence, convergence_report

    rows = convergence(timesteps_s=(0.005, 0.0025), duration=1.0, starts=2)
    assert len(rows) == 2 * 4 and all(r["sd"].shape == (3,) for r in rows)
    text = convergence_report(rows)
    assert "5 ms against 2.5 ms" in text and "distance within 3%" in text and "heading within 5°" in text


def test_halving_the_timestep_does_not_stop_the_old_contact_creeping():
    from hexlib.bench.sim import creep, creep_report

    rows = creep()
    assert rows[1]["travel_m"] < rows[0]["travel_m"]  # less creep at 0.5 ms ...
    assert rows[1]["travel_m"] > 2e-5  # ... but far beyond what the slope fix allows (0.02 mm)
    assert "0.5 ms" in creep_report(rows)
    from hexlib.robot.scene import Scene, build_model
    from hexlib.profiles import LEGACY_CONTACT

    assert build_model(Scene("incline", 25.0), LEGACY_CONTACT).opt.timestep == 0.001  # the shared model is untouched
