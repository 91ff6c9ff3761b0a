import numpy as np
import pytest

from hexlib.experiments.claims import (LEVEL, Claim, Criterion, binomial_interval, binomial_criterion, bootstrap_interval,
                                       bootstrap_criterion, claims_table, decide)


def test_the_rule_holds_fails_or_leaves_undecided_by_where_the_interval_lies():
    assert decide((1.1, 1.4), (1.0, np.inf)) == "holds"         # wholly on the holding side
    assert decide((0.5, 0.9), (1.0, np.inf)) == "fails"         # wholly on the other side
    assert decide((0.9, 1.2), (1.0, np.inf)) == "undecided"     # straddles the threshold
    assert decide((0.45, 0.7), (0.4, 0.8)) == "holds" and decide((0.7, 0.9), (0.4, 0.8)) == "undecided"
    assert decide((0.85, 0.9), (0.4, 0.8)) == "fails" and decide((0.0, 0.05), (-np.inf, 0.1)) == "holds"
    assert decide((1.1, 1.4), (1.0, np.inf), n=1) == "undecided"  # one repetition: no interval to judge
    assert decide((np.nan, np.nan), (1.0, np.inf)) == "undecided"


def _ratio_test(a, b):
    return bootstrap_criterion("median a / median b", [len(a), len(b)], lambda i, j: np.median(a[i]) / np.median(b[j]),
                          (1.0, np.inf), 1)


def test_constructed_data_give_a_clear_pass_a_clear_fail_and_a_straddle():
    rng = np.random.default_rng(0)
    base = rng.normal(1.0, 0.02, 20)
    assert _ratio_test(base * 1.3, base).verdict == "holds"
    assert _ratio_test(base * 0.7, base).verdict == "fails"
    straddle = _ratio_test(rng.normal(1.0, 0.3, 20), rng.normal(1.0, 0.3, 20))
    assert straddle.verdict == "undecided" and straddle.interval[0] < 1.0 < straddle.interval[1]


def test_the_bootstrap_is_seeded_resamples_every_group_and_covers_the_statistic():
    a = np.random.default_rng(4).normal(size=12)
    first = bootstrap_interval([12], lambda i: a[i].mean(), 1, "x")
    assert first == bootstrap_interval([12], lambda i: a[i].mean(), 1, "x")  # bit-identical
    assert first != bootstrap_interval([12], lambda i: a[i].mean(), 2, "x")  # another claim, other resamples
    assert first[0] < a.mean() < first[1]
    assert np.isnan(bootstrap_interval([1], lambda i: a[i].mean(), 1, "x")).all()  # one repetition: no interval


def test_success_rates_get_exact_binomial_intervals():
    low, high = binomial_interval(8, 10)
    assert round(low, 3) == 0.493 and round(high, 3) == 0.963  # Clopper-Pearson at 90%
    assert binomial_criterion("solved", 9, 10, (0.5, 1.0)).verdict == "holds"
    assert binomial_criterion("solved", 8, 10, (0.5, 1.0)).verdict == "undecided"
    assert binomial_criterion("solved", 1, 10, (0.5, 1.0)).verdict == "fails"
    assert LEVEL == 0.9


def test_a_claim_holds_when_every_test_holds_and_fails_when_any_fails():
    ok = Criterion("a", 1.2, (1.1, 1.3), (1.0, np.inf), 10, "m")
    near = Criterion("b", 1.05, (1.01, 1.1), (1.0, np.inf), 10, "m")
    unsure = Criterion("c", 1.0, (0.9, 1.1), (1.0, np.inf), 10, "m")
    bad = Criterion("d", 0.5, (0.4, 0.6), (1.0, np.inf), 10, "m")
    assert Claim.of(1, "", [ok, near]).verdict == "holds" and Claim.of(1, "", [ok, near]).deciding is near
    assert Claim.of(1, "", [ok, unsure]).verdict == "undecided" and Claim.of(1, "", [ok, unsure]).deciding is unsure
    claim = Claim.of(1, "text", [ok, unsure, bad])
    assert claim.verdict == "fails" and claim.deciding is bad and not claim.holds
    doc = claim.as_dict()
    assert doc["verdict"] == "fails" and doc["interval"] == [0.4, 0.6] and doc["level"] == 0.9 and len(doc["criteria"]) == 3
    assert "Claim 1 [fails]" in claims_table([claim]) and "d 0.5 [0.4, 0.6] (rule ≥ 1; fails)" in claims_table([claim])


@pytest.mark.parametrize("region, words", [((1.0, np.inf), "≥ 1"), ((-np.inf, 0.1), "≤ 0.1"), ((0.4, 0.8), "within 0.4–0.8")])
def test_a_threshold_reads_as_its_rule(region, words):
    assert Criterion("s", 0.0, (0.0, 0.0), region, 2, "m").threshold == words


def test_the_decisive_budget_reruns_only_the_notebooks_of_undecided_claims():
    from hexlib.experiments.claims import undecided_notebooks

    doc = {"claims": [{"number": 1, "notebook": "01_bo_walk", "profiles": {"authors": {"verdict": "undecided"},
                                                                          "robot": {"verdict": "holds"}}},
                      {"number": 2, "notebook": "01_bo_walk", "profiles": {"authors": {"verdict": "undecided"}}},
                      {"number": 8, "notebook": "07_maze", "profiles": {"authors": {"verdict": "fails"},
                                                                       "robot": {"verdict": "undecided"}}}]}
    assert undecided_notebooks(doc, "authors") == ["01_bo_walk"] and undecided_notebooks(doc, "robot") == ["07_maze"]


def test_a_ratio_records_its_denominator_with_an_interval_from_the_same_resamples():
    rng = np.random.default_rng(1)
    a, b = rng.normal(2.0, 0.1, 15), rng.normal(1.0, 0.1, 15)
    t = bootstrap_criterion("median a / median b", [15, 15], lambda i, j: np.median(a[i]) / np.median(b[j]),
                            (1.0, np.inf), 1, denominator=lambda i, j: np.median(b[j]))
    value, (low, high) = t.denominator
    assert value == np.median(b) and low < value < high and low > 0
    assert t.as_dict()["denominator"] == {"value": value, "interval": [low, high]}
    assert _ratio_test(a, b).denominator is None and _ratio_test(a, b).as_dict()["denominator"] is None


def test_a_claim_is_decided_by_a_test_that_has_a_statistic_before_one_that_has_none():
    """Claim 3 without a crossover in its data: the crossover's place is no number, the share of levels is."""
    nowhere = Criterion("crossover / top speed", np.nan, (0.6, 1.0), (0.4, 0.8), 5, "m", "%")
    share = Criterion("share from it on where ripple does", 0.0, (0.0, 1.0), (0.5, 1.0), 5, "m", "%")
    claim = Claim.of(3, "no crossover", [nowhere, share])
    assert claim.verdict == "undecided" and claim.deciding is share and claim.as_dict()["statistic"] == 0.0
