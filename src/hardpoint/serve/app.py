"""The Dash page of ``hardpoint serve`` and the guards of its web server.

Dash is used because the page is made of plotly figures (our builders in
:mod:`hardpoint.report.interactive` return them), its callbacks map one edit to one Python
function, it can send a figure *patch* instead of the whole figure, and it runs on Flask,
whose request hooks give the size and rate caps. Only this module imports Dash.

Every callback reads the design from the browser's store and checks it again
(:func:`hardpoint.serve.state.from_json`); a request the page itself would never send is
answered with 400, too many requests with 429, a body over the size cap with 413, and a
request under another host name than this machine's, or a state-changing one sent by a page
of another site, with 403 (the DNS-rebinding guard, :class:`hardpoint.serve.limits.HostCheck`).
"""

from __future__ import annotations

import base64
import binascii
import functools
import logging
import math
import re
import sys
from typing import Any

import dash
import flask
import numpy as np
from dash import ALL, Input, Output, Patch, State, ctx, dcc, html
from dash.exceptions import DependencyException
from werkzeug.exceptions import BadRequest, HTTPException, NotFound, TooManyRequests

from hardpoint.change import change_text
from hardpoint.corner import Corner
from hardpoint.errors import InputError
from hardpoint.kinematics.responses import baseline_kpi_deg
from hardpoint.kinematics.sweep import DEFAULT_TRAVEL_MM
from hardpoint.names import AXES, DESIGN_VARIABLES, POINTS, RESPONSE_DESCRIPTIONS
from hardpoint.optim.constraints import DEFAULT_CONSTRAINTS, ConstraintSet
from hardpoint.serve import figures
from hardpoint.serve import state as st
from hardpoint.serve.evaluate import Evaluation, Evaluator
from hardpoint.serve.files import (
    DOWNLOAD_FORMATS,
    MAX_UPLOAD_BYTES,
    UPLOAD_SUFFIXES,
    base_name,
    corner_download,
    corner_from_upload,
)
from hardpoint.serve.limits import HostCheck, RateLimiter

log = logging.getLogger("hardpoint.serve")

MAX_REQUEST_BYTES = 2 * MAX_UPLOAD_BYTES
"""Largest request body, bytes: an upload arrives base64-encoded (4/3 of its size) beside the
page's state."""

DEFAULT_RATE_PER_S = 20.0
DEFAULT_BURST = 120

DEFAULT_SLIDERS: tuple[str, ...] = ("lca_outer.z", "uca_outer.z", "tierod_inner.z",
                                    "tierod_outer.z")
"""Design variables given sliders when the page opens."""

SAVE_LABELS = {"toml": "TOML", "adams": "ADAMS .sub", "chrono": "Chrono .json",
               "csv": "CSV table"}
SLIDER_STEP_MM = 0.1
_SAFE_NAME = re.compile(r"[^A-Za-z0-9._-]+")


def _coord_id(variable: str) -> dict[str, str]:
    return {"type": "coord", "var": variable}


def _fmt(value: float) -> str:
    return f"{value:.10g}"


def _num(value: float | None, digits: int = 4, unit: str = "") -> str:
    if value is None or not math.isfinite(value):
        return "—"
    return f"{value:.{digits}f}{(' ' + unit) if unit else ''}"


# ----------------------------------------------------------------------------- layout
def _hardpoint_table(corner: Corner) -> html.Table:
    head = html.Tr([html.Th("point")] + [html.Th(f"{a}, mm") for a in AXES]
                   + [html.Th(f"baseline {a}") for a in AXES] + [html.Th(f"Δ{a}") for a in AXES])
    rows = [head]
    for p, xyz in zip(POINTS, corner.points, strict=True):
        cells: list[Any] = [html.Td(p, className="point")]
        for a, v in zip(AXES, xyz, strict=True):
            var = f"{p}.{a}"
            cells.append(html.Td(dcc.Input(id=_coord_id(var), type="text", value=_fmt(v),
                                           debounce=True, className="coord",
                                           style={"width": "7.5em"})))
        for a in AXES:
            cells.append(html.Td(id={"type": "base", "var": f"{p}.{a}"}, className="num"))
        for a in AXES:
            cells.append(html.Td(id={"type": "delta", "var": f"{p}.{a}"}, className="num"))
        rows.append(html.Tr(cells))
    return html.Table(rows, className="hardpoints")


