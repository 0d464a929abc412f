"""The NSGA-II driver (the only module of hardpoint that imports pymoo).

:func:`minimize_nsga2` runs pymoo's NSGA-II on any batched function ``X -> (F, G)``
with a seed, a per-generation callback, clean stopping on Ctrl-C, atomic checkpoints
and bit-identical resume. It knows nothing about suspensions (the ZDT1 test uses it);
the hardpoint problem on top of it is :func:`hardpoint.optim.optimize.optimize`.

Interrupting a run
------------------
With ``NSGA2Settings(handle_interrupt=True)`` (the default, main thread only) the first
Ctrl-C asks the run to stop after the generation in progress: the result holds the best
designs so far and, with a checkpoint folder, a checkpoint of that generation is written.
A second Ctrl-C interrupts at once (``KeyboardInterrupt``).

Checkpoints
-----------
``DIR/checkpoint.npz`` (restart ``r`` of :func:`hardpoint.optim.optimize.optimize`:
``checkpoint-<r>.npz``) holds plain arrays and a JSON manifest, read with
``numpy.load(allow_pickle=False)``, so that reading it cannot run code:

* the population, arrays of shape (population, ...): ``X``, ``F``, ``G``, ``CV`` and what
  NSGA-II keeps on each design to go on (the non-dominated ``rank`` and the ``crowding``
  distance, the generation ``n_gen`` / ``n_iter`` it was born in);
* the history (:class:`GenerationRecord`, one row per generation);
* in the manifest (a JSON string array ``manifest``): the format version, the counters
  ``n_iter`` and ``n_eval``, the state of the algorithm's random generator (pymoo 0.6.2
  draws every random number of this NSGA-II from one ``numpy.random.Generator``, PCG64,
  ``algorithm.random_state``, made by ``setup`` from the seed; numpy's global state is not
  used), the fingerprint of the inputs (its arrays stored beside the population), the
  SHA-256 of the fingerprint and of every array, and the SHA-256 of the manifest itself.

The file is written atomically. Resuming reads it, checks the hashes (a changed or
damaged file is refused) and the fingerprint, sets the algorithm up as a fresh run would
(``algorithm.setup``), then puts back the population, the counters and the random
generator's state, so a resumed run ends with exactly the population of an uninterrupted
run with the same seed. The offspring of the last generation is not stored: the next
generation of NSGA-II reads only the population. The stable fields of
:class:`NSGA2Settings` (population and seed, :meth:`NSGA2Settings.fingerprint`) are part of
the fingerprint; the number of generations is not, so that a run can be resumed to more
generations. The hashes find a damaged or edited file; they are no signature (whoever
edits a file can recompute them), and they need none: nothing in the file is executed.

Older hardpoints wrote ``checkpoint.pkl``, a pickle of the whole pymoo algorithm (format
versions 1 and 2). Unpickling a file runs whatever code the file names, so a pickle is
refused unless ``NSGA2Settings(trust_checkpoint=True)`` (``--trust-checkpoint``) says that
it is the user's own; it is then read and the run goes on from it, and the next checkpoint
is written as ``checkpoint.npz`` (the pickle is left in place, and no longer read once the
``.npz`` exists).
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import pickle
import signal
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, cast

import numpy as np
import numpy.typing as npt

from hardpoint import defaults
from hardpoint.errors import InputError
from hardpoint.io.files import write_bytes
from hardpoint.optim.feasibility import check_box
from hardpoint.values import by_value

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

CHECKPOINT_NAME = "checkpoint.npz"
"""The checkpoint of a run (restart ``r`` > 0 of an optimisation: :func:`checkpoint_name`)."""
LEGACY_CHECKPOINT_NAME = "checkpoint.pkl"
"""The pickle checkpoint of older hardpoints, read only when trusted."""
_CHECKPOINT_KIND = "hardpoint-nsga2-checkpoint"
_CHECKPOINT_FORMAT = (_CHECKPOINT_KIND, 3)
"""Version 3: arrays and a JSON manifest in an ``.npz``."""
_PICKLE_FORMAT = (_CHECKPOINT_KIND, 2)
"""Version 2 pickles fingerprinted the population as ``"population"`` (version 1:
``"pop_size"``, written when the driver lived in ``hardpoint.optim.optimize``); both are
read when trusted."""
_POPULATION_KEYS = ("X", "F", "G", "CV", "ranked", "rank", "crowding", "n_gen", "n_iter")
"""The arrays of the population in a checkpoint, in this order."""


BatchFunction = Callable[[FloatArray], tuple[FloatArray, FloatArray]]
"""``X (n, n_var) -> (F (n, n_obj), G (n, n_constr))``, every value finite."""


@dataclass(frozen=True)
class GenerationRecord:
    """State after one generation.

    Attributes
    ----------
    n_gen : int
        Generations completed (1 = the initial population).
    n_eval : int
        Function evaluations so far.
    n_feasible : int
        Feasible designs in the population.
    min_cv : float
        Smallest constraint violation in the population (0 once a design is feasible).
    best_f : tuple of float
        Smallest value of each objective over the feasible designs (NaN if none).
    """

    n_gen: int
    n_eval: int
    n_feasible: int
    min_cv: float
    best_f: tuple[float, ...]


def _check_integer(key: str, value: object, least: int) -> None:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < least:
        raise InputError("optimisation", key, value, f"must be an integer >= {least}")


@dataclass(frozen=True)
class NSGA2Settings:
    """How :func:`minimize_nsga2` runs: size, length, seed, checkpoints and callbacks.

    Attributes
    ----------
    population : int
        Population size (>= 4), default 100.
    generations : int
        Generations (>= 1; the initial population counts as the first), default 200.
    seed : int
        Seed of the algorithm's random generator (and of the top-up of given start
        designs), default 1.
    checkpoint_folder : Path or None
        Folder for the checkpoint, written atomically every ``checkpoint_every``
        generations, at the end and when stopped; None: no checkpoint.
    checkpoint_every : int
        Generations between checkpoints (>= 1), default 10.
    resume : bool
        Continue from the checkpoint in ``checkpoint_folder`` (its fingerprint must match).
        A run resumed to ``generations`` ends exactly as an uninterrupted run of
        ``generations`` generations.
    on_generation : callable or None
        Called with a :class:`GenerationRecord` after every generation (not compared).
    handle_interrupt : bool
        Turn the first Ctrl-C into a clean stop after the current generation.
    trust_checkpoint : bool
        Read a pickle checkpoint of an older hardpoint (``checkpoint.pkl``) when there is no
        ``checkpoint.npz``: unpickling runs code, so only for a file the user wrote. The next
        checkpoint is written in the current format. Default False: such a file is refused.

    Raises
    ------
    InputError
        For a size, length, cadence or seed that is not an integer in range, or ``resume``
        without a checkpoint folder.
    """

    population: int = defaults.POPULATION
    generations: int = defaults.GENERATIONS
    seed: int = defaults.SEED
    checkpoint_folder: Path | None = None
    checkpoint_every: int = defaults.CHECKPOINT_EVERY
    resume: bool = False
    on_generation: Callable[[GenerationRecord], None] | None = field(default=None,
                                                                    compare=False)
    handle_interrupt: bool = True
    trust_checkpoint: bool = False

    def __post_init__(self) -> None:
        for key, least in (("population", 4), ("generations", 1), ("checkpoint_every", 1)):
            _check_integer(key, getattr(self, key), least)
        _check_integer("seed", self.seed, 0)
        if self.checkpoint_folder is not None and not isinstance(self.checkpoint_folder, Path):
            object.__setattr__(self, "checkpoint_folder", Path(self.checkpoint_folder))
        if self.resume and self.checkpoint_folder is None:
            raise InputError("optimisation", "resume", True, "needs a checkpoint folder")

    def fingerprint(self) -> dict[str, int]:
        """The settings a resumed run must share with its checkpoint: population and seed
        (the generations may grow; folder, cadence, callback and Ctrl-C handling do not
        change the result)."""
        return {"population": int(self.population), "seed": int(self.seed)}


DEFAULT_NSGA2 = NSGA2Settings()
"""The default settings: population 100, 200 generations, seed 1, no checkpoint."""


@by_value
@dataclass(frozen=True)
class NSGA2Run:
    """Outcome of :func:`minimize_nsga2`.

    Attributes
    ----------
    X, F, G, CV : ndarray
        The optimum set: the feasible non-dominated designs of the final population, or
        the single least-violating design when none is feasible; shapes (n_opt, n_var),
        (n_opt, n_obj), (n_opt, n_constr), (n_opt,).
    pop_X, pop_F, pop_G, pop_CV : ndarray
        The whole final population, shapes (population, ...).
    n_gen, n_eval : int
        Generations completed and function evaluations.
    history : tuple of GenerationRecord
        One record per generation.
    interrupted : bool
        True if the run stopped early on Ctrl-C.
    resumed_from : int
        Generations already done in the checkpoint the run resumed from (0 = fresh run).
    elapsed_s : float
        Wall time of this call, s.
    """

    X: FloatArray
    F: FloatArray
    G: FloatArray
    CV: FloatArray
    pop_X: FloatArray
    pop_F: FloatArray
    pop_G: FloatArray
    pop_CV: FloatArray
    n_gen: int
    n_eval: int
    history: tuple[GenerationRecord, ...]
    interrupted: bool
    resumed_from: int
    elapsed_s: float

    @property
    def feasible(self) -> BoolArray:
        """Feasibility of the optimum set, shape (n_opt,)."""
        return self.CV <= 0.0


def _batch_problem(function: BatchFunction, xl: FloatArray, xu: FloatArray, n_obj: int,
                   n_constr: int) -> Any:
    """A pymoo problem that hands the whole population to one batched function.

    pymoo is imported here, on first use, so that importing hardpoint stays light.
    """
    from pymoo.core.problem import Problem

    class _BatchProblem(Problem):  # type: ignore[misc]  # pymoo has no type information
        def __init__(self) -> None:
            super().__init__(n_var=len(xl), n_obj=n_obj, n_ieq_constr=n_constr, xl=xl, xu=xu,
                             vtype=float)

        def _evaluate(self, x: Any, out: Any, *args: Any, **kwargs: Any) -> None:
            F, G = function(np.asarray(x, dtype=np.float64))
            out["F"] = F
            if n_constr:
                out["G"] = G

    return _BatchProblem()


def _nsga2(pop_size: int, seed: int, initial_X: FloatArray | None = None) -> Any:
    """pymoo's NSGA-II with its standard operators, each a fresh instance.

    ``initial_X`` (pop_size, n_var), when given, is the initial population; otherwise it is
    drawn uniformly in the box by pymoo."""
    from pymoo.algorithms.moo.nsga2 import NSGA2, RankAndCrowding, binary_tournament
    from pymoo.config import Config
    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM
    from pymoo.operators.sampling.rnd import FloatRandomSampling
    from pymoo.operators.selection.tournament import TournamentSelection

    Config.warnings["not_compiled"] = False
    return NSGA2(
        pop_size=pop_size,
        sampling=FloatRandomSampling() if initial_X is None else initial_X,
        selection=TournamentSelection(func_comp=binary_tournament),
        crossover=SBX(eta=15, prob=0.9), mutation=PM(eta=20), survival=RankAndCrowding(),
        eliminate_duplicates=True, seed=seed,
    )


class _NoStop:
    """Stand-in for :class:`_StopFlag` that never asks to stop."""

    requested = False

    def __enter__(self) -> _NoStop:
        return self

    def __exit__(self, *exc: object) -> None:
        return None


class _StopFlag:
    """First SIGINT sets the flag, the second one raises KeyboardInterrupt."""

    def __init__(self) -> None:
        self.requested = False
        self._previous: Any = None
        self._installed = False

    def _handler(self, signum: int, frame: Any) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True

    def __enter__(self) -> _StopFlag:
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGINT, self._handler)
            self._installed = True
        return self

    def __exit__(self, *exc: object) -> None:
        if self._installed:
            signal.signal(signal.SIGINT, self._previous)


def _record(algorithm: Any, n_obj: int) -> GenerationRecord:
    pop = algorithm.pop
    F, CV = pop.get("F"), pop.get("CV").ravel()
    feasible = CV <= 0.0
    best = tuple(float(v) for v in F[feasible].min(axis=0)) if feasible.any() \
        else (math.nan,) * n_obj
    return GenerationRecord(n_gen=int(algorithm.n_iter) - 1, n_eval=int(algorithm.evaluator.n_eval),
                            n_feasible=int(feasible.sum()), min_cv=float(CV.min()), best_f=best)


def _initial_population(initial_X: npt.ArrayLike | None, xl: FloatArray, xu: FloatArray,
                        pop_size: int, seed: int) -> FloatArray | None:
    """The given start designs, clipped to the box, topped up to ``pop_size`` with uniform
    draws of a generator seeded by ``seed`` (None when no designs are given)."""
    if initial_X is None:
        return None
    X0 = np.atleast_2d(np.asarray(initial_X, dtype=np.float64))[:pop_size]
    if X0.shape[1] != xl.size or not np.all(np.isfinite(X0)):
        raise InputError("optimisation", "initial_X", X0.shape,
                         f"need finite start designs with {xl.size} variables")
    rng = np.random.default_rng(seed)
    fill = xl + rng.random((pop_size - X0.shape[0], xl.size)) * (xu - xl)
    return np.vstack([np.clip(X0, xl, xu), fill])


# -- checkpoints ---------------------------------------------------------------------------

def checkpoint_name(restart: int) -> str:
    """File name of the checkpoint of restart ``restart`` (0: :data:`CHECKPOINT_NAME`)."""
    return CHECKPOINT_NAME if restart == 0 else f"checkpoint-{restart}.npz"


def _legacy_name(name: str) -> str:
    """The pickle an older hardpoint wrote where ``name`` (``*.npz``) is written now."""
    return f"{name[:-4]}.pkl" if name.endswith(".npz") else name


@dataclass(frozen=True, eq=False)
class Checkpoint:
    """What a checkpoint holds, as read by :func:`read_checkpoint`.

    Attributes
    ----------
    fingerprint : dict
        The inputs the run was started with (see :func:`minimize_nsga2`).
    population : dict of str to ndarray
        The population after the last generation: ``X`` (n, n_var), ``F`` (n, n_obj),
        ``G`` (n, n_constr), ``CV`` (n,) float; ``rank`` (n,) int (non-dominated front, 0
        best) and ``crowding`` (n,) float (crowding distance, inf at the ends of a front)
        where ``ranked`` (n,) bool is True (the feasible designs; elsewhere -1 and NaN,
        which pymoo does not hold); ``n_gen`` and ``n_iter`` (n,) int (the generation each
        design was born in).
    n_iter : int
        pymoo's iteration counter (the generations done + 1).
    n_eval : int
        Function evaluations so far.
    rng : dict
        State of the algorithm's ``numpy.random.Generator`` (``bit_generator.state`` of
        its PCG64).
    history : tuple of GenerationRecord
        One record per generation done.
    path : Path
        The file read.
    """

    fingerprint: dict[str, Any]
    population: dict[str, npt.NDArray[Any]]
    n_iter: int
    n_eval: int
    rng: dict[str, Any]
    history: tuple[GenerationRecord, ...]
    path: Path


def _plain_array(value: npt.NDArray[Any]) -> npt.NDArray[Any]:
    if value.dtype.kind not in "biufU":  # no object arrays: they would need pickle
        raise TypeError(f"cannot store an array of dtype {value.dtype} in a checkpoint")
    return np.ascontiguousarray(value)


def _encode(value: Any, arrays: dict[str, npt.NDArray[Any]]) -> Any:
    """``value`` as JSON: arrays stored in ``arrays`` and named ``{"array": name}``,
    tuples and lists as lists, NumPy scalars as Python numbers."""
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        return float(value)
    if isinstance(value, np.ndarray):
        name = f"fingerprint_{len(arrays)}"
        arrays[name] = _plain_array(value)
        return {"array": name}
    if isinstance(value, tuple | list):
        return [_encode(v, arrays) for v in value]
    raise TypeError(f"cannot store a {type(value).__name__} in a checkpoint fingerprint")


def _decode(value: Any, arrays: Mapping[str, npt.NDArray[Any]]) -> Any:
    """Inverse of :func:`_encode` (lists come back as tuples)."""
    if isinstance(value, list):
        return tuple(_decode(v, arrays) for v in value)
    if isinstance(value, dict):
        name = value.get("array")
        if set(value) != {"array"} or not isinstance(name, str) or name not in arrays:
            raise ValueError(f"fingerprint entry {value!r} names no array of the file")
        return arrays[name]
    if value is None or isinstance(value, bool | int | float | str):
        return value
    raise ValueError(f"fingerprint entry {value!r} is not a value")


def _canonical(data: Any) -> str:
    """One spelling of a JSON value (sorted keys, no spaces): what is hashed."""
    return json.dumps(data, sort_keys=True, separators=(",", ":"))


def _sha256_text(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _sha256_array(a: npt.NDArray[Any]) -> str:
    """SHA-256 of an array's dtype, shape and bytes (C order)."""
    h = hashlib.sha256(_canonical([a.dtype.str, list(a.shape)]).encode("utf-8"))
    h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


