import numpy as np
import pytest

from hexlib.gaits import PARAM_BOUNDS
from hexlib.primitives import LocomotionPrimitives, choose, expected_sq_error, sobol_candidates


def _synthetic(X):
    """A smooth known map θ → [Δx, Δy, Δψ] with the sizes of the real one."""
    w, x, rl, rr = (X[:, k] for k in range(4))
    dx = 2e-4 * w * np.sin(x) * (rl + rr) / 2
    dpsi = 0.8 * (rr - rl) * np.sin(x)
    return np.column_stack([dx, 0.5 * dx * dpsi, dpsi])


def test_the_model_recovers_a_known_displacement_map():
    X = sobol_candidates(256, PARAM_BOUNDS, seed=1)
    noise = np.random.default_rng(0).normal(0, [5e-5, 5e-5, 5e-3], size=(256, 3))
    model = LocomotionPrimitives(seed=0).fit(X, _synthetic(X) + noise)
    test = sobol_candidates(200, PARAM_BOUNDS, seed=2)
    mean, std = model.predict(test, return_std=True)
    truth = _synthetic(test)
    rmse = np.sqrt(np.mean((mean - truth) ** 2, axis=0))
    spread = truth.std(axis=0)
    assert np.all(rmse < 0.2 * spread)                      # explains > 96% of the variance (noise included)
    assert np.mean(np.abs(mean - truth) <= 2 * std) > 0.85  # honest uncertainty


def test_hyperparameters_on_a_subset_still_condition_on_all_data():
    X = sobol_candidates(300, PARAM_BOUNDS, seed=3)
    Y = _synthetic(X)
    model = LocomotionPrimitives(max_fit_points=80, seed=0).fit(X, Y)
    assert model.n_train_ == 300 and model.gps_[0].X_train_.shape[0] == 300
    assert np.sqrt(np.mean((model.predict(X) - Y) ** 2, axis=0)).max() < 0.05 * Y.std(axis=0).max()


def test_shooting_picks_the_best_of_the_samples_it_was_given():
    mean = np.array([[1.0, 0.0, 0], [0.5, 0.5, 0], [0.9, 0.1, 0], [1.0, 0.0, 0]])
    std = np.array([[0.3, 0.3, 0], [0.0, 0.0, 0], [0.05, 0.05, 0], [0.0, 0.0, 0]])
    target = [1.0, 0.0]
    assert choose(mean, std, target) == 3  # exact and certain
    assert choose(mean[:3], std[:3], target) == 2  # the uncertain exact one loses to a sure near miss
    np.testing.assert_allclose(expected_sq_error(mean, std, target)[0], 0.18)
    X = sobol_candidates(64, PARAM_BOUNDS, seed=4)
    model = LocomotionPrimitives(seed=0).fit(X, _synthetic(X))
    cands = sobol_candidates(500, PARAM_BOUNDS, seed=5)
    theta, mu, sd = model.shoot([0.006, 0.0], candidates=cands)
    m, s = model.predict(cands, return_std=True)
    assert np.array_equal(theta, cands[np.argmin(expected_sq_error(m, s, [0.006, 0.0]))])


@pytest.mark.parametrize("X, Y, message", [
    (np.zeros((5, 3)), np.zeros((5, 3)), "X must have shape"),
    (np.zeros((5, 4)), np.zeros((5, 2)), "Y must have shape"),
    (np.full((5, 4), np.nan), np.zeros((5, 3)), "finite"),
])
def test_bad_training_data_is_rejected(X, Y, message):
    with pytest.raises(ValueError, match=message):
        LocomotionPrimitives().fit(X, Y)
