"""The compliance (K&C) stage for a study: the static-load analysis of several designs
(the baseline and the delivered design) with their bushings, written to one folder.

Not wired into :mod:`hardpoint.pipeline.study` yet: :func:`run_compliance` returns typed
results that :func:`hardpoint.report.compliance_section.compliance_section` turns into a
report section, so a study can add the stage without reading anything back.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from hardpoint.analyses.compliance import ComplianceDocument, ComplianceResult, Loads, compliance
from hardpoint.corner import Corner
from hardpoint.io.files import write_csv
from hardpoint.joints import JointSet
from hardpoint.plotting import save
from hardpoint.plotting.compliance import compliance_figure

JointsFor = Callable[[Corner], JointSet]
"""The joint stiffness of a design (pivot-frame values follow each design's own pivots)."""


@dataclass(frozen=True, eq=False)
class ComplianceRun:
    """Outcome of :func:`run_compliance`.

    Attributes
    ----------
    labels : tuple of str
        One per design, e.g. ``("baseline", "chosen")``.
    results : tuple of ComplianceResult
        In the order of ``labels``.
    files : tuple of Path
        Every file written: ``<label>_compliance.json``/``.csv``/``_forces.csv``/``.png``.
    """

    labels: tuple[str, ...]
    results: tuple[ComplianceResult, ...]
    files: tuple[Path, ...]

    def result(self, label: str) -> ComplianceResult:
        """The result of the design called ``label``."""
        return self.results[self.labels.index(label)]


def run_compliance(designs: Sequence[tuple[str, Corner]], joints_for: JointsFor,
                   out: Path, *, travel_mm: float = 0.0,
                   loads: Loads | None = None) -> ComplianceRun:
    """Run the static-load analysis of every ``(label, corner)`` and write its files.

    Raises
    ------
    InputError, KinematicsError
        As :func:`hardpoint.analyses.compliance.compliance`.
    """
    out.mkdir(parents=True, exist_ok=True)
    results: list[ComplianceResult] = []
    files: list[Path] = []
    for label, corner in designs:
        result = compliance(corner, joints_for(corner), travel_mm, loads)
        results.append(result)
        stem = out / f"{label}_compliance"
        files.append(ComplianceDocument.of(result).save(stem.with_suffix(".json")))
        write_csv(stem.with_suffix(".csv"), result.to_pandas())
        write_csv(out / f"{label}_compliance_forces.csv", result.forces_table())
        save(compliance_figure(result), stem.with_suffix(".png"))
        files += [stem.with_suffix(".csv"), out / f"{label}_compliance_forces.csv",
                  stem.with_suffix(".png")]
    return ComplianceRun(tuple(label for label, _ in designs), tuple(results), tuple(files))
