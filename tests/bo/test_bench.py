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
    rows = {ln.split()[0]: ln for ln in out.splitlines() if ln.startswith(("Levy-4", "ZDT1-3", "MovingOptimum"))}
    assert set(rows) == {"Levy-4", "ZDT1-3", "MovingOptimum"}
    assert "1-0" in rows["Levy-4"]  # hexlib beats random search on Levy-4 with seed 0
    assert "within the IQR of the better peer: MISSING" in out  # no peer ran: said, not hidden
