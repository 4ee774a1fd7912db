"""Reading a camera file from a request, the same way for ``POST /api/v1/cameras/import`` and the
``/cameras`` page's import form.

The body is read by hand, at most 1 MB (plus room for the multipart envelope) before anything is
parsed, so an oversized upload is refused without being spooled. It may be

- ``multipart/form-data``: the file in ``file`` (or its text in ``text``), options as fields;
- ``application/x-www-form-urlencoded``: ``text`` and the options;
- ``application/json``: :class:`~app.schemas.camera_import.ImportTextRequest`;
- anything else (``text/plain``, ``application/xml``, ``application/yaml``, ...): the file itself,
  options in the query string.

The file is parsed in a child process (at most :data:`PARSERS` at once per worker) with a time
limit, so an import never holds up the event loop that answers the other requests. Nothing is
written on the server.
"""

import functools
import json
import math
import re
from collections.abc import AsyncIterator, Mapping

import anyio
from fastapi import HTTPException, Request
from pydantic import ValidationError
from starlette.datastructures import UploadFile
from starlette.formparsers import FormParser, MultiPartException, MultiPartParser

from app.errors import InputError
from app.schemas.camera_import import MAX_IMPORT_BYTES, ImportOptions, ImportResult, ImportTextRequest
from app.schemas.common import FROM_TEXT
from app.services.cameras.import_safety import MAX_DEPTH, PARSE_SECONDS, Deadline
from app.services.cameras.importer import CameraImportError, import_cameras
from app.services.child import ChildTimeout, run_limited

BODY_LIMIT = MAX_IMPORT_BYTES + 64 * 1024
"""Largest request body read: the 1 MB file and its multipart envelope. [bytes]"""

_OPTION_FIELDS = tuple(ImportOptions.model_fields)

PARSERS = anyio.CapacityLimiter(2)
"""Imports parsed at once by one worker, each in a child process; more wait for one of them."""
WAIT_SECONDS = 10.0
"""Longest an import waits for its parser, the child's time on a shared core included. [s]"""
CHILD_CPU_SECONDS = math.ceil(PARSE_SECONDS) + 2
"""The kernel's limit on the child's processor time: the parser's own (:data:`PARSE_SECONDS`) and
the child's start. [s]"""


class BodyProblem(InputError):
    pass


_JSON_STRING = re.compile(rb'"(?:[^"\\]|\\.)*"')
_JSON_BRACKET = re.compile(rb"[][{}]")


def json_depth(body: bytes) -> int:
    """How deep the arrays and objects of a JSON text nest, read without parsing it (the parser
    recurses once a level, and 64 kB of ``[`` is past Python's recursion limit)."""
    depth = deepest = 0
    for m in _JSON_BRACKET.finditer(_JSON_STRING.sub(b"", body)):
        depth += 1 if m.group() in b"[{" else -1
        deepest = max(deepest, depth)
    return deepest


async def read_capped(request: Request, limit: int = BODY_LIMIT) -> bytes:
    """The request body, refused as soon as it passes ``limit`` bytes."""
    declared = request.headers.get("content-length", "")
    if declared.isdigit() and int(declared) > limit:
        raise BodyProblem(("file",), f"file too large: over the {MAX_IMPORT_BYTES} byte (1 MB) limit", "too_large")
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > limit:
            raise BodyProblem(("file",), f"file too large: over the {MAX_IMPORT_BYTES} byte (1 MB) limit", "too_large")
        chunks.append(chunk)
    return b"".join(chunks)


async def _once(body: bytes) -> AsyncIterator[bytes]:
    yield body


def _options(values: Mapping[str, str]) -> ImportOptions:
    data = {k: v for k, v in values.items() if k in _OPTION_FIELDS and isinstance(v, str) and v.strip() != ""}
    try:
        return ImportOptions.model_validate(data, context=FROM_TEXT)
    except ValidationError as exc:
        e = exc.errors()[0]
        raise BodyProblem(tuple(e["loc"]), e["msg"], e["type"]) from exc


