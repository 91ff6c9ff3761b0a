import time

from hexlib import timing


def test_blocks_add_to_their_category_once_and_only_when_asked(tmp_path, monkeypatch):
    monkeypatch.setattr(timing, "_totals", timing.defaultdict(float))
    with timing.timed("simulation"):  # off: no folder named
        time.sleep(0.01)
    assert not timing._totals
    monkeypatch.setenv(timing.ENV, str(tmp_path))
    with timing.timed("task"):
        with timing.timed("simulation"):
            with timing.timed("simulation"):  # nested in its own category: counted once
                time.sleep(0.05)
    timing._flush()
    spent = timing.collect(tmp_path)
    assert 0.05 <= spent["simulation"] < 0.1 and spent["simulation in tasks"] == spent["simulation"]
    assert spent["task"] >= spent["simulation"]
