"""A check of the glitter frames' annotations that does not read their horizon: the same view's
clean frames, registered on the fixed scene below the horizon.

The shore camera of the shared photos returns to a few fixed views (the breakwater, the pole and
the beach in the same place): its clean frames of one view put the horizon on the same rows to a
few tenths of a pixel. A frame whose horizon is hard to read (glitter up to it, haze over it) can be
registered on what does not move - the beach, the breakwater, the pole - against the clean frames
of its view; their horizon, moved with the registration, is where that frame's horizon would be if
the dip and the lens were the same. It is not ground truth (a dip anomaly moves the horizon and not
the beach, and the registration of a glittering frame is weaker), but it is independent of any
reading of the edge, so it says how far the read edge may be from the horizon.

For each frame: the clean frames it registers best on (ECC, translation, on the gradient magnitude
below the horizon); for a clean frame, the prediction from the other clean frames of its view
against its own annotation (how good the method is); for the others, the read annotation and the
line sea_sky answers against the prediction, at the visible columns.

    python -m bench.same_view [--views 3]

Nothing here asserts: the table is read by people.
"""

import argparse
import sys
from pathlib import Path

import cv2
import numpy as np

from app.models.horizon_detect import HorizonNotFound, detect, undistort_points
from bench.photos import annotated_points, geometry, load

MIN_CORRELATION = 0.15
"""ECC correlation below which two frames are not taken for the same view. [-]"""
SAME_VIEW_PX = 2.0
"""Largest median distance between the horizons two registered clean frames predict for them to be
taken for one view: the clean frames of a view agree within 1 px. [px]"""
SCENE_MARGIN_PX = 8
"""Rows below the annotated horizon where the registered scene starts. [px]"""


def _gradient(image: np.ndarray) -> np.ndarray:
    grey = cv2.GaussianBlur(cv2.cvtColor(image, cv2.COLOR_BGR2GRAY).astype(np.float32), (0, 0), 1.5)
    magnitude = cv2.magnitude(cv2.Sobel(grey, cv2.CV_32F, 1, 0), cv2.Sobel(grey, cv2.CV_32F, 0, 1))
    return magnitude / (float(magnitude.mean()) + 1e-6)


def _horizon_rows(entry: dict, width: int) -> np.ndarray:
    pts = np.asarray(entry["points_px"], dtype=float)
    return np.interp(np.arange(width, dtype=float), pts[:, 0], pts[:, 1])


def register(reference: np.ndarray, frame: np.ndarray, mask: np.ndarray) -> tuple[float, float, float] | None:
    """(correlation, dx, dy) moving the reference's pixels onto the frame's, or None where ECC fails. [-, px, px]"""
    warp = np.eye(2, 3, dtype=np.float32)
    criteria = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 200, 1e-5)
    try:
        cc, warp = cv2.findTransformECC(reference, frame, warp, cv2.MOTION_TRANSLATION, criteria, mask, 5)
    except cv2.error:
        return None
    return float(cc), float(warp[0, 2]), float(warp[1, 2])


def predicted_rows(clean: dict, shift: tuple[float, float], width: int) -> np.ndarray:
    """The clean frame's annotated horizon moved by the registration (dx, dy), at every column. [px]"""
    dx, dy = shift
    cols = np.arange(width, dtype=float)
    return np.interp(cols, cols + dx, _horizon_rows(clean, width) + dy)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--views", type=int, default=3, help="clean frames of the view each prediction averages")
    args = parser.parse_args(argv)
    annotations = load()
    photos_dir = Path(annotations["photos_dir"])
    if not photos_dir.is_dir():
        print(f"the photos are not on this machine: {photos_dir}")
        return 1
    g = geometry(annotations)
    entries = annotations["photos"]
    images = {e["file"]: cv2.imread(str(photos_dir / e["file"])) for e in entries}
    grads = {f: _gradient(im) for f, im in images.items()}
    # the frames read column by column; the others (glitter, a line drawn over the source) carry a note
    clean = [e for e in entries if not e["note"]]
    print(f"# {len(entries)} photos, {len(clean)} clean: each frame against the clean frames of its view")
    print("error: largest distance along the column from the prediction over the visible columns; bias: its median [px]\n")
    print(f"{'photo':16} {'kind':8} {'refs':12} {'cc':>5} {'dy':>6} {'annotation':>17} {'sea_sky':>17}")
    for entry in entries:
        h, w = images[entry["file"]].shape[:2]
        rows = _horizon_rows(entry, w)
        mask = np.zeros((h, w), np.uint8)
        for c in range(w):
            mask[min(h - 1, int(rows[c]) + SCENE_MARGIN_PX) :, c] = 255
        found = []
        for ref in clean:
            if ref["file"] == entry["file"]:
                continue
            r = register(grads[ref["file"]], grads[entry["file"]], mask)
            if r is not None and r[0] >= MIN_CORRELATION:
                found.append((r[0], ref, r[1], r[2]))
        kind = "clean" if entry in clean else "noted"
        if not found:
            print(f"{entry['file']:16} {kind:8} no clean frame of the same view registers (ECC correlation < {MIN_CORRELATION})")
            continue
        found.sort(key=lambda t: -t[0])
        # the best-registered clean frame, and those after it that put the horizon on the same rows
        # (a frame of another view may register weakly too)
        first = predicted_rows(found[0][1], found[0][2:], w)
        best = [t for t in found if abs(np.median(predicted_rows(t[1], t[2:], w) - first)) <= SAME_VIEW_PX][: args.views]
        prediction = np.mean([predicted_rows(ref, (dx, dy), w) for _, ref, dx, dy in best], axis=0)
        pts = annotated_points(entry)
        cols = pts[:, 0].astype(int)
        annotation_err = pts[:, 1] - prediction[cols]
        detected = _detected(images[entry["file"]], g, pts, prediction)
        refs = ",".join(ref["file"][7:-5] for _, ref, _, _ in best)
        print(
            f"{entry['file']:16} {kind:8} {refs:12} {best[0][0]:5.2f} {np.mean([t[3] for t in best]):+6.2f} "
            f"{_summary(annotation_err):>17} {detected:>17}"
        )
    return 0


def _summary(err: np.ndarray) -> str:
    return f"{np.max(np.abs(err)):4.1f} (bias {np.median(err):+4.1f})"


def _detected(image, g, pts, prediction) -> str:
    """sea_sky's line against the prediction at the annotated visible columns, in the distorted frame."""
    try:
        fit = detect(image, g, "sea_sky")
    except HorizonNotFound:
        return "refused"
    cols, rows = undistort_points(g, pts[:, 0], prediction[pts[:, 0].astype(int)])
    return _summary(fit.rows_at(cols) - rows)


if __name__ == "__main__":
    sys.exit(main())