def _layout(corner: Corner, range_mm: float) -> html.Div:
    travel = DEFAULT_TRAVEL_MM
    start = st.initial(corner)
    formats = ", ".join(UPLOAD_SUFFIXES)
    save_buttons = [html.Button(f"Save {SAVE_LABELS.get(fmt, fmt)}",
                                id={"type": "save", "fmt": fmt})
                    for fmt in DOWNLOAD_FORMATS]
    return html.Div([
        dcc.Store(id="state", data=st.to_json(start)),
        dcc.Store(id="design", data=st.design_json(start)),
        dcc.Store(id="loaded", data=0),
        dcc.Store(id="drawn", data=-1),
        dcc.Store(id="drawn3d", data=-1),
        dcc.Download(id="download"),
        html.H1(["hardpoint serve: ", html.Span(start.name, id="corner-name"),
                 html.Span([" against the baseline ",
                            html.Span(start.baseline.name, id="baseline-name")],
                           className="against")]),
        html.Div(id="status", className="status"),
        html.Div([
            html.Button("Undo", id="undo"), html.Button("Redo", id="redo"),
            html.Button("Reset to baseline", id="reset"),
            html.Button("Make this the baseline", id="make-baseline",
                        title="measure Km and the scrub guard against the current design "
                              "from now on (Undo takes it back)"),
            dcc.Upload(html.Button(f"Load corner file ({formats})"), id="upload",
                       max_size=MAX_UPLOAD_BYTES, multiple=False, className="upload"),
            *save_buttons,
        ], className="toolbar"),
        html.Div(id="upload-message", className="message"),
        html.Div([
            html.Div([
                html.H2("Hardpoints"),
                html.P(f"Type a coordinate and press Enter; each may move up to "
                       f"±{range_mm:g} mm from its baseline.", className="hint"),
                _hardpoint_table(start.corner),
                html.Div(id="entry-message", className="message"),
                html.H2("Design variables"),
                dcc.Dropdown(id="dv-select", options=list(DESIGN_VARIABLES),
                             value=list(DEFAULT_SLIDERS), multi=True),
                html.Div(id="sliders"),
            ], className="column fixed"),
            html.Div([
                html.H2("Constraints"), html.Div(id="constraints"),
                html.H2("Responses"), html.Div(id="responses"),
                html.H2("Wear work (stroke mean)"), html.Div(id="wear-summary"),
            ], className="column"),
        ], className="columns"),
        dcc.Graph(id="alignment", config={"displaylogo": False}),
        html.Div([
            html.Div([
                dcc.Graph(id="corner3d", config={"displaylogo": False}),
                html.Label("wheel travel, mm (jounce +)"),
                dcc.Slider(id="travel", min=float(travel[0]), max=float(travel[-1]),
                           step=float(travel[1] - travel[0]), value=0.0,
                           marks={int(v): f"{v:g}" for v in np.linspace(travel[0], travel[-1],
                                                                         9)},
                           updatemode="mouseup"),
            ], className="column"),
            html.Div([dcc.Graph(id="wear-stroke", config={"displaylogo": False}),
                      dcc.Graph(id="wear-camber", config={"displaylogo": False}),
                      dcc.Graph(id="wear-toe", config={"displaylogo": False})],
                     className="column"),
        ], className="columns"),
    ], className="page")


# ----------------------------------------------------------------------------- tables
def _data(**values: str) -> dict[str, Any]:
    """HTML ``data-*`` attributes (the exact values, for scripts and tests)."""
    return {f"data-{k}": v for k, v in values.items()}


def _constraint_table(ev: Evaluation) -> html.Table:
    rows = [html.Tr([html.Th(h) for h in ("constraint", "bound", "baseline", "current",
                                           "margin", "status")])]
    for base, cur in zip(*ev.constraints, strict=True):
        status = ("cannot assemble" if not cur.assessed
                  else "pass" if cur.satisfied else "fail")
        rows.append(html.Tr([
            html.Td(cur.name), html.Td(cur.describe()),
            html.Td(_num(base.value, 4, cur.unit), className="num"),
            html.Td(_num(cur.value, 4, cur.unit), className="num"),
            html.Td(_num(cur.margin, 4, cur.unit), className="num"),
            html.Td(status, className=f"status-{status.split()[0]}"),
        ], id=f"constraint-{cur.name}",
            **_data(status=status, value=repr(math.nan if cur.value is None else cur.value))))
    return html.Table(rows, className="results")


