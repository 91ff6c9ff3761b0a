"""ParEGO: ZDT1 hypervolume, scalarisation, weights, resume, bad input."""

import sys

import cloudpickle  # joblib's own pickler for its workers (a dependency of joblib)
import numpy as np
import pytest
from joblib import Parallel, delayed

from hexlib.bo import FailedEvaluationWarning, ParEGO, hypervolume, pareto_front
from hexlib.bo.parego import simplex_lattice, simplex_sobol
from hexlib.bo.testfunctions import ZDT1

from .gradcheck import assert_gradient

# The independent runs below go to worker processes; they get this module's helpers by value, as
# pytest imports test files under names the workers cannot import.
cloudpickle.register_pickle_by_value(sys.modules[__name__])

REF = np.array([1.1, 1.1])


def test_zdt1_reaches_90_percent_of_the_true_front_hypervolume_in_80_evaluations():
    """The median run of five does; not every run does (see ParEGO's docstring).

    On an AMD EPYC (OpenBLAS's Haswell kernels) seeds 0-9 end at 0.99, 0.98, 0.37, 0.82, 0.92, 0.99,
    0.95, 0.98, 0.98 and 0.97 of the front's hypervolume; seed 2 passed 0.90 on the machine this test
    was written on. The runs below 0.9 miss the end of the front where objective 2 is smallest.
    """
    # The five runs are independent: one per core (each run's result does not depend on where it runs).
    ratios = Parallel(n_jobs=-1)(delayed(_zdt1_ratio)(seed) for seed in range(5))
    assert np.median(ratios) >= 0.90, ratios


def _zdt1_ratio(seed: int) -> float:
    f = ZDT1(3)
    mo = ParEGO(f.bounds, n_objectives=2, seed=seed)
    X, Y = mo.minimize(f, 80)
    assert mo.n_observations == 80
    return hypervolume(Y, REF) / ZDT1.front_hypervolume(REF)


def test_simplex_lattice():
    W = simplex_lattice(2, 10)
    assert W.shape == (11, 2)
    np.testing.assert_allclose(W.sum(axis=1), 1.0)
    np.testing.assert_allclose(np.sort(W[:, 0]), np.linspace(0, 1, 11))
    W3 = simplex_lattice(3, 4)
    assert W3.shape == (15, 3) and len(np.unique(W3, axis=0)) == 15
    np.testing.assert_allclose(W3.sum(axis=1), 1.0)
    assert ParEGO([[0, 1]], n_objectives=2).weights_.shape == (11, 2)
    assert ParEGO([[0, 1]], n_objectives=3).weights_.shape == (15, 3)
    assert ParEGO([[0, 1]], n_objectives=2, n_divisions=4).weights_.shape == (5, 2)


def test_augmented_chebyshev_scalarisation_by_hand():
    mo = ParEGO([[0, 1]], n_objectives=2, rho=0.05)
    mo.tell_many([[0.1], [0.5], [0.9]], [[0.0, 10.0], [2.0, 5.0], [4.0, 0.0]])
    w = np.array([0.3, 0.7])
    # normalised: (0, 1), (0.5, 0.5), (1, 0)
    expected = [max(0, 0.7) + 0.05 * 0.7, max(0.15, 0.35) + 0.05 * 0.5, max(0.3, 0) + 0.05 * 0.3]
    np.testing.assert_allclose(mo.scalarize(mo.Y_, w), expected)


def _weights_seen(mo, f, n):
    """Run n asks and tells; the weight vectors of the model-based asks."""
    seen = []
    for _ in range(n):
        x = mo.ask()
        if mo.weight_ is not None:
            seen.append(mo.weight_.copy())
        mo.tell(x, f(x))
    return seen


def test_weights_come_from_the_lattice_and_pareto_is_observed_front():
    f = ZDT1(3)
    mo = ParEGO(f.bounds, n_objectives=2, seed=1, n_initial=5, weights="lattice")
    seen = _weights_seen(mo, f, 12)
    assert len(seen) == 7
    for w in seen:
        assert any(np.allclose(w, row) for row in mo.weights_)
    X, Y = mo.pareto()
    np.testing.assert_allclose(Y, f(X))
    assert np.all(pareto_front(Y))
    allY = mo.trace.y
    for y in allY[~pareto_front(allY)]:
        assert any(np.all(p <= y) and np.any(p < y) for p in Y)


def test_failed_objective_vector_is_flagged():
    f = ZDT1(3)
    mo = ParEGO(f.bounds, n_objectives=2, seed=0, n_initial=4)
    with pytest.warns(FailedEvaluationWarning, match=r"y = \[nan, "):
        for i in range(9):
            x = mo.ask()
            y = f(x)
            if i % 3 == 0:
                y = np.array([np.nan, y[1]])
            mo.tell(x, y)
    assert mo.trace.failed.tolist() == [i % 3 == 0 for i in range(9)]
    assert np.all(np.isfinite(mo._targets()))
    assert np.all(np.isfinite(mo.pareto()[1]))


