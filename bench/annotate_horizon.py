"""Annotate the sea horizon of a photo: a person gives the line roughly, the tool proposes the
sky-sea step near it column by column, and the person confirms it on magnified crops.

    python -m bench.annotate_horizon shore_v3.jpeg --seed 100,194 1180,172 --sheet /tmp/v3.png
    python -m bench.annotate_horizon shore_v3.jpeg --sheet /tmp/v3.png --write   # seed: the annotation on file

1. The seed is the person's reading: two or more (column, row) points on the horizon, clicked
   or read off a crop, or the points already on file.
2. Every ``--step`` columns the tool takes the mean of the 11 columns about it, smooths it down
   the column (Gaussian, 1 px) and finds the steepest step from the sky's brightness to the sea's
   within ``--reach`` rows of the seed, to a tenth of a pixel (parabola through the peak).
   This is the plain column-gradient reading a person makes on a crop, not the app's detector.
3. A point more than 2 px from a quadratic through the others, or whose step is weaker than a
   third of the median, is left out and its column marked not visible (a pole, a ship, glare).
   The quadratic allows the bow a lens's distortion gives the horizon.
4. The sheet shows 4x crops along the width with the seed (green) and the proposed points
   (yellow; left out: red), rows ticked every 5 px; the person looks at it, and ``--write``
   records the quadratic through the kept points at their columns, and the visible column ranges,
   in bench/horizon_photos.json.
"""

import argparse
import json
import sys
from pathlib import Path

import cv2
import numpy as np

from bench.photos import ANNOTATIONS

HALF_WIDTH_PX = 5


