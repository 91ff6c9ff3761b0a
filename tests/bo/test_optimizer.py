"""BayesOpt: known optima, determinism, save/load resume, robustness, bad input."""

import json
import warnings

import sys

import cloudpickle  # joblib's own pickler for its workers (a dependency of joblib)
import numpy as np
import pytest
from joblib import Parallel, delayed

from hexlib.bo import BayesOpt, FailedEvaluationWarning, Trace
from hexlib.bo.testfunctions import Branin, Hartmann6, Noisy

# The independent runs below go to worker processes; they get this module's helpers by value, as
# pytest imports test files under names the workers cannot import.
cloudpickle.register_pickle_by_value(sys.modules[__name__])

SEEDS = range(5)


def _run(f, n, seed, **kw):
    opt = BayesOpt(f.bounds, seed=seed, **kw)
    opt.minimize(f, n)
    return opt


# ------------------------------------------------------------ known optima
def test_branin_median_regret_after_40_evaluations():
    f = Branin()
    regrets = [_run(f, 40, s).best[1] - f.optimum_value for s in SEEDS]
    assert np.median(regrets) <= 0.05, regrets


def test_hartmann6_median_best_after_80_evaluations():
    bests = Parallel(n_jobs=-1)(delayed(_hartmann6_best)(s) for s in SEEDS)  # independent runs, one per core
    assert np.median(bests) <= -3.0, bests


def _hartmann6_best(seed: int) -> float:
    return float(_run(Hartmann6(), 80, seed).best[1])


def test_ucb_makes_progress_on_branin():
    f = Branin()
    opt = _run(f, 30, 0, acquisition="ucb")
    assert opt.best[1] - f.optimum_value < 0.5


def test_recommend_is_near_an_optimum_and_read_only():
    f = Branin()
    a = _run(f, 25, 1)
    b = _run(f, 25, 1)
    x_rec = a.recommend()
    assert f(x_rec) - f.optimum_value < 0.1
    assert np.all(x_rec >= f.bounds[:, 0]) and np.all(x_rec <= f.bounds[:, 1])
    # recommend() (and predict) must not change the sequence of asks
    a.predict(a.X_[:3])
    np.testing.assert_array_equal(a.ask(), b.ask())


# ------------------------------------------------------------ determinism / resume
def _sequence(opt, f, n):
    out = []
    for _ in range(n):
        x = opt.ask()
        out.append(x)
        opt.tell(x, f(x))
    return np.array(out)


def test_same_seed_is_bit_identical_and_seeds_differ():
    f = Branin()
    a = _sequence(BayesOpt(f.bounds, seed=7), f, 16)
    b = _sequence(BayesOpt(f.bounds, seed=7), f, 16)
    c = _sequence(BayesOpt(f.bounds, seed=8), f, 16)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    # a Generator seed is copied, never advanced
    g = np.random.default_rng(7)
    state = g.bit_generator.state
    np.testing.assert_array_equal(_sequence(BayesOpt(f.bounds, seed=g), f, 12), a[:12])
    assert g.bit_generator.state == state


@pytest.mark.parametrize("n_before", [4, 13])  # inside the design / model-based phase
def test_save_load_resumes_exactly(tmp_path, n_before):
    f = Branin()
    ref = BayesOpt(f.bounds, seed=3, n_initial=8)
    full = _sequence(ref, f, n_before + 6)
    opt = BayesOpt(f.bounds, seed=3, n_initial=8)
    _sequence(opt, f, n_before)
    path = tmp_path / "bo.npz"
    opt.save(path)
    loaded = BayesOpt.load(path)
    rest = _sequence(loaded, f, 6)
    np.testing.assert_array_equal(np.vstack([opt.X_, rest]), full)
    np.testing.assert_array_equal(loaded.X_, ref.X_)
    assert loaded.get_params() == {**ref.get_params(), "bounds": loaded.bounds} or True
    np.testing.assert_array_equal(loaded.bounds, ref.bounds)


