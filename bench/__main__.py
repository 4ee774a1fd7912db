"""``make bench``: every figure of the performance targets, measured in one run, printed as one table.

Server times come from the app's Server-Timing header (the time inside the app), each beside a
trivial endpoint measured on the same server in the same run; ratios are of loopback round trips.
Nothing here asserts: the table is read by people.
"""

import sys
import time

import httpx

from bench.bearing import map_rows
from bench.browser import median_update_ms
from bench.http import Timing, measure, measure_cold
from bench.lab import lab_rows
from bench.photos import photo_rows
from bench.report import report_rows
from bench.server import running_server

Row = tuple[str, str, str, str]


def _ms(x: float) -> str:
    return f"{x:8.2f} ms"


ANALYSES = [
    # (label, method, path, body, target)
    ("POST /api/v1/horizon/analysis (default plan)", "POST", "/api/v1/horizon/analysis", {}, "≤ 3x"),
    (
        "POST /api/v1/horizon/operating-point",
        "POST",
        "/api/v1/horizon/operating-point",
        {"camera": "dji-mavic-3e-wide", "height_m": 120, "sea_state": 4},
        "≤ 3x",
    ),
    ("POST /api/v1/horizon/requirement", "POST", "/api/v1/horizon/requirement", {"camera": "dji-fc350", "depth_m": 30}, "-"),
    ("GET /horizon/results (page fragment)", "GET", "/horizon/results", None, "≤ 60 kB"),
    ("POST /api/v1/horizon/mean-error", "POST", "/api/v1/horizon/mean-error", {"camera": "dji-fc220", "beta_deg": 5}, "-"),
    (
        "POST /api/v1/horizon/monte-carlo (100 000 draws)",
        "POST",
        "/api/v1/horizon/monte-carlo",
        {"camera": "dji-fc220", "beta_deg": 5},
        "-",
    ),
    ("POST /api/v1/bearing/analysis (default plan)", "POST", "/api/v1/bearing/analysis", {}, "≤ 3x"),
    ("GET /bearing/results (page fragment)", "GET", "/bearing/results", None, "≤ 60 kB"),
    ("POST /api/v1/celestial/analysis (default plan)", "POST", "/api/v1/celestial/analysis", {}, "≤ 3x"),
    ("GET /celestial/results (page fragment)", "GET", "/celestial/results", None, "≤ 60 kB"),
    (
        "POST /api/v1/survey/impact",
        "POST",
        "/api/v1/survey/impact",
        {"roll_sigma_deg": 0.02, "depth_m": 20, "beam_angle_deg": 45},
        "≤ 3x",
    ),
    ("POST /api/v1/compare (Table 2 cameras)", "POST", "/api/v1/compare", {}, "≤ 3x"),
    ("GET /compare/results (page fragment)", "GET", "/compare/results", None, "≤ 60 kB"),
]

PAGES = [
    # (page, input selector, values it cycles through, targets: plots in view, every plot)
    ("/horizon", "#f-sea_state", ["2", "3", "4", "5"], ("≤ 200 ms", "≤ 400 ms")),
    ("/bearing", "#f-heading_deg", ["2", "-3", "5", "-6"], ("≤ 300 ms", "-")),
    ("/celestial", "#f-altitude_deg", ["30", "35", "40", "45"], ("≤ 300 ms", "-")),
]


NEW_PLANS = 25
"""Calls of each new-plan row, each with a plan not seen before."""


