"""Figures of a sensitivity study: ranked share of the total effect per response."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from matplotlib.figure import Figure

from hardpoint import palette
from hardpoint.doe.sensitivity import SHARE_INDEX, SensitivityResult
from hardpoint.names import DESIGN_VARIABLES, RESPONSE_DESCRIPTIONS, dv_number

OBJECTIVE_DESCRIPTIONS = {
    "f1": "camber change Cx - Cs, deg",
    "f2": "toe change Tx - Ts, deg",
}


def _label(name: str) -> str:
    return f"{name} (DV{dv_number(name)})" if name in DESIGN_VARIABLES else name


def share_bar_chart(result: SensitivityResult, response: str, *,
                    threshold_pct: float | None = None, selected: Iterable[str] = (),
                    top: int | None = None) -> Figure:
    """Ranked horizontal bar chart of each variable's share of the total effect.

    Parameters
    ----------
    result : SensitivityResult
    response : str
        One of ``result.responses``.
    threshold_pct : float, optional
        Selection threshold, %, drawn as a vertical line.
    selected : iterable of str
        Selected variables, drawn in a darker colour.
    top : int, optional
        Show only the ``top`` largest shares.
    """
    ranking = result.ranking(response)
    if top is not None:
        ranking = ranking[:top]
    names = [n for n, _ in ranking][::-1]
    shares = np.array([s for _, s in ranking][::-1])
    chosen = set(selected)
    colours = ["tab:blue" if n in chosen else "tab:gray" for n in names]
    fig = Figure(figsize=(7.0, 0.28 * len(names) + 1.4), layout="constrained")
    ax = fig.subplots()
    ax.barh(np.arange(len(names)), shares, color=colours)
    ax.set_yticks(np.arange(len(names)), [_label(n) for n in names], fontsize=8)
    for y, s in enumerate(shares):
        ax.text(s, y, f" {s:.1f}", va="center", fontsize=7)
    if chosen:  # say what the colours drawn mean
        for colour, label in (("tab:blue", "kept by the screen (by any of its responses)"),
                              ("tab:gray", "not kept")):
            if colour in colours:
                ax.plot([], [], ls="", marker="s", color=colour, label=label)
    if threshold_pct is not None:
        ax.axvline(threshold_pct, color="tab:red", lw=1.0, ls="--",
                   label=f"threshold {threshold_pct:g} %")
    if chosen or threshold_pct is not None:
        ax.legend(loc="lower right", fontsize=8)
    ax.set_xlim(0.0, max(float(shares.max(initial=0.0)) * 1.15, 1.0))
    ax.set_xlabel(f"share of total effect, % (from {SHARE_INDEX[result.method]})")
    description = RESPONSE_DESCRIPTIONS.get(response, OBJECTIVE_DESCRIPTIONS.get(response, ""))
    ax.set_title(f"{response}: {description}\n{result.method} sensitivity, "
                 f"{result.n_evaluated} runs, {result.n_failed} failed", fontsize=9)
    ax.grid(True, axis="x", alpha=0.3)
    return fig


def share_heatmap(z: np.ndarray, rows: list[str], cols: list[str], *, title: str,
                  selected_rows: list[bool], threshold: float) -> Figure:
    """Variables × responses heatmap of shares, %, selected rows marked with ▶.

    The PNG twin of :func:`hardpoint.report.interactive.heatmap`.
    """
    z = np.asarray(z, dtype=float)
    fig = Figure(figsize=(0.8 * len(cols) + 3.0, 0.28 * len(rows) + 2.2), layout="constrained")
    ax = fig.subplots()
    image = ax.imshow(z, cmap=palette.HEATMAP_SCALE, vmin=0.0, aspect="auto")
    ax.set_xticks(np.arange(len(cols)), cols, fontsize=8, rotation=35, ha="right")
    ax.set_yticks(np.arange(len(rows)),
                  [f"{'▶ ' if sel else ''}{n}" for n, sel in zip(rows, selected_rows,
                                                                  strict=True)], fontsize=7)
    top = float(np.nanmax(z)) if z.size else 1.0
    for i in range(z.shape[0]):
        for j in range(z.shape[1]):
            ax.text(j, i, f"{z[i, j]:.1f}", ha="center", va="center", fontsize=6,
                    color="white" if z[i, j] > 0.6 * top else "black")
    fig.colorbar(image, ax=ax, label="share, %")
    ax.set_title(f"{title} (▶ selected: share > {threshold:g} %)", fontsize=9)
    return fig