def test_resume_is_identical(tmp_path):
    f = ZDT1(3)
    ref = ParEGO(f.bounds, n_objectives=2, seed=4, n_initial=6)
    opt = ParEGO(f.bounds, n_objectives=2, seed=4, n_initial=6)
    for o in (ref, opt):
        o.minimize(f, 9)
    opt.save(tmp_path / "p.npz")
    loaded = ParEGO.load(tmp_path / "p.npz")
    ref.minimize(f, 4)
    loaded.minimize(f, 4)
    np.testing.assert_array_equal(loaded.X_, ref.X_)
    np.testing.assert_array_equal(loaded.weight_, ref.weight_)


@pytest.mark.parametrize("model", ["objectives", "scalarized"])
def test_resume_right_after_a_model_based_ask_and_mid_batch(tmp_path, model):
    """The objective GPs fitted for the pending batch are rebuilt exactly, without optimisation."""
    f = ZDT1(3)
    ref = ParEGO(f.bounds, n_objectives=2, seed=5, n_initial=6, model=model)
    opt = ParEGO(f.bounds, n_objectives=2, seed=5, n_initial=6, model=model)
    for o in (ref, opt):
        o.minimize(f, 10)
    Xr, Xo = ref.ask(n=2), opt.ask(n=2)
    np.testing.assert_array_equal(Xr, Xo)
    opt.tell(Xo[0], f(Xo[0]))
    opt.save(tmp_path / "m.npz")
    loaded = ParEGO.load(tmp_path / "m.npz")
    loaded.tell(Xo[1], f(Xo[1]))
    ref.tell_many(Xr, f(Xr))
    np.testing.assert_array_equal(loaded.ask(n=2), ref.ask(n=2))


def test_bad_input():
    with pytest.raises(ValueError, match="n_objectives must be an integer >= 2"):
        ParEGO([[0, 1]], n_objectives=1)
    with pytest.raises(ValueError, match="rho must be"):
        ParEGO([[0, 1]], rho=-0.1)
    mo = ParEGO([[0, 1], [0, 2]], n_objectives=2)
    with pytest.raises(ValueError, match=r"y must have length n_objectives = 2; got shape \(3,\)"):
        mo.tell([0.5, 0.5], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"x\[1\] = 3.0 is outside bounds\[1\] = \[0.0, 2.0\]"):
        mo.tell([0.5, 3.0], [1.0, 2.0])
    with pytest.raises(AttributeError, match="use pareto"):
        mo.best


def test_tell_many_checks_every_row():
    mo = ParEGO([[0, 1]], n_objectives=2, seed=0)
    with pytest.raises(ValueError, match=r"Y\[1\] must be a real number .* got None"):
        mo.tell_many([[0.1], [0.2]], [[1.0, 2.0], [None, 1.0]])
    with pytest.raises(ValueError, match=r"Y must have one value per row of X, shape \(2, 2\)"):
        mo.tell_many([[0.1], [0.2]], [1.0, 2.0, 3.0, 4.0])
    assert mo.n_observations == 0


def test_objective_models_converge_closer_to_an_interior_front_than_one_scalarised_model():
    """DTLZ2's front lies inside the box (x_2.. = 0.5). Modelling each smooth objective and
    scalarising their posterior gets the evaluated front nearer to it than modelling the kinked
    scalarisation itself (median over 3 seeds of the front's mean distance term)."""
    models = ("objectives", "scalarized")
    d = Parallel(n_jobs=-1)(delayed(_dtlz2_distance)(model, seed) for model in models for seed in range(3))
    dist = {model: np.median(d[3 * k:3 * k + 3]) for k, model in enumerate(models)}
    assert dist["objectives"] < 0.7 * dist["scalarized"], dist


def _dtlz2_distance(model: str, seed: int) -> float:
    from hexlib.bo.testfunctions import DTLZ2

    f = DTLZ2(4)
    mo = ParEGO(f.bounds, n_objectives=2, seed=seed, model=model)
    X, _ = mo.minimize(f, 40)
    return float(np.mean(f.distance(X)))


def test_scalarised_ei_gradient_matches_finite_differences():
    f = ZDT1(3)
    mo = ParEGO(f.bounds, n_objectives=2, seed=3)
    mo.minimize(f, 14)
    mo._before_fit()
    acq, rank = mo._model_acquisition(lambda U: U, mo.X_, np.empty((0, 3)))
    np.testing.assert_allclose(rank, mo._chebyshev(mo._normalised()))
    Q = np.random.default_rng(0).random((4, 3)) * 0.8 + 0.1
    v, g = acq(Q, grad=True)
    assert_gradient(g, acq, Q)