def _fingerprint_sha256(encoded: Mapping[str, Any], arrays: Mapping[str, npt.NDArray[Any]]
                        ) -> str:
    names = sorted(k for k in arrays if k.startswith("fingerprint_"))
    return _sha256_text(_canonical({"fingerprint": encoded,
                                    "arrays": {k: _sha256_array(arrays[k]) for k in names}}))


def _population_arrays(algorithm: Any) -> dict[str, npt.NDArray[Any]]:
    """The population of a pymoo algorithm as the arrays of :attr:`Checkpoint.population`."""
    pop = algorithm.pop
    n = len(pop)
    out: dict[str, npt.NDArray[Any]] = {}
    for key in ("X", "F", "G"):
        a = np.asarray(pop.get(key), dtype=np.float64)
        out[key] = a.reshape(n, a.size // max(n, 1))
    out["CV"] = np.asarray(pop.get("CV"), dtype=np.float64).reshape(n)
    # the survival ranks the feasible designs only: an infeasible one has no rank and no
    # crowding distance (pymoo's get gives None), and must have none again on resume
    rank, crowding = pop.get("rank", to_numpy=False), pop.get("crowding", to_numpy=False)
    ranked = np.array([r is not None for r in rank], dtype=np.bool_)
    if any((c is not None) != flag for c, flag in zip(crowding, ranked, strict=True)):
        raise ValueError("a design has a rank without a crowding distance or the reverse")
    out["ranked"] = ranked
    out["rank"] = np.array([-1 if r is None else r for r in rank], dtype=np.int64)
    out["crowding"] = np.array([np.nan if c is None else c for c in crowding],
                               dtype=np.float64)
    for key in ("n_gen", "n_iter"):
        out[key] = np.asarray(pop.get(key), dtype=np.int64).reshape(n)
    return out


def _snapshot(algorithm: Any, fingerprint: Mapping[str, Any],
              history: Sequence[GenerationRecord], path: Path) -> Checkpoint:
    """The state of a running algorithm that a resumed run needs."""
    return Checkpoint(fingerprint=dict(fingerprint), population=_population_arrays(algorithm),
                      n_iter=int(algorithm.n_iter), n_eval=int(algorithm.evaluator.n_eval),
                      rng=dict(algorithm.random_state.bit_generator.state),
                      history=tuple(history), path=path)


def _rng_to_json(state: Mapping[str, Any]) -> dict[str, Any]:
    inner = state["state"]
    return {"bit_generator": str(state["bit_generator"]),
            # 128-bit integers, as decimal strings (JSON readers other than Python's
            # would round them)
            "state": {"state": str(int(inner["state"])), "inc": str(int(inner["inc"]))},
            "has_uint32": int(state["has_uint32"]), "uinteger": int(state["uinteger"])}


def _rng_from_json(data: Any) -> dict[str, Any]:
    """The generator state of a manifest, checked by giving it to a PCG64."""
    if not isinstance(data, dict) or data.get("bit_generator") != "PCG64" \
            or not isinstance(data.get("state"), dict):
        raise ValueError("the random generator state is not that of a PCG64")
    inner = data["state"]
    words = (int(str(inner["state"])), int(str(inner["inc"])))
    has_uint32, uinteger = data["has_uint32"], data["uinteger"]
    if not all(0 <= w < 2**128 for w in words) or has_uint32 not in (0, 1) \
            or not isinstance(uinteger, int) or not 0 <= uinteger < 2**32:
        raise ValueError("the random generator state is out of range")
    state: dict[str, Any] = {"bit_generator": "PCG64",
                             "state": {"state": words[0], "inc": words[1]},
                             "has_uint32": int(has_uint32), "uinteger": uinteger}
    np.random.PCG64().state = cast("Any", state)  # raises ValueError for an invalid one
    return state


def _checkpoint_bytes(checkpoint: Checkpoint) -> bytes:
    """The ``.npz`` file of ``checkpoint``: arrays and a hashed JSON manifest."""
    arrays: dict[str, npt.NDArray[Any]] = {}
    fingerprint = {str(k): _encode(v, arrays) for k, v in checkpoint.fingerprint.items()}
    fingerprint_sha256 = _fingerprint_sha256(fingerprint, arrays)
    for key in _POPULATION_KEYS:
        arrays[f"pop_{key}"] = _plain_array(checkpoint.population[key])
    records = checkpoint.history
    arrays["history_counts"] = np.array([(r.n_gen, r.n_eval, r.n_feasible) for r in records],
                                        dtype=np.int64).reshape(len(records), 3)
    arrays["history_min_cv"] = np.array([r.min_cv for r in records], dtype=np.float64)
    arrays["history_best_f"] = np.array([r.best_f for r in records], dtype=np.float64
                                        ).reshape(len(records), -1)
    from pymoo.version import __version__ as pymoo_version

    body = {"kind": _CHECKPOINT_KIND, "version": _CHECKPOINT_FORMAT[1],
            "fingerprint": fingerprint, "fingerprint_sha256": fingerprint_sha256,
            "n_iter": int(checkpoint.n_iter), "n_eval": int(checkpoint.n_eval),
            "rng": _rng_to_json(checkpoint.rng),
            "arrays": {name: _sha256_array(a) for name, a in sorted(arrays.items())},
            "written_with": {"pymoo": str(pymoo_version)}}
    manifest = _canonical({**body, "sha256": _sha256_text(_canonical(body))})
    buffer = io.BytesIO()
    np.savez(buffer, allow_pickle=False, manifest=np.array(manifest), **arrays)
    return buffer.getvalue()


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def _read_npz(path: Path) -> Checkpoint:
    """Read and check a ``.npz`` checkpoint; nothing in it is executed."""
    try:
        # from memory: numpy leaves a file open when a damaged .npz fails to open
        loaded = np.load(io.BytesIO(path.read_bytes()), allow_pickle=False)
    except Exception as exc:  # a truncated, foreign or pickled file: report, do not crash
        raise InputError(str(path), "checkpoint", None,
                         f"cannot be read ({_one_line(exc)})") from None
    if not isinstance(loaded, np.lib.npyio.NpzFile):
        raise InputError(str(path), "format", None, "not a hardpoint NSGA-II checkpoint")
    try:
        with loaded:
            arrays = {name: loaded[name] for name in loaded.files}
    except Exception as exc:  # object arrays (allow_pickle=False), damaged members
        raise InputError(str(path), "checkpoint", None,
                         f"cannot be read ({_one_line(exc)})") from None
    text = arrays.pop("manifest", None)
    try:
        if text is None or text.dtype.kind != "U" or text.ndim != 0:
            raise ValueError("no manifest")
        manifest = json.loads(str(text[()]))
        if not isinstance(manifest, dict):
            raise ValueError("the manifest is not a JSON object")
    except ValueError:
        raise InputError(str(path), "format", None,
                         "not a hardpoint NSGA-II checkpoint") from None
    if manifest.get("kind") != _CHECKPOINT_KIND:
        raise InputError(str(path), "format", None, "not a hardpoint NSGA-II checkpoint")
    if manifest.get("version") != _CHECKPOINT_FORMAT[1]:
        raise InputError(str(path), "format version", manifest.get("version"),
                         f"this hardpoint resumes version {_CHECKPOINT_FORMAT[1]} .npz "
                         "checkpoints; start the run again without --resume")
    body = {k: v for k, v in manifest.items() if k != "sha256"}
    hashes = body.get("arrays")
    changed = (manifest.get("sha256") != _sha256_text(_canonical(body))
               or not isinstance(hashes, dict) or set(hashes) != set(arrays)
               or any(hashes[k] != _sha256_array(a) for k, a in arrays.items())
               or body.get("fingerprint_sha256") != _fingerprint_sha256(
                   body.get("fingerprint", {}), arrays))
    if changed:
        raise InputError(str(path), "sha256", None,
                         "the checkpoint does not match its hashes (changed or damaged "
                         "since it was written); start the run again without --resume")
    try:
        return _checkpoint_of(path, body, arrays)
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise InputError(str(path), "format", None,
                         f"not a hardpoint NSGA-II checkpoint ({_one_line(exc)})") from None


def _checkpoint_of(path: Path, body: Mapping[str, Any],
                   arrays: Mapping[str, npt.NDArray[Any]]) -> Checkpoint:
    """The :class:`Checkpoint` of a manifest and its arrays, shapes and types checked."""
    fingerprint = body["fingerprint"]
    if not isinstance(fingerprint, dict):
        raise ValueError("the fingerprint is not a JSON object")
    population = {key: arrays[f"pop_{key}"] for key in _POPULATION_KEYS}
    n = len(population["X"])
    for key, a in population.items():
        kind, ndim = ("f", 2) if key in ("X", "F", "G") else \
            ("f", 1) if key in ("CV", "crowding") else ("b", 1) if key == "ranked" else ("i", 1)
        if a.dtype.kind != kind or a.ndim != ndim or len(a) != n or n == 0:
            raise ValueError(f"population array {key} of dtype {a.dtype} and shape {a.shape}")
    counts, min_cv, best_f = (arrays[k] for k in ("history_counts", "history_min_cv",
                                                   "history_best_f"))
    h = len(counts)
    if (counts.dtype.kind != "i" or counts.shape != (h, 3) or min_cv.shape != (h,)
            or best_f.shape != (h, population["F"].shape[1]) or h == 0):
        raise ValueError("history arrays of inconsistent shapes")
    history = tuple(GenerationRecord(n_gen=int(c[0]), n_eval=int(c[1]), n_feasible=int(c[2]),
                                     min_cv=float(m), best_f=tuple(float(v) for v in b))
                    for c, m, b in zip(counts, min_cv, best_f, strict=True))
    n_iter, n_eval = body["n_iter"], body["n_eval"]
    if not isinstance(n_iter, int) or not isinstance(n_eval, int) or n_iter != h + 1 \
            or n_eval < 0:
        raise ValueError(f"counters n_iter = {n_iter!r}, n_eval = {n_eval!r} for {h} "
                         "generations")
    return Checkpoint(fingerprint={str(k): _decode(v, arrays) for k, v in fingerprint.items()},
                      population=dict(population), n_iter=n_iter, n_eval=n_eval,
                      rng=_rng_from_json(body["rng"]), history=history, path=path)


def _read_pickle(path: Path) -> Checkpoint:
    """Unpickle a checkpoint of an older hardpoint (format versions 1 and 2). This runs any
    code the file names: only for a file the user trusts."""
    try:
        with path.open("rb") as stream:
            state = _CheckpointUnpickler(stream).load()
    except Exception as exc:  # a truncated or foreign file: report, do not crash
        raise InputError(str(path), "checkpoint", None,
                         f"cannot be read ({_one_line(exc)})") from None
    fmt = state.get("format") if isinstance(state, dict) else None
    if isinstance(fmt, tuple) and len(fmt) == 2 and fmt[0] == _CHECKPOINT_KIND \
            and fmt[1] not in (1, 2):
        raise InputError(str(path), "format version", fmt[1],
                         "this hardpoint resumes version 1 and 2 checkpoints; "
                         "start the run again without --resume")
    if fmt not in ((_CHECKPOINT_KIND, 1), _PICKLE_FORMAT):
        raise InputError(str(path), "format", None, "not a hardpoint NSGA-II checkpoint")
    assert isinstance(state, dict)
    fingerprint = dict(state.get("fingerprint", {}))
    if fmt == (_CHECKPOINT_KIND, 1) and "pop_size" in fingerprint:
        fingerprint["population"] = fingerprint.pop("pop_size")
    try:
        return _snapshot(state["algorithm"], fingerprint, state["history"], path)
    except Exception as exc:
        raise InputError(str(path), "format", None,
                         f"not a hardpoint NSGA-II checkpoint ({_one_line(exc)})") from None


def _refused(pickle_path: Path) -> InputError:
    return InputError(str(pickle_path), "format", "pickle",
                      "refused: this is a checkpoint of an older hardpoint, and unpickling "
                      "a file runs any code it holds; if you wrote it yourself, resume with "
                      "--trust-checkpoint (its next checkpoint is written as "
                      f"{pickle_path.stem}.npz), else start the run again without --resume")


def find_checkpoint(folder: str | Path, name: str = CHECKPOINT_NAME, *,
                    trust: bool = False) -> Path | None:
    """The checkpoint a run resumed in ``folder`` reads: ``folder/name``, else the pickle of
    an older hardpoint beside it (``.pkl``); None when there is neither.

    Raises
    ------
    InputError
        For a pickle without ``trust`` (unpickling runs code).
    """
    folder = Path(folder)
    if not name.endswith(".pkl") and (folder / name).is_file():
        return folder / name
    legacy = folder / _legacy_name(name)
    if not legacy.is_file():
        return None
    if not trust:
        raise _refused(legacy)
    return legacy


def read_checkpoint(folder: str | Path, name: str = CHECKPOINT_NAME, *,
                    trust: bool = False) -> Checkpoint:
    """Load the checkpoint ``folder/name`` (default ``checkpoint.npz``) and check its hashes.

    Without it, an older hardpoint's pickle beside it (``checkpoint.pkl``) is read when
    ``trust`` is True, and refused otherwise.

    Raises
    ------
    InputError
        If there is no checkpoint, it is a pickle and not trusted, or the file is not a
        hardpoint NSGA-II checkpoint, damaged or changed.
    """
    path = find_checkpoint(folder, name, trust=trust)
    if path is None:
        raise InputError("command line", "--resume", str(folder),
                         f"no checkpoint {name} in this folder")
    return _read_pickle(path) if path.suffix == ".pkl" else _read_npz(path)


class _CheckpointUnpickler(pickle.Unpickler):
    """Finds :class:`GenerationRecord` in version 1 checkpoints, written when the driver
    lived in ``hardpoint.optim.optimize`` (trusted pickles only)."""

    def find_class(self, module: str, name: str) -> Any:
        if (module, name) == ("hardpoint.optim.optimize", "GenerationRecord"):
            return GenerationRecord
        return super().find_class(module, name)


def _restore(algorithm: Any, checkpoint: Checkpoint) -> None:
    """Put the population, counters and generator state of ``checkpoint`` into an algorithm
    that has been set up (``algorithm.setup``) and not run."""
    from pymoo.core.individual import Individual
    from pymoo.core.population import Population

    p = checkpoint.population
    evaluated = set(algorithm.evaluator.evaluate_values_of)
    individuals = []
    for i in range(len(p["X"])):
        ranks: dict[str, Any] = {"rank": int(p["rank"][i]),
                                 "crowding": np.float64(p["crowding"][i])} \
            if p["ranked"][i] else {}
        individuals.append(Individual(
            X=p["X"][i].copy(), F=p["F"][i].copy(), G=p["G"][i].copy(),
            CV=p["CV"][i:i + 1].copy(), evaluated=set(evaluated), n_gen=int(p["n_gen"][i]),
            n_iter=int(p["n_iter"][i]), **ranks))
    algorithm.pop = Population.create(*individuals)
    algorithm.off = None
    algorithm.n_iter = int(checkpoint.n_iter)
    algorithm.is_initialized = True
    algorithm.start_time = time.time()
    algorithm.evaluator.n_eval = int(checkpoint.n_eval)
    algorithm.random_state.bit_generator.state = checkpoint.rng
    algorithm._set_optimum()  # what pymoo computes after each generation


def _check_shapes(checkpoint: Checkpoint, n_var: int, n_obj: int, n_constr: int) -> None:
    p = checkpoint.population
    got = (p["X"].shape[1], p["F"].shape[1], p["G"].shape[1])
    if got != (n_var, n_obj, n_constr):
        raise InputError(str(checkpoint.path), "population", f"{got}",
                         f"need {n_var} variables, {n_obj} objectives and {n_constr} "
                         "constraints; start the run again without --resume")


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.shape == b.shape and bool(np.array_equal(a, b))
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)


