"""Smoke test of ``python -m hexlib.bench bo`` (hexlib and random search only)."""

import hexlib.bench.bo as bench


def test_bench_runs_and_reports_missing_peers(monkeypatch, capsys):
    monkeypatch.setattr(bench, "_peer_status", lambda: {"skopt": "ImportError: no skopt", "botorch": None})
    rc = bench.main(["--quick", "--seeds", "1", "--jobs", "1", "--methods", "hexlib,random,skopt"])
    out = capsys.readouterr().out
    assert rc == 0
    assert "skopt gp_minimize: skipped, needs the `bench` extra" in out
    assert "Median best value after N evaluations" in out
    assert "Median seconds per iteration" in out
    lines = [ln for ln in out.splitlines() if ln.startswith(("Branin", "Hartmann-6", "Shekel-10"))]
    assert len(lines) == 4 and all("skipped" in ln for ln in lines)
