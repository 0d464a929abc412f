"""``compliance``: the static-load (K&C) analysis of a corner with bushings.

At a chosen travel the rigid corner is the reference pose; each load case adds one load
to the knuckle and :mod:`hardpoint.analyses.compliance_model` solves the equilibrium. Per
case: the toe and camber change, its elastic part (the change minus what the rigid corner
does at the same wheel-centre height: zero when every joint is rigid), the wheel-centre
and contact-point displacement, the stiffness along the load, and the force in every
joint and link.

Signs (vehicle frame x rearward, y right, z up; see ``docs/compliance.md``): lateral force
positive towards the vehicle centreline (inboard), longitudinal positive rearward (a
braking force on the tyre; drive is negative), vertical positive upward, aligning moment
positive about +z. Toe-in and camber top-outboard are positive.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from hardpoint.analyses import compliance_model as cm
from hardpoint.arrays import FloatArray
from hardpoint.corner import Corner
from hardpoint.errors import InputError, KinematicsError
from hardpoint.io.codec import Coded
from hardpoint.io.documents import Document, finite_or_none
from hardpoint.joints import RIGID, JointSet
from hardpoint.kinematics import alignment
from hardpoint.values import by_value

if TYPE_CHECKING:
    import pandas as pd


COMPLIANCE_KIND = "hardpoint.compliance"

COUPLE_ARM_MM = 100.0
"""Spacing of the two forces that apply the aligning moment as a couple, mm."""

CASES: dict[str, str] = {
    "lateral_contact": "lateral force at the contact patch (inboard +)",
    "lateral_wheel_center": "lateral force at the wheel centre (inboard +)",
    "braking_contact": "braking force at the contact patch, torque reacted at the knuckle "
                       "(in-wheel motor)",
    "braking_wheel_center": "braking force at the wheel centre, torque reacted inboard",
    "drive_contact": "drive force at the contact patch, torque reacted at the knuckle "
                     "(in-wheel motor)",
    "vertical_contact": "vertical force at the contact patch (up +)",
    "aligning_moment": "aligning moment about the vertical (+z) on the wheel",
}
"""The load cases, in output order."""


@dataclass(frozen=True)
class Loads:
    """Magnitudes of the load cases: N, and N m for the moment."""

    lateral_n: float = 1000.0
    longitudinal_n: float = 1000.0
    vertical_n: float = 1000.0
    aligning_n_m: float = 100.0

    def check(self, source: str = "loads") -> None:
        for key in ("lateral_n", "longitudinal_n", "vertical_n", "aligning_n_m"):
            value = getattr(self, key)
            if not (np.isfinite(value) and value > 0.0):
                raise InputError(source, key, value, "must be a finite number > 0")


@by_value
@dataclass(frozen=True)
class CaseResult:
    """One solved load case (see the module notes for signs).

    Attributes
    ----------
    case : str
        A key of :data:`CASES`.
    load : float
        Its magnitude, N (N m for the aligning moment).
    toe_change_deg, camber_change_deg : float
        Total change from the reference pose, deg.
    elastic_toe_deg, elastic_camber_deg : float
        The change minus the rigid corner's change at the same wheel-centre height, deg.
    steer_per_load, camber_per_load : float
        Compliance steer and camber: the elastic parts per kN (per kN m), deg/kN.
    wheel_center_mm, contact_mm : ndarray, shape (3,)
        Displacement of the wheel centre and of the contact point, mm.
    stiffness_n_per_mm : float or None
        Load over the load point's displacement along the load (force cases), N/mm.
    forces_n : dict of str to ndarray, shape (3,)
        Force on the wheel-side member of each joint and link, N.
    axial_n : dict of str to float
        Tie-rod tension and spring compression, N.
    iterations : int
    residual_n : float
    """

    case: str
    load: float
    toe_change_deg: float
    camber_change_deg: float
    elastic_toe_deg: float
    elastic_camber_deg: float
    steer_per_load: float
    camber_per_load: float
    wheel_center_mm: FloatArray
    contact_mm: FloatArray
    stiffness_n_per_mm: float | None
    forces_n: dict[str, FloatArray]
    axial_n: dict[str, float]
    iterations: int
    residual_n: float


def case_loads(model: cm.Model, case: str, loads: Loads
               ) -> tuple[list[tuple[FloatArray, FloatArray]], FloatArray, FloatArray, float]:
    """The forces of one case: ([(point, force)], load point, unit direction, magnitude)."""
    ref, corner = model.ref, model.corner
    wc = ref["wheel_center"]
    contact = alignment.contact_point(wc, ref["spin_axis"], corner.wheel.loaded_radius_mm)
    inboard = np.array([0.0, corner.side_sign, 0.0])
    rear, up = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    table = {
        "lateral_contact": (contact, inboard, loads.lateral_n),
        "lateral_wheel_center": (wc, inboard, loads.lateral_n),
        "braking_contact": (contact, rear, loads.longitudinal_n),
        "braking_wheel_center": (wc, rear, loads.longitudinal_n),
        "drive_contact": (contact, -rear, loads.longitudinal_n),
        "vertical_contact": (contact, up, loads.vertical_n),
    }
    if case in table:
        point, unit, size = table[case]
        return [(point, size * unit)], point, unit, size
    # a couple of two x forces at contact -/+ half the arm along y: moment M about +z
    force = -loads.aligning_n_m * 1000.0 / COUPLE_ARM_MM
    half = np.array([0.0, COUPLE_ARM_MM / 2.0, 0.0])
    pairs = [(contact + half, force * rear), (contact - half, -force * rear)]
    return pairs, contact, up, loads.aligning_n_m


def _angles(spin: FloatArray, side: float) -> tuple[float, float]:
    return float(alignment.toe_deg(spin, side)), float(alignment.camber_deg(spin))


def solve_case(model: cm.Model, case: str, loads: Loads) -> CaseResult:
    """Solve one load case.

    Raises
    ------
    KinematicsError
        Naming the load when it drives the corner out of assembly.
    """
    pairs, point, unit, size = case_loads(model, case, loads)
    unit_name = "N m" if case == "aligning_moment" else "N"
    where = f"load case {case} ({size:g} {unit_name}: {CASES[case]})"
    eq = cm.equilibrium(model, pairs)
    corner, ref = model.corner, model.ref
    if eq is None:
        raise KinematicsError(f"{corner.name}: {where}: no equilibrium near the reference "
                              f"pose; the load drives the corner out of assembly")
    side = corner.side_sign
    spin = cm.knuckle_rotation(model, eq.q) @ ref["spin_axis"]
    toe0, camber0 = _angles(ref["spin_axis"], side)
    toe, camber = _angles(spin, side)
    moved = cm.knuckle_points(model, eq.q, np.stack([ref["wheel_center"], point]))
    dwc, dpoint = moved[0] - ref["wheel_center"], moved[1] - point
    try:
        rigid = cm.reference_pose(corner, model.travel_mm + float(dwc[2]))
    except KinematicsError:
        raise KinematicsError(f"{corner.name}: {where}: the loaded wheel centre is "
                              f"{dwc[2]:+.3f} mm from the reference, where the rigid corner "
                              f"does not assemble; the load drives it out of assembly") from None
    toe_k, camber_k = _angles(rigid["spin_axis"], side)
    elastic_toe, elastic_camber = (toe - toe0) - (toe_k - toe0), (camber - camber0) - \
        (camber_k - camber0)
    along = float(dpoint @ unit)
    stiffness = None if case == "aligning_moment" or abs(along) < 1e-12 else size / along
    forces = cm.element_forces(model, eq)
    return CaseResult(
        case=case, load=size, toe_change_deg=toe - toe0, camber_change_deg=camber - camber0,
        elastic_toe_deg=elastic_toe, elastic_camber_deg=elastic_camber,
        steer_per_load=elastic_toe / size * 1000.0, camber_per_load=elastic_camber / size * 1000.0,
        wheel_center_mm=dwc, contact_mm=dpoint, stiffness_n_per_mm=stiffness,
        forces_n={k: v[0] for k, v in forces.items()},
        axial_n={k: v[1] for k, v in forces.items() if v[1] is not None},
        iterations=eq.iterations, residual_n=eq.residual_n)


@by_value
@dataclass(frozen=True)
class ComplianceResult:
    """The static-load analysis of one corner at one travel.

    Attributes
    ----------
    corner_name : str
    travel_mm : float
    joints : JointSet
    loads : Loads
    cases : tuple of CaseResult
        In the order of :data:`CASES`.
    """

    corner_name: str
    travel_mm: float
    joints: JointSet
    loads: Loads
    cases: tuple[CaseResult, ...]

    def case(self, name: str) -> CaseResult:
        """The result of load case ``name``."""
        return next(c for c in self.cases if c.case == name)

    @property
    def lateral_stiffness_contact_n_per_mm(self) -> float | None:
        return self.case("lateral_contact").stiffness_n_per_mm

    @property
    def lateral_stiffness_wheel_center_n_per_mm(self) -> float | None:
        return self.case("lateral_wheel_center").stiffness_n_per_mm

    @property
    def longitudinal_stiffness_contact_n_per_mm(self) -> float | None:
        return self.case("braking_contact").stiffness_n_per_mm

    @property
    def longitudinal_stiffness_wheel_center_n_per_mm(self) -> float | None:
        return self.case("braking_wheel_center").stiffness_n_per_mm

    def to_pandas(self) -> pd.DataFrame:
        """One row per load case (compliance.csv)."""
        import pandas as pd

        return pd.DataFrame([_row(c) for c in self.cases])

    def forces_table(self) -> pd.DataFrame:
        """One row per load case and joint or link: the force on its wheel-side member."""
        import pandas as pd

        rows = [{"case": c.case, "joint": j, "fx_n": f[0], "fy_n": f[1], "fz_n": f[2],
                 "magnitude_n": float(np.linalg.norm(f)), "axial_n": c.axial_n.get(j)}
                for c in self.cases for j, f in c.forces_n.items()]
        return pd.DataFrame(rows)


def _row(c: CaseResult) -> dict[str, Any]:
    return {"case": c.case, "load": c.load,
            "load_unit": "N m" if c.case == "aligning_moment" else "N",
            "toe_change_deg": c.toe_change_deg,
            "camber_change_deg": c.camber_change_deg, "elastic_toe_deg": c.elastic_toe_deg,
            "elastic_camber_deg": c.elastic_camber_deg,
            "compliance_steer_deg_per_unit": c.steer_per_load,
            "compliance_camber_deg_per_unit": c.camber_per_load,
            "per_unit": "kN m" if c.case == "aligning_moment" else "kN",
            "wheel_center_dx_mm": c.wheel_center_mm[0], "wheel_center_dy_mm": c.wheel_center_mm[1],
            "wheel_center_dz_mm": c.wheel_center_mm[2], "contact_dx_mm": c.contact_mm[0],
            "contact_dy_mm": c.contact_mm[1], "contact_dz_mm": c.contact_mm[2],
            "stiffness_n_per_mm": c.stiffness_n_per_mm}


def compliance(corner: Corner, joints: JointSet = RIGID, travel_mm: float = 0.0,
               loads: Loads | None = None, cases: tuple[str, ...] = tuple(CASES)
               ) -> ComplianceResult:
    """Run the static-load analysis.

    Parameters
    ----------
    corner : Corner
    joints : JointSet
        The bushings (default: every joint rigid).
    travel_mm : float
        Wheel travel of the reference pose, jounce +, mm.
    loads : Loads, optional
        Load magnitudes (default :class:`Loads`).
    cases : tuple of str
        Keys of :data:`CASES` to run.

    Raises
    ------
    InputError
        For a mechanism under load (naming the joints) or a bad load.
    KinematicsError
        If the corner does not assemble at ``travel_mm`` or a load drives it out of assembly.
    """
    loads = loads or Loads()
    loads.check()
    model = cm.build(corner, joints, float(travel_mm))
    problem = cm.mechanism(model)
    if problem is not None:
        raise InputError(joints.source, "joints", corner.name, problem)
    results = tuple(solve_case(model, case, loads) for case in cases)
    return ComplianceResult(corner.name, float(travel_mm), joints, loads, results)


def _finite(value: float | None) -> float | None:
    return None if value is None else finite_or_none(value)


@dataclass(frozen=True)
class CaseFacts(Coded):
    """One load case of ``compliance.json``: the load and its unit, the toe and camber
    changes (deg) and the elastic part of each, the compliance steer and camber per kN (or
    kN m), the wheel-centre and contact-patch moves (mm), the stiffness at the contact
    (N/mm; None for a moment), the joint forces (N, x y z), the axial force of each
    two-force link (N) and the solver's iterations. None: not finite."""

    case: str
    load: float | None
    load_unit: str
    toe_change_deg: float | None
    camber_change_deg: float | None
    elastic_toe_deg: float | None
    elastic_camber_deg: float | None
    compliance_steer_deg_per_unit: float | None
    compliance_camber_deg_per_unit: float | None
    per_unit: str
    wheel_center_dx_mm: float | None
    wheel_center_dy_mm: float | None
    wheel_center_dz_mm: float | None
    contact_dx_mm: float | None
    contact_dy_mm: float | None
    contact_dz_mm: float | None
    stiffness_n_per_mm: float | None
    forces_n: dict[str, tuple[float | None, ...]]
    axial_n: dict[str, float | None]
    iterations: int

    @classmethod
    def of(cls, c: CaseResult) -> CaseFacts:
        row: dict[str, Any] = {
            k: (finite_or_none(float(v)) if isinstance(v, float | np.floating) else v)
            for k, v in _row(c).items()}
        return cls(**row, forces_n={j: tuple(finite_or_none(x) for x in f)
                                    for j, f in c.forces_n.items()},
                   axial_n={j: finite_or_none(v) for j, v in c.axial_n.items()},
                   iterations=int(c.iterations))


