"""The ``hardpoint serve`` web app through its HTTP API (Flask's test client, the real Dash app):
edits, undo, uploads, downloads, refusals, size and rate caps, and a fuzz of the endpoints."""

from __future__ import annotations

import base64
import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as hs

from hardpoint.io import corner_from_text, corner_to_text
from hardpoint.io.corner_file import load_preset, parse, preset_text
from hardpoint.kinematics.responses import baseline_kpi_deg, responses
from hardpoint.kinematics.sweep import sweep
from hardpoint.names import RESPONSES
from hardpoint.optim.constraints import DEFAULT_CONSTRAINTS
from hardpoint.serve import state as st
from hardpoint.serve.app import MAX_REQUEST_BYTES, create_app
from hardpoint.serve.client import COORDINATES, callback_body, coord_prop, find_callback
from hardpoint.serve.evaluate import CURVE_METRICS
from hardpoint.serve.figures import current_traces
from hardpoint.serve.files import DOWNLOAD_FORMATS
from hardpoint.tyre.model import TyreModel

ROVER = load_preset("lunar-rover")
UPDATE = "/_dash-update-component"
MATCHES = {"coord": COORDINATES, "dv": [], "base": COORDINATES, "delta": COORDINATES,
           "save": ["toml", "adams", "chrono", "csv"]}


@pytest.fixture(scope="module")
def app():
    return create_app(ROVER, rate_per_s=1e9, burst=10**9)


@pytest.fixture(scope="module")
def http(app):
    return app.server.test_client()


@pytest.fixture(scope="module")
def deps(http):
    return http.get("/_dash-dependencies").get_json()


def page_values(state: st.EditState) -> list[str]:
    return [f"{v:.10g}" for v in state.points.ravel()]


def call(http, deps, output: str, values: dict, changed: list[str], matches=None):
    body = callback_body(find_callback(deps, output), values, {**MATCHES, **(matches or {})},
                         changed)
    return http.post(UPDATE, json=body)


def edit(http, deps, state: st.EditState, variable: str | None, text, *, trigger=None,
         upload=None, loaded=0):
    values = page_values(state)
    changed = [] if trigger is None else [trigger]
    if variable is not None:
        values[COORDINATES.index(variable)] = text
        changed = [coord_prop(variable)]
    vals = {"coord.value": values, "state.data": st.to_json(state), "loaded.data": loaded}
    if upload is not None:
        vals["upload.contents"], vals["upload.filename"] = upload
    r = call(http, deps, "state.data", vals, changed)
    assert r.status_code == 200, r.data[:300]
    return r.get_json()["response"]


def render(http, deps, design, loaded=0, drawn=0):
    r = call(http, deps, "status.children",
             {"design.data": design, "loaded.data": loaded, "drawn.data": drawn},
             ["design.data"])
    assert r.status_code == 200, r.data[:300]
    return r.get_json()["response"]


def rows(table_json) -> dict[str, dict]:
    """``{row id: props}`` of a results table in a callback response."""
    return {tr["props"]["id"]: tr["props"] for tr in table_json["props"]["children"]
            if "id" in tr["props"]}


def patch_values(patch: dict) -> dict[tuple, object]:
    assert patch["__dash_patch_update"] == "__dash_patch_update"
    return {tuple(op["location"]): op["params"]["value"] for op in patch["operations"]
            if op["operation"] == "Assign"}


