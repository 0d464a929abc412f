"""``wear.json``: the typed wear-work document of ``hardpoint wear`` (written and read here).

:class:`WearReport` holds the comprehensive figures of one corner (and, with a second
corner, the before/after change). :class:`WearChange` is also the ``"wear"`` section of the
optimiser's ``summary.json``. The JSON keys are those of the files written before these
classes existed, plus ``"kind"`` and ``"version"``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar

from hardpoint.change import CHANGE_DEFINITION
from hardpoint.io.documents import Document, Fields, finite_or_none
from hardpoint.io.files import json_number
from hardpoint.tyre.wear import SUMMARY_FIGURES, SweepWear, WearComparison

WEAR_KIND = "hardpoint.wear"
WEAR_VERSION = 2
"""Version 2: ``change_pct`` is ``100 (after / before - 1)``, negative = less wear (version 1:
``100 (1 - after / before)``, positive = less)."""
FIGURES: tuple[str, ...] = tuple(name for name, _ in SUMMARY_FIGURES)
"""The figure names, in table order: ``comprehensive_nmm``, ``camber_part_nmm``, ..."""


@dataclass(frozen=True)
class WearFigures:
    """Comprehensive figures of one corner's stroke, N·mm per contact passage."""

    comprehensive_nmm: float
    camber_part_nmm: float
    toe_part_nmm: float
    max_nmm: float
    rebound_end_nmm: float
    jounce_end_nmm: float
    weighted: bool = False

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {name: getattr(self, name) for name in FIGURES}
        out["weighted"] = self.weighted
        return out

    @classmethod
    def from_fields(cls, f: Fields) -> WearFigures:
        return cls(f.real("comprehensive_nmm"), f.real("camber_part_nmm"),
                   f.real("toe_part_nmm"), f.real("max_nmm"), f.real("rebound_end_nmm"),
                   f.real("jounce_end_nmm"), weighted=f.boolean("weighted"))


@dataclass(frozen=True)
class CornerWear:
    """Wear work of one corner through its stroke.

    Attributes
    ----------
    name : str
        The corner.
    camber_mode : str
        Camber route of the brush model.
    figures : WearFigures
    travel_min_mm, travel_max_mm : float
    travel_points : int
    assumptions : tuple of str
        The tyre model's assumption sentences.
    tyre : dict
        Tyre parameters and derived values (:meth:`hardpoint.tyre.model.TyreModel.to_dict`).
    """

    name: str
    camber_mode: str
    figures: WearFigures
    travel_min_mm: float
    travel_max_mm: float
    travel_points: int
    assumptions: tuple[str, ...]
    tyre: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def of(cls, result: SweepWear) -> CornerWear:
        """The document of a single-corner wear result."""
        d = result.to_dict()
        return cls.from_fields(Fields(json_number(d), "wear result"))

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "mode": self.camber_mode, **self.figures.to_dict(),
                "travel": {"min_mm": self.travel_min_mm, "max_mm": self.travel_max_mm,
                           "n": self.travel_points},
                "assumptions": list(self.assumptions), "tyre": dict(self.tyre)}

    @classmethod
    def from_fields(cls, f: Fields) -> CornerWear:
        travel = f.sub("travel")
        return cls(name=f.text("name"), camber_mode=f.text("mode"),
                   figures=WearFigures.from_fields(f), travel_min_mm=travel.real("min_mm"),
                   travel_max_mm=travel.real("max_mm"), travel_points=travel.integer("n"),
                   assumptions=f.texts("assumptions"), tyre=f.table("tyre"))


@dataclass(frozen=True)
class FigureChange:
    """One figure before and after, N·mm; ``change_pct = 100 (after / before - 1)``,
    negative = less wear (None when ``before`` is 0)."""

    before_nmm: float
    after_nmm: float
    change_pct: float | None

    def to_dict(self) -> dict[str, Any]:
        return {"before_nmm": self.before_nmm, "after_nmm": self.after_nmm,
                "change_pct": self.change_pct}


@dataclass(frozen=True)
class WearChange:
    """Before/after wear work of two corners with the same tyre.

    Attributes
    ----------
    before, after : str
        The corners' names.
    camber_mode : str
    figures : dict of str to FigureChange
        One per figure of :data:`FIGURES`, in that order.
    """

    before: str
    after: str
    camber_mode: str
    figures: dict[str, FigureChange]

    @classmethod
    def of(cls, comparison: WearComparison) -> WearChange:
        return cls(before=comparison.before.name, after=comparison.after.name,
                   camber_mode=comparison.before.mode,
                   figures={r.figure: FigureChange(r.before_nmm, r.after_nmm,
                                                   finite_or_none(r.change_pct))
                            for r in comparison.rows})

    def to_dict(self) -> dict[str, Any]:
        return {"before": self.before, "after": self.after, "mode": self.camber_mode,
                "change_definition": CHANGE_DEFINITION,
                "figures": {k: v.to_dict() for k, v in self.figures.items()}}

    @classmethod
    def from_fields(cls, f: Fields) -> WearChange:
        figures = {}
        for name, g in f.sub("figures").items():
            figures[name] = FigureChange(g.real("before_nmm"), g.real("after_nmm"),
                                         g.number("change_pct"))
        return cls(before=f.text("before"), after=f.text("after"),
                   camber_mode=f.text("mode"), figures=figures)


@dataclass(frozen=True)
class WearReport(Document):
    """The document ``wear.json``: one corner's wear work, and optionally a comparison.

    Attributes
    ----------
    corner : str
        The corner studied.
    wear : CornerWear
    change : WearChange or None
        Before (``corner``) / after (``other``) with ``--compare``.
    other : CornerWear or None
        The second corner's wear work (same tyre parameters).
    """

    corner: str
    wear: CornerWear
    change: WearChange | None = None
    other: CornerWear | None = None

    KIND: ClassVar[str] = WEAR_KIND
    VERSION: ClassVar[int] = WEAR_VERSION

    def body(self) -> dict[str, Any]:
        out: dict[str, Any] = {"corner": self.corner, **self.wear.to_dict()}
        if self.change is not None and self.other is not None:
            out["compare"] = {**self.change.to_dict(), "other": self.other.to_dict()}
        return out

    @classmethod
    def _from_fields(cls, f: Fields) -> WearReport:
        cmp = f.maybe_sub("compare")
        return cls(corner=f.text("corner"), wear=CornerWear.from_fields(f),
                   change=None if cmp is None else WearChange.from_fields(cmp),
                   other=None if cmp is None else CornerWear.from_fields(cmp.sub("other")))


__all__ = ["FIGURES", "WEAR_KIND", "WEAR_VERSION", "CornerWear", "FigureChange", "WearChange",
           "WearFigures", "WearReport"]
