"""One self-contained HTML report, rendered by Jinja2 templates with autoescaping.

The page is a list of :class:`Section` objects, each a list of blocks (text, status lines,
tables, figures, images, collapsible details). Every string is escaped by the template
engine; the only markup passed through is plotly's own figure ``<div>`` (whose data plotly
data is JSON with ``<``, ``>`` and ``&`` escaped) and base64 PNG data. The plotly
JavaScript is embedded once in the page head, so the file opens without a network; each
figure is drawn when it nears the viewport (``hardpointRenderAll()`` draws them all, as
printing does). No maths here.
"""

from __future__ import annotations

import base64
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jinja2
import pandas as pd
import plotly.graph_objects as go
import plotly.io as pio
from plotly.offline import get_plotlyjs

from hardpoint.io.files import write_text

_ENV = jinja2.Environment(
    loader=jinja2.PackageLoader("hardpoint.report", "templates"),
    autoescape=jinja2.select_autoescape(enabled_extensions=("html", "j2"),
                                        default_for_string=True, default=True),
    undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)


@dataclass(frozen=True)
class Text:
    """A paragraph of plain text; ``css`` one of "", "note", "good", "bad", "warn"."""

    text: str
    css: str = "note"
    kind: str = field(default="text", init=False)


@dataclass(frozen=True)
class Table:
    """A table of already formatted cells.

    Attributes
    ----------
    caption : str
    columns : list of str
    rows : list of list of str
    sortable : bool
        Click a heading to sort by that column.
    row_css : list of str, optional
        A CSS class per row ("bad", "warn", ...).
    table_id : str
        ``id`` of the ``<table>`` (for tests and links), optional.
    """

    caption: str
    columns: list[str]
    rows: list[list[str]]
    sortable: bool = False
    row_css: list[str] | None = None
    table_id: str = ""
    kind: str = field(default="table", init=False)


@dataclass(frozen=True)
class Figure:
    """A plotly figure (rendered without its JavaScript library) and a caption."""

    figure: go.Figure
    caption: str = ""
    kind: str = field(default="figure", init=False)


@dataclass(frozen=True)
class Image:
    """A PNG file embedded as base64 data (the report stays self-contained).

    The file is read when the report is rendered, so that a figure still being written in
    the background can be referred to.
    """

    path: Path
    caption: str
    kind: str = field(default="image", init=False)

    @classmethod
    def from_file(cls, path: str | os.PathLike[str], caption: str) -> Image:
        return cls(Path(path), caption)

    @property
    def data_uri(self) -> str:
        png = self.path.read_bytes()
        return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


@dataclass(frozen=True)
class Gallery:
    """Several images side by side."""

    images: list[Image]
    caption: str = ""
    kind: str = field(default="gallery", init=False)


@dataclass(frozen=True)
class Details:
    """Blocks hidden behind a one-line summary until clicked."""

    summary: str
    blocks: list[Any]
    kind: str = field(default="details", init=False)


@dataclass(frozen=True)
class Facts:
    """Label/value pairs in a grid (the executive summary); ``css`` per value."""

    items: list[tuple[str, str, str]]
    kind: str = field(default="facts", init=False)


@dataclass
class Section:
    """One part of the report: a title and a list of blocks, drawn in order."""

    title: str
    blocks: list[Any] = field(default_factory=list)
    anchor: str = ""

    def __post_init__(self) -> None:
        if not self.anchor:
            self.anchor = "".join(c if c.isalnum() else "-"
                                  for c in self.title.lower()).strip("-")


def table(caption: str, df: pd.DataFrame, *, sortable: bool = False,
          formats: dict[str, str] | None = None, default_format: str = "{:.4g}",
          row_css: list[str] | None = None, table_id: str = "") -> Table:
    """A :class:`Table` from a DataFrame; numbers formatted by column (``formats``)."""
    formats = formats or {}

    def cell(col: str, v: Any) -> str:
        if v is None or (isinstance(v, float) and v != v):
            return "–"
        if isinstance(v, bool):
            return "yes" if v else "no"
        if isinstance(v, int | float) and not isinstance(v, bool):
            return formats.get(col, default_format).format(v)
        return str(v)

    rows = [[cell(c, v) for c, v in zip(df.columns, r, strict=True)]
            for r in df.itertuples(index=False)]
    return Table(caption, [str(c) for c in df.columns], rows, sortable, row_css, table_id)


def figure_json(fig: go.Figure) -> str:
    """The figure as JSON safe inside ``<script type="application/json">``.

    ``<``, ``>`` and ``&`` occur in JSON only inside strings, where their ``\\u`` escapes
    mean the same text; escaped, no user string (a constraint name) can close the script.
    """
    text = str(pio.to_json(fig, validate=False, engine="json"))
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def _figure_html(fig: go.Figure, div_id: str) -> str:
    """A placeholder of the figure's height and its JSON; the page script draws it when it
    comes near the viewport (so the page opens fast however many figures it holds)."""
    height = int(fig.layout.height or 450)
    return (f'<div class="plotly-graph-div lazy-plot" id="{div_id}" '
            f'style="height:{height}px; width:100%;"></div>'
            f'<script type="application/json" id="{div_id}-data">{figure_json(fig)}</script>')


def render(title: str, subtitle_lines: Sequence[str], sections: Sequence[Section]) -> str:
    """Return the HTML text of a report."""
    counter = {"n": 0}

    def figure_html(fig: go.Figure) -> str:
        counter["n"] += 1
        return _figure_html(fig, f"figure-{counter['n']}")

    template = _ENV.get_template("report.html.j2")
    return template.render(title=title, subtitle_lines=list(subtitle_lines),
                           sections=list(sections), plotly_js=get_plotlyjs(),
                           figure_html=figure_html)


def write(path: str | os.PathLike[str], title: str, subtitle_lines: Sequence[str],
          sections: Sequence[Section]) -> Path:
    """Write the report to ``path`` atomically; return the path."""
    return write_text(path, render(title, subtitle_lines, sections))
