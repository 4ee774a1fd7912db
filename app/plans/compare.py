"""The comparison plan in a query string (``/compare``, its fragment, JSON twin, CSV and PDF).

The plan travels in the query string, readable and complete:

- ``cam`` once per camera, in table order: a catalog id (``cam=dji-fc220``), a catalog id at a focal
  length (``cam=dji-fc350@14``), or a custom camera
  ``cam=custom:sw=6.16,sh=4.62,iw=4000,ih=3000,f=5,mf=0.002,name=My camera`` (sensor width and
  height [mm], image width and height [px], focal length [mm], optional calibrated m_f [mm] and
  aperture ``ap`` [mm]; ``name`` last, it may contain commas);
- ``f`` once per ``cam``, as the form sends it: a focal length [mm] for the camera in the same
  position, empty for its own (this is how the form rows submit; the canonical URL folds it into
  ``cam=id@f``);
- ``wave_heights_m=0.5,1,1.5,2`` and ``betas_deg=0,5,10,15``: comma-separated lists;
- every other field of :class:`~app.schemas.compare.CompareRequest` by its own name.

No ``cam`` at all is the paper's Table 2 line-up.
"""

from collections.abc import Mapping
from dataclasses import dataclass, field
from urllib.parse import quote_plus

from pydantic import ValidationError

from app.errors import InputError
from app.plans import FORM_LEVEL, cross_field, decimal_point, number_text, plan_values
from app.plans.messages import human, unit_of
from app.schemas.common import FROM_TEXT, CustomCamera
from app.schemas.compare import MAX_CAMERAS, CompareEntry, CompareRequest

LIST_FIELDS = ("wave_heights_m", "betas_deg")
SCALAR_FIELDS = tuple(n for n in CompareRequest.model_fields if n not in ("cameras", *LIST_FIELDS))
SHARE_FORM, SHARE_FIELD = "budget_share_pct", "budget_share"
"""The survey's budget share, typed in % on the form (as on /horizon) and a fraction in the model."""
FORM_SCALARS = tuple(SHARE_FORM if n == SHARE_FIELD else n for n in SCALAR_FIELDS)
CUSTOM_TOKEN = "custom:"
CUSTOM_KEYS = {
    "sw": "sensor_width_mm",
    "sh": "sensor_height_mm",
    "iw": "image_width_px",
    "ih": "image_height_px",
    "f": "focal_length_mm",
    "mf": "m_f_mm",
    "ap": "aperture_mm",
    "name": "name",
}
_KEY_OF = {v: k for k, v in CUSTOM_KEYS.items()}


class TokenError(ValueError):
    pass


def parse_custom(token: str, focal_length_mm: str = "") -> CustomCamera:
    """A custom camera from its ``custom:sw=..,sh=..,iw=..,ih=..,f=..,name=..`` token; a non-empty
    ``focal_length_mm`` (a form row's) replaces the token's ``f``."""
    data: dict[str, str] = {}
    parts = token.removeprefix(CUSTOM_TOKEN).split(",")
    for i, part in enumerate(parts):
        key, sep, value = part.partition("=")
        key = key.strip()
        if not sep or key not in CUSTOM_KEYS:
            raise TokenError(f"'{part}' is not one of {', '.join(k + '=' for k in CUSTOM_KEYS)}")
        if key == "name":
            data["name"] = ",".join([value, *parts[i + 1 :]]).strip()
            break
        data[CUSTOM_KEYS[key]] = value.strip()
    if focal_length_mm:
        data["focal_length_mm"] = focal_length_mm
    try:
        return CustomCamera.model_validate(data, context=FROM_TEXT)
    except ValidationError as exc:
        raise TokenError(
            "; ".join(f"{_KEY_OF.get(str(e['loc'][0]), e['loc'][0]) if e['loc'] else 'camera'}: {e['msg']}" for e in exc.errors())
        ) from exc


def custom_token(camera: CustomCamera) -> str:
    parts = [
        f"{key}={getattr(camera, name):.8g}"
        for key, name in CUSTOM_KEYS.items()
        if key != "name" and getattr(camera, name) is not None
    ]
    return CUSTOM_TOKEN + ",".join(parts + [f"name={camera.name}"])


def entry_token(entry: CompareEntry) -> str:
    if isinstance(entry.camera, CustomCamera):
        return custom_token(entry.camera)
    return entry.camera + (f"@{entry.focal_length_mm:g}" if entry.focal_length_mm is not None else "")


@dataclass
class CompareForm:
    plan: CompareRequest | None
    rows: list[dict[str, str]]
    values: dict[str, str]
    errors: dict[str, str] = field(default_factory=dict)
    row_of: list[int] = field(default_factory=list)

    def absorb(self, exc: InputError) -> None:
        self.errors[_error_key(tuple(exc.loc), self.row_of) or FORM_LEVEL] = _message(tuple(exc.loc), exc.msg)

    @property
    def query(self) -> str:
        if self.plan is not None:
            cams = [entry_token(e) for e in self.plan.cameras]
        else:
            cams = [
                r["cam"] + (f"@{r['f']}" if r["f"] and not r["cam"].startswith(CUSTOM_TOKEN) else "")
                for r in self.rows
                if r["cam"]
            ]
        parts = [f"cam={quote_plus(c, safe='@:,=')}" for c in cams]
        parts += [f"{k}={quote_plus(v, safe=',')}" for k, v in self.values.items() if v != ""]
        return "&".join(parts)


def _rows(params) -> list[dict[str, str]]:
    cams = [c.strip() for c in params.getlist("cam")]
    focals = [f.strip() for f in params.getlist("f")]
    rows = []
    for i, cam in enumerate(cams[: MAX_CAMERAS * 2]):
        f = focals[i] if i < len(focals) else ""
        if not cam.startswith(CUSTOM_TOKEN) and "@" in cam:
            cam, _, at = cam.partition("@")
            f = f or at
        rows.append({"cam": cam, "f": f})
    return rows


