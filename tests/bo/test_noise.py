"""The noise path: noisy EI and recommend() on a noisy objective."""

import numpy as np
import pytest

from hexlib.bo import BayesOpt
from hexlib.bo.testfunctions import Branin, Noisy


@pytest.mark.parametrize("acquisition", ["ei", "nei"])
def test_under_noise_the_model_learns_the_noise_and_recommend_finds_the_optimum(acquisition):
    """Branin observed with N(0, 0.5^2) noise, 40 evaluations, 3 seeds: the fitted noise is
    near 0.5, the lowest observation is optimistic by about the noise (luck), and the true value
    at the posterior-mean recommendation is within 0.2 of the optimum."""
    for seed in range(3):
        f = Noisy(Branin(), 0.5, seed=seed)
        opt = BayesOpt(f.bounds, seed=seed, acquisition=acquisition)
        opt.minimize(f, 40)
        noise_sd = np.sqrt(opt.gp_.noise_) * opt.gp_.y_std_
        assert 0.25 < noise_sd < 1.0, noise_sd
        assert opt.best[1] < f.optimum_value - 0.25  # the best noisy value is luck
        assert f.true(opt.recommend()) - f.optimum_value < 0.2


def test_noisy_ei_runs_are_deterministic():
    runs = []
    for _ in range(2):
        f = Noisy(Branin(), 0.5, seed=0)
        opt = BayesOpt(f.bounds, seed=1, acquisition="nei")
        opt.minimize(f, 16)
        runs.append(opt.X_)
    np.testing.assert_array_equal(*runs)