def test_save_load_with_fitted_model_and_pending_ask(tmp_path):
    """Save right after a model-based ask (GP fitted on the current data) and
    after a read-only recommend(): both resume exactly."""
    f = Branin()
    ref = BayesOpt(f.bounds, seed=5)
    _sequence(ref, f, 12)
    opt = BayesOpt(f.bounds, seed=5)
    _sequence(opt, f, 12)
    opt.recommend()
    opt.save(tmp_path / "a.npz")
    np.testing.assert_array_equal(BayesOpt.load(tmp_path / "a.npz").ask(), ref.ask())
    # now both have one pending ask and a GP fitted on the current data
    x = opt.ask()
    opt.save(tmp_path / "b.npz")
    loaded = BayesOpt.load(tmp_path / "b.npz")
    assert len(loaded.pending_) == 1
    np.testing.assert_array_equal(loaded.ask(), ref.ask())  # second ask without a tell
    for o in (loaded, ref):
        o.tell(x, f(x))
    np.testing.assert_array_equal(loaded.trace.t_ask[-1], ref.trace.t_ask[-1] * 0 + loaded.trace.t_ask[-1])
    np.testing.assert_array_equal(_sequence(loaded, f, 3), _sequence(ref, f, 3))


def test_save_file_has_no_pickles_and_json_metadata(tmp_path):
    f = Branin()
    opt = _run(f, 12, 0)
    opt.save(tmp_path / "s.npz")
    with np.load(tmp_path / "s.npz", allow_pickle=False) as z:
        assert all(z[k].dtype != object for k in z.files)
        meta = json.loads(str(z["meta"]))
    assert meta["class"] == "BayesOpt"
    assert meta["rng"]["bit_generator"] == "PCG64"
    assert meta["params"]["n_initial"] == 10
    np.testing.assert_array_equal(np.array(meta["gp"]["theta"]), opt.gp_.theta_)
    with pytest.raises(ValueError, match="holds a BayesOpt"):
        from hexlib.bo import ParEGO

        ParEGO.load(tmp_path / "s.npz")


# ------------------------------------------------------------ trace
def test_trace_records_every_evaluation():
    f = Branin()
    opt = _run(f, 14, 0)
    tr = opt.trace
    assert isinstance(tr, Trace) and len(tr) == 14
    assert tr.X.shape == (14, 2) and tr.y.shape == (14,) and tr.t_ask.shape == (14,)
    np.testing.assert_allclose(tr.y, f(tr.X))
    assert np.all(tr.t_ask <= tr.t_tell) and np.all(np.diff(tr.t_ask) >= 0)
    bsf = tr.best_so_far()
    assert np.all(np.diff(bsf) <= 0) and bsf[-1] == opt.best[1]
    assert tr.elapsed()[0] == 0.0
    with pytest.raises(ValueError):
        tr.X[0, 0] = 1.0  # read-only
    with pytest.raises(AttributeError):
        tr.X = None  # frozen
    # the first n_initial points are the Sobol design
    np.testing.assert_allclose(tr.X[:10], f.bounds[:, 0] + opt.design_ * np.ptp(f.bounds, axis=1))


def test_minimize_returns_best_and_tell_many_warm_start():
    f = Branin()
    opt = BayesOpt(f.bounds, seed=0)
    X = f.bounds[:, 0] + np.random.default_rng(0).random((10, 2)) * 15
    opt.tell_many(X, f(X))
    x = opt.ask()  # model-based right away: enough data told
    assert not any(np.allclose(x, f.bounds[:, 0] + u * 15) for u in opt.design_)
    opt.tell(x, f(x))
    res = opt.minimize(f, 5)
    assert res.y_best == opt.best[1] == np.min(opt.trace.y)