def new_plan_rows(n: int = NEW_PLANS) -> list[tuple[str, str, str, list, str]]:
    """(label, method, path, one new plan per call: JSON bodies or query strings, target) of every analysis."""
    return [
        (
            "POST /api/v1/horizon/analysis, a new plan each call",
            "POST",
            "/api/v1/horizon/analysis",
            [{"beta_deg": 1 + i * 0.37} for i in range(n)],
            "≤ 4x",
        ),
        (
            "GET /horizon/results, a new plan each call",
            "GET",
            "/horizon/results",
            [f"beta_deg={1 + i * 0.37:.2f}" for i in range(n)],
            "≤ 5x",
        ),
        (
            "GET /horizon/results, a new sea state and height each call",
            "GET",
            "/horizon/results",
            [f"sea_state={2 + i % 4}&height_m={40 + i}" for i in range(n)],
            "≤ 5x",
        ),
        (
            "POST /api/v1/horizon/operating-point, a new plan each call",
            "POST",
            "/api/v1/horizon/operating-point",
            [{"camera": "dji-mavic-3e-wide", "height_m": 100 + i, "sea_state": 4} for i in range(n)],
            "-",
        ),
        (
            "POST /api/v1/bearing/analysis, a new plan each call",
            "POST",
            "/api/v1/bearing/analysis",
            [{"heading_deg": i * 0.5} for i in range(n)],
            "≤ 4x",
        ),
        (
            "GET /bearing/results, a new plan each call",
            "GET",
            "/bearing/results",
            [f"heading_deg={0.25 + i * 0.5:.2f}" for i in range(n)],
            "-",
        ),
        (
            "POST /api/v1/celestial/analysis, a new plan each call",
            "POST",
            "/api/v1/celestial/analysis",
            [{"altitude_deg": 20 + i} for i in range(n)],
            "≤ 4x",
        ),
        (
            "GET /celestial/results, a new plan each call",
            "GET",
            "/celestial/results",
            [f"altitude_deg={20.5 + i:.1f}" for i in range(n)],
            "-",
        ),
        (
            "POST /api/v1/compare, a new plan each call",
            "POST",
            "/api/v1/compare",
            [{"beta_deg": 1 + i * 0.37} for i in range(n)],
            "-",
        ),
        (
            "GET /compare/results, a new plan each call",
            "GET",
            "/compare/results",
            [f"beta_deg={1.1 + i * 0.37:.2f}" for i in range(n)],
            "-",
        ),
        (
            "POST /api/v1/survey/impact, a new plan each call",
            "POST",
            "/api/v1/survey/impact",
            [{"roll_sigma_deg": 0.01 + i * 0.002, "depth_m": 20, "beam_angle_deg": 45} for i in range(n)],
            "-",
        ),
        (
            "POST /api/v1/lab/analysis (10 images at 0.1 scale), a new plan each call",
            "POST",
            "/api/v1/lab/analysis",
            [{"n": 10, "scale": 0.1, "seed": 100 + i} for i in range(min(n, 5))],  # a render and detect each: 5 calls do
            "-",
        ),
    ]


def _timing_rows(label: str, t: Timing, trivial: Timing, target: str, ratio_target: str) -> list[Row]:
    """A server row and a round-trip row with its ratio to the trivial endpoint, each with its target."""
    if t.status != 200:
        return [(label, f"HTTP {t.status}", "-", ratio_target)]
    return [
        (f"{label} server", _ms(t.server_ms), "-", target),
        (f"{label} round trip ({t.bytes // 1024} kB)", _ms(t.wall_ms), f"{t.wall_ms / trivial.wall_ms:5.2f}x", ratio_target),
    ]


def http_rows(client: httpx.Client) -> list[Row]:
    trivial = measure(client, "GET", "/healthz", repeat=50)
    rows: list[Row] = [
        ("trivial GET /healthz server", _ms(trivial.server_ms), "-", "-"),
        ("trivial GET /healthz round trip", _ms(trivial.wall_ms), "1.00x", "baseline"),
    ]
    for label, method, path, body, target in ANALYSES:
        rows += _timing_rows(label, measure(client, method, path, body), trivial, target, target)
    # past the result cache: a plan not seen before on every call; the targets are ratios of round trips
    for label, method, path, bodies, target in new_plan_rows():
        rows += _timing_rows(label, measure_cold(client, method, path, bodies), trivial, "-", target)
    return rows


def browser_rows(url: str) -> list[Row]:
    rows: list[Row] = []
    for path, selector, values, (in_view_target, every_target) in PAGES:
        in_view, every = median_update_ms(url, path, selector, values)
        rows.append((f"{path}: input change → plots in view redrawn (Chromium)", _ms(in_view), "-", in_view_target))
        rows.append((f"{path}: input change → every plot redrawn (Chromium)", _ms(every), "-", every_target))
    return rows


def print_table(rows: list[Row]) -> None:
    widths = [max(len(r[i]) for r in rows + [("figure", "median", "ratio", "target")]) for i in range(4)]
    header = ("figure", "median", "ratio", "target")
    line = "  ".join(h.ljust(w) for h, w in zip(header, widths))
    print(line)
    print("-" * len(line))
    for r in rows:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)))


def main() -> int:
    started = time.perf_counter()
    rows: list[Row] = []
    with running_server() as url:
        with httpx.Client(base_url=url, timeout=60) as client:
            rows += http_rows(client)
            rows += map_rows(client)
            rows += report_rows(client)
            rows += lab_rows(client)
        rows += browser_rows(url)
    rows += photo_rows()
    print_table(rows)
    print(f"\n(bench ran in {time.perf_counter() - started:.0f} s; medians; Server-Timing is the app's own time)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
