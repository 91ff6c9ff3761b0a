"""Smoke test of ``python -m hexlib.bench bo`` (hexlib and random search only)."""

import hexlib.bench.bo as bench


def test_bench_runs_and_reports_missing_peers(monkeypatch, capsys):
    monkeypatch.setattr(bench, "_peer_status", lambda: {"random": None, "skopt": "ImportError: no skopt",
                                                        "botorch": "ImportError: no torch"})
    rc = bench.main(["--suite", "quick", "--seeds", "1", "--jobs", "1", "--methods", "hexlib,random,skopt",
                     "--problems", "Levy-4,ZDT1-3,MovingOptimum", "--peers", "live"])
    out = capsys.readouterr().out
    assert rc == 0  # the quick suite only reports
    assert "skopt: skipped, needs the `bench` extra" in out
    for title in ("Single objective, noise-free", "Multi-objective", "Contextual", "Seconds per iteration"):
        assert title in out
    rows = {}
    for ln in out.splitlines():  # the first row of each problem: its score table's (the near-repeat table follows)
        if ln.startswith(("Levy-4", "ZDT1-3", "MovingOptimum")):
            rows.setdefault(ln.split()[0], ln)
    assert set(rows) == {"Levy-4", "ZDT1-3", "MovingOptimum"}
    assert "Near-repeats: hexlib's model-based proposals" in out and "all deterministic" in out
    assert "1-0" in rows["Levy-4"]  # hexlib beats random search on Levy-4 with seed 0
    assert "within the IQR of the better peer: MISSING" in out  # no peer ran: said, not hidden


def test_noisy_problems_run_more_seeds_in_the_full_suite_only():
    from hexlib.bench.bo_suite import NOISY_SEEDS, SUITES, problem

    noisy, plain = problem("Branin+noise 0.5"), problem("Levy-4")
    assert bench._seeds_for(noisy, "full", SUITES["full"][1], None) == list(range(NOISY_SEEDS))
    assert bench._seeds_for(plain, "full", SUITES["full"][1], None) == list(range(10))
    assert bench._seeds_for(noisy, "quick", SUITES["quick"][1], None) == list(range(3))
    assert bench._seeds_for(noisy, "full", 10, 2) == [0, 1]  # --seeds overrides
    seeds = {p.name: bench._seeds_for(p, "full", 10, None) for p in (plain, noisy)}
    assert bench._seed_summary([plain, noisy], seeds, 10) == f"seeds 0-9 (Branin+noise 0.5: 0-{NOISY_SEEDS - 1})"
    assert bench._seed_summary([noisy], {noisy.name: list(range(30))}, 10) == "seeds 0-29"


def test_block_medians_say_when_runs_are_missing():
    v = {s: float(s) for s in range(10)} | {10: 10.0, 11: 12.0}
    assert bench._block_medians(v, bench._blocks(list(range(20)), 10)) == "4.5 / 11 n=2"


def test_a_run_that_refines_a_side_basin_past_its_stored_last_digit_is_still_in_it():
    from hexlib.bench.bo import SIDE_TOL, _in_side
    from hexlib.bench.bo_suite import problem

    p = problem("Hartmann-6")
    f = p.make()
    gap = f.side_value - f.optimum_value
    assert _in_side(p, f.side_value) and _in_side(p, f.side_value - 1e-14)
    assert not _in_side(p, f.side_value - 10 * SIDE_TOL * gap) and not _in_side(p, f.optimum_value)


def test_the_side_basin_requirement_asks_for_fewer_side_basin_endings_than_botorch_or_none():
    assert bench.escapes_more(34, 38) and not bench.escapes_more(38, 38) and not bench.escapes_more(5, 2)
    assert bench.escapes_more(0, 0)  # neither ends a run in a side basin: nothing to escape


def test_bad_arguments_stop_before_any_run_and_name_the_option(capsys):
    import pytest

    for argv, option in ((["--seeds", "0"], "--seeds must be >= 1; got 0"),
                         (["--methods", "hexlib,nope"], "--methods must be a subset of")):
        with pytest.raises(SystemExit) as stop:
            bench.main(argv)
        assert stop.value.code == 2
        assert option in capsys.readouterr().err


def test_the_design_study_draws_the_same_maximin_latin_hypercube_from_a_seed():
    import numpy as np

    from hexlib.bench.bo_design import lhs_maximin

    D = lhs_maximin(10, 4, seed=3)
    np.testing.assert_array_equal(D, lhs_maximin(10, 4, seed=3))
    assert not np.array_equal(D, lhs_maximin(10, 4, seed=4))
    # a Latin hypercube: every input has one point in each tenth of its range
    assert all(sorted(np.floor(D[:, j] * 10).astype(int)) == list(range(10)) for j in range(4))
