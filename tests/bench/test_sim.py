from hexlib.bench.sim import report, run


def test_the_benchmark_prints_every_contender_side_by_side():
    text = report(run(repeats=1, batch=2))
    for row in ("raw mujoco.rollout", "hexlib.evaluate", "evaluate_batch, 1 thread", "overhead", "real-time"):
        assert row in text