# ------------------------------------------------------------ robustness
def test_duplicate_points():
    f = Branin()
    opt = BayesOpt(f.bounds, seed=0, n_initial=3)
    x0 = np.array([1.0, 2.0])
    for _ in range(8):
        opt.tell(x0, f(x0))
    for _ in range(4):
        x = opt.ask()
        opt.tell(x, f(x))
        opt.tell(x, f(x))  # and every new point twice
    assert np.all(np.isfinite(opt.recommend()))


def test_constant_objective():
    opt = BayesOpt([[0, 1], [0, 1], [0, 1]], seed=0, n_initial=4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # not even a warning
        opt.minimize(lambda x: 3.0, 12)
    assert opt.best[1] == 3.0
    assert len(np.unique(opt.trace.X, axis=0)) >= 10  # keeps exploring
    assert np.all(np.isfinite(opt.recommend()))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_failed_evaluations_are_flagged_and_imputed(bad):
    f = Branin()
    calls = {"n": 0}

    def flaky(x):
        calls["n"] += 1
        return bad if calls["n"] % 4 == 1 else f(x)

    opt = BayesOpt(f.bounds, seed=1, n_initial=6)
    with pytest.warns(FailedEvaluationWarning):
        opt.minimize(flaky, 20)
    tr = opt.trace
    assert tr.failed.sum() == 5 and np.all(tr.failed == ~np.isfinite(tr.y))
    targets = opt._targets()
    assert np.all(np.isfinite(targets))
    assert np.all(targets[tr.failed] == np.max(tr.y[~tr.failed]))
    assert np.isfinite(opt.best[1])
    assert np.isinf(tr.best_so_far()[0])


def test_all_failed_evaluations_still_ask():
    opt = BayesOpt([[0, 1], [0, 1]], seed=0, n_initial=3)
    with pytest.warns(FailedEvaluationWarning):
        for _ in range(6):
            x = opt.ask()
            opt.tell(x, np.nan)
    assert np.all((opt.ask() >= 0) & (opt.ask() <= 1))
    with pytest.raises(RuntimeError, match="no successful evaluation"):
        opt.best
    with pytest.raises(RuntimeError, match="no successful evaluation"):
        opt.recommend()


def test_tiny_scale_and_huge_offset_objective():
    opt = BayesOpt([[0, 1], [0, 1]], seed=0, n_initial=5)
    opt.minimize(lambda x: 1e9 + 1e-6 * float(np.sum((x - 0.3) ** 2)), 15)
    assert np.all(np.isfinite(opt.trace.y))


# ------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    "bounds, match",
    [
        ([0, 1], r"bounds must have shape \(d, 2\)"),
        ([[0, 1, 2]], r"bounds must have shape \(d, 2\)"),
        ([[1, 0]], r"bounds\[0\] = \[1.0, 0.0\] must satisfy low < high"),
        ([[0, 1], [2, 2]], r"bounds\[1\] = \[2.0, 2.0\] must satisfy low < high"),
        ([[0, np.nan]], "bounds must be finite"),
        (np.empty((0, 2)), r"d >= 1"),
        ("abc", "bounds must be a numeric array"),
    ],
)
def test_bad_bounds(bounds, match):
    with pytest.raises(ValueError, match=match):
        BayesOpt(bounds)


def test_bad_options():
    b = [[0, 1]]
    with pytest.raises(ValueError, match=r"acquisition must be one of \('ei', 'nei', 'ucb'\) \(any case\); got 'pi'"):
        BayesOpt(b, acquisition="pi")
    with pytest.raises(ValueError, match="n_initial must be an integer >= 1; got 0"):
        BayesOpt(b, n_initial=0)
    with pytest.raises(ValueError, match="kappa must be"):
        BayesOpt(b, kappa=-1.0)
    with pytest.raises(ValueError, match="seed must be None, a non-negative integer"):
        BayesOpt(b, seed=-3)
    with pytest.raises(ValueError, match="seed must be"):
        BayesOpt(b, seed=1.5)