def _response_table(ev: Evaluation) -> html.Table:
    rows = [html.Tr([html.Th(h) for h in ("response", "meaning", "baseline", "current", "Δ")])]
    for name, (b, c) in ev.responses.items():
        rows.append(html.Tr([
            html.Td(name), html.Td(RESPONSE_DESCRIPTIONS.get(name, ""), className="meaning"),
            html.Td(_num(b), className="num"), html.Td(_num(c), className="num"),
            html.Td(_num(c - b), className="num"),
        ], id=f"response-{name}", **_data(value=repr(c))))
    return html.Table(rows, className="results")


def _wear_table(ev: Evaluation) -> html.Div:
    base, cur = ev.wear
    if base is None:
        return html.Div("the baseline cannot assemble through the stroke", className="bad")
    rows = [html.Tr([html.Th(h) for h in ("N·mm per contact passage", "baseline", "current",
                                           "change")])]
    for key, label in (("comprehensive_nmm", "stroke mean"),
                       ("camber_part_nmm", "camber part (mean)"),
                       ("toe_part_nmm", "toe part (mean)"), ("max_nmm", "largest")):
        b = float(getattr(base.summary, key))
        c = float(getattr(cur.summary, key)) if cur is not None else math.nan
        rows.append(html.Tr([html.Td(label), html.Td(_num(b, 2), className="num"),
                             html.Td(_num(c, 2), className="num"),
                             html.Td(change_text(b, c), className="num")],
                            id=f"wear-{key}", **_data(value=repr(c))))
    note = html.P("change = 100 (current/baseline − 1): negative = less wear", className="hint")
    return html.Div([html.Table(rows, className="results"), note])


def _status(ev: Evaluation) -> html.Div:
    if ev.failure is not None:
        return html.Div(f"The current design cannot assemble: {ev.failure}", id="failure",
                        className="bad")
    n_fail = sum(1 for r in ev.constraints[1] if not r.satisfied)
    text = ("assembles through the stroke; all constraints met" if n_fail == 0 else
            f"assembles through the stroke; {n_fail} of {len(ev.constraints[1])} "
            "constraints not met")
    return html.Div(text, className="good" if n_fail == 0 else "warn")


# ----------------------------------------------------------------------------- app
_FLAT_INDEX = {f"{p}.{a}": 3 * i + j for i, p in enumerate(POINTS) for j, a in enumerate(AXES)}


def _flat_index(component_id: object) -> int:
    """Index into the flattened (33,) hardpoints of a pattern id ``{"var": "<point>.<axis>"}``."""
    var = component_id.get("var") if isinstance(component_id, dict) else None
    if var not in _FLAT_INDEX:
        raise BadRequest("unknown coordinate")
    return _FLAT_INDEX[var]


def _patch(update: dict[int, dict[str, Any]]) -> Patch:
    """A figure patch setting properties of some traces: ``{trace index: {prop: value}}``."""
    patch = Patch()
    for index, props in update.items():
        for key, value in props.items():
            patch["data"][index][key] = value
    return patch


def _load_state(data: object) -> st.EditState:
    try:
        return st.from_json(data)
    except st.InvalidState as exc:
        raise BadRequest(f"invalid page state: {exc}") from None


def _sent_design(data: object) -> tuple[Corner, np.ndarray, str]:
    """The baseline, points and name of the design the page sent (a bad one: 400)."""
    try:
        return st.design_from_json(data)
    except st.InvalidState as exc:
        raise BadRequest(f"invalid design: {exc}") from None


def _slider(variable: str, baseline: Corner, points: np.ndarray, range_mm: float) -> html.Div:
    base = baseline.coordinate(variable)
    value = baseline.with_points(points).coordinate(variable)
    lo, hi = base - range_mm, base + range_mm
    return html.Div([
        html.Label(variable, className="slider-label"),
        dcc.Slider(id={"type": "dv", "var": variable}, min=lo, max=hi, step=SLIDER_STEP_MM,
                   value=value, marks={lo: f"{lo:g}", base: "baseline", hi: f"{hi:g}"},
                   updatemode="mouseup", tooltip={"placement": "bottom"}),
    ], className="slider")


