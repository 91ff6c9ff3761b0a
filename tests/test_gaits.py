import numpy as np
import pytest

from hexlib import gaits


def test_the_paper_table_is_encoded():
    assert gaits.NAMED_GAITS == ("tripod", "ripple", "wave", "four-two")
    assert gaits.GAITS["tripod"].leg_phases == (0, np.pi, 0, np.pi, 0, np.pi)
    assert gaits.GAITS["four-two"].phase_vh_rad == 1.9025
    assert [g.omega_rad_s for g in gaits.GAITS.values()] == [30, 25, 30, 35]


def test_bounds_are_the_papers():
    np.testing.assert_allclose(gaits.param_bounds("tripod"), [[1, 60], [-np.pi, np.pi], [0, 1], [0, 1]])
    free = gaits.param_bounds("free")
    assert free.shape == (8, 2)
    np.testing.assert_allclose(free[2:], [[0, 2 * np.pi]] * 6)


@pytest.mark.parametrize("params, field", [
    ([0.5, 1.0, 1.0, 1.0], "omega_rad_s"),
    ([30, 4.0, 1.0, 1.0], "phase_vh_rad"),
    ([30, 1.0, -0.1, 1.0], "amp_left"),
    ([30, 1.0, 1.0, np.nan], "amp_right"),
])
def test_a_bad_value_names_its_field_and_range(params, field):
    with pytest.raises(ValueError, match=rf"{field} must be a finite number in \["):
        gaits.check_params("tripod", params)


def test_wrong_length_and_unknown_gait():
    with pytest.raises(ValueError, match="must have length 4"):
        gaits.check_params("tripod", [30, 1.0])
    with pytest.raises(ValueError, match="must have length 8"):
        gaits.check_params("free", [30, 1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match="gait must be one of tripod, ripple, wave, four-two, free"):
        gaits.check_params("trot", [30, 1.0, 1.0, 1.0])


def test_free_gait_defaults_to_tripod_phases():
    p = gaits.default_params("free")
    assert p.shape == (8,)
    np.testing.assert_allclose(p[2:], gaits.GAITS["tripod"].leg_phases)


@pytest.mark.parametrize("params", [{"omega": 30}, [30, 1.0, 1.0, 1j], "30 1 1 1", [30, "1", 1, 1], [[30, 1], [1]]],
                         ids=["dict", "complex", "str", "str-item", "ragged"])
def test_params_that_are_not_real_numbers_are_a_value_error(params):
    with pytest.raises(ValueError, match="params must be real numbers"):
        gaits.check_params("tripod", params)
