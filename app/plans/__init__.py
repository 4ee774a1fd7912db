"""Reading a plan from a page's query string, the same way for every analysis page.

A plan parser turns the query parameters into a :class:`PlanForm`: the validated plan (or None), the
values as typed, the errors by form field, and the canonical query string. :func:`parse_plan` is the
parser of every analysis whose request model is flat; :mod:`app.plans.compare` has the comparison's.

The query string carries the whole plan (so a reload or a shared link reproduces it) with the request
model's own field names; a custom camera travels as ``camera=custom`` plus ``custom_<field>`` keys.
Errors come back keyed by form field, to show beside it. A field the form declares in other units than
the model's (:mod:`app.forms`: ``budget_share_pct``, typed in %) travels in the form's units.
"""

import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Protocol
from urllib.parse import urlencode

from pydantic import BaseModel, ValidationError

from app.errors import InputError
from app.forms import Field, scaled_fields
from app.plans.messages import human, required, unit_of
from app.schemas.common import FROM_TEXT, CustomCamera

CUSTOM = "custom"
CUSTOM_PREFIX = "custom_"
FORM_LEVEL = "__all__"


def number_text(value: float) -> str:
    """A number as the form and the URL show it: 12 significant digits (no 7.065600000000001)."""
    return f"{value:.12g}"


class PlanForm(Protocol):
    """What every plan parser returns."""

    plan: BaseModel | None
    values: dict[str, str]
    errors: dict[str, str]

    @property
    def query(self) -> str: ...

    def absorb(self, exc: InputError) -> None:
        """Record an error the service raised for this plan, beside the field it names."""


@dataclass
class FormResult:
    plan: BaseModel | None
    values: dict[str, str]
    errors: dict[str, str] = field(default_factory=dict)
    model: type[BaseModel] | None = None

    @property
    def query(self) -> str:
        return urlencode({k: v for k, v in self.values.items() if v != ""})

    def absorb(self, exc: InputError) -> None:
        self.errors = collect_errors(exc, self.values.get("camera") == CUSTOM, self.model)


def _custom_fields() -> set[str]:
    return {CUSTOM_PREFIX + name for name in CustomCamera.model_fields}


def _field_of(loc: tuple, camera_is_custom: bool) -> str | None:
    """The form field an error location points at, or None for an error of the other union branch."""
    if not loc:
        return FORM_LEVEL
    head = str(loc[0])
    if head != "camera" or len(loc) == 1:
        return head
    branch = str(loc[1])
    if branch == "CustomCamera":
        return CUSTOM_PREFIX + str(loc[2]) if camera_is_custom and len(loc) > 2 else None
    if isinstance(loc[1], str) and loc[1] in CustomCamera.model_fields:
        return CUSTOM_PREFIX + loc[1]
    return None if camera_is_custom else "camera"


def _form_names(model: type[BaseModel] | None) -> dict[str, str]:
    """The form's name of each model field the form types in its own units."""
    return {f.target: f.name for f in scaled_fields(model).values()} if model is not None else {}


def _message(model: type[BaseModel] | None, name: str, msg: str) -> str:
    scaled = scaled_fields(model).get(name) if model is not None else None
    if scaled is not None:
        return human(msg, scaled.unit, 1.0 / scaled.factor)
    target = CustomCamera if name.startswith(CUSTOM_PREFIX) else model
    return human(msg, unit_of(target, name.removeprefix(CUSTOM_PREFIX)) if target is not None else "")


def cross_field(msg: str, fields) -> tuple[str, str]:
    """A plan-level message "<field>: <text>" belongs beside that field."""
    head, sep, text = msg.partition(": ")
    return (head, text) if sep and head in fields else (FORM_LEVEL, msg)


def collect_errors(
    exc: ValidationError | InputError, camera_is_custom: bool, model: type[BaseModel] | None = None
) -> dict[str, str]:
    form_names = _form_names(model)
    if isinstance(exc, InputError):
        name = _field_of(tuple(exc.loc), camera_is_custom) or "camera"
        return {form_names.get(name, name): exc.msg}
    errors: dict[str, str] = {}
    fields = model.model_fields if model is not None else {}
    for e in exc.errors():
        name = _field_of(tuple(e["loc"]), camera_is_custom)
        if name is None:
            continue
        msg = e["msg"].removeprefix("Value error, ")
        if name == FORM_LEVEL:
            name, msg = cross_field(msg, fields)
        name = form_names.get(name, name)
        errors.setdefault(name, _message(model, name, msg))
    return errors


_DECIMAL_COMMA = re.compile(r"^[+-]?\d+,\d+$")


