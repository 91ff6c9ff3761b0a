from hexlib.experiments import robot_and_cpg as ex
from hexlib.experiments.common import save_figure
from hexlib.gaits import NAMED_GAITS


def test_every_gait_has_a_row_and_the_table_shows_it():
    rows = ex.default_gaits(duration=0.3)
    assert [r.gait for r in rows] == list(NAMED_GAITS)
    table = ex.gait_table(rows)
    for g in NAMED_GAITS:
        assert g in table
    assert ex.fastest(rows).trial.speed_m_s == max(r.trial.speed_m_s for r in rows)


def test_figures_are_saved_under_data_figures(tmp_path):
    fig = ex.figure_gait_diagrams(gaits=("tripod",), seconds=0.1)
    path = save_figure(fig, ex.NAME, "test", "smoke", root=tmp_path)
    assert path == tmp_path / "figures" / "00_robot_and_cpg_test.png" and path.stat().st_size > 1000
