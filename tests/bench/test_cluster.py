import pytest

from hexlib.bench import cluster


@pytest.mark.parametrize("argv", [["--reps", "0"], ["--iters", "10"]])
def test_the_cluster_benchmark_refuses_a_budget_it_cannot_run(argv, capsys):
    with pytest.raises(SystemExit) as stop:
        cluster.main(argv)
    assert stop.value.code == 2 and "--iters >= 11" in capsys.readouterr().err
