"""Thermal alignment: ``hardpoint thermal`` -> ``thermal.json``
(:class:`~hardpoint.optim.thermal.ThermalResult`), ``thermal.csv`` (the alignment curves at
the three temperatures) and ``thermal.png``; and :class:`ThermalModel`, the optimiser's
model with the constraints at both extreme temperatures too (``thermal = true``)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner, Materials
from hardpoint.io.files import write_csv
from hardpoint.kinematics.sweep import Sweep, sweep
from hardpoint.kinematics.thermal import expanded_corner
from hardpoint.optim.constraints import DEFAULT_SLACK, ConstraintSet, Slack
from hardpoint.optim.optimize import ExactModel, ModelOutput, ResponseModel
from hardpoint.optim.thermal import (
    STATES,
    TEMPERATURE_KEYS,
    ThermalResult,
    state_suffix,
    thermal_alignment,
    thermal_states,
)
from hardpoint.plotting import save
from hardpoint.plotting.thermal import thermal_figure

if TYPE_CHECKING:
    import pandas as pd


THERMAL_FILES = ("thermal.json", "thermal.csv", "thermal.png")
"""Files written by :func:`run_thermal`."""

CURVE_COLUMNS: tuple[str, ...] = (
    "camber_deg", "toe_deg", "caster_deg", "kpi_deg", "scrub_radius_mm", "trail_mm",
    "half_track_change_mm", "wheel_center_x_shift_mm", "roll_center_height_mm")
"""The alignment curves of ``thermal.csv`` (columns of :class:`~hardpoint.kinematics.sweep.
Sweep`)."""


@dataclass(frozen=True, eq=False)
class ThermalModel:
    """The exact model (or the one with the full-lock guards) whose constraints must also
    hold at the two extreme temperatures of ``materials``: each batch is evaluated as
    usual, and at both extremes in one more call of the fused kernel (the designs at the
    cold and at the hot temperature stacked). Their constraint columns follow the usual
    ones (``g_names``: ``"Cs>=-4@-170C"`` ...); the constraints on the guards at full lock
    and on the load-weighted wear are judged at the reference temperature only. A design
    that cannot assemble at an extreme fails."""

    inner: ResponseModel
    """The plain, steered or load-weighted exact model (an ``ExactModel`` inside)."""
    constraints: ConstraintSet
    materials: Materials

    @property
    def exact(self) -> ExactModel:
        """The plain exact model inside ``inner`` (its kernel and baseline)."""
        model: Any = self.inner
        while not isinstance(model, ExactModel):  # SteeredModel.exact, LoadWearModel.inner
            model = model.exact if hasattr(model, "exact") else model.inner
        return model

    @cached_property
    def g_names(self) -> tuple[str, ...]:
        """Constraint columns: the usual ones, then those of each extreme."""
        judged = self.constraints.stroke_only().g_names
        return (*self.constraints.g_names,
                *(f"{n}{state_suffix(s, self.materials)}" for s in ("cold", "hot")
                  for n in judged))

    def __call__(self, points: FloatArray) -> ModelOutput:
        out = self.inner(points)
        exact = self.exact
        batch = thermal_states(exact.kernel, exact.corner, points, self.materials,
                               ("cold", "hot"))
        every = out.ok.copy()
        failure = list(out.failure)
        for state in ("cold", "hot"):
            t = self.materials.value(TEMPERATURE_KEYS[state])
            for i in np.flatnonzero(every & ~batch.ok[state]):
                every[i] = False
                failure[i] = f"does not assemble through the stroke at {t:g} degC"
        return ModelOutput(out.responses, every, tuple(failure), objectives=out.objectives,
                           states=(batch.responses["cold"], batch.responses["hot"]))


@dataclass(frozen=True, eq=False)
class ThermalRun:
    """Outcome of :func:`run_thermal`: the document, the sweeps at cold, reference and hot
    temperature, and the files written."""

    result: ThermalResult
    sweeps: tuple[Sweep, ...]
    files: tuple[Path, ...]

    def to_pandas(self) -> pd.DataFrame:
        """``thermal.csv``: one row per temperature and travel sample."""
        import pandas as pd

        frames = []
        for state, sw in zip(self.result.states, self.sweeps, strict=True):
            cols = {"state": state.state, "temperature_c": state.temperature_c,
                    "travel_mm": sw.travel_mm}
            cols.update({c: np.asarray(getattr(sw, c)) for c in CURVE_COLUMNS})
            frames.append(pd.DataFrame(cols))
        return pd.concat(frames, ignore_index=True)


def thermal_sweeps(corner: Corner, travel_mm: npt.ArrayLike | None = None
                   ) -> tuple[Sweep, ...]:
    """Sweeps of ``corner`` at its cold, reference and hot temperature (aligned at the
    reference, not re-aligned).

    Raises
    ------
    KinematicsError
        If the corner cannot assemble through the stroke at one of them.
    """
    materials = corner.materials or Materials()
    return tuple(sweep(expanded_corner(corner, materials.value(TEMPERATURE_KEYS[s]),
                                       materials), travel_mm) for s in STATES)


def run_thermal(corner: Corner, constraints: ConstraintSet, out: str | Path,
                travel_mm: npt.ArrayLike | None = None,
                tolerance: Slack = DEFAULT_SLACK) -> ThermalRun:
    """Judge ``corner`` at its reference and extreme temperatures and write
    :data:`THERMAL_FILES` into ``out``."""
    from hardpoint.kinematics.response_kernel import FusedResponses

    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    kernel = FusedResponses(corner.reference(), travel_mm)
    result = thermal_alignment(corner, constraints, kernel, tolerance)
    sweeps = thermal_sweeps(corner, kernel.travel_mm)
    run = ThermalRun(result, sweeps, tuple(folder / n for n in THERMAL_FILES))
    result.save(folder / "thermal.json")
    write_csv(folder / "thermal.csv", run.to_pandas())
    title = (f"{corner.name}: aligned at {result.state('reference').temperature_c:+g} °C, "
             "not re-aligned")
    save(thermal_figure(sweeps, [s.temperature_c for s in result.states],
                        result.state("reference").temperature_c, title),
         folder / "thermal.png")
    return run


@dataclass(frozen=True, eq=False)
class ThermalDesignsRun:
    """A study's ``thermal`` stage: one :class:`ThermalRun` per design label, each in the
    stage folder's sub-folder of that name."""

    runs: dict[str, ThermalRun]

    def result(self, label: str) -> ThermalResult:
        return self.runs[label].result


