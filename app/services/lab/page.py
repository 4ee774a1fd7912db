"""What the lab's page needs beyond the analysis: its choices, the job it starts by itself, the
preview and the example picture of a plan."""

import numpy as np

from app.cache import LRUCache
from app.catalog import CameraCatalog
from app.models.horizon_detect import detect_all
from app.models.sea_state import DOUGLAS_SCALE, describe_sea_state, sea_state_wave_height_m
from app.schemas import lab as s
from app.services.admission import OVERLAYS
from app.services.cameras import camera_choices
from app.services.lab import overlay as lab_overlay
from app.services.lab.core import plan_geometry, render
from app.services.lab.plan import needs_job, plan_key, prepare

OVERLAY_CACHE = 16
"""Example pictures kept, by the plan's hash (the page and its PDF ask for the same one)."""
PREVIEW_WIDTH_PX = 960
"""Width of the page's preview: the example picture's display width, so a smaller render looks the same. [px]"""


def preview_request(catalog: CameraCatalog, req: s.LabRequest) -> s.LabRequest:
    """The plan with its scale lowered so its first image is at most :data:`PREVIEW_WIDTH_PX` wide: the
    picture the lab page shows before a run (:func:`example_png` of it costs a fraction of a second)."""
    camera, _, _ = prepare(catalog, req)
    scale = min(req.scale, PREVIEW_WIDTH_PX / camera.image_width_px)
    return req if scale == req.scale else req.model_copy(update={"scale": max(s.MIN_SCALE, scale)})


def sea_state_choices() -> list[tuple[int, str]]:
    return [(k, f"{describe_sea_state(k)} (lab uses {sea_state_wave_height_m(k):g} m)") for k in DOUGLAS_SCALE]


def page_context(catalog: CameraCatalog, form, result) -> dict:
    """What the lab's templates need beyond the form and the result (the registry's ``context``).

    A valid plan that must run as a job has its "n" message dropped: the page starts the job instead.
    """
    # the photo form offers every photo detector, its schema's default selected
    ctx = {
        "cameras": camera_choices(catalog),
        "sea_states": sea_state_choices(),
        "photo_methods": s.PHOTO_METHOD_LABELS,
        "photo_method": s.PhotoRequest.model_fields["method"].default,
        "photo_distortion": {name: s.PhotoRequest.model_fields[name] for name in ("k1", "k2", "p1", "p2")},
    }
    if result is None and form.plan is not None and needs_job(catalog, form.plan):
        ctx.update(job_needed=True, errors={k: v for k, v in form.errors.items() if k != "n"})
    if result is not None and form.plan is not None:
        # only the PDF embeds the picture (the page loads it from /lab/overlay.png): drawn when asked for
        ctx["overlay_data_uri"] = lambda: lab_overlay.data_uri(example_png(catalog, form.plan))
    return ctx


_OVERLAYS: LRUCache[bytes] = LRUCache(OVERLAY_CACHE)


def example_png(catalog: CameraCatalog, req: s.LabRequest) -> bytes:
    """The first image of the plan's Monte Carlo with the truth and each detector's horizon drawn over it.

    Drawn once per plan (kept by its hash, :data:`OVERLAY_CACHE` of them), and admitted by the
    megapixels it renders (:data:`app.services.admission.OVERLAYS`).
    """
    camera, plan, work = prepare(catalog, req)
    key = plan_key(req, camera)
    png = _OVERLAYS.get(key)
    if png is not None:
        return png
    with OVERLAYS.admit(work.pixels_per_image / 1e6):
        shot = render(plan, np.random.SeedSequence(req.seed).spawn(1)[0], jitter=True)
        geometry = plan_geometry(plan)
        fits = detect_all(shot.image, geometry, req.methods, shot.truth.dip_rad, smooth_px=plan.smooth_px, subpixel=plan.subpixel)
        png = lab_overlay.example_png(shot, fits, geometry)
    return _OVERLAYS.put(key, png)
