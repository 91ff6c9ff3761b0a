from hexlib.bench.sim import report, run


def test_the_benchmark_prints_every_contender_side_by_side():
    text = report(run(repeats=1, batch=2))
    for row in ("raw mujoco.rollout", "hexlib.evaluate", "evaluate_batch, 1 thread", "overhead", "real-time"):
        assert row in text


def test_halving_the_timestep_does_not_stop_the_old_contact_creeping():
    from hexlib.bench.sim import creep, creep_report

    rows = creep()
    assert rows[1]["travel_m"] < rows[0]["travel_m"]  # less creep at 0.5 ms ...
    assert rows[1]["travel_m"] > 2e-5  # ... but far beyond what the slope fix allows (0.02 mm)
    assert "0.5 ms" in creep_report(rows)
    from hexlib.robot.scene import Scene, build_model
    from hexlib.profiles import LEGACY_CONTACT

    assert build_model(Scene("incline", 25.0), LEGACY_CONTACT).opt.timestep == 0.001  # the shared model is untouched