def _check_callback_body(app: dash.Dash) -> None:
    """Refuse (400) a callback request whose shape the page never sends."""
    body = flask.request.get_json(silent=True)
    if not isinstance(body, dict):
        raise BadRequest("callback request must be a JSON object")
    output = body.get("output")
    if not isinstance(output, str) or output not in app.callback_map:
        raise BadRequest("unknown callback output")
    for key in ("inputs", "state"):
        items = body.get(key, [])
        if not isinstance(items, list):
            raise BadRequest(f"{key} must be a list")
        for item in items:
            group = item if isinstance(item, list) else [item]
            for entry in group:
                if (not isinstance(entry, dict) or "id" not in entry
                        or not isinstance(entry.get("property"), str)
                        or not isinstance(entry["id"], str | dict)):
                    raise BadRequest(f"malformed {key} entry")
    outputs = body.get("outputs")
    groups = outputs if isinstance(outputs, list) else [outputs]
    for item in groups:
        for entry in item if isinstance(item, list) else [item]:
            if not isinstance(entry, dict) or not isinstance(entry.get("property"), str):
                raise BadRequest("malformed outputs entry")
    changed = body.get("changedPropIds", [])
    if not isinstance(changed, list) or not all(isinstance(c, str) for c in changed):
        raise BadRequest("changedPropIds must be a list of strings")


SAFE_METHODS = ("GET", "HEAD")
"""Methods that change nothing: their ``Origin`` header is not checked."""


def _forbidden(reason: str) -> flask.Response:
    """403 with a one-line plain-text reason."""
    response = flask.Response(f"403 forbidden: {reason}\n", status=403, mimetype="text/plain")
    response.headers["X-Content-Type-Options"] = "nosniff"
    return response


def create_app(corner: Corner, *, range_mm: float = st.DEFAULT_RANGE_MM,
               constraints: ConstraintSet = DEFAULT_CONSTRAINTS,
               rate_per_s: float = DEFAULT_RATE_PER_S, burst: int = DEFAULT_BURST,
               host: str = "127.0.0.1", port: int | None = None) -> dash.Dash:
    """Build the Dash app editing ``corner``.

    Parameters
    ----------
    corner : Corner
        The baseline design shown first.
    range_mm : float
        How far an entry or slider may move a coordinate from its baseline, mm.
    constraints : ConstraintSet
        The constraints rated with pass/fail and margin (any response expressions, e.g.
        guards such as ``trail_min_mm``).
    rate_per_s, burst : float, int
        Request-rate cap per client address: sustained requests per second and burst size.
    host : str
        The address the server listens on (``--host``): requests whose ``Host`` header
        names it or a loopback name are answered, any other with 403.
    port : int, optional
        The server's port, which the ``Origin`` header of a state-changing request must
        name; default: the port the request came in on.
    """
    app = dash.Dash(__name__, title=f"hardpoint serve: {corner.name}",
                    update_title=None, serve_locally=True)
    app.layout = _layout(corner, range_mm)
    server: flask.Flask = app.server
    server.config["MAX_CONTENT_LENGTH"] = MAX_REQUEST_BYTES
    limiter = RateLimiter(rate_per_s, burst)
    update_path = app.config.routes_pathname_prefix + "_dash-update-component"

    _guard_requests(app, HostCheck(host), limiter, port, update_path)
    _edit_callback(app, range_mm)
    _view_callbacks(app, constraints)
    _slider_and_download_callbacks(app, range_mm)
    return app


