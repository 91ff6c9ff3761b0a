import dataclasses

from hexlib.budget import BUDGETS
from hexlib.experiments import robot_and_cpg as ex
from hexlib.gaits import NAMED_GAITS
from hexlib.profiles import AUTHORS, ROBOT


def test_every_gait_has_a_row_and_the_table_shows_it():
    short = dataclasses.replace(BUDGETS["smoke"], max_trial_s=0.3)
    rows = ex.default_gaits(ex.EXPERIMENT.context(short))
    assert [r.gait for r in rows] == list(NAMED_GAITS)
    table = ex.gait_table(rows)
    for g in NAMED_GAITS:
        assert g in table
    assert ex.fastest(rows).trial.speed_m_s == max(r.trial.speed_m_s for r in rows)


def test_figures_are_saved_under_data_figures(tmp_path):
    fig = ex.figure_gait_diagrams(AUTHORS, gaits=("tripod",), seconds=0.1)
    ctx = ex.EXPERIMENT.context("smoke", profile=AUTHORS, root=tmp_path)
    path = ctx.save_figure(fig, "test")
    assert path == tmp_path / "figures" / "authors" / "00_robot_and_cpg_test.png" and path.stat().st_size > 1000
    mtime = path.stat().st_mtime_ns
    assert ctx.save_figure(fig, "test") == path and path.stat().st_mtime_ns == mtime  # same image: untouched
    assert ctx.with_profile(ROBOT).save_figure(fig, "test").parent.name == "robot"


def test_the_authors_landscape_peaks_inside_the_box_and_the_robots_at_its_edge(tmp_path):
    tiny = dataclasses.replace(BUDGETS["smoke"], landscape_points=6)  # ω = 10, 20, ..., 60
    rows = {(r.gait, r.profile): r for r in ex.landscapes(ex.EXPERIMENT.context(tiny, root=tmp_path))}
    for gait in NAMED_GAITS:  # the 20 Hz hold: at the ω bound the authors' robot barely walks
        authors = rows[gait, "authors"]
        assert authors.speed_omega_m_s[-1] < 0.5 * authors.speed_omega_m_s.max()
    for gait in ("tripod", "ripple", "wave"):
        assert rows[gait, "authors"].best_omega < 45  # its speed peaks near π/(2·50 ms) ≈ 31 rad/s
        robot = rows[gait, "robot"]
        assert robot.speed_omega_m_s[-1] > 1.5 * robot.speed_omega_m_s[2]  # faster at 60 than at 30 rad/s
    table = ex.landscape_table(list(rows.values()))
    assert "inside the box" in table and "at the ω bound" in table


def test_the_standing_check_contrasts_the_old_contact():
    check = ex.standing_check(angles_deg=(25.0,))
    assert check.displacement_m["robot, hexlib 0.1 contact"][0] > 100 * check.displacement_m["robot"][0]
    assert "hexlib 0.1 contact" in ex.standing_table(check)
