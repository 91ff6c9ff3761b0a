"""Contextual BO: moving optimum, incumbent at the context, warm start, resume, bad input."""

import numpy as np
import pytest

from hexlib.bo import ContextualBO
from hexlib.bo.testfunctions import MovingOptimum

F = MovingOptimum()


def _train(seed, n=40, **kw):
    cbo = ContextualBO(F.bounds, F.context_bounds, seed=seed, **kw)
    rng = np.random.default_rng(100 + seed)
    for _ in range(n):
        c = rng.random(1)
        x = cbo.ask(context=c)
        cbo.tell(x, c, F(x, c))
    return cbo


@pytest.mark.parametrize("seed", [0, 1])
def test_recommend_at_unseen_contexts_tracks_the_moving_optimum(seed):
    cbo = _train(seed)
    width = np.ptp(F.bounds, axis=1)
    for c in (0.25, 0.5, 0.75):
        assert not np.any(np.isclose(cbo.C_[:, 0], c, atol=1e-6))  # never tried
        theta = cbo.recommend([c])
        err = np.linalg.norm((theta - F.optimum(c)) / width)
        assert err <= 0.05, (c, theta, F.optimum(c))


def test_ask_holds_the_context_fixed_and_design_is_sobol_in_theta():
    cbo = ContextualBO(F.bounds, F.context_bounds, seed=0, n_initial=4)
    xs = []
    for c in (0.1, 0.9, 0.3, 0.7):
        xs.append(cbo.ask(context=[c]))
        cbo.tell(xs[-1], [c], F(xs[-1], c))
    np.testing.assert_allclose(np.array(xs), cbo.design_)  # unit box: design == theta
    np.testing.assert_allclose(cbo.C_[:, 0], [0.1, 0.9, 0.3, 0.7])
    x = cbo.ask(context=[0.5])
    assert x.shape == (2,)
    assert cbo.pending_[-1][1].tolist() == [0.5]


def test_incumbent_is_the_best_posterior_mean_at_the_context():
    # Great values only at c = 0, poor ones at c = 1 for the same thetas.
    cbo = ContextualBO(F.bounds, F.context_bounds, seed=0, n_initial=2)
    rng = np.random.default_rng(0)
    thetas = rng.random((12, 2))
    C = np.repeat([[0.0], [1.0]], 6, axis=0)
    y = np.where(C[:, 0] == 0.0, -10.0, 5.0) + thetas[:, 0]
    cbo.tell_many(thetas, C, y)
    inc = cbo.incumbent([1.0])
    mean, _ = cbo.predict(cbo.X_, np.ones((12, 1)))
    assert inc == pytest.approx(mean.min())
    assert inc > 0.0 > cbo.best[1]  # not the best value over all contexts


def test_warm_start_from_other_contexts():
    rng = np.random.default_rng(1)
    X = rng.random((30, 2))
    C = rng.uniform(0.0, 0.4, (30, 1))
    y = np.array([F(x, c) for x, c in zip(X, C)])
    cbo = ContextualBO(F.bounds, F.context_bounds, seed=0)
    cbo.tell_many(X, C, y)
    x = cbo.ask(context=[0.2])  # straight to the model: 30 >= n_initial
    assert not any(np.allclose(x, d) for d in cbo.design_)
    for _ in range(10):
        x = cbo.ask(context=[0.2])
        cbo.tell(x, [0.2], F(x, 0.2))
    assert np.linalg.norm(cbo.recommend([0.2]) - F.optimum(0.2)) <= 0.05


def test_resume_is_identical(tmp_path):
    contexts = np.linspace(0, 1, 17)
    ref = ContextualBO(F.bounds, F.context_bounds, seed=2, n_initial=5)
    opt = ContextualBO(F.bounds, F.context_bounds, seed=2, n_initial=5)
    for o in (ref, opt):
        for c in contexts[:11]:
            x = o.ask(context=[c])
            o.tell(x, [c], F(x, c))
    opt.recommend([0.33])  # read-only, must not matter
    opt.save(tmp_path / "c.npz")
    loaded = ContextualBO.load(tmp_path / "c.npz")
    np.testing.assert_array_equal(loaded.context_bounds, ref.context_bounds)
    for o in (ref, loaded):
        for c in contexts[11:]:
            x = o.ask(context=[c])
            o.tell(x, [c], F(x, c))
    np.testing.assert_array_equal(loaded.X_, ref.X_)
    np.testing.assert_array_equal(loaded.recommend([0.5]), ref.recommend([0.5]))