# ----------------------------------------------------------------------------- edits
def test_an_edit_updates_toe_curve_and_constraints_as_the_sweep_does(http, deps):
    out = edit(http, deps, st.initial(ROVER), "uca_outer.z", "550.1")
    new = st.from_json(out["state"]["data"])
    assert new.corner.coordinate("uca_outer.z") == 550.1
    assert new.can_undo
    assert out["design"]["data"] == st.design_json(new)
    page = render(http, deps, out["design"]["data"])
    corner = ROVER.moved({"uca_outer.z": 550.1})
    reference = sweep(corner)
    ops = patch_values(page["alignment"]["figure"])
    toe = ops[("data", current_traces(DEFAULT_CONSTRAINTS)[CURVE_METRICS.index("toe_deg")],
               "y")]
    np.testing.assert_allclose(np.array(toe, dtype=float), reference.toe_deg, rtol=0, atol=0)
    want = responses(reference, baseline_kpi_deg(ROVER),
                     baseline_scrub_mm=sweep(ROVER).scrub_radius_mm,
                     tyre=TyreModel.from_corner(ROVER), names=RESPONSES)
    got = rows(page["constraints"]["children"])
    report = DEFAULT_CONSTRAINTS.report({k: np.atleast_1d(v) for k, v in want.items()})
    assert len(report) == len(got)
    for r in report:
        status = got[f"constraint-{r.name}"]["data-status"]
        assert status == ("pass" if r.satisfied else "fail")
        assert float(got[f"constraint-{r.name}"]["data-value"]) == pytest.approx(
            r.value, rel=1e-12, abs=1e-12)
    deltas = page[json.dumps({"type": "delta", "var": "uca_outer.z"}, sort_keys=True,
                             separators=(",", ":"))]["children"]
    assert deltas == "-5.000"


def test_a_bad_entry_is_refused_in_its_field(http, deps):
    state = st.initial(ROVER)
    out = edit(http, deps, state, "lca_outer.z", "12a")
    assert "state" not in out and "design" not in out  # the design is unchanged
    key = json.dumps({"type": "coord", "var": "lca_outer.z"}, sort_keys=True,
                     separators=(",", ":"))
    assert out[key]["className"] == "coord bad"
    assert out[key]["value"] == "12a"  # the entry stays for the user to correct
    message = out["entry-message"]["children"]["props"]["children"]
    assert message == "lca_outer.z: '12a' refused: is not a number (mm)"
    far = edit(http, deps, state, "lca_outer.z", "999")
    assert "outside the baseline 130.02 +/- 20 mm" in far["entry-message"]["children"][
        "props"]["children"]


def test_a_slider_moves_its_design_variable_within_bounds(http, deps):
    state = st.initial(ROVER)
    dv_prop = json.dumps({"type": "dv", "var": "tierod_outer.z"}, sort_keys=True,
                         separators=(",", ":")) + ".value"

    def slide(value):
        r = call(http, deps, "state.data",
                 {"coord.value": page_values(state), "dv.value": [value],
                  "state.data": st.to_json(state), "loaded.data": 0}, [dv_prop],
                 matches={"dv": ["tierod_outer.z"]})
        assert r.status_code == 200
        return r.get_json()["response"]

    moved = st.from_json(slide(334.5)["state"]["data"])
    assert moved.corner.coordinate("tierod_outer.z") == 334.5
    refused = slide(351.0)
    assert "state" not in refused
    assert "outside the baseline 330 +/- 20 mm" in refused["entry-message"]["children"][
        "props"]["children"]


def test_undo_redo_reset(http, deps):
    state = st.from_json(edit(http, deps, st.initial(ROVER), "tierod_inner.z",
                              "333")["state"]["data"])
    undone = st.from_json(edit(http, deps, state, None, None, trigger="undo.n_clicks")
                          ["state"]["data"])
    np.testing.assert_array_equal(undone.points, ROVER.points)
    redone = st.from_json(edit(http, deps, undone, None, None, trigger="redo.n_clicks")
                          ["state"]["data"])
    assert redone.corner.coordinate("tierod_inner.z") == 333.0
    reset = st.from_json(edit(http, deps, redone, None, None, trigger="reset.n_clicks")
                         ["state"]["data"])
    np.testing.assert_array_equal(reset.points, ROVER.points)
    assert reset.can_undo


def test_upload_reads_the_content_never_the_path(http, deps, tmp_path):
    text = preset_text("lunar-rover-published-opt")
    contents = "data:application/octet-stream;base64," + base64.b64encode(
        text.encode()).decode()
    # the name points at a real file on this machine with other content: it must not be read
    decoy = tmp_path / "decoy.toml"
    decoy.write_text(preset_text("lunar-rover"))
    out = edit(http, deps, st.initial(ROVER), None, None, trigger="upload.contents",
               upload=(contents, str(decoy)))
    loaded = st.from_json(out["state"]["data"])
    # the file is the current design; the baseline stays (the file records none)
    assert loaded.name == "lunar-rover-published-opt"
    assert loaded.baseline == ROVER
    np.testing.assert_array_equal(loaded.points, parse(
        __import__("tomllib").loads(text), "x").points)
    assert out["loaded"]["data"] == 1
    assert out["corner-name"]["children"] == "lunar-rover-published-opt"
    assert out["baseline-name"]["children"] == "lunar-rover"
    assert out["undo"]["disabled"] is False
    page = render(http, deps, out["design"]["data"], loaded=1, drawn=0)
    assert "data" in page["alignment"]["figure"]  # a new corner gets whole new figures