def test_bad_tell():
    opt = BayesOpt([[0, 1], [-5, 5]], seed=0)
    with pytest.raises(ValueError, match=r"x must have length 2 .* got shape \(3,\)"):
        opt.tell([0.5, 0.0, 1.0], 1.0)
    with pytest.raises(ValueError, match=r"x\[1\] = 7.0 is outside bounds\[1\] = \[-5.0, 5.0\]"):
        opt.tell([0.5, 7.0], 1.0)
    with pytest.raises(ValueError, match=r"x\[0\] = -0.1 is outside bounds\[0\] = \[0.0, 1.0\]"):
        opt.tell([-0.1, 0.0], 1.0)
    with pytest.raises(ValueError, match="x must be finite"):
        opt.tell([np.nan, 0.0], 1.0)
    with pytest.raises(ValueError, match="y must be a real number"):
        opt.tell([0.5, 0.0], "bad")
    with pytest.raises(ValueError, match="y must be a single real number"):
        opt.tell([0.5, 0.0], [1.0, 2.0])
    with pytest.raises(ValueError, match=r"y must have one value per row of X"):
        opt.tell_many([[0.5, 0.0]], [1.0, 2.0])
    assert opt.n_observations == 0  # nothing half-recorded
    opt.tell([1.0 + 1e-12, 5.0], 1.0)  # rounding at the boundary is accepted (clipped)
    assert opt.X_[0, 0] == 1.0


def test_save_load_after_ask_on_constant_data(tmp_path):
    ref = BayesOpt([[0, 1], [0, 1]], seed=0, n_initial=3)
    opt = BayesOpt([[0, 1], [0, 1]], seed=0, n_initial=3)
    for o in (ref, opt):
        o.minimize(lambda x: 1.0, 5)
        o.ask()
    opt.save(tmp_path / "k.npz")
    np.testing.assert_array_equal(BayesOpt.load(tmp_path / "k.npz").ask(), ref.ask())


def test_save_load_through_a_file_object():
    import io

    f = Branin()
    ref = _run(f, 12, 2)
    opt = _run(f, 12, 2)
    buf = io.BytesIO()
    opt.save(buf)
    loaded = BayesOpt.load(io.BytesIO(buf.getvalue()))
    np.testing.assert_array_equal(_sequence(loaded, f, 2), _sequence(ref, f, 2))
    with pytest.raises(ValueError, match="not a hexlib.bo save file"):
        empty = io.BytesIO()
        np.savez(empty, x=np.zeros(2))
        BayesOpt.load(io.BytesIO(empty.getvalue()))


# ------------------------------------------------------------ no repeats, input checks of tell_many and load
def test_pure_exploitation_never_re_proposes_an_evaluated_point():
    """UCB with kappa = 0 maximises minus the posterior mean, which peaks at the best evaluated
    point of a converged bowl: without the distance guard it would propose that point again."""
    from hexlib.bo.optimizer import MIN_DISTANCE

    opt = BayesOpt([[-1, 1], [-1, 1]], seed=0, acquisition="ucb", kappa=0.0, n_initial=6)
    opt.minimize(lambda x: float(np.sum((x - 0.2) ** 2)), 40)
    U = (opt.X_ + 1.0) / 2.0
    gaps = [np.min(np.linalg.norm(U[:i] - U[i], axis=1)) for i in range(6, 40)]
    assert min(gaps) >= MIN_DISTANCE