def _guard_requests(app: dash.Dash, hosts: HostCheck, limiter: RateLimiter, port: int | None,
                    update_path: str) -> None:
    """Refuse a request naming another host, a state-changing one from another origin, one
    over the rate cap or a malformed callback; answer an unexpected error in one line."""
    server: flask.Flask = app.server

    @server.before_request
    def _guard() -> flask.Response | None:
        request = flask.request
        problem = hosts.host_problem(request.headers.get("Host"))
        if problem is None and request.method not in SAFE_METHODS:
            here = port if port is not None else int(request.environ.get("SERVER_PORT") or 0)
            problem = hosts.origin_problem(request.headers.get("Origin"), here)
        if problem is not None:
            return _forbidden(problem)
        if not limiter.allow(flask.request.remote_addr or "?"):
            raise TooManyRequests("too many requests; slow down")
        if flask.request.path == update_path and flask.request.method == "POST":
            _check_callback_body(app)
        return None

    @server.errorhandler(Exception)
    def _malformed(exc: Exception) -> Any:
        if isinstance(exc, HTTPException):
            return exc
        if isinstance(exc, DependencyException):
            # a script or style outside Dash's registered libraries: there is no such file
            return NotFound()
        if flask.request.path == update_path:
            # Dash could not apply a callback request that passed the shape check (e.g. lists
            # of the wrong length): the request is at fault, not the server
            log.warning("refused a malformed callback request: %s: %s",
                        type(exc).__name__, exc)
            return BadRequest("malformed callback request")
        log.exception("internal error")
        return flask.Response("internal error", status=500)


def _edit_callback(app: dash.Dash, range_mm: float) -> None:
    """The callback of every edit: entries, sliders, undo, redo, reset, make-baseline and
    upload."""

    @app.callback(
        Output("state", "data"),
        Output("design", "data"),
        Output("loaded", "data"),
        Output({"type": "coord", "var": ALL}, "value"),
        Output({"type": "coord", "var": ALL}, "className"),
        Output({"type": "dv", "var": ALL}, "value"),
        Output("entry-message", "children"),
        Output("upload-message", "children"),
        Output("corner-name", "children"),
        Output("baseline-name", "children"),
        Output("undo", "disabled"),
        Output("redo", "disabled"),
        Input({"type": "coord", "var": ALL}, "value"),
        Input({"type": "dv", "var": ALL}, "value"),
        Input("undo", "n_clicks"),
        Input("redo", "n_clicks"),
        Input("reset", "n_clicks"),
        Input("make-baseline", "n_clicks"),
        Input("upload", "contents"),
        State("upload", "filename"),
        State("state", "data"),
        State("loaded", "data"),
    )
    def _edit(coord_values: list[Any], dv_values: list[Any], _undo: Any, _redo: Any,
              _reset: Any, _make_baseline: Any, upload: Any, filename: Any, data: Any,
              loaded: Any) -> tuple[Any, ...]:
        state = before = _load_state(data)
        trigger = ctx.triggered_id
        entry_msg: Any = ""
        upload_msg: Any = dash.no_update
        refused: str | None = None
        refused_text: Any = None
        new_loaded: Any = dash.no_update
        if trigger == "undo":
            state = st.undo(state)
        elif trigger == "redo":
            state = st.redo(state)
        elif trigger == "reset":
            state = st.reset(state)
        elif trigger == "make-baseline":
            state = st.make_baseline(state)
            upload_msg = html.Span(
                f"{state.name} is now the baseline: Km and the scrub guard are measured "
                "against it (Undo takes this back)." if state != before else
                f"{state.name} is the baseline already.", className="good",
                id="baseline-message")
        elif trigger == "upload":
            state, upload_msg = _upload(state, upload, filename, range_mm)
        elif isinstance(trigger, dict) and trigger.get("type") in ("coord", "dv"):
            variable = trigger.get("var")
            if variable not in (DESIGN_VARIABLES if trigger["type"] == "dv" else _FLAT_INDEX):
                raise BadRequest("unknown coordinate")
            value = ctx.triggered[0]["value"] if ctx.triggered else None
            try:
                state = st.push(state, st.check_entry(state, str(variable), value, range_mm))
            except InputError as exc:
                refused, refused_text = variable, value
                entry_msg = html.Span(f"{variable}: {exc.value!r} refused: {exc.problem}",
                                      className="bad", id="entry-error")
        current = state.corner
        flat = state.points.ravel()
        ids = [o["id"] for o in ctx.outputs_list[3]]
        values = [refused_text if i.get("var") == refused else _fmt(flat[_flat_index(i)])
                  for i in ids]
        classes = ["coord bad" if i.get("var") == refused else "coord" for i in ids]
        dv_out = []
        for o in ctx.outputs_list[5]:
            var = o["id"].get("var")
            if var not in DESIGN_VARIABLES:
                raise BadRequest("unknown design variable")
            dv_out.append(current.coordinate(var))
        if state.baseline != before.baseline or (trigger == "upload" and state != before):
            # a new baseline (or a loaded file): whole new figures and sliders
            new_loaded = (loaded if isinstance(loaded, int) else 0) + 1
        # the first call (page load) must send the state: the figures wait for it
        unchanged = trigger is not None and state == before
        if unchanged:
            stored: Any = dash.no_update
            design: Any = dash.no_update
        else:
            stored, design = st.to_json(state), st.design_json(state)
        return (stored, design, new_loaded, values, classes, dv_out, entry_msg, upload_msg,
                state.name, state.baseline.name, not state.can_undo, not state.can_redo)