def _error_key(loc: tuple, row_of: list[int]) -> str | None:
    if not loc:
        return FORM_LEVEL
    head = str(loc[0])
    if head == "cameras":
        if len(loc) > 1 and isinstance(loc[1], int) and loc[1] < len(row_of):
            return None if "CustomCamera" in loc else f"cam-{row_of[loc[1]]}"
        return "cameras"
    return head


def _message(loc: tuple, msg: str) -> str:
    msg = msg.removeprefix("Value error, ")
    if "focal_length_mm" in loc and "focal_length_mm" not in msg:
        return f"focal length: {human(msg, 'mm')}"
    if len(loc) > 1 and str(loc[0]) in LIST_FIELDS and isinstance(loc[1], int):
        return f"value {loc[1] + 1}: {human(msg)}"
    return msg


def parse_compare(params: Mapping) -> CompareForm:
    rows = _rows(params)
    values = {k: str(params.get(k, "")).strip() for k in (*LIST_FIELDS, *FORM_SCALARS) if k in params}
    form = CompareForm(plan=None, rows=rows, values=values)
    data: dict[str, object] = {k: decimal_point(v) for k, v in values.items() if v != "" and k in SCALAR_FIELDS}
    if values.get(SHARE_FORM):
        try:
            data[SHARE_FIELD] = float(decimal_point(values[SHARE_FORM])) / 100.0
        except ValueError:
            form.errors[SHARE_FORM] = "enter a number"
    for k in LIST_FIELDS:
        items = [x.strip() for x in values.get(k, "").split(",") if x.strip()]
        if items:
            data[k] = items
    cameras = []
    for i, row in enumerate(rows):
        if not row["cam"]:
            continue
        if row["cam"].startswith(CUSTOM_TOKEN):
            try:
                cameras.append({"camera": parse_custom(row["cam"], row["f"])})
            except TokenError as exc:
                form.errors[f"cam-{i}"] = str(exc)
                continue
        else:
            cameras.append({"camera": row["cam"], "focal_length_mm": row["f"] or None})
        form.row_of.append(i)
    if "cam" in params:
        if not cameras and not form.errors:
            form.errors["cam-0"] = "pick at least one camera"
        data["cameras"] = cameras
    if len(cameras) > MAX_CAMERAS:
        form.errors[FORM_LEVEL] = f"compare at most {MAX_CAMERAS} cameras"
    if form.errors:
        return form
    try:
        form.plan = CompareRequest.model_validate(data, context=FROM_TEXT)
    except ValidationError as exc:
        for e in exc.errors():
            key = _error_key(tuple(e["loc"]), form.row_of)
            msg = e["msg"]
            if key == FORM_LEVEL:
                key, msg = cross_field(msg.removeprefix("Value error, "), CompareRequest.model_fields)
            if key == SHARE_FIELD:
                key, msg = SHARE_FORM, msg.replace("1", "100 %") if "less than or equal" in msg else msg
            if key is not None:
                form.errors.setdefault(
                    key, human(_message(tuple(e["loc"]), msg), unit_of(CompareRequest, key) if key in SCALAR_FIELDS else "")
                )
    return form


def compare_form(plan: CompareRequest) -> CompareForm:
    """The form of a plan validated elsewhere (a JSON body): its query gives the same plan back."""
    values = {k: v for k, v in plan_values(plan).items() if k in SCALAR_FIELDS and k != SHARE_FIELD}
    if SHARE_FIELD in plan.model_fields_set:
        values[SHARE_FORM] = number_text(100.0 * plan.budget_share)
    values.update(
        {k: ",".join(number_text(float(x)) for x in getattr(plan, k)) for k in LIST_FIELDS if k in plan.model_fields_set}
    )
    return CompareForm(plan=plan, rows=[], values=values)


def display_rows(form: CompareForm) -> list[dict[str, str]]:
    """The form's camera rows (the plan's when valid), padded to MAX_CAMERAS with empty rows."""
    if form.plan is not None:
        rows = [
            {
                "cam": custom_token(e.camera) if isinstance(e.camera, CustomCamera) else e.camera,
                "f": "" if e.focal_length_mm is None or isinstance(e.camera, CustomCamera) else f"{e.focal_length_mm:g}",
                "label": e.camera.name if isinstance(e.camera, CustomCamera) else "",
            }
            for e in form.plan.cameras
        ]
    else:
        rows = [{**r, "label": r["cam"].partition("name=")[2] or "custom camera"} for r in form.rows if r["cam"]]
    return rows + [{"cam": "", "f": "", "label": ""}] * (MAX_CAMERAS - len(rows))


def form_values(form: CompareForm) -> dict[str, str]:
    defaults = CompareRequest()
    out = {k: ",".join(f"{x:g}" for x in getattr(defaults, k)) for k in LIST_FIELDS}
    for k in SCALAR_FIELDS:
        value = getattr(defaults, k)
        if k == SHARE_FIELD:
            out[SHARE_FORM] = number_text(100.0 * value)
        else:
            out[k] = "" if value is None else number_text(value) if isinstance(value, float) else str(value)
    return {**out, **form.values}


ERROR_NAMES = [f"cam-{i}" for i in range(MAX_CAMERAS)] + list(LIST_FIELDS) + list(FORM_SCALARS) + ["cameras", FORM_LEVEL]
"""Every key an error of the comparison form can have, for the out-of-band field messages."""
ERROR_LABELS = {f"cam-{i}": f"camera {i + 1}" for i in range(MAX_CAMERAS)} | {FORM_LEVEL: "plan"}
