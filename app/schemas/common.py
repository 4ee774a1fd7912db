"""Conventions shared by every request and result model of the API.

Every request model forbids unknown fields and refuses NaN, infinities and magnitudes below
:data:`TINY` (subnormals among them), so a bad number is a 422 naming the field, never a 500 or a
null further down.
"""

import enum
import re
import sys
from dataclasses import dataclass
from typing import Annotated, Literal, get_args, get_origin

from pydantic import BaseModel, ConfigDict, Field, GetJsonSchemaHandler, ValidationInfo, field_validator

TINY = sys.float_info.min
"""Smallest non-zero magnitude a request may send, the smallest normal float (2.2e-308): a subnormal
means nothing as a measurement, and once converted and squared it turns into 0 or NaN downstream."""


def _admits_bool(annotation) -> bool:
    return annotation is bool or any(_admits_bool(a) for a in get_args(annotation))


def _admits_str(annotation) -> bool:
    if annotation is str or (isinstance(annotation, type) and issubclass(annotation, (str, enum.Enum, BaseModel))):
        return True
    if get_origin(annotation) is Literal:
        return any(isinstance(a, str) for a in get_args(annotation))
    return any(_admits_str(a) for a in get_args(annotation) if not isinstance(a, (int, float, str)))


FROM_TEXT = {"from_text": True}
"""Validation context of a request read from text (a query string, form fields, a camera file): its
numbers arrive as strings, which a JSON body must not send (``model_validate(data, context=FROM_TEXT)``)."""


class ApiModel(BaseModel):
    """Base of all request models: strict about extra fields, non-finite numbers and booleans.

    Pydantic's lax mode reads JSON true/false as 1/0 for a number, and "4" as 4; here a boolean is
    refused wherever the field does not take one, and so is a string for a number unless the request
    was read from text (:data:`FROM_TEXT`), as the OpenAPI schema says.
    """

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    @field_validator("*", mode="before")
    @classmethod
    def _no_boolean_numbers(cls, value, info: ValidationInfo):
        items = value if isinstance(value, (list, tuple)) else (value,)
        annotation = cls.model_fields[info.field_name].annotation
        if any(isinstance(v, bool) for v in items) and not _admits_bool(annotation):
            raise ValueError("a number or text is required here, not true or false")
        if not (info.context or {}).get("from_text") and any(isinstance(v, str) for v in items) and not _admits_str(annotation):
            raise ValueError("a number is required here, not text (a JSON number, without quotes)")
        return value

    @field_validator("*", mode="after")
    @classmethod
    def _no_tiny_numbers(cls, value):
        items = value if isinstance(value, (list, tuple)) else (value,)
        if any(isinstance(v, float) and 0.0 < abs(v) < TINY for v in items):
            raise ValueError(f"a number this close to 0 is refused: send 0 or a magnitude of at least {TINY:g}")
        return value


@dataclass(frozen=True)
class EnumNames:
    """Generator-friendly member names for an enum whose values are not identifiers (``'1a'``,
    ``'circular_2.45'``), as ``x-enum-varnames`` (read by openapi-python-client and openapi-generator).

    The values stay the API's (the forms and URLs use them); only generated code gets the names, made
    from the values: ``Annotated[Literal["1a", "circular_2.45"], EnumNames(prefix="ORDER")]`` names them
    ``ORDER_1A`` and ``CIRCULAR_2_45`` (a prefix where a name would start with a digit).
    """

    prefix: str = "VALUE"

    def member_name(self, value: str) -> str:
        name = re.sub(r"\W+", "_", str(value)).strip("_").upper()
        return f"{self.prefix}_{name}" if not name or not name[0].isalpha() else name

    def __get_pydantic_json_schema__(self, core_schema, handler: GetJsonSchemaHandler) -> dict:
        schema = handler(core_schema)
        target = handler.resolve_ref_schema(schema)
        values = target.get("enum", [])
        names = [self.member_name(v) for v in values]
        if len(set(names)) != len(names):
            raise ValueError(f"enum names {names} do not match the values {values}")
        target["x-enum-varnames"] = names
        return schema


def example(body: dict) -> ConfigDict:
    """``model_config`` of a request model with ``body`` as its OpenAPI example: one the API accepts
    (tests/api/test_openapi_contract.py posts every example of the spec)."""
    return ConfigDict(json_schema_extra={"examples": [body]})


class ResultModel(BaseModel):
    """Base of all result models."""

    model_config = ConfigDict(allow_inf_nan=True)


CameraId = Annotated[
    str,
    Field(
        pattern=r"^[a-z0-9]+(?:-[a-z0-9]+)*$",
        max_length=64,
        description="Id of a camera of the catalog (GET /api/v1/cameras).",
        examples=["dji-fc220"],
    ),
]

RefractionK = Annotated[
    float,
    Field(ge=0.0, le=0.5, description="Terrestrial refraction coefficient k; 0 gives the geometric horizon. [-]"),
]
EarthRadiusM = Annotated[
    float,
    Field(ge=6_300_000.0, le=6_400_000.0, description="Earth radius R. [m]"),
]

Convention = Literal["geometric", "paper"]


class CustomCamera(ApiModel):
    """A camera typed in by the user instead of taken from the catalog."""

    name: str = Field("Custom camera", max_length=80, description="Label shown in results.")
    sensor_width_mm: float = Field(ge=0.5, le=100, description="Matrix (sensor) width w. [mm]")
    sensor_height_mm: float = Field(ge=0.5, le=100, description="Matrix (sensor) height. [mm]")
    image_width_px: int = Field(ge=16, le=100_000, description="Pixels in a row n_p. [px]")
    image_height_px: int = Field(ge=16, le=100_000, description="Pixels in a column. [px]")
    focal_length_mm: float = Field(ge=0.5, le=5_000, description="Focal length f. [mm]")
    aperture_mm: float | None = Field(None, ge=0.1, le=1_000, description="Entrance-pupil diameter. [mm]")
    m_f_mm: float | None = Field(None, gt=0, le=10, description="Standard error of the focal length, from a calibration. [mm]")


CameraRef = Annotated[
    CameraId | CustomCamera,
    Field(
        description="A catalog id (a string; an id not in GET /api/v1/cameras is a 422), or a custom camera "
        "described inline (an object)."
    ),
]

FocalLengthMm = Annotated[
    float | None,
    Field(
        None,
        ge=0.5,
        le=5_000,
        description="Focal length to use: within a zoom lens' range (outside it a 422), or overriding a fixed one. [mm]",
    ),
]


class ErrorDetail(BaseModel):
    loc: list[str | int]
    msg: str
    type: str


class ErrorResponse(BaseModel):
    detail: list[ErrorDetail] | str