def _upload(state: st.EditState, contents: Any, filename: Any, range_mm: float
            ) -> tuple[st.EditState, Any]:
    """Load an uploaded corner file as the current design, with the message saying so."""
    if not isinstance(contents, str) or not isinstance(filename, str):
        raise BadRequest("upload needs contents and filename")
    _, _, encoded = contents.partition(",")
    try:
        raw = base64.b64decode(encoded, validate=True)
    except (binascii.Error, ValueError):
        raise BadRequest("upload is not base64 data") from None
    try:
        corner, notes = corner_from_upload(raw, filename, defaults=state.baseline)
    except InputError as exc:
        return state, html.Span(str(exc), className="bad", id="upload-error")
    new = st.load(state, corner)
    parts = [f"loaded {corner.name} from {base_name(filename)} as the current design"]
    if corner.baseline_points is not None:
        parts[0] += (f"; the file records the baseline it was made from, {new.baseline.name}, "
                     "which is now the baseline (Undo takes both back).")
    else:
        parts[0] += (f"; the baseline stays {new.baseline.name} (Km and the scrub guard "
                     "are measured against it; Undo takes the upload back; "
                     "\"Make this the baseline\" makes the file the baseline).")
        differ = st.differing_data(state.baseline, corner)
        if differ:
            parts.append(f"The file's {', '.join(differ)} data differ from the "
                         "baseline's and are not used: the page rates every design with "
                         "the baseline's.")
    far = st.outside_range(new, range_mm)
    if far:
        parts.append(f"{len(far)} coordinates ({', '.join(far[:3])}"
                     f"{', ...' if len(far) > 3 else ''}) lie further than "
                     f"±{range_mm:g} mm from the baseline: entries and sliders move a "
                     "coordinate only within that range of it.")
    msg = html.Span(" ".join((*parts, *notes)), className="good", id="upload-ok")
    return new, msg