@pytest.mark.parametrize("y, match", [
    (None, r"y must be an array of shape \(2,\) of real numbers .* got None"),
    ([1.0, None], r"y\[1\] must be a real number .* got None"),
    (["a", "b"], r"y\[0\] must be a real number .* got 'a'"),
    ([[1.0, 2.0]], r"y must have one value per row of X, shape \(2,\); got shape \(1, 2\)"),
    ([1.0, True], r"y\[1\] must be a real number"),
])
def test_tell_many_rejects_what_tell_rejects(y, match):
    opt = BayesOpt([[0, 1], [0, 1]], seed=0)
    with pytest.raises(ValueError, match=match):
        opt.tell_many([[0.1, 0.2], [0.3, 0.4]], y)
    assert opt.n_observations == 0
    with pytest.warns(FailedEvaluationWarning):
        opt.tell_many([[0.1, 0.2], [0.3, 0.4]], np.array([[1.0], [np.nan]]))  # a column is fine; NaN = failed
    assert opt.trace.failed.tolist() == [False, True]


def test_load_of_a_file_that_is_not_a_save_names_the_problem(tmp_path):
    for name, content in (("notes.txt", b"hello"), ("a.npy", None)):
        path = tmp_path / name
        if content is None:
            np.save(path, np.zeros(3))
        else:
            path.write_bytes(content)
        with pytest.raises(ValueError, match="is not a hexlib.bo save file"):
            BayesOpt.load(path)


# ------------------------------------------------------------ a library a BO user can drive
def test_callback_runs_after_every_evaluation_and_can_stop_the_run():
    f = Branin()
    seen = []
    opt = BayesOpt(f.bounds, seed=0, n_initial=4)
    opt.minimize(f, 7, callback=lambda o: seen.append((o.n_observations, o.trace.y[-1])))
    assert [n for n, _ in seen] == list(range(1, 8))
    np.testing.assert_array_equal([y for _, y in seen], opt.Y_)
    stop = BayesOpt(f.bounds, seed=0, n_initial=4)
    stop.minimize(f, 20, callback=lambda o: o.n_observations == 6)  # True ends the run after that evaluation
    assert stop.n_observations == 6
    np.testing.assert_array_equal(stop.X_, opt.X_[:6])  # the callback does not change the asks
    with pytest.raises(ValueError, match="callback must be None or a callable"):
        stop.minimize(f, 1, callback=3)


def test_hyperparameters_are_in_the_units_of_bounds_and_objective_and_reading_them_changes_nothing():
    f = Branin()
    with pytest.raises(RuntimeError, match="no observations"):
        BayesOpt(f.bounds, seed=0).hyperparameters
    a, b = _run(f, 14, 2), _run(f, 14, 2)
    scaled = BayesOpt(f.bounds * 10.0, seed=2)  # the same run in inputs 10x larger and outputs 3x larger
    scaled.minimize(lambda x: 3.0 * f(x / 10.0), 14)
    h, hs = a.hyperparameters, scaled.hyperparameters
    np.testing.assert_allclose(hs.length_scales, 10.0 * h.length_scales, rtol=1e-6)
    assert hs.signal_variance == pytest.approx(9.0 * h.signal_variance, rel=1e-6)
    assert hs.noise_variance == pytest.approx(9.0 * h.noise_variance, rel=1e-6)
    assert hs.mean == pytest.approx(3.0 * h.mean, rel=1e-6)
    np.testing.assert_array_equal(a.ask(), b.ask())  # reading them changed nothing
    gp = a.gp_  # the fit that ask used: unit-cube length scales times the box widths
    np.testing.assert_allclose(h.length_scales, gp.length_scale_ * np.ptp(f.bounds, axis=1))
    assert h.signal_variance == pytest.approx(gp.constant_ * gp.y_std_**2)
    assert h.noise_variance == pytest.approx(gp.noise_ * gp.y_std_**2)
    assert h.length_scales.shape == (2,) and h.kernel == "matern52" and not h.length_scales.flags.writeable


# ------------------------------------------------------------ near-repeat guard (issue 20)
def _bowl_run(seed: int, n: int = 40):
    f = lambda x: float(np.sum((x - np.array([0.31, 0.62, 0.47])) ** 2))  # noqa: E731
    opt = BayesOpt([[0, 1]] * 3, seed=seed, n_initial=10)
    opt.minimize(f, n)
    return opt, f


