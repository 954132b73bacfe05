"""Kriging on its own: fit, predict mean and standard deviation, EI."""
import numpy as np
import pytest

import egompc


def data(n=25, d=2, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.uniform(-1, 1, size=(n, d))
    y = np.sin(3 * X[:, 0]) + X[:, 1] ** 2
    return X, y


def test_ml_fit_interpolates_the_data_and_predicts_between():
    X, y = data()
    m = egompc.fit_kriging(X, y, [-1, -1], [1, 1], options={"length_scale_mode": "ml", "correlation": "matern52",
                                                             "trend": "constant"})
    assert m.length_scales.shape == (2,) and np.all(m.length_scales > 0)
    mean, sd = m.predict(X)
    assert np.allclose(mean, y, atol=1e-4)
    assert np.all(sd < 1e-2)
    q = np.array([[0.1, -0.2], [0.5, 0.5]])
    mq, sq = m.predict(q)
    truth = np.sin(3 * q[:, 0]) + q[:, 1] ** 2
    assert np.allclose(mq, truth, atol=0.1)
    assert np.all(sq > 0)


def test_c_and_fortran_ordered_queries_give_the_same_numbers():
    X, y = data()
    m = egompc.fit_kriging(X, y, [-1, -1], [1, 1], length_scales=np.array([0.7, 1.3]))
    assert np.allclose(m.length_scales, [0.7, 1.3])
    q = np.random.default_rng(1).uniform(-1, 1, size=(50, 2))
    a = m.predict(np.ascontiguousarray(q))
    b = m.predict(np.asfortranarray(q))
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_expected_improvement_is_nonnegative_and_zero_at_known_points():
    X, y = data()
    m = egompc.fit_kriging(X, y, [-1, -1], [1, 1])
    q = np.random.default_rng(2).uniform(-1, 1, size=(200, 2))
    ei = m.expected_improvement(q)
    assert ei.shape == (200,) and np.all(ei >= 0) and ei.max() > 0
    assert np.all(m.expected_improvement(X) < 1e-6)


def test_bad_inputs_are_clear_errors():
    X, y = data()
    with pytest.raises(egompc.InputError, match="rows but y has"):
        egompc.fit_kriging(X, y[:-1], [-1, -1], [1, 1])
    m = egompc.fit_kriging(X, y, [-1, -1], [1, 1])
    with pytest.raises(egompc.InputError, match="expected 2 columns, got 3"):
        m.predict(np.zeros((4, 3)))
    with pytest.raises(egompc.InputError, match="options.corelation"):
        egompc.fit_kriging(X, y, [-1, -1], [1, 1], options={"corelation": "matern52"})


def test_a_factorization_no_allowed_jitter_saves_is_a_numerical_error_not_bad_input():
    # The same point twice with different values, and the jitter capped far below what it needs.
    X = np.array([[0.1, 0.2], [0.5, 0.5], [0.5, 0.5]])
    y = np.array([1.0, 2.0, 3.0])
    with pytest.raises(egompc.NumericalError, match="not positive definite") as e:
        egompc.fit_kriging(X, y, [0, 0], [1, 1], options={"initial_jitter": 1e-18, "max_jitter": 1e-17})
    assert isinstance(e.value, RuntimeError) and not isinstance(e.value, ValueError)
    egompc.fit_kriging(X, y, [0, 0], [1, 1], options={"initial_jitter": 1e-18})  # the default cap allows it