def propose(grey: np.ndarray, seed_px: np.ndarray, step_px: int = 20, reach_px: int = 8):
    """Column-gradient horizon points near the seed polyline.

    Returns
    -------
    tuple of ndarray
        (columns, rows, kept): the proposed points [px] and which survive the outlier test.
    """
    h, w = grey.shape
    img = cv2.GaussianBlur(grey.astype(np.float32), (0, 0), 1.0)
    cols = np.arange(step_px // 2, w - HALF_WIDTH_PX, step_px)
    seed_rows = np.interp(cols, seed_px[:, 0], seed_px[:, 1])
    sky_minus_sea = []
    rows, strength = [], []
    for c, r in zip(cols, seed_rows):
        r0 = int(round(r))
        lo, hi = max(1, r0 - reach_px - 1), min(h - 2, r0 + reach_px + 1)
        profile = img[lo : hi + 2, max(0, c - HALF_WIDTH_PX) : c + HALF_WIDTH_PX + 1].mean(axis=1)
        sky = img[max(0, r0 - 25) : max(1, r0 - 10), max(0, c - HALF_WIDTH_PX) : c + HALF_WIDTH_PX + 1].mean()
        sea = img[r0 + 10 : r0 + 25, max(0, c - HALF_WIDTH_PX) : c + HALF_WIDTH_PX + 1].mean()
        sign = 1.0 if sky >= sea else -1.0
        fall = -np.diff(profile) * sign
        i = int(np.argmax(fall[1:-1])) + 1
        den = fall[i - 1] - 2.0 * fall[i] + fall[i + 1]
        offset = 0.5 * (fall[i - 1] - fall[i + 1]) / den if den < 0 else 0.0
        rows.append(lo + i + 0.5 + offset)
        strength.append(fall[i])
        sky_minus_sea.append(sky - sea)
    return _kept(cols, np.asarray(rows), np.asarray(strength), w)


def propose_departure(grey: np.ndarray, seed_px: np.ndarray, step_px: int = 20, reach_px: int = 8):
    """First-departure-from-the-sky horizon points near the seed polyline, for glitter up to the horizon.

    Where glints make the sea both brighter and darker than the sky, and a haze band lies between,
    the steepest step of :func:`propose` is often inside the glitter. Here, in the mean of the 21
    columns about each point, the sky is the 10 rows from ``reach_px`` + 10 to ``reach_px`` above
    the seed, and going down from there the first row whose brightness departs from the sky's by
    more than 3 grey levels, or whose texture (mean |Laplacian| of the log grey level) is more than
    five times the sky's, is the first row of the sea; the point is half a row above it (the edge
    between two rows). This is where a person sees the sky stop on a crop. The strength is the
    texture below over the sky's.

    Returns
    -------
    tuple of ndarray
        (columns, rows, kept) as :func:`propose`. [px]
    """
    h, w = grey.shape
    img = grey.astype(np.float32)
    lap = np.abs(cv2.Laplacian(np.log1p(img), cv2.CV_32F, ksize=3))
    cols = np.arange(step_px // 2, w - HALF_WIDTH_PX, step_px)
    seed_rows = np.interp(cols, seed_px[:, 0], seed_px[:, 1])
    rows, strength = [], []
    for c, r in zip(cols, seed_rows):
        r0 = int(round(r))
        span = slice(max(0, c - 2 * HALF_WIDTH_PX), c + 2 * HALF_WIDTH_PX + 1)
        column, texture = img[:, span].mean(axis=1), lap[:, span].mean(axis=1)
        top = max(0, r0 - reach_px - 10)
        sky, sky_texture = column[top : top + 10].mean(), texture[top : top + 10].mean() + 1e-3
        lo = top + 10
        departs = (np.abs(column[lo : r0 + 2 * reach_px] - sky) > 3.0) | (texture[lo : r0 + 2 * reach_px] > 5.0 * sky_texture)
        first = lo + int(np.argmax(departs)) if departs.any() else r0
        rows.append(first - 0.5)
        strength.append(float(texture[first : first + 10].mean() / sky_texture))
    return _kept(cols, np.asarray(rows), np.asarray(strength), w)


def _kept(cols, rows, strength, w):
    kept = strength > np.median(strength) / 3.0
    for _ in range(3):
        u = (cols - (w - 1) / 2.0) / ((w - 1) / 2.0)
        coef = np.polyfit(u[kept], rows[kept], 2)
        kept = (np.abs(rows - np.polyval(coef, u)) <= 2.0) & (strength > np.median(strength) / 3.0)
    return cols.astype(float), rows, kept


def visible_ranges(cols: np.ndarray, kept: np.ndarray, step_px: int) -> list[list[int]]:
    """Column ranges [first, last] over which the kept points run without a gap of two steps. [px]"""
    ranges, start, prev = [], None, None
    for c, k in zip(cols, kept):
        if k and start is None:
            start = c
        if k:
            prev = c
        if not k and start is not None and c - prev >= 2 * step_px:
            ranges.append([int(start), int(prev)])
            start = None
    if start is not None:
        ranges.append([int(start), int(prev)])
    return ranges


def sheet(image: np.ndarray, seed_px: np.ndarray, cols, rows, kept, path: Path, zoom: int = 4) -> None:
    """Crops 80 px wide and 32 px high along the width, magnified, with the seed and the proposed points."""
    h, w = image.shape[:2]
    tiles = []
    for c in np.linspace(40, w - 41, 8).astype(int):
        r = int(round(np.interp(c, seed_px[:, 0], seed_px[:, 1])))
        top = int(np.clip(r - 16, 0, h - 32))
        crop = image[top : top + 32, c - 40 : c + 40]
        crop = cv2.createCLAHE(2.0, (2, 2)).apply(cv2.cvtColor(crop, cv2.COLOR_BGR2GRAY)) if crop.ndim == 3 else crop
        big = cv2.cvtColor(cv2.resize(crop, None, fx=zoom, fy=zoom, interpolation=cv2.INTER_NEAREST), cv2.COLOR_GRAY2BGR)
        for x in range(c - 40, c + 40, 2):
            y = np.interp(x, seed_px[:, 0], seed_px[:, 1])
            cv2.circle(big, (int((x - c + 40.5) * zoom), int((y - top + 0.5) * zoom)), 1, (0, 200, 0), -1)
        for x, y, k in zip(cols, rows, kept):
            if c - 40 <= x < c + 40:
                cv2.drawMarker(
                    big,
                    (int((x - c + 40.5) * zoom), int((y - top + 0.5) * zoom)),
                    (0, 255, 255) if k else (0, 0, 255),
                    cv2.MARKER_CROSS,
                    9,
                    1,
                )
        for k in range(0, 32, 5):
            cv2.line(big, (0, int((k + 0.5) * zoom)), (6, int((k + 0.5) * zoom)), (255, 255, 0), 1)
        cv2.putText(big, f"col {c}, rows {top}-{top + 31}", (8, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 255, 255), 1)
        tiles.append(big)
    grid = np.vstack([np.hstack(tiles[i : i + 4]) for i in range(0, 8, 4)])
    cv2.imwrite(str(path), grid)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file")
    parser.add_argument("--seed", nargs="*", help="col,row points on the horizon; default the annotation on file")
    parser.add_argument("--step", type=int, default=20)
    parser.add_argument("--reach", type=int, default=8)
    parser.add_argument(
        "--cue", choices=("gradient", "departure"), default="gradient", help="departure: for glitter up to the horizon"
    )
    parser.add_argument("--sheet", type=Path)
    parser.add_argument("--write", action="store_true", help="record the proposed points in bench/horizon_photos.json")
    args = parser.parse_args(argv)
    annotations = json.loads(ANNOTATIONS.read_text())
    entry = next(e for e in annotations["photos"] if e["file"] == args.file)
    image = cv2.imread(str(Path(annotations["photos_dir"]) / args.file))
    seed = (
        np.array([[float(v) for v in s.split(",")] for s in args.seed])
        if args.seed
        else np.asarray(entry["points_px"], dtype=float)
    )
    seed = seed[np.argsort(seed[:, 0])]
    if args.cue == "departure":
        cols, rows, kept = propose_departure(cv2.cvtColor(image, cv2.COLOR_BGR2GRAY), seed, args.step, args.reach)
    else:
        cols, rows, kept = propose(cv2.cvtColor(image, cv2.COLOR_BGR2GRAY), seed, args.step, args.reach)
    if args.sheet:
        sheet(image, seed, cols, rows, kept, args.sheet)
    u = (cols - 639.5) / 639.5
    bow = np.polyfit(u[kept], rows[kept], 2)[0]
    print(
        f"{args.file}: {kept.sum()} of {len(cols)} points kept, bow {bow:+.1f} px over the half-width, "
        f"visible {visible_ranges(cols, kept, args.step)}"
    )
    if args.write:
        # the person's line is the smooth curve through the confirmed points, not each point's scatter
        smooth = np.polyval(np.polyfit(u[kept], rows[kept], 2), u)
        entry["points_px"] = [[float(c), round(float(r), 1)] for c, r, k in zip(cols, smooth, kept) if k]
        entry["visible_columns_px"] = visible_ranges(cols, kept, args.step)
        ANNOTATIONS.write_text(json.dumps(annotations, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
