"""What a lab Monte Carlo run says: each detector's statistics over its images, the run's result,
and the Monte Carlo's own uncertainty of a sigma (:func:`std_standard_error`, :func:`added_sigma`)."""

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class MethodStats:
    """One detector over a Monte Carlo run; errors are detected minus true. [rad], times [ms].

    A paired run (``monte_carlo(..., paired=True)``) also renders every image without the plan's
    field errors: ``base_errors_rad`` and ``base_pitch_errors_rad`` are those images' errors (for
    the images where both were found), ``field_std_rad`` and ``field_pitch_std_rad`` what the field
    errors alone add to beta's and the pitch's sigma (:func:`added_sigma`; NaN unpaired).
    """

    method: str
    n_ok: int
    n_failed: int
    bias_rad: float
    std_rad: float
    rms_rad: float
    mean_sigma_rad: float
    pitch_bias_rad: float
    pitch_std_rad: float
    detect_ms: float
    errors_rad: np.ndarray = field(repr=False)
    pitch_errors_rad: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    field_std_rad: float = math.nan
    field_pitch_std_rad: float = math.nan
    paired_errors_rad: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    paired_pitch_errors_rad: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    base_errors_rad: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    base_pitch_errors_rad: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)


@dataclass(frozen=True)
class MonteCarloResult:
    """Per-method statistics beside eq. (3) for the rendered camera.

    ``analytic_m_beta_rad``: eq. (3) with the paper's one-pixel errors; ``width_px``/``height_px``:
    the rendered size; ``render_ms``/``edges_ms``: mean time per image to render and to find the edge
    points all methods share (of the image with the field errors, in a paired run); ``wall_s``: the
    whole run; ``cancelled``: stopped early, statistics over ``n_done`` images.
    """

    n_requested: int
    n_done: int
    seed: int
    workers: int
    cancelled: bool
    methods: dict[str, MethodStats]
    analytic_m_beta_rad: float
    width_px: int
    height_px: int
    wave_amplitude_px: float
    render_ms: float
    edges_ms: float
    wall_s: float


def std_standard_error(values) -> float:
    """Standard error of a sample standard deviation: the Monte Carlo's own uncertainty of a sigma.

    Returns
    -------
    float
        s sqrt((kurtosis - 1) / (4 n)), the delta method on the sample variance with its sample
        kurtosis; s / sqrt(2 n) for normal errors. NaN below three values. [unit of values]
    """
    x = np.asarray(values, dtype=float)
    if x.size < 3:
        return math.nan
    d = x - x.mean()
    m2 = float(np.mean(d**2))
    if m2 <= 0.0:
        return 0.0
    kurtosis = float(np.mean(d**4)) / m2**2
    return float(x.std(ddof=1) * math.sqrt(max(kurtosis - 1.0, 0.0) / (4.0 * x.size)))


def added_sigma(with_errors, without) -> tuple[float, float]:
    """What some errors add to a standard deviation, from images rendered with and without them.

    Parameters
    ----------
    with_errors, without : array_like
        The errors of the same images (attitude, waves, noise) with and without them.

    Returns
    -------
    tuple of float
        sqrt(var(with) - var(without)) and its standard error (the delta method on the mean of the
        paired differences of squared deviations); (0, the standard error's scale) where the
        variance does not grow. NaN below three pairs.

    Notes
    -----
    Not the standard deviation of the paired differences: where the errors move the edge by more
    than a pixel the images' sub-pixel errors decorrelate, and the differences would count them
    twice. The difference of the variances is unbiased either way; the pairing only narrows it.
    """
    a, b = np.asarray(with_errors, dtype=float), np.asarray(without, dtype=float)
    if a.size < 3:
        return math.nan, math.nan
    q = (a - a.mean()) ** 2 - (b - b.mean()) ** 2
    gain = float(q.mean()) * a.size / (a.size - 1)
    se = float(q.std(ddof=1)) / math.sqrt(a.size)
    if gain <= 0.0:
        return 0.0, math.sqrt(se)
    sigma = math.sqrt(gain)
    return sigma, se / (2.0 * sigma)


def statistics(method: str, rows: list[dict]) -> MethodStats:
    """One detector's :class:`MethodStats` from a run's rows (one per image, as the core's chunks give them)."""
    values = np.array([r[method] for r in rows], dtype=float).reshape(-1, 5)
    ok = np.isfinite(values[:, 0])
    err, sig, pitch = values[ok, 0], values[ok, 1], values[ok, 2]
    both = ok & np.isfinite(values[:, 3])
    on_beta, on_pitch, off_beta, off_pitch = values[both, 0], values[both, 2], values[both, 3], values[both, 4]
    nan = math.nan
    return MethodStats(
        method=method,
        n_ok=int(ok.sum()),
        n_failed=int((~ok).sum()),
        bias_rad=float(err.mean()) if err.size else nan,
        std_rad=float(err.std(ddof=1)) if err.size > 1 else nan,
        rms_rad=float(np.sqrt(np.mean(err**2))) if err.size else nan,
        mean_sigma_rad=float(np.nanmean(sig)) if np.any(np.isfinite(sig)) else nan,
        pitch_bias_rad=float(pitch.mean()) if pitch.size else nan,
        pitch_std_rad=float(pitch.std(ddof=1)) if pitch.size > 1 else nan,
        detect_ms=1e3 * float(np.mean([r[method + "_time"] for r in rows])) if rows else nan,
        errors_rad=err,
        pitch_errors_rad=pitch,
        field_std_rad=added_sigma(on_beta, off_beta)[0],
        field_pitch_std_rad=added_sigma(on_pitch, off_pitch)[0],
        paired_errors_rad=on_beta,
        paired_pitch_errors_rad=on_pitch,
        base_errors_rad=off_beta,
        base_pitch_errors_rad=off_pitch,
    )