def test_bad_model():
    with pytest.raises(ValueError, match=r"model must be one of \('objectives', 'scalarized'\); got 'x'"):
        ParEGO([[0, 1]], model="x")


def test_sobol_weights_spread_evenly_over_the_simplex():
    """Successive weights stratify the simplex (16 draws: one in each of 16 bins of w_1)."""
    W = np.array([simplex_sobol(2, i, seed=3, edge=0.0) for i in range(16)])
    np.testing.assert_allclose(W.sum(axis=1), 1.0)
    assert sorted(np.floor(W[:, 0] * 16).astype(int).tolist()) == list(range(16))
    W3 = np.array([simplex_sobol(3, i, seed=3) for i in range(8)])
    assert np.all(W3 >= 0) and np.allclose(W3.sum(axis=1), 1.0) and len(np.unique(W3, axis=0)) == 8
    np.testing.assert_array_equal(simplex_sobol(2, 5, seed=3, edge=0.0), W[5])  # a pure function of (i, seed)
    # with an edge, the draws near a vertex land on it (so both ends of the front keep being pushed out)
    E = np.array([simplex_sobol(2, i, seed=3, edge=0.1) for i in range(64)])
    assert 8 <= np.sum(np.isin(E[:, 0], (0.0, 1.0))) <= 18


def test_default_weights_are_the_sobol_sequence_not_the_lattice():
    """The 11 lattice directions cap an interior front's hypervolume; the default aims at a new one each ask."""
    f = ZDT1(3)
    mo = ParEGO(f.bounds, n_objectives=2, seed=2, n_initial=4, n_polish=1, n_candidates=64)
    seen = _weights_seen(mo, f, 8)
    assert len(seen) == 4 and mo.n_weights_ == 4
    np.testing.assert_array_equal(seen, [simplex_sobol(2, i, mo._weight_seed) for i in range(4)])
    assert not all(any(np.allclose(w, row) for row in mo.weights_) for w in seen)


def test_normalisation_by_the_front_not_by_dominated_outliers():
    """A far dominated point must not squeeze the front: a symmetric front stays symmetric."""
    mo = ParEGO([[0, 1]], n_objectives=2)
    mo.tell_many([[0.1], [0.5], [0.9]], [[0.0, 1.0], [1.0, 0.0], [0.5, 10.0]])
    s = mo.scalarize(mo.Y_, np.array([0.5, 0.5]))
    assert s[0] == pytest.approx(s[1])
    Z = mo._normalised()
    np.testing.assert_allclose(Z[:2], [[0.0, 1.0], [1.0, 0.0]])
    assert Z[2, 1] == pytest.approx(10.0)


def test_resume_keeps_the_weight_sequence(tmp_path):
    f = ZDT1(3)
    ref = ParEGO(f.bounds, n_objectives=2, seed=6, n_initial=4, n_polish=1, n_candidates=64)
    opt = ParEGO(f.bounds, n_objectives=2, seed=6, n_initial=4, n_polish=1, n_candidates=64)
    for o in (ref, opt):
        o.minimize(f, 6)
    opt.save(tmp_path / "w.npz")
    loaded = ParEGO.load(tmp_path / "w.npz")
    assert loaded.weights == "sobol" and loaded.n_weights_ == ref.n_weights_ == 2
    ref.minimize(f, 2)
    loaded.minimize(f, 2)
    np.testing.assert_array_equal(loaded.X_, ref.X_)
    np.testing.assert_array_equal(loaded.weight_, ref.weight_)


def test_range_normalisation_is_knowles_and_a_bad_choice_names_the_options():
    mo = ParEGO([[0, 1]], n_objectives=2, weights="lattice", normalize="range")
    mo.tell_many([[0.1], [0.5], [0.9]], [[0.0, 1.0], [1.0, 0.0], [0.5, 10.0]])
    np.testing.assert_allclose(mo._normalised(), [[0.0, 0.1], [1.0, 0.0], [0.5, 1.0]])
    with pytest.raises(ValueError, match=r"normalize must be one of \('front', 'range'\); got 'x'"):
        ParEGO([[0, 1]], normalize="x")
    with pytest.raises(ValueError, match=r"weights must be one of \('sobol', 'lattice'\); got 'x'"):
        ParEGO([[0, 1]], weights="x")


def test_saves_from_before_the_options_resume_as_knowles_parego(tmp_path, save_from_before):
    f = ZDT1(3)
    mo = ParEGO(f.bounds, n_objectives=2, seed=1, n_initial=4, n_polish=1, n_candidates=64)
    mo.minimize(f, 5)
    old = ParEGO.load(save_from_before(mo, "weights", "normalize"))
    new = ParEGO.load(tmp_path / "new.npz")
    assert (old.weights, old.normalize) == ("lattice", "range")
    assert (new.weights, new.normalize) == ("sobol", "front")