def _contents(text: str) -> str:
    return "data:;base64," + base64.b64encode(text.encode()).decode()


def test_upload_then_make_baseline_each_one_undoable_step(http, deps):
    opt = load_preset("lunar-rover-published-opt")
    start = st.from_json(edit(http, deps, st.initial(ROVER), "lca_outer.z", "131")
                         ["state"]["data"])
    out = edit(http, deps, start, None, None, trigger="upload.contents",
               upload=(_contents(corner_to_text(opt, "toml")), "opt.toml"))
    loaded = st.from_json(out["state"]["data"])
    assert loaded.baseline == ROVER and loaded.name == opt.name
    message = out["upload-message"]["children"]["props"]["children"]
    assert "as the current design; the baseline stays lunar-rover" in message
    # the baseline's Km and scrub guard are 0 with their whole margin; the upload's are
    # measured against the baseline
    page = render(http, deps, out["design"]["data"], loaded=1, drawn=0)
    km, scrub = (rows(page["constraints"]["children"])[f"constraint-{n}"]["children"]
                 for n in ("Km", "scrub_change_max_mm"))
    assert [c["props"]["children"] for c in km[2:5]] == [
        "0.0000 deg", f"{baseline_kpi_deg(opt) - baseline_kpi_deg(ROVER):.4f} deg",
        f"{1 - abs(baseline_kpi_deg(opt) - baseline_kpi_deg(ROVER)):.4f} deg"]
    assert scrub[2]["props"]["children"] == "0.0000 mm"
    assert scrub[3]["props"]["children"] != "0.0000 mm"
    undone = st.from_json(edit(http, deps, loaded, None, None, trigger="undo.n_clicks")
                          ["state"]["data"])
    np.testing.assert_array_equal(undone.points, start.points)

    made_out = edit(http, deps, loaded, None, None, trigger="make-baseline.n_clicks")
    made = st.from_json(made_out["state"]["data"])
    assert made.baseline.name == opt.name
    np.testing.assert_array_equal(made.baseline.points, opt.points)
    assert made_out["baseline-name"]["children"] == opt.name
    assert made_out["loaded"]["data"] == 1  # a new baseline: whole new figures
    assert made_out["undo"]["disabled"] is False
    assert "is now the baseline" in made_out["upload-message"]["children"]["props"]["children"]
    back_out = edit(http, deps, made, None, None, trigger="undo.n_clicks", loaded=1)
    back = st.from_json(back_out["state"]["data"])
    assert back.baseline == ROVER and back_out["baseline-name"]["children"] == "lunar-rover"
    assert back_out["loaded"]["data"] == 2


def test_upload_of_a_file_recording_its_baseline_uses_that_baseline(http, deps):
    older = ROVER.moved({"uca_outer.z": 552.0}, name="older-rover")
    chosen = load_preset("lunar-rover-published-opt").with_baseline(older)
    out = edit(http, deps, st.initial(ROVER), None, None, trigger="upload.contents",
               upload=(_contents(corner_to_text(chosen, "toml")), "chosen.toml"))
    loaded = st.from_json(out["state"]["data"])
    assert loaded.baseline.name == "older-rover"
    np.testing.assert_array_equal(loaded.baseline.points, older.points)
    np.testing.assert_array_equal(loaded.points, chosen.points)
    message = out["upload-message"]["children"]["props"]["children"]
    assert "records the baseline it was made from, older-rover, which is now the baseline" in (
        message)
    back = st.undo(loaded)
    assert back.baseline == ROVER
    np.testing.assert_array_equal(back.points, ROVER.points)


