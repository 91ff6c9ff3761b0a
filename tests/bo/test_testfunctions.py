"""Benchmark functions: known optima and fronts."""

import numpy as np
import pytest

from hexlib.bo import hypervolume
from hexlib.bo.testfunctions import (
    DTLZ2, ZDT1, ZDT2, Ackley, Alpine1, Colville, ContextualHartmann, Hartmann3, Hartmann6, Levy, Noisy, Perm,
    PhaseValley, Shekel, StyblinskiTang,
)


@pytest.mark.parametrize("f", [Hartmann3(), Ackley(5), Levy(4), StyblinskiTang(6), Colville(), Alpine1(5),
                               Perm(4, 10.0), PhaseValley(), Shekel(5)], ids=lambda f: type(f).__name__)
def test_value_at_the_optimiser_is_the_optimum_and_nothing_random_is_lower(f):
    x = f.optimizer if hasattr(f, "optimizer") and len(f.optimizer) == len(f.bounds) else None
    if x is not None and not isinstance(f, Shekel):  # Shekel's optimizer is m = 10's
        assert f(x) == pytest.approx(f.optimum_value, abs=1e-5)
    U = np.random.default_rng(0).random((2000, len(f.bounds)))
    assert np.min(f(f.bounds[:, 0] + U * np.ptp(f.bounds, axis=1))) > f.optimum_value


@pytest.mark.parametrize("cls", [ZDT1, ZDT2])
def test_zdt_front_hypervolume_matches_a_dense_front(cls):
    assert hypervolume(cls.front(4001), [1.1, 1.1]) == pytest.approx(cls.front_hypervolume([1.1, 1.1]), abs=1e-3)


def test_dtlz2_front_is_the_unit_quarter_circle_inside_the_box():
    f = DTLZ2(4)
    x = np.column_stack([np.linspace(0, 1, 4001), np.full((4001, 3), 0.5)])
    Y = f(x)
    np.testing.assert_allclose(np.hypot(Y[:, 0], Y[:, 1]), 1.0)
    assert f.distance(x).max() == 0.0
    assert hypervolume(Y, [1.1, 1.1]) == pytest.approx(DTLZ2.front_hypervolume([1.1, 1.1]), abs=1e-3)


def test_noisy_wrapper_is_reproducible_and_unbiased():
    a, b = Noisy(Hartmann6(), 0.1, seed=3), Noisy(Hartmann6(), 0.1, seed=3)
    x = Hartmann6.optimizer
    va = [a(x) for _ in range(400)]
    assert va == [b(x) for _ in range(400)]
    assert np.mean(va) == pytest.approx(a.true(x), abs=0.03) and np.std(va) == pytest.approx(0.1, rel=0.2)


def test_contextual_hartmann_is_hartmann6_split():
    f = ContextualHartmann(2)
    x = Hartmann6.optimizer
    assert f(x[:4], x[4:]) == pytest.approx(Hartmann6.optimum_value)


def test_shekel5_side_value_is_a_local_minimum_above_the_global_one():
    from scipy.optimize import minimize

    f = Shekel(5)
    res = minimize(lambda x: float(f(x)), np.full(4, 8.0), method="L-BFGS-B", bounds=f.bounds, tol=1e-14)
    assert res.fun == pytest.approx(f.side_value, abs=1e-9) and f.side_value > f.optimum_value + 5


def test_phase_valley_is_periodic_in_its_first_input():
    f = PhaseValley()
    a = np.array([[-np.pi, 0.2, -0.3], [np.pi, 0.2, -0.3]])
    assert f(a)[0] == pytest.approx(f(a)[1], abs=1e-12) and f.periodic == (0,)