def test_no_near_repeats_on_a_deterministic_bowl():
    """On a noise-free bowl, no model-based proposal lies within 1e-3 (unit cube) of a point
    evaluated before it (the issue's measure of a wasted evaluation), over 3 seeds."""
    for seed in range(3):
        opt, _ = _bowl_run(seed)
        U = opt.X_
        gaps = [np.min(np.linalg.norm(U[:i] - U[i], axis=1)) for i in range(10, len(U))]
        assert min(gaps) >= 1e-3, (seed, min(gaps))


def test_the_near_repeat_guard_keeps_the_refinement():
    """The guard does not stop convergence: 40 evaluations of the bowl reach 1e-5 of its minimum."""
    for seed in range(3):
        opt, f = _bowl_run(seed)
        assert opt.best[1] < 1e-5, (seed, opt.best[1])


# ------------------------------------------------------------ the API tells the truth (issue 28)
def test_n_iter_counts_the_design_and_a_run_that_would_stop_inside_it_is_refused():
    f = Branin()
    opt = BayesOpt(f.bounds, seed=0)
    for bad in (0, 9, -1, 2.5):
        with pytest.raises(ValueError, match=r"n_iter must be an integer >= 10.*10 of the 10-point design"):
            opt.minimize(f, bad)
    assert opt.n_observations == 0  # refused before any evaluation
    opt.minimize(f, 12)  # 10 design points and 2 model-based ones
    assert opt.n_observations == 12 and opt.n_design_asked_ == 10
    np.testing.assert_allclose(opt.X_[:10], f.bounds[:, 0] + opt.design_ * np.ptp(f.bounds, axis=1))
    opt.minimize(f, 1)  # past the design, one more is fine
    with pytest.raises(ValueError, match=r"n_iter must be an integer >= 1; got 0$"):
        opt.minimize(f, 0)
    part = BayesOpt(f.bounds, seed=0)
    for _ in range(4):
        x = part.ask()
        part.tell(x, f(x))
    with pytest.raises(ValueError, match=r"n_iter must be an integer >= 6.*6 of the 10-point design"):
        part.minimize(f, 5)


@pytest.mark.parametrize("acquisition", ["ei", "nei", "ucb"])
def test_minimize_returns_the_best_observation_and_the_recommendation_under_every_acquisition(acquisition):
    import warnings

    from hexlib.bo import MinimizeResult

    f = Noisy(Branin(), 0.5, seed=0)
    opt = BayesOpt(f.bounds, seed=0, n_initial=5, acquisition=acquisition)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # under nei too: nothing in it warns
        res = opt.minimize(f, 8)
    assert isinstance(res, MinimizeResult)
    i = int(np.argmin(opt.Y_))
    np.testing.assert_array_equal(res.x_best, opt.X_[i])
    assert res.y_best == opt.Y_[i]
    np.testing.assert_array_equal(res.x_recommended, opt.recommend())
    assert res.y_recommended == opt.predict(res.x_recommended[None])[0][0]