@dataclass(frozen=True)
class ComplianceDocument(Document):
    """``compliance.json``: the result in JSON, with the joints' source and assumption
    (bushing matrices 6x6, N/mm and N mm/rad; loads N and N m; stiffnesses N/mm)."""

    KIND: ClassVar[str] = COMPLIANCE_KIND
    VERSION: ClassVar[int] = 1

    corner: str
    travel_mm: float
    joints_source: str
    assumption: str | None
    bushings: dict[str, tuple[tuple[float, ...], ...]]
    loads: Loads
    lateral_stiffness_contact_n_per_mm: float | None
    lateral_stiffness_wheel_center_n_per_mm: float | None
    longitudinal_stiffness_contact_n_per_mm: float | None
    longitudinal_stiffness_wheel_center_n_per_mm: float | None
    cases: tuple[CaseFacts, ...]

    @classmethod
    def of(cls, result: ComplianceResult) -> ComplianceDocument:
        return cls(
            corner=result.corner_name, travel_mm=result.travel_mm,
            joints_source=result.joints.source, assumption=result.joints.assumption,
            bushings={j: tuple(tuple(float(x) for x in row) for row in k.matrix)
                      for j, k in result.joints.stiffness.items()},
            loads=result.loads,
            lateral_stiffness_contact_n_per_mm=_finite(result.lateral_stiffness_contact_n_per_mm),
            lateral_stiffness_wheel_center_n_per_mm=_finite(result.lateral_stiffness_wheel_center_n_per_mm),
            longitudinal_stiffness_contact_n_per_mm=_finite(result.longitudinal_stiffness_contact_n_per_mm),
            longitudinal_stiffness_wheel_center_n_per_mm=_finite(result.longitudinal_stiffness_wheel_center_n_per_mm),
            cases=tuple(CaseFacts.of(c) for c in result.cases))