def run_thermal_designs(designs: dict[str, Corner], constraints: ConstraintSet,
                        out: str | Path, travel_mm: npt.ArrayLike | None = None
                        ) -> ThermalDesignsRun:
    """:func:`run_thermal` of each design into ``out/<label>/``."""
    return ThermalDesignsRun({label: run_thermal(c, constraints, Path(out) / label, travel_mm)
                              for label, c in designs.items()})


def change_lines(result: ThermalResult) -> list[str]:
    """Terminal lines: the static camber and toe change and the constraints at each
    extreme."""
    lines = []
    ref = result.state("reference")
    for state in ("cold", "hot"):
        s = result.state(state)
        failed = [k for k, m in s.margins.items() if not m >= 0.0]
        new = [k for k in failed if ref.margins[k] >= 0.0]
        judged = ("all met" if s.met else
                  f"not met: {', '.join(failed) or 'does not assemble'} ("
                  + (f"newly at this temperature: {', '.join(new)})" if new
                     else f"each also at {ref.temperature_c:+g} degC)"))
        camber, toe = (result.change(state, k) for k in ("static_camber_deg", "static_toe_deg"))
        lines.append(
            f"  at {s.temperature_c:+g} degC: camber {camber:+.4f} deg, toe {toe:+.4f} deg "
            f"at the design position; camber change Cx-Cs "
            f"{_delta(result, state, 'Cx', 'Cs'):+.4f} deg, toe change Tx-Ts "
            f"{_delta(result, state, 'Tx', 'Ts'):+.4f} deg; constraints {judged}")
    return lines


def thermal_range_text(materials: Materials) -> str:
    """``"-170 degC and +120 degC"``: the two extremes of ``materials``."""
    return " and ".join(f"{materials.value(TEMPERATURE_KEYS[s]):+g} degC" for s in ("cold", "hot"))


def thermal_model_id(materials: Materials) -> str:
    """The checkpoint's model label of a thermal search: a resumed run must share its
    coefficients and temperatures."""
    from hardpoint.corner import MATERIAL_DEFAULTS

    return "thermal " + ",".join(f"{k}={materials.value(k)!r}" for k in MATERIAL_DEFAULTS)


def _delta(result: ThermalResult, state: str, a: str, b: str) -> float:
    return result.change(state, a) - result.change(state, b)


__all__ = ["CURVE_COLUMNS", "THERMAL_FILES", "ThermalModel", "ThermalRun", "change_lines",
           "run_thermal", "thermal_model_id", "thermal_range_text", "thermal_sweeps"]