@pytest.mark.parametrize(("payload", "name", "message"), [
    (b"#" * 1_000_001, "big.toml", "too large"),
    (b"[points]\nuca_front = 3\n", "bad.toml", "bad.toml: points.uca_front = 3"),
    (b"MZ\x90\x00", "x.exe", "unknown corner file type"),
])
def test_a_bad_upload_is_named_and_the_design_kept(http, deps, payload, name, message):
    contents = "data:;base64," + base64.b64encode(payload).decode()
    out = edit(http, deps, st.initial(ROVER), None, None, trigger="upload.contents",
               upload=(contents, name))
    assert "state" not in out
    assert message in out["upload-message"]["children"]["props"]["children"]


@pytest.mark.parametrize(("fmt", "suffix"), [("toml", ".toml"), ("adams", ".sub"),
                                             ("chrono", ".json"), ("csv", ".csv")])
def test_download_is_the_current_design(http, deps, fmt, suffix):
    state = st.from_json(edit(http, deps, st.initial(ROVER), "lca_front.x",
                              "1570.5")["state"]["data"])
    fmts = list(DOWNLOAD_FORMATS)
    r = call(http, deps, "download.data",
             {"save.n_clicks": [1 if f == fmt else None for f in fmts],
              "design.data": st.design_json(state)},
             [json.dumps({"fmt": fmt, "type": "save"}, separators=(",", ":")) + ".n_clicks"],
             matches={"save": fmts})
    assert r.status_code == 200
    data = r.get_json()["response"]["download"]["data"]
    assert data["filename"] == f"lunar-rover{suffix}"
    corner = corner_from_text(data["content"], fmt, source=data["filename"], defaults=ROVER)
    np.testing.assert_array_equal(corner.points, state.points)


def test_upload_of_an_adams_file(http, deps):
    opt = load_preset("lunar-rover-published-opt")
    text = corner_to_text(opt, "adams")
    contents = "data:;base64," + base64.b64encode(text.encode()).decode()
    out = edit(http, deps, st.initial(ROVER), None, None, trigger="upload.contents",
               upload=(contents, "front_left.sub"))
    loaded = st.from_json(out["state"]["data"])
    np.testing.assert_array_equal(loaded.points, opt.points)
    assert loaded.name == "front_left"
    assert loaded.baseline == ROVER  # the upload changes the current design only
    # data the .sub file does not hold comes from the corner that was open
    assert loaded.corner.tyre == ROVER.tyre


def test_an_unassemblable_design_renders_with_its_reason(http, deps):
    out = edit(http, deps, st.initial(ROVER), "uca_outer.z", "540")
    state = st.from_json(out["state"]["data"])
    state = st.push(state, ROVER.moved({"uca_outer.z": 475.1}).points)  # beyond the entry range
    page = render(http, deps, st.design_json(state))
    status = page["status"]["children"]["props"]
    assert status["id"] == "failure"
    assert "fails at travel" in status["children"] and "arms lock up" in status["children"]
    statuses = {r["data-status"] for r in rows(page["constraints"]["children"]).values()}
    assert statuses == {"cannot assemble"}


# ----------------------------------------------------------------------------- safety
def test_request_size_cap(http):
    r = http.post(UPDATE, data=b"x" * (MAX_REQUEST_BYTES + 1),
                  content_type="application/json")
    assert r.status_code == 413


def test_request_rate_cap():
    limited = create_app(ROVER, rate_per_s=0.5, burst=5).server.test_client()
    codes = [limited.get("/_dash-layout").status_code for _ in range(8)]
    assert codes[:5] == [200] * 5
    assert set(codes[5:]) == {429}


def test_no_file_outside_the_page_is_served(http):
    for path in ("/assets/../app.py", "/assets/..%2fapp.py", "/etc/passwd",
                 "/_dash-component-suites/../../../etc/passwd", "/assets/%2e%2e/state.py",
                 "/_dash-component-suites/dash/../../hardpoint/serve/app.py",
                 "/assets/..%2f..%2f..%2fcorner.py"):
        with http.get(path) as r:
            r.get_data()
        # Dash answers unknown paths with its page (client-side routing) or refuses them
        assert r.status_code in (400, 404) or (
            r.status_code == 200 and b"<title>hardpoint serve: lunar-rover</title>" in r.data
            and b'id="react-entry-point"' in r.data), path
        assert b"def " not in r.data and b"root:" not in r.data, path
    with http.get("/assets/serve.css") as css:
        assert b"input.coord" in css.data


