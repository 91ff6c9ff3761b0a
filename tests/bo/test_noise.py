"""The noise path: noisy EI and recommend() on a noisy objective."""

import contextlib

import numpy as np
import pytest

from hexlib.bo import BayesOpt, NoisyBestWarning
from hexlib.bo.testfunctions import Branin, Noisy


@pytest.mark.parametrize("acquisition", ["ei", "nei"])
def test_under_noise_the_model_learns_the_noise_and_recommend_finds_the_optimum(acquisition):
    """Branin observed with N(0, 0.5^2) noise, 40 evaluations, 3 seeds: the fitted noise is
    near 0.5, the lowest observation is optimistic by about the noise (luck), and the true value
    at the posterior-mean recommendation is within 0.2 of the optimum."""
    for seed in range(3):
        f = Noisy(Branin(), 0.5, seed=seed)
        opt = BayesOpt(f.bounds, seed=seed, acquisition=acquisition)
        told_noisy = pytest.warns(NoisyBestWarning) if acquisition == "nei" else contextlib.nullcontext()
        with told_noisy:
            opt.minimize(f, 40)
        noise_sd = np.sqrt(opt.gp_.noise_) * opt.gp_.y_std_
        assert 0.25 < noise_sd < 1.0, noise_sd
        with told_noisy:
            assert opt.best[1] < f.optimum_value - 0.25  # the best noisy value is luck
        assert f.true(opt.recommend()) - f.optimum_value < 0.2


def test_noisy_ei_runs_are_deterministic():
    runs = []
    for _ in range(2):
        f = Noisy(Branin(), 0.5, seed=0)
        opt = BayesOpt(f.bounds, seed=1, acquisition="nei")
        with pytest.warns(NoisyBestWarning):  # minimize returns best
            opt.minimize(f, 16)
        runs.append(opt.X_)
    np.testing.assert_array_equal(*runs)


def test_best_warns_when_the_optimiser_is_told_the_objective_is_noisy():
    """With acquisition="nei" (the user's word that the objective is noisy) reading best warns and
    names recommend(); with the default it does not. The values are unchanged either way."""
    import warnings

    from hexlib.bo import NoisyBestWarning

    f = Noisy(Branin(), 0.5, seed=0)
    opt = BayesOpt(f.bounds, seed=0, acquisition="nei", n_initial=5)
    with pytest.warns(NoisyBestWarning, match=r"recommend\(\)"):
        opt.minimize(f, 8)
    with pytest.warns(NoisyBestWarning, match="lowest noisy observation"):
        x, y = opt.best
    assert y == float(np.min(opt.Y_)) and x.shape == (2,)
    plain = BayesOpt(f.bounds, seed=0, n_initial=5)
    with warnings.catch_warnings():
        warnings.simplefilter("error", NoisyBestWarning)
        plain.minimize(Noisy(Branin(), 0.5, seed=0), 8)
        assert plain.best[1] == float(np.min(plain.Y_))


def test_nei_fits_the_noisy_prior_and_ei_the_noise_free_one():
    """acquisition="nei" says the objective is noisy: its GP gets Hvarfner et al.'s noise prior
    LogNormal(-4, 1) with floor 1e-6; the default expects a deterministic objective (LogNormal(-8, 2),
    floor 1e-8), and so does a reloaded optimiser."""
    import io

    from hexlib.bo.gp import NOISY_BOUNDS, NOISY_PRIOR

    nei = BayesOpt([[0, 1], [0, 1]], seed=0, acquisition="nei")
    assert nei.gp_.noise_prior == NOISY_PRIOR == (-4.0, 1.0) and nei.gp_.noise_bounds == NOISY_BOUNDS
    ei = BayesOpt([[0, 1], [0, 1]], seed=0)
    assert ei.gp_.noise_prior == (-8.0, 2.0) and ei.gp_.noise_bounds == (1e-8, 1.0)
    buf = io.BytesIO()
    nei.save(buf)
    assert BayesOpt.load(io.BytesIO(buf.getvalue())).gp_.noise_prior == NOISY_PRIOR