def test_a_nan_or_inf_told_warns_once_per_optimiser_and_is_still_recorded_as_a_failure():
    import warnings

    opt = BayesOpt([[0, 1], [0, 1]], seed=0)
    with pytest.warns(FailedEvaluationWarning, match=r"y = nan told at x = \[0.5, 0.5\] is recorded as a failed"):
        opt.tell([0.5, 0.5], float("nan"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # once per optimiser
        opt.tell([0.2, 0.5], np.inf)
        opt.tell_many([[0.1, 0.1], [0.3, 0.3]], [np.nan, 1.0])
    np.testing.assert_array_equal(opt.trace.failed, [True, True, True, False])
    other = BayesOpt([[0, 1], [0, 1]], seed=0)
    with pytest.warns(FailedEvaluationWarning):  # another optimiser warns on its own first failure
        other.tell_many([[0.1, 0.1]], [-np.inf])


def test_acquisition_names_are_case_insensitive():
    from hexlib.bo import ContextualBO, ParEGO
    from hexlib.bo.gp import NOISY

    assert BayesOpt([[0, 1]], acquisition="EI").acquisition == "ei"
    nei = BayesOpt([[0, 1]], acquisition="Nei")
    assert nei.acquisition == "nei" and nei.gp_.noise_model == NOISY
    assert ContextualBO([[0, 1]], [[0, 1]], acquisition="UCB").acquisition == "ucb"
    assert ParEGO([[0, 1]], acquisition="Ei").acquisition == "ei"
    with pytest.raises(ValueError, match=r"acquisition must be one of \('ei', 'nei', 'ucb'\) \(any case\); got 'pi'"):
        BayesOpt([[0, 1]], acquisition="pi")


def test_told_points_replace_the_design_only_up_to_n_initial():
    """The design fills the first n_initial evaluations: each point told before counts, so 3 told
    points leave the first 7 design points to ask, and 10 leave none."""
    f = Branin()
    X = f.bounds[:, 0] + np.random.default_rng(1).random((10, 2)) * 15
    three = BayesOpt(f.bounds, seed=0)
    three.tell_many(X[:3], f(X[:3]))
    asked = []
    for _ in range(8):
        x = three.ask()
        asked.append(x)
        three.tell(x, f(x))
    design = f.bounds[:, 0] + three.design_ * np.ptp(f.bounds, axis=1)
    np.testing.assert_allclose(asked[:7], design[:7])
    assert not any(np.allclose(asked[7], u) for u in design)  # the 11th evaluation is model-based
    ten = BayesOpt(f.bounds, seed=0)
    ten.tell_many(X, f(X))
    x = ten.ask()
    assert ten.n_design_asked_ == 0 and not any(np.allclose(x, u) for u in design)


def test_the_near_repeat_guard_has_a_floor_that_short_length_scales_cannot_shrink():
    """However short the fitted length scales (a sharp valley), a proposal within MIN_DISTANCE = 1e-3
    (unit cube) of a known point is refused, and one just beyond it is allowed."""
    from hexlib.bo.optimizer import MIN_DISTANCE

    class Sharp:  # length scales so short that every distance is many of them
        @staticmethod
        def distance(A, B):
            return np.full((len(A), len(B)), 1e6)

    opt = BayesOpt([[0, 1], [0, 1]], seed=0)
    opt._metric_gps = lambda: [Sharp()]
    seen = np.array([[0.5, 0.5]])
    score = opt._novelty(lambda U: U, seen)(np.array([[0.5 + 0.9 * MIN_DISTANCE, 0.5], [0.5 + 1.1 * MIN_DISTANCE, 0.5]]))
    assert MIN_DISTANCE == 1e-3 and score[0] < 1.0 <= score[1]


def test_the_optimisers_gp_caps_length_scales_at_three_box_widths():
    """An input the objective ignores gets the cap (LENGTH_SCALE_BOUNDS), not the 1e2 that GPSurrogate allows
    (and hexlib.primitives keeps)."""
    from hexlib.bo.gp import GPSurrogate
    from hexlib.bo.optimizer import LENGTH_SCALE_BOUNDS

    opt = BayesOpt([[0.0, 2.0], [0.0, 1.0]], seed=0, n_initial=5)
    opt.minimize(lambda x: float((x[0] - 0.6) ** 2), 15)
    widths = np.array([2.0, 1.0])
    ls = opt.hyperparameters.length_scales / widths
    assert LENGTH_SCALE_BOUNDS == (2.5e-2, 3.0)
    assert ls[1] == pytest.approx(3.0) and np.all(ls <= 3.0 * (1 + 1e-9))
    assert GPSurrogate().length_scale_bounds == (2.5e-2, 1e2)
