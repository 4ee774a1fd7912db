"""The uncertainty engine's Monte Carlo: a seeded draw kept between calls gives the numbers of a fresh generator."""

import numpy as np
import pytest

from app.models import uncertainty


def _fresh(seed, samples, rho):
    """The same Monte Carlo written out with its own generator: y = a + 2 b, a and b correlated rho."""
    z = np.random.default_rng(seed).standard_normal((samples, 2))
    corr = np.array([[1.0, rho], [rho, 1.0]])
    eigval, eigvec = np.linalg.eigh(corr)
    z = z @ (eigvec * np.sqrt(np.clip(eigval, 0.0, None))).T
    y = (1.0 + 0.1 * z[:, 0]) + 2.0 * (3.0 + 0.2 * z[:, 1])
    return float(np.mean(y)), float(np.std(y, ddof=1))


# kept below the bound (and reused on the second call); drawn every time above it (two inputs)
@pytest.mark.parametrize("samples", [1_000, uncertainty.KEPT_DRAWS // 2 + 1])
@pytest.mark.parametrize("rho", [0.0, 0.6])
def test_kept_draws_equal_a_fresh_generator(samples, rho):
    args = ({"a": 1.0, "b": 3.0}, {"a": 0.1, "b": 0.2}, {("a", "b"): rho})
    for _ in range(2):
        got = uncertainty.monte_carlo(lambda a, b: a + 2.0 * b, *args, samples=samples, seed=7)
        assert got == _fresh(7, samples, rho)


def test_kept_draws_are_read_only_and_an_unseeded_run_draws_afresh():
    kept = uncertainty._kept_deviates(11, 500, ((1.0, 0.2), (0.2, 1.0)))
    assert not kept.flags.writeable
    with pytest.raises(ValueError):
        kept[0, 0] = 0.0
    runs = {uncertainty.monte_carlo(lambda a: a, {"a": 0.0}, {"a": 1.0}, samples=500, seed=None)[1] for _ in range(3)}
    assert len(runs) == 3


@pytest.mark.parametrize("correlations", [None, {("a", "b"): -0.4}])
def test_the_total_and_the_components_alone_are_those_of_the_full_propagation(correlations):
    rng = np.random.default_rng(5)
    partials = {"a": rng.normal(size=(4, 1)), "b": 2.0, "c": rng.normal(size=3)}
    sigmas = {"a": 0.3, "b": rng.uniform(0.1, 1.0, size=(4, 3)), "c": 1e-3}
    full = uncertainty.gauss_propagation(partials, sigmas, correlations)
    assert np.array_equal(uncertainty.gauss_sigma(partials, sigmas, correlations), full.total)
    parts = uncertainty.gauss_components(partials, sigmas)
    assert list(parts) == ["a", "b", "c"] and all(np.array_equal(parts[n], full.components[n]) for n in parts)
    # and the total is the components' quadrature sum where nothing is correlated (an independent check)
    if correlations is None:
        assert np.allclose(full.total, np.sqrt(sum(v**2 for v in parts.values())), rtol=1e-14)