def _view_callbacks(app: dash.Dash, constraints: ConstraintSet) -> None:
    """The callbacks drawing the evaluated design: status, tables, curves and 3-D view."""

    @functools.lru_cache(maxsize=4)
    def evaluator(baseline_text: str) -> Evaluator:
        """The evaluator of one baseline (its own sweep, responses and wear done once)."""
        return Evaluator(st.baseline_from_text(baseline_text), constraints=constraints)

    @functools.lru_cache(maxsize=8)
    def _evaluated(baseline_text: str, points: tuple[float, ...]) -> Evaluation:
        return evaluator(baseline_text)(np.array(points).reshape(11, 3))

    def load_design(data: Any) -> tuple[Corner, np.ndarray, Evaluation]:
        """Check the design sent by the page and evaluate it (the tables and the 3-D view
        ask for the same design one after the other: the second gets it from the cache)."""
        baseline, points, _ = _sent_design(data)
        return baseline, points, _evaluated(data["baseline"], tuple(points.ravel().tolist()))

    @app.callback(
        Output("status", "children"),
        Output({"type": "base", "var": ALL}, "children"),
        Output({"type": "delta", "var": ALL}, "children"),
        Output("constraints", "children"),
        Output("responses", "children"),
        Output("wear-summary", "children"),
        Output("alignment", "figure"),
        Output("wear-stroke", "figure"),
        Output("wear-camber", "figure"),
        Output("wear-toe", "figure"),
        Output("drawn", "data"),
        Input("design", "data"),
        Input("loaded", "data"),
        State("drawn", "data"),
    )
    def _render(data: Any, loaded: Any, drawn: Any) -> tuple[Any, ...]:
        baseline, points, ev = load_design(data)
        # the whole figure for a newly loaded corner (or the first drawing), else a patch
        full = loaded != drawn
        base = baseline.points.ravel()
        delta = points.ravel() - base
        base_cells = [_fmt(base[_flat_index(o["id"])]) for o in ctx.outputs_list[1]]
        delta_cells = [f"{delta[k]:+.3f}" if delta[k] != 0.0 else "0"
                       for k in (_flat_index(o["id"]) for o in ctx.outputs_list[2])]
        if full:
            alignment: Any = figures.figure_dict(figures.alignment_figure(
                ev, constraints, baseline_kpi_deg(baseline)))
            stroke: Any = figures.figure_dict(figures.wear_stroke_figure(ev))
            by_angle: list[Any] = [figures.figure_dict(figures.wear_angle_figure(ev, a))
                                   for a in ("camber", "toe")]
        else:
            alignment = _patch(figures.alignment_update(ev, constraints))
            stroke = _patch(figures.wear_stroke_update(ev))
            by_angle = [_patch(figures.wear_angle_update(ev, a)) for a in ("camber", "toe")]
        return (_status(ev), base_cells, delta_cells, _constraint_table(ev),
                _response_table(ev), _wear_table(ev), alignment, stroke, *by_angle, loaded)

    @app.callback(
        Output("corner3d", "figure"),
        Output("drawn3d", "data"),
        Input("design", "data"),
        Input("travel", "value"),
        Input("loaded", "data"),
        State("drawn3d", "data"),
    )
    def _corner3d(data: Any, travel_mm: Any, loaded: Any, drawn: Any) -> tuple[Any, ...]:
        baseline, points, ev = load_design(data)
        if (isinstance(travel_mm, bool) or not isinstance(travel_mm, int | float)
                or not math.isfinite(travel_mm)):
            raise BadRequest("travel must be a number")
        index = int(np.argmin(np.abs(DEFAULT_TRAVEL_MM - float(travel_mm))))
        title, traces = figures.corner_update(baseline, points, ev, index)
        if loaded != drawn:
            fig: Any = figures.figure_dict(figures.corner_figure(baseline, points, ev))
            for i, xyz in traces.items():
                fig["data"][i].update(xyz)
        else:
            fig = _patch(traces)
        fig["layout"]["title"]["text"] = title
        return fig, loaded


def _slider_and_download_callbacks(app: dash.Dash, range_mm: float) -> None:
    """The callbacks of the slider list and of the downloads."""

    @app.callback(
        Output("sliders", "children"),
        Input("dv-select", "value"),
        Input("loaded", "data"),
        State("design", "data"),
    )
    def _sliders(selected: Any, _loaded: Any, data: Any) -> list[html.Div]:
        baseline, points, _ = _sent_design(data)
        if selected is None:
            selected = []
        if not isinstance(selected, list) or not all(v in DESIGN_VARIABLES for v in selected):
            raise BadRequest("unknown design variable")
        return [_slider(v, baseline, points, range_mm) for v in dict.fromkeys(selected)]

    @app.callback(
        Output("download", "data"),
        Input({"type": "save", "fmt": ALL}, "n_clicks"),
        State("design", "data"),
        prevent_initial_call=True,
    )
    def _download(clicks: Any, data: Any) -> Any:
        trigger = ctx.triggered_id
        if not isinstance(trigger, dict) or trigger.get("fmt") not in DOWNLOAD_FORMATS:
            raise BadRequest("unknown download format")
        if not any(isinstance(c, int) and c > 0 for c in (clicks or [])):
            return dash.no_update
        baseline, points, name = _sent_design(data)
        fmt = str(trigger["fmt"])
        corner = baseline.with_points(points, name=name)
        name = _SAFE_NAME.sub("_", corner.name).strip("._") or "corner"
        return {"content": corner_download(corner, fmt),
                "filename": f"{name}{DOWNLOAD_FORMATS[fmt]}", "type": "text/plain"}


def run(app: dash.Dash, host: str, port: int) -> None:
    """Serve ``app`` until interrupted (Flask's threaded server)."""
    logging.getLogger("werkzeug").setLevel(logging.WARNING)
    print(f"hardpoint serve: http://{host}:{port}/  (Ctrl+C to stop)", file=sys.stdout,
          flush=True)
    app.run(host=host, port=port, debug=False)


__all__ = ["create_app", "run"]
