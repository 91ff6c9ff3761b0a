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
    with warnings.catch_warnings():
        warnings.simplefilter("error", NoisyBestWarning)
        opt.minimize(f, 8)  # returns both: nothing to warn about
    with pytest.warns(NoisyBestWarning, match=r"lowest noisy observation.*recommend\(\)"):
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
    buf = io.BytesIO()
    ei.save(buf)
    back = BayesOpt.load(io.BytesIO(buf.getvalue())).gp_
    assert back.noise_prior == (-8.0, 2.0) and back.noise_bounds == (1e-8, 1.0)


def test_a_save_from_before_the_noise_free_prior_continues_under_the_prior_it_had():
    """A save without the noise model (hexlib before issue 20, when every GP had LogNormal(-4, 1) and
    floor 1e-6) loads with that prior, so the run continues as it would have."""
    import io
    import json

    from hexlib.bo.gp import NOISY_BOUNDS, NOISY_PRIOR

    opt = BayesOpt([[0, 1], [0, 1]], seed=0)
    opt.minimize(lambda x: float(np.sum((x - 0.3) ** 2)), 12)
    buf = io.BytesIO()
    opt.save(buf)
    arrays = dict(np.load(io.BytesIO(buf.getvalue()), allow_pickle=False))
    meta = json.loads(str(arrays["meta"]))
    del meta["gp"]["noise_prior"], meta["gp"]["noise_bounds"]
    arrays["meta"] = np.array(json.dumps(meta))
    old = io.BytesIO()
    np.savez(old, **arrays)
    back = BayesOpt.load(io.BytesIO(old.getvalue()))
    assert back.gp_.noise_prior == NOISY_PRIOR and back.gp_.noise_bounds == NOISY_BOUNDS


@pytest.mark.parametrize("bad", [{"noise_prior": (-8.0, 0.0)}, {"noise_prior": (np.nan, 1.0)}, {"noise_prior": (1.0,)},
                                 {"noise_bounds": (0.0, 1.0)}, {"noise_bounds": (1.0, 1e-3)}])
def test_a_noise_model_out_of_range_is_refused_where_it_arrives(bad):
    from hexlib.bo.gp import GPSurrogate

    with pytest.raises(ValueError, match="noise_prior|noise_bounds"):
        GPSurrogate(**bad)


def test_a_save_whose_noise_model_is_out_of_range_is_refused_on_load():
    """The load path validates the saved noise model as the constructor does (one NoiseModel, one check)."""
    import io
    import json

    opt = BayesOpt([[0, 1], [0, 1]], seed=0, acquisition="nei")
    opt.minimize(lambda x: float(np.sum((x - 0.3) ** 2)), 11)
    buf = io.BytesIO()
    opt.save(buf)
    arrays = dict(np.load(io.BytesIO(buf.getvalue()), allow_pickle=False))
    meta = json.loads(str(arrays["meta"]))
    meta["gp"]["noise_bounds"] = [1e-3, 1e-6]
    arrays["meta"] = np.array(json.dumps(meta))
    bad = io.BytesIO()
    np.savez(bad, **arrays)
    with pytest.raises(ValueError, match="noise_bounds must be"):
        BayesOpt.load(io.BytesIO(bad.getvalue()))


def test_under_nei_the_signal_prior_has_its_mode_at_the_unit_variance_and_a_save_keeps_it():
    """Noisy EI's GP puts the mode of its signal-variance prior at the standardised outputs' unit variance
    (issue 28: at the default's 0.57 its proposals stayed near the incumbent); the default keeps location 0,
    and a save from before the option loads with location 0."""
    import io
    import json

    from hexlib.bo.gp import HyperPrior

    nei, ei = BayesOpt([[0, 1]], acquisition="nei"), BayesOpt([[0, 1]])
    mode = HyperPrior(1, nei.gp_.signal_scale, signal_loc=nei.gp_.signal_loc).mode()[0]
    assert np.exp(mode) == pytest.approx(1.0, abs=1e-12)
    assert ei.gp_.signal_loc == 0.0 and np.exp(ei.gp_.prior(1).mode()[0]) == pytest.approx(np.exp(-0.75**2))
    buf = io.BytesIO()
    nei.save(buf)
    assert BayesOpt.load(io.BytesIO(buf.getvalue())).gp_.signal_loc == nei.gp_.signal_loc
    arrays = dict(np.load(io.BytesIO(buf.getvalue()), allow_pickle=False))
    meta = json.loads(str(arrays["meta"]))
    del meta["gp"]["signal_loc"]
    arrays["meta"] = np.array(json.dumps(meta))
    old = io.BytesIO()
    np.savez(old, **arrays)
    assert BayesOpt.load(io.BytesIO(old.getvalue())).gp_.signal_loc == 0.0