JSON = hs.recursive(hs.none() | hs.booleans() | hs.floats(allow_nan=False)
                    | hs.integers() | hs.text(max_size=20),
                    lambda inner: hs.lists(inner, max_size=4)
                    | hs.dictionaries(hs.text(max_size=10), inner, max_size=4), max_leaves=15)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(body=hs.one_of(JSON.map(json.dumps), hs.binary(max_size=200).map(bytes)))
def test_fuzz_random_bodies_get_4xx(http, body):
    r = http.post(UPDATE, data=body, content_type="application/json")
    assert 400 <= r.status_code < 500


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(which=hs.integers(0, 5), values=hs.lists(JSON, min_size=1, max_size=6),
       tamper=hs.integers(0, 4), data=hs.data())
def test_fuzz_page_shaped_requests_with_random_values_never_crash(http, deps, which, values,
                                                                  tamper, data):
    """Requests shaped like the page's own, with random values and random damage."""
    dep = deps[which % len(deps)]
    keys = [f"{i['id']}.{i['property']}" for i in dep["inputs"] + dep["state"]]
    vals = {k: values[j % len(values)] for j, k in enumerate(keys)}
    for k in keys:
        if "ALL" in k:
            kind = json.loads(k.rpartition(".")[0])["type"]
            vals[f"{kind}.{k.rpartition('.')[2]}"] = data.draw(hs.lists(JSON, max_size=40))
    matches = {k: data.draw(hs.lists(hs.sampled_from(v) if v else hs.text(max_size=8),
                                     max_size=40)) if tamper == 1 else v
               for k, v in MATCHES.items()}
    body = callback_body(dep, vals, matches, data.draw(hs.lists(hs.sampled_from(keys)
                                                                 | hs.text(), max_size=3)))
    if tamper == 2:
        body[data.draw(hs.sampled_from(sorted(body)))] = data.draw(JSON)
    elif tamper == 3:
        body["state"] = body["state"][:-1]
    r = http.post(UPDATE, json=body)
    assert r.status_code < 500, r.data[:300]
    if r.status_code >= 400:
        assert r.status_code in (400, 413, 429)


def test_the_server_still_works_after_the_fuzz(http, deps):
    out = edit(http, deps, st.initial(ROVER), "lca_outer.x", "1760")
    assert math.isclose(st.from_json(out["state"]["data"]).corner.coordinate("lca_outer.x"),
                        1760.0)


def _broken_workbooks() -> dict[str, bytes]:
    """Workbooks the audit sent: a truncated sheet XML, NaN in a numeric cell, no sheet."""
    import io
    import zipfile

    from hardpoint.io import corner_to_bytes

    good = corner_to_bytes(ROVER, "xlsx")

    def rewrite(change) -> bytes:
        src = zipfile.ZipFile(io.BytesIO(good))
        out = io.BytesIO()
        with zipfile.ZipFile(out, "w") as dst:
            for item in src.infolist():
                data = change(item.filename, src.read(item.filename))
                if data is not None:
                    dst.writestr(item, data)
        return out.getvalue()

    sheet = "xl/worksheets/sheet1.xml"
    return {
        "truncated": rewrite(lambda n, d: d[: len(d) // 2] if n == sheet else d),
        "nan": rewrite(lambda n, d: d.replace(b"<v>1697.45</v>", b"<v>NaN</v>")
                       if n == sheet else d),
        "no sheet": rewrite(lambda n, d: None if n == sheet else d),
    }


@pytest.mark.parametrize("case", ["truncated", "nan", "no sheet"])
def test_a_broken_workbook_upload_shows_its_one_line_reason(http, deps, case):
    """Such an upload got HTTP 400 'malformed callback request' and nothing on the page;
    now the page keeps the design and shows the reader's one line."""
    data = _broken_workbooks()[case]
    contents = "data:;base64," + base64.b64encode(data).decode()
    start = st.initial(ROVER)
    out = edit(http, deps, start, None, None, trigger="upload.contents",
               upload=(contents, "corner.xlsx"))
    message = str(out["upload-message"]["children"])
    assert "corner.xlsx" in message and "Traceback" not in message, message
    assert len(message.splitlines()) == 1
    if "state" in out:  # else left as it was (no update)
        assert st.from_json(out["state"]["data"]).points.tolist() == start.points.tolist()
