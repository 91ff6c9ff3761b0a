import dataclasses

import numpy as np
import pytest

from hexlib.budget import BUDGETS
from hexlib.experiments import robot_and_cpg as ex
from hexlib.gaits import NAMED_GAITS
from hexlib.profiles import AUTHORS, AUTHORS_MICRO, ROBOT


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
    ctx = ex.EXPERIMENT.context(tiny, root=tmp_path)
    rows = {(r.gait, r.profile): r for r in ex.landscapes(ctx, profiles=(AUTHORS, AUTHORS_MICRO, ROBOT))}
    for gait in NAMED_GAITS:  # the 20 Hz hold: at the ω bound the authors' loop on the micro body barely walks
        micro = rows[gait, "authors-micro"]
        assert micro.speed_omega_m_s[-1] < 0.5 * micro.speed_omega_m_s.max()
        # the scene robot's speed peaks near π/(2·50 ms) ≈ 31 rad/s, inside the box
        assert rows[gait, "authors"].best_omega < 45
    for gait in ("tripod", "ripple", "wave"):
        assert rows[gait, "authors-micro"].best_omega < 45
        robot = rows[gait, "robot"]
        assert robot.speed_omega_m_s[-1] > 1.5 * robot.speed_omega_m_s[2]  # faster at 60 than at 30 rad/s
    table = ex.landscape_table(list(rows.values()))
    assert "inside the box" in table and "at the ω bound" in table


def test_the_standing_check_contrasts_the_old_contact():
    check = ex.standing_check(angles_deg=(25.0,))
    assert check.displacement_m["robot, hexlib 0.1 contact"][0] > 100 * check.displacement_m["robot"][0]
    assert set(check.displacement_m) == {"authors", "robot", "robot, hexlib 0.1 contact"}
    assert "hexlib 0.1 contact" in ex.standing_table(check)


def test_the_model_table_names_each_body_and_its_scale():
    scene, micro = ex.model_table(AUTHORS), ex.model_table(ROBOT)
    assert "V-REP scene robot" in scene and "10.20 kg" in scene
    assert "1.800 m of scene = 1.8 real cm" in scene and "5.0 ms" in scene
    assert "micro walker" in micro and " mg" in micro and "1.0 ms" in micro


def test_the_checks_are_tasks_kept_with_the_results_and_their_tables_show_every_gait(tmp_path):
    ctx = ex.EXPERIMENT.context("smoke", profile=AUTHORS, root=tmp_path)
    c = ex.checks(ctx)
    assert c.bias["heading_change_rad"].shape == (2, len(NAMED_GAITS)) and c.climb["speed_m_s"].shape == (5, 4)
    assert len(c.mirror["dy_m"]) == ex.CHECK_SAMPLES and c.targets_m.shape == (5, 2)
    assert np.hypot(*c.targets_m[0]) == pytest.approx(0.04)  # the authors' 4 m of scene, at the real scale
    closest = c.closest_to_targets()
    end = np.column_stack([c.turning["dx_m"], c.turning["dy_m"]])
    assert closest[0] == pytest.approx(np.hypot(*(end - c.targets_m[0]).T).min())
    m = c.mirror_asymmetry()
    assert m["n"] == ex.CHECK_SAMPLES and m["dy_sum_m"] > 0 and m["heading_rad"] > 0
    for table in (ex.bias_table(c), ex.climb_table(c)):
        assert all(g in table for g in NAMED_GAITS)
    assert "0.925" in ex.bias_table(c) and "R_l ↔ R_r" in ex.mirror_text(c) and "+45.0°" in ex.turning_table(c)
    files = sorted(p.name for p in ctx.results_dir.iterdir())
    again = ex.checks(ctx)  # loaded, not recomputed
    assert sorted(p.name for p in ctx.results_dir.iterdir()) == files
    assert np.array_equal(again.mirror["dy_m"], c.mirror["dy_m"])