def test_bad_input():
    with pytest.raises(ValueError, match=r"context_bounds must have shape \(d, 2\)"):
        ContextualBO(F.bounds, [0, 1])
    with pytest.raises(ValueError, match=r"context_bounds\[0\] = \[1.0, 0.0\] must satisfy low < high"):
        ContextualBO(F.bounds, [[1, 0]])
    cbo = ContextualBO(F.bounds, [[-1.0, 1.0]], seed=0)
    with pytest.raises(ValueError, match="context is required"):
        cbo.ask(context=None)
    with pytest.raises(ValueError, match=r"context\[0\] = 2.0 is outside context_bounds\[0\] = \[-1.0, 1.0\]"):
        cbo.ask(context=[2.0])
    with pytest.raises(ValueError, match=r"context must have length 1"):
        cbo.ask(context=[0.1, 0.2])
    with pytest.raises(ValueError, match=r"x\[0\] = 1.5 is outside bounds\[0\]"):
        cbo.tell([1.5, 0.5], [0.0], 1.0)
    with pytest.raises(ValueError, match=r"context\[0\] = -3.0 is outside context_bounds"):
        cbo.tell([0.5, 0.5], [-3.0], 1.0)
    with pytest.raises(ValueError, match=r"context\[0\] = 1.2 is outside context_bounds"):
        cbo.recommend([1.2])
    with pytest.raises(ValueError, match="same length"):
        cbo.tell_many([[0.5, 0.5]], [[0.0], [0.1]], [1.0])


def test_kernel_chosen_by_evidence_interpolates_a_smooth_response_across_contexts():
    """Matern-5/2 misplaces the optimum at unseen contexts of a smooth response; the evidence picks RBF."""
    width = np.ptp(F.bounds, axis=1)
    errs = {}
    for kernel in ("auto", "matern52"):
        errs[kernel] = []
        for seed in (0, 1):
            cbo = _train(seed, kernel=kernel)
            assert cbo.gp_.kernel_ == ("rbf" if kernel == "auto" else "matern52")
            errs[kernel] += [np.linalg.norm((cbo.recommend([c]) - F.optimum(c)) / width) for c in (0.25, 0.5, 0.75)]
    assert ContextualBO(F.bounds, F.context_bounds).kernel == "auto"
    assert np.mean(errs["auto"]) < 0.85 * np.mean(errs["matern52"]), errs


def test_saves_from_before_the_kernel_option_resume_with_matern(tmp_path, save_from_before):
    cbo = _train(1, n=12)
    assert ContextualBO.load(save_from_before(cbo, "kernel")).kernel == "matern52"
    assert ContextualBO.load(tmp_path / "new.npz").kernel == "auto"


def test_the_near_repeat_guard_judges_a_known_theta_at_its_own_context(monkeypatch):
    """A θ evaluated at one context is news at a far one: the guard scores it novel there (≥ 1), and a
    near-repeat (< 1) only at the context it was evaluated at."""
    import hexlib.bo.optimizer as optimizer

    rng = np.random.default_rng(0)
    opt = ContextualBO([[0, 1], [0, 1]], [[0, 1]], seed=0, n_initial=4)
    for _ in range(12):
        x = rng.random(2)
        c = rng.random(1) * 0.2  # every evaluation at contexts near 0
        opt.tell(x, c, float(np.sum((x - 0.5) ** 2) + c[0]))
    seen = {}
    real = optimizer.maximize

    def spy(*args, **kw):
        seen["novelty"] = kw["novelty"]
        return real(*args, **kw)

    monkeypatch.setattr(optimizer, "maximize", spy)
    known = (opt.X_[-1] - opt.bounds[:, 0]) / (opt.bounds[:, 1] - opt.bounds[:, 0])
    opt.ask(np.array([1.0]))  # far from every evaluated context
    assert seen["novelty"](known[None])[0] >= 1.0
    opt.ask(opt.C_[-1])  # the context the last θ was evaluated at
    assert seen["novelty"](known[None])[0] < 1.0
