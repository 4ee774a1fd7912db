"""The uncertainty engine shared by every analysis: Gauss propagation and Monte Carlo.

Inputs are named; each has a standard error and, optionally, a correlation with another input.
Everything broadcasts, so a whole curve of results is one call.
"""

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

Correlations = Mapping[tuple[str, str], float]


@dataclass(frozen=True)
class Propagation:
    """Result of a Gauss propagation.

    ``components[name]`` is |d y / d x| m_x, the error y would have from that input alone (the
    paper's "component"); ``contribution_pct[name]`` is that input's share of the variance of y,
    cross terms with correlated inputs split equally between the pair, so the shares add to 100.
    """

    total: np.ndarray
    components: dict[str, np.ndarray]
    contribution_pct: dict[str, np.ndarray]


def _rho(correlations: Correlations | None, a: str, b: str) -> float:
    if a == b:
        return 1.0
    if not correlations:
        return 0.0
    return float(correlations.get((a, b), correlations.get((b, a), 0.0)))


def gauss_propagation(
    partials: Mapping[str, np.ndarray],
    sigmas: Mapping[str, np.ndarray],
    correlations: Correlations | None = None,
) -> Propagation:
    """First-order (Gauss) propagation of input errors to an output.

    Parameters
    ----------
    partials : mapping of name to array_like
        Partial derivatives d y / d x_i, in output units per input unit.
    sigmas : mapping of name to array_like
        Standard (mean) errors m_i of the inputs, in input units.
    correlations : mapping of (name, name) to float, optional
        Correlation coefficients between pairs of inputs; absent pairs are independent.

    Returns
    -------
    Propagation
        m_y = sqrt(sum_ij rho_ij (dy/dx_i m_i)(dy/dx_j m_j)), its components and their shares.
    """
    names = list(partials)
    signed, covar_row, variance = _variance(partials, sigmas, correlations)
    total = np.sqrt(np.maximum(variance, 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        per_variance = np.where(variance > 0, 100.0 / variance, 0.0)
    shares = {n: signed[n] * covar_row[n] * per_variance for n in names}
    return Propagation(total=total, components={n: np.abs(signed[n]) for n in names}, contribution_pct=shares)


def gauss_sigma(
    partials: Mapping[str, np.ndarray],
    sigmas: Mapping[str, np.ndarray],
    correlations: Correlations | None = None,
) -> np.ndarray:
    """The total m_y of :func:`gauss_propagation` alone (the same numbers, without components and shares)."""
    return np.sqrt(np.maximum(_variance(partials, sigmas, correlations)[2], 0.0))


def gauss_components(partials: Mapping[str, np.ndarray], sigmas: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The components |dy/dx_i| m_i of :func:`gauss_propagation` alone (the same numbers, without the total)."""
    return {n: np.abs(s) for n, s in _signed(partials, sigmas).items()}


def _signed(partials, sigmas):
    return {n: np.asarray(partials[n], dtype=float) * np.asarray(sigmas[n], dtype=float) for n in partials}


def _variance(partials, sigmas, correlations):
    """Signed terms dy/dx_i m_i, their covariance rows sum_j rho_ij (dy/dx_j m_j), and the variance of y."""
    names = list(partials)
    signed = _signed(partials, sigmas)
    if correlations:
        covar_row = {n: sum(_rho(correlations, n, m) * signed[m] for m in names) for n in names}
    else:  # independent inputs: each row of the covariance is the input's own term (the same sums, n instead of n^2)
        covar_row = signed
    return signed, covar_row, sum(signed[n] * covar_row[n] for n in names)


def correlated_normals(
    names: list[str],
    sigmas: Mapping[str, float],
    correlations: Correlations | None,
    samples: int,
    rng: np.random.Generator,
) -> dict[str, np.ndarray]:
    """Zero-mean normal deviates with the given standard errors and correlations.

    The covariance square root comes from an eigen-decomposition, so a correlation of exactly 1
    (a singular covariance) is allowed.
    """
    return _correlate(names, sigmas, correlations, rng.standard_normal((samples, len(names))))


def _correlate(names: list[str], sigmas: Mapping[str, float], correlations: Correlations | None, z: np.ndarray):
    """Independent standard normals ``z`` (samples x inputs) turned into the inputs' correlated deviates."""
    return _scale(names, sigmas, z @ _root(_correlation(names, correlations)).T)


def _scale(names: list[str], sigmas: Mapping[str, float], unit: np.ndarray) -> dict[str, np.ndarray]:
    return {n: unit[:, i] * float(sigmas[n]) for i, n in enumerate(names)}


def _correlation(names: list[str], correlations: Correlations | None) -> tuple[tuple[float, ...], ...]:
    return tuple(tuple(_rho(correlations, a, b) for b in names) for a in names)


def _root(correlation: tuple[tuple[float, ...], ...]) -> np.ndarray:
    """A square root of the correlation matrix by eigen-decomposition (a correlation of 1 allowed)."""
    eigval, eigvec = np.linalg.eigh(np.array(correlation))
    return eigvec * np.sqrt(np.clip(eigval, 0.0, None))


KEPT_DRAWS = 250_000
"""Largest seeded draw (samples x inputs) kept by :func:`_kept_deviates`: 2 MB each, eight kept, so a page's
Monte Carlo checks (10 000 x 4 for the horizon, 20 000 x 2 for the celestial calibration) are drawn once per
process while a one-off request of a million samples is not held in memory. A memory bound, not physics."""


@lru_cache(maxsize=8)
def _kept_deviates(seed: int, samples: int, correlation: tuple[tuple[float, ...], ...]) -> np.ndarray:
    """Unit deviates with the given correlation matrix from the standard normals a generator seeded ``seed``
    draws first, as a read-only array: every Monte Carlo of the same seed, size and correlations draws
    the same numbers, so they are drawn (and correlated) once."""
    z = np.random.default_rng(seed).standard_normal((samples, len(correlation))) @ _root(correlation).T
    z.flags.writeable = False
    return z


def monte_carlo(
    function: Callable[..., np.ndarray],
    means: Mapping[str, float],
    sigmas: Mapping[str, float],
    correlations: Correlations | None = None,
    samples: int = 100_000,
    seed: int | None = 0,
) -> tuple[float, float]:
    """Empirical mean and standard deviation of ``function(**inputs)`` over sampled inputs.

    Parameters
    ----------
    function : callable
        Takes the inputs by name as arrays and returns an array of outputs.
    means, sigmas : mapping of name to float
        Mean value and standard error of each input.
    samples : int
        Number of draws.
    seed : int, optional
        Seed of the generator, for reproducible runs; a seeded draw of up to :data:`KEPT_DRAWS` numbers is
        drawn once and reused (the same numbers a fresh generator would give).
    """
    names = list(means)
    if seed is not None and samples * len(names) <= KEPT_DRAWS:
        deviates = _scale(names, sigmas, _kept_deviates(seed, samples, _correlation(names, correlations)))
    else:
        deviates = correlated_normals(names, sigmas, correlations, samples, np.random.default_rng(seed))
    y = function(**{n: means[n] + deviates[n] for n in names})
    return float(np.mean(y)), float(np.std(y, ddof=1))