async def _form(request: Request, body: bytes) -> tuple[bytes, ImportOptions]:
    content_type = request.headers.get("content-type", "")
    try:
        if content_type.startswith("multipart/form-data"):
            parser = MultiPartParser(request.headers, _once(body), max_files=1, max_fields=10, max_part_size=MAX_IMPORT_BYTES + 1)
        else:
            parser = FormParser(request.headers, _once(body), max_fields=10, max_part_size=MAX_IMPORT_BYTES + 1)
        form = await parser.parse()
    except MultiPartException as exc:
        raise BodyProblem(("file",), f"malformed form: {exc.message}", "malformed_form") from exc
    try:
        upload = form.get("file")
        text = form.get("text")
        if isinstance(upload, UploadFile) and upload.filename:
            data = await upload.read(MAX_IMPORT_BYTES + 1)
        elif isinstance(text, str) and text.strip():
            data = text.encode("utf-8")
        else:
            raise BodyProblem(("file",), "send the camera file in 'file' or its text in 'text'", "missing")
        return data, _options({k: v for k, v in form.items() if isinstance(v, str)})
    finally:
        await form.close()


async def read_import(request: Request) -> tuple[bytes, ImportOptions]:
    """The file's bytes and the import options, from whichever body shape the client chose."""
    body = await read_capped(request)
    content_type = request.headers.get("content-type", "").lower()
    if content_type.startswith(("multipart/form-data", "application/x-www-form-urlencoded")):
        return await _form(request, body)
    if content_type.startswith("application/json"):
        if json_depth(body) > MAX_DEPTH:
            raise BodyProblem((), f"the JSON body is nested too deeply (over {MAX_DEPTH} levels)", "json_invalid")
        try:
            req = ImportTextRequest.model_validate(json.loads(body))
        except (json.JSONDecodeError, UnicodeDecodeError) as exc:
            raise BodyProblem((), f"malformed JSON body: {exc}", "json_invalid") from exc
        except ValidationError as exc:
            e = exc.errors()[0]
            raise BodyProblem(tuple(e["loc"]), e["msg"], e["type"]) from exc
        return req.text.encode("utf-8"), ImportOptions.model_validate(req.model_dump(include=set(_OPTION_FIELDS)))
    return body, _options(dict(request.query_params))


def run_import(data: bytes, options: ImportOptions, deadline: Deadline | None = None) -> ImportResult:
    try:
        return import_cameras(data, options, deadline)
    except CameraImportError as exc:
        raise InputError(("file",), str(exc), "import_refused") from exc


def _import_in_child(data: bytes, options: ImportOptions) -> tuple:
    # in the child: a refusal travels as its parts (an InputError of three arguments does not unpickle)
    try:
        return "ok", run_import(data, options, Deadline(PARSE_SECONDS))
    except InputError as exc:
        return "refused", exc.loc, exc.msg, exc.type


async def run_import_off_loop(data: bytes, options: ImportOptions) -> ImportResult:
    """:func:`run_import` in a child process (:func:`app.services.child.run_limited`), at most
    :data:`PARSERS` at once per worker: the parsers are pure Python, and in a thread of the worker
    they held the GIL that its event loop needs (three of the largest files kept ``/healthz`` at
    200-500 ms). Refused past :data:`PARSE_SECONDS` of processor time (the parser's own check, a
    422), :data:`CHILD_CPU_SECONDS` (the kernel's, the same 422) or :data:`WAIT_SECONDS` of waiting
    (a 503: the server is busy)."""
    try:
        answer = await anyio.to_thread.run_sync(
            functools.partial(
                run_limited, _import_in_child, data, options, cpu_s=CHILD_CPU_SECONDS, wall_s=WAIT_SECONDS, what="reading it"
            ),
            limiter=PARSERS,
        )
    except ChildTimeout as exc:
        if exc.processor:
            raise InputError(("file",), f"{exc}: the file costs too much to read", "import_refused") from None
        raise HTTPException(
            503, f"the file was not read within {WAIT_SECONDS:g} s: the server is busy, try again", headers={"Retry-After": "2"}
        ) from None
    if answer[0] == "refused":
        raise InputError(answer[1], answer[2], answer[3])
    return answer[1]
