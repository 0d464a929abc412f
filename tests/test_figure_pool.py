"""Figures written by background processes: the same files, warnings and errors as inline.

Real worker processes (forked from a real fork server) draw the figures; nothing is
mocked.
"""

from __future__ import annotations

import os
import signal
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure

from hardpoint.errors import HardpointError
from hardpoint.io.corner_file import load_preset
from hardpoint.kinematics.sweep import sweep
from hardpoint.pipeline.fit import run_fit
from hardpoint.pipeline.options import (
    FitOptions,
    SensitivityOptions,
    SweepOptions,
    Travel,
    WearOptions,
)
from hardpoint.pipeline.sensitivity import run_sensitivity
from hardpoint.pipeline.sweep import run_sweep
from hardpoint.pipeline.wear import run_wear
from hardpoint.plotting import PlotFontWarning, background, draw_and_save, save
from hardpoint.plotting.sweep import alignment_figure


def _line_figure(title: str = "camber through the stroke") -> Figure:
    fig = Figure(figsize=(4.0, 3.0), layout="constrained")
    ax = fig.subplots()
    x = np.linspace(-120.0, 120.0, 241)
    ax.plot(x, 1e-3 * x**2)
    ax.set_title(title)
    return fig


def _assert_same_png(got: Path, expected: Path) -> None:
    """The two files are the same bytes; if not, the message says how their pixels differ
    (none: only the compression differs)."""
    a, b = got.read_bytes(), expected.read_bytes()
    if a == b:
        return
    from matplotlib.image import imread

    pa, pb = imread(got), imread(expected)
    if pa.shape != pb.shape:
        detail = f"pixel arrays {pa.shape} and {pb.shape}"
    else:
        rows, cols = np.nonzero(np.any(pa != pb, axis=-1))
        detail = ("no pixel differs (only the compression)" if rows.size == 0 else
                  f"{rows.size} pixels differ, rows {rows.min()}-{rows.max()}, "
                  f"columns {cols.min()}-{cols.max()}, largest difference "
                  f"{np.abs(pa - pb).max():.3f}")
    raise AssertionError(f"{got.name} ({len(a)} bytes) is not {expected.name} "
                         f"({len(b)} bytes): {detail}")


def _pngs(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes()
            for p in sorted(folder.rglob("*.png"))}


def test_a_pool_writes_the_same_bytes_as_an_inline_save(tmp_path: Path) -> None:
    corner = load_preset("lunar-rover")
    fig = alignment_figure([sweep(corner, np.linspace(-120.0, 120.0, 61))], [corner.name])
    save(fig, tmp_path / "inline.png")
    with background.FigurePool(1) as pool:
        save(fig, tmp_path / "pooled.png")
        assert background.active() is pool
        assert background.exists(tmp_path / "pooled.png")
    assert background.active() is None
    assert pool.figures == 1 and pool.worker_cpu_s > 0.0
    _assert_same_png(tmp_path / "pooled.png", tmp_path / "inline.png")


TRAVEL = Travel(-120.0, 120.0, 41)


def _same_figures_with_and_without_a_pool(stages: Callable[[Path], None], out: Path,
                                          expected: set[str]) -> None:
    stages(out / "inline")
    with background.FigurePool(2):
        stages(out / "pooled")
    inline, pooled = _pngs(out / "inline"), _pngs(out / "pooled")
    assert expected <= set(inline)
    assert pooled == inline


def test_pipeline_stages_write_identical_figures_with_and_without_a_pool(
        tmp_path: Path) -> None:
    corner = load_preset("lunar-rover")

    def stages(out: Path) -> None:
        run_sweep(corner, SweepOptions(travel=TRAVEL), out / "sweep")
        run_wear(corner, WearOptions(travel=TRAVEL), out / "wear")
        # the worker gets the drawing function and its data, not a Figure
        run_sensitivity(corner, SensitivityOptions(travel=TRAVEL), out / "sensitivity")

    _same_figures_with_and_without_a_pool(
        stages, tmp_path, {"sweep/sweep.png", "wear/wear_stroke.png", "sensitivity/share_f1.png"})


@pytest.mark.slow
def test_the_fit_stage_writes_identical_figures_with_and_without_a_pool(
        tmp_path: Path) -> None:
    corner = load_preset("lunar-rover")

    def stages(out: Path) -> None:
        run_sensitivity(corner, SensitivityOptions(travel=TRAVEL), out / "sensitivity")
        run_fit(corner, FitOptions(selection_file=out / "sensitivity" / "selection.json",
                                   travel=TRAVEL), out / "fit")

    _same_figures_with_and_without_a_pool(stages, tmp_path, {"fit/pred_vs_actual_Cx.png"})


def test_a_later_figure_for_the_same_file_wins(tmp_path: Path) -> None:
    save(_line_figure("second"), tmp_path / "expected.png")
    with background.FigurePool(2):
        save(_line_figure("first"), tmp_path / "f.png")
        save(_line_figure("second"), tmp_path / "f.png")
    _assert_same_png(tmp_path / "f.png", tmp_path / "expected.png")