def _show(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist() if value.size <= 6 else f"<array of shape {value.shape}>"
    return value


def _check_fingerprint(path: Path, stored: Mapping[str, Any], wanted: Mapping[str, Any]) -> None:
    for key in [*wanted, *(k for k in stored if k not in wanted)]:
        if key not in stored or key not in wanted or not _same(stored[key], wanted[key]):
            raise InputError(str(path), key, _show(stored.get(key)),
                             f"the checkpoint was written with a different {key} "
                             f"(now {_show(wanted.get(key))!r}); resume with the same inputs")


def minimize_nsga2(
    function: BatchFunction,
    xl: npt.ArrayLike,
    xu: npt.ArrayLike,
    *,
    n_obj: int,
    n_constr: int,
    settings: NSGA2Settings = DEFAULT_NSGA2,
    fingerprint: Mapping[str, Any] | None = None,
    initial_X: npt.ArrayLike | None = None,
    checkpoint_name: str = CHECKPOINT_NAME,
) -> NSGA2Run:
    """Minimise a batched function with pymoo's NSGA-II.

    Parameters
    ----------
    function : callable
        ``X (n, n_var) -> (F (n, n_obj), G (n, n_constr))``; called once per generation
        with the whole offspring population. Constraints are satisfied when ``G <= 0``.
        Values must be finite.
    xl, xu : array_like, shape (n_var,)
        Variable bounds.
    n_obj, n_constr : int
        Numbers of objectives and inequality constraints.
    settings : NSGA2Settings
        Population, generations, seed, checkpoints, resume, callback and Ctrl-C handling.
    fingerprint : mapping or None
        Inputs that a resumed run must share with the checkpoint (the bounds, sizes, the
        start designs and :meth:`NSGA2Settings.fingerprint` are always included).
    initial_X : array_like, shape (k, n_var), optional
        Designs to start from (e.g. feasible points of a feasibility stage), clipped to
        the box; the rest of the initial population is drawn uniformly in the box with a
        generator seeded by ``settings.seed``. At most ``settings.population`` rows are used.
    checkpoint_name : str
        File name of the checkpoint in ``settings.checkpoint_folder``, ending in ``.npz``
        (resuming reads the pickle of an older hardpoint of the same stem, ``.pkl``, only
        with ``settings.trust_checkpoint``).

    Returns
    -------
    NSGA2Run
    """
    t0 = time.perf_counter()
    if not checkpoint_name.endswith(".npz"):
        raise ValueError(f"checkpoint_name must end in .npz, not {checkpoint_name!r}")
    xl_a, xu_a = check_box(xl, xu, "optimisation")
    pop_size, n_gen, seed = int(settings.population), int(settings.generations), int(settings.seed)
    start = _initial_population(initial_X, xl_a, xu_a, pop_size, seed)
    full_fp = {**(fingerprint or {}), "xl": xl_a, "xu": xu_a, "n_obj": n_obj,
               "n_constr": n_constr, **settings.fingerprint(), "initial_X": start}
    folder = settings.checkpoint_folder

    problem = _batch_problem(function, xl_a, xu_a, n_obj, n_constr)
    history: list[GenerationRecord] = []
    resumed_from = 0
    checkpoint: Checkpoint | None = None
    if settings.resume and folder is not None:
        checkpoint = read_checkpoint(folder, checkpoint_name, trust=settings.trust_checkpoint)
        _check_fingerprint(checkpoint.path, checkpoint.fingerprint, full_fp)
        _check_shapes(checkpoint, len(xl_a), n_obj, n_constr)
        history = list(checkpoint.history)
        resumed_from = len(history)
        if resumed_from > n_gen:
            raise InputError("command line", "--generations", n_gen,
                             f"the checkpoint already holds {resumed_from} generations")
    from pymoo.core.termination import NoTermination

    # a resumed run is set up as a fresh one, then given the checkpoint's state
    algorithm = _nsga2(pop_size, seed, start)
    algorithm.setup(problem, termination=NoTermination(), verbose=False)
    if checkpoint is not None:
        _restore(algorithm, checkpoint)

    def save() -> None:
        if folder is not None and history:
            path = folder / checkpoint_name
            write_bytes(path, _checkpoint_bytes(_snapshot(algorithm, full_fp, history, path)))

    with _StopFlag() if settings.handle_interrupt else _NoStop() as stop:
        while len(history) < n_gen and not stop.requested:
            algorithm.next()
            history.append(_record(algorithm, n_obj))
            if settings.on_generation is not None:
                settings.on_generation(history[-1])
            if len(history) % settings.checkpoint_every == 0 and len(history) < n_gen:
                save()
    interrupted = len(history) < n_gen
    save()

    pop = algorithm.pop
    opt = algorithm.opt
    empty_g = np.zeros((len(pop), 0))
    pop_G = pop.get("G") if n_constr else empty_g
    opt_G = opt.get("G") if n_constr else np.zeros((len(opt), 0))
    return NSGA2Run(
        X=np.array(opt.get("X"), dtype=np.float64), F=np.array(opt.get("F"), dtype=np.float64),
        G=np.array(opt_G, dtype=np.float64), CV=np.array(opt.get("CV"), dtype=np.float64).ravel(),
        pop_X=np.array(pop.get("X"), dtype=np.float64),
        pop_F=np.array(pop.get("F"), dtype=np.float64),
        pop_G=np.array(pop_G, dtype=np.float64),
        pop_CV=np.array(pop.get("CV"), dtype=np.float64).ravel(),
        n_gen=len(history), n_eval=int(algorithm.evaluator.n_eval), history=tuple(history),
        interrupted=interrupted, resumed_from=resumed_from, elapsed_s=time.perf_counter() - t0,
    )


__all__ = ["CHECKPOINT_NAME", "DEFAULT_NSGA2", "LEGACY_CHECKPOINT_NAME", "BatchFunction",
           "Checkpoint", "GenerationRecord", "NSGA2Run", "NSGA2Settings", "checkpoint_name",
           "find_checkpoint", "minimize_nsga2", "read_checkpoint"]
