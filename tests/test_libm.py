import math

import numpy as np

from hexlib import libm


def test_exp_cos_sin_and_atan2_are_the_c_librarys_element_by_element():
    x = np.random.default_rng(0).uniform(-40.0, 40.0, 5000)
    y = np.random.default_rng(1).uniform(-1.0, 1.0, 5000)
    c, s = libm.cos_sin(x)
    assert np.array_equal(c, [math.cos(v) for v in x]) and np.array_equal(s, [math.sin(v) for v in x])
    assert np.array_equal(libm.exp(x / 10), [math.exp(v / 10) for v in x])
    assert np.array_equal(libm.atan2(y, x), [math.atan2(a, b) for a, b in zip(y, x)])
    assert np.array_equal(libm.expi(x), c + 1j * s)


def test_products_are_summed_left_to_right_without_blas():
    a = np.random.default_rng(2).normal(size=(7, 3))
    r = np.random.default_rng(3).normal(size=(3, 3))
    expected = np.array([[(p[0] * r[0, j] + p[1] * r[1, j]) + p[2] * r[2, j] for j in range(3)] for p in a])
    assert np.array_equal(libm.rotate_rows(a, r), expected)
    assert np.array_equal(libm.dot(a, r[:, 0]), expected[:, 0])