def test_a_workers_font_warning_reaches_the_caller(tmp_path: Path) -> None:
    title = "corner \u6f22\u5b57"  # not in the plotting font
    with pytest.warns(PlotFontWarning, match="inline.png"):
        save(_line_figure(title), tmp_path / "inline.png")
    with pytest.warns(PlotFontWarning, match="pooled.png"):
        with background.FigurePool(1):
            save(_line_figure(title), tmp_path / "pooled.png")
    _assert_same_png(tmp_path / "pooled.png", tmp_path / "inline.png")


def test_a_figure_that_cannot_be_written_names_its_file(tmp_path: Path) -> None:
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("a file where a folder should be")
    with pytest.raises(HardpointError, match="not-a-folder"):
        with background.FigurePool(1):
            save(_line_figure(), blocker / "f.png")


def test_figures_of_a_killed_worker_are_drawn_by_the_caller(tmp_path: Path) -> None:
    save(_line_figure(), tmp_path / "expected.png")
    with background.FigurePool(1) as pool:
        save(_line_figure(), tmp_path / "first.png")
        pool.wait()  # the worker is up
        executor = pool._executor
        assert executor is not None
        for pid in list(executor._processes):  # the real worker process
            os.kill(pid, signal.SIGKILL)
        for k in range(3):
            save(_line_figure(), tmp_path / f"after_{k}.png")
    for name in ("first.png", "after_0.png", "after_1.png", "after_2.png"):
        _assert_same_png(tmp_path / name, tmp_path / "expected.png")
    assert pool.figures == 4
    assert pool.drawn_here == 3  # the three saved after the kill


def test_a_drawing_function_that_returns_no_figure_is_an_error(tmp_path: Path) -> None:
    with pytest.raises(HardpointError, match="returned str, not a matplotlib Figure"):
        with background.FigurePool(1):
            draw_and_save(tmp_path / "f.png", str, "not a figure")


def test_a_pool_needs_at_least_one_worker() -> None:
    with pytest.raises(HardpointError, match="figure workers = 0"):
        background.FigurePool(0)


def test_the_study_command_refuses_a_negative_number_of_figure_workers(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from hardpoint.cli import main

    assert main(["study", "--preset", "lunar-rover", "--out", str(tmp_path / "o"),
                 "--figure-workers", "-1"]) == 2
    err = capsys.readouterr().err
    assert "--figure-workers" in err and "-1" in err and "must be 0 or more" in err
    assert not (tmp_path / "o" / "sweep").exists()


def _unpicklable_figure(title: str) -> Figure:
    fig = _line_figure(title)
    fig.hardpoint_note = lambda: None  # a lambda cannot be pickled
    return fig


def test_a_figure_that_cannot_be_pickled_is_drawn_by_the_caller(tmp_path: Path) -> None:
    save(_line_figure("unpicklable"), tmp_path / "expected.png")
    with background.FigurePool(1) as pool:
        save(_unpicklable_figure("unpicklable"), tmp_path / "figure.png")
        assert not pool.pending(tmp_path / "figure.png")  # already written, here
        draw_and_save(tmp_path / "drawing.png", lambda t: _line_figure(t), "unpicklable")
        assert not pool.pending(tmp_path / "drawing.png")
    _assert_same_png(tmp_path / "figure.png", tmp_path / "expected.png")
    _assert_same_png(tmp_path / "drawing.png", tmp_path / "expected.png")


def test_a_worker_starts_with_every_plotting_module_loaded() -> None:
    """On Linux a worker is forked from a server that imported them: a drawing of any
    plotting module finds its module loaded (elsewhere the workers are spawned and import
    them on demand)."""
    import sys

    import hardpoint.plotting as plotting

    if not sys.platform.startswith("linux"):
        pytest.skip("workers are spawned interpreters on this system")
    folder = Path(plotting.__file__).parent
    expected = {f"hardpoint.plotting.{p.stem}" for p in folder.glob("*.py")
                if p.stem != "__init__"}
    with background.FigurePool(1) as pool:
        assert pool._executor is not None
        # a builtin as the job, so that unpickling it imports nothing in the worker
        loaded = pool._executor.submit(eval, "list(__import__('sys').modules)").result()
    assert expected <= set(loaded)


def test_workers_come_from_a_fork_server_on_linux(tmp_path: Path) -> None:
    import sys

    method = background._context().get_start_method()
    assert method == ("forkserver" if sys.platform.startswith("linux") else "spawn")
    background.start_server()  # started early and again: the pool still works
    background.start_server()
    save(_line_figure(), tmp_path / "expected.png")
    with background.FigurePool(2) as pool:
        for k in range(3):
            save(_line_figure(), tmp_path / f"f{k}.png")
    assert pool.figures == 3
    for k in range(3):
        _assert_same_png(tmp_path / f"f{k}.png", tmp_path / "expected.png")