def decimal_point(text: str) -> str:
    """A number typed with a decimal comma ("12,5") as the model reads it ("12.5"); anything else unchanged.

    Only one comma between digits and no point: "1,234.5" or "1,2,3" stay as typed and are refused as not a
    number, never read as 1234.5 or 123.
    """
    return text.replace(",", ".") if _DECIMAL_COMMA.match(text) else text


def _scaled(scaled: dict[str, Field], values: dict[str, str], data: dict[str, object], errors: dict[str, str]) -> None:
    for form_name, f in scaled.items():
        text = values.get(form_name, "")
        if text == "":
            continue
        try:
            data[f.target] = float(decimal_point(text)) * f.factor
        except ValueError:
            errors[form_name] = "enter a number"


def _empty_but_needed(model: type[BaseModel], values: dict[str, str]) -> dict[str, str]:
    """Fields sent empty (a cleared input, or letters the browser could not read as a number) whose
    blank has no meaning: the plan would silently take the default, so the form says so instead."""
    errors = {}
    scaled = scaled_fields(model)
    for name, text in values.items():
        field, factor = (scaled[name].target, scaled[name].factor) if name in scaled else (name, 1.0)
        info = model.model_fields.get(field)
        if text != "" or info is None:
            continue
        default = info.get_default(call_default_factory=True)
        if default is not None and not isinstance(default, BaseModel):
            errors[name] = required(default / factor if isinstance(default, float) else default)
    return errors


def parse_plan(model: type[BaseModel], params: Mapping[str, str]) -> FormResult:
    """Validate a plan from query parameters; unknown keys are ignored.

    A key left out takes the field's default; a key sent empty is an error when the field's blank
    means nothing (a cleared Depth), and the field's default otherwise (an empty focal length: the lens').
    """
    scaled = {name: f for name, f in scaled_fields(model).items() if f.target in model.model_fields}
    allowed = set(model.model_fields) | _custom_fields() | set(scaled)
    values = {k: str(v).strip() for k, v in params.items() if k in allowed}
    is_custom = values.get("camera") == CUSTOM
    if not is_custom:
        values = {k: v for k, v in values.items() if not k.startswith(CUSTOM_PREFIX)}
    errors = _empty_but_needed(model, values)
    data: dict[str, object] = {
        k: decimal_point(v) for k, v in values.items() if v != "" and not k.startswith(CUSTOM_PREFIX) and k not in scaled
    }
    _scaled(scaled, values, data, errors)
    if is_custom:
        data["camera"] = {
            k.removeprefix(CUSTOM_PREFIX): decimal_point(v) for k, v in values.items() if k.startswith(CUSTOM_PREFIX) and v != ""
        }
    try:
        plan = model.model_validate(data, context=FROM_TEXT)
    except ValidationError as exc:
        return FormResult(plan=None, values=values, errors={**collect_errors(exc, is_custom, model), **errors}, model=model)
    if errors:
        return FormResult(plan=None, values=values, errors=errors, model=model)
    return FormResult(plan=plan, values=values, model=model)


def _text(value) -> str:
    return number_text(value) if isinstance(value, float) else str(value)


def form_defaults(model: type[BaseModel]) -> dict[str, str]:
    """The default of every field, as the form shows it (a scaled field in its form's units)."""
    out = {}
    scaled = {f.target: f for f in scaled_fields(model).values()}
    for name, info in model.model_fields.items():
        default = info.get_default(call_default_factory=True)
        if name in scaled and isinstance(default, float):
            out[scaled[name].name] = number_text(default / scaled[name].factor)
        out[name] = "" if default is None or isinstance(default, BaseModel) else _text(default)
    return out


def plan_values(plan: BaseModel) -> dict[str, str]:
    """The query-string values of a validated plan (its explicitly given fields), as the form sends them.

    ``parse_plan(type(plan), plan_values(plan))`` gives the same plan back (to 12 significant digits),
    except for a field given as null whose default is not: a form cannot send null, so the page uses
    the default there.
    """
    values: dict[str, str] = {}
    scaled = {f.target: f for f in scaled_fields(type(plan)).values()}
    for name in type(plan).model_fields:
        if name not in plan.model_fields_set:
            continue
        value = getattr(plan, name)
        if isinstance(value, CustomCamera):
            values[name] = CUSTOM
            for sub in type(value).model_fields:
                sub_value = getattr(value, sub)
                if sub_value is not None:
                    values[CUSTOM_PREFIX + sub] = _text(sub_value)
        elif name in scaled and isinstance(value, float):
            values[scaled[name].name] = number_text(value / scaled[name].factor)
        elif value is not None:
            values[name] = _text(value)
    return values
