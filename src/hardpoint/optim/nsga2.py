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

import math
import signal
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from hardpoint import defaults
from hardpoint.arrays import BoolArray, FloatArray
from hardpoint.errors import InputError
from hardpoint.io.files import write_bytes
from hardpoint.optim.checkpoint import (
    CHECKPOINT_NAME,
    LEGACY_CHECKPOINT_NAME,
    Checkpoint,
    GenerationRecord,
    _check_fingerprint,
    _check_shapes,
    _snapshot,
    checkpoint_bytes,
    checkpoint_name,
    find_checkpoint,
    read_checkpoint,
)
from hardpoint.optim.feasibility import check_box
from hardpoint.values import by_value

BatchFunction = Callable[[FloatArray], tuple[FloatArray, FloatArray]]
"""``X (n, n_var) -> (F (n, n_obj), G (n, n_constr))``, every value finite."""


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
    generations, n_eval : int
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
    generations: int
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
    return GenerationRecord(generation=int(algorithm.n_iter) - 1,
                            n_eval=int(algorithm.evaluator.n_eval),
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


def _checkpoint_bytes(checkpoint: Checkpoint) -> bytes:
    """The ``.npz`` file of ``checkpoint`` (:func:`~hardpoint.optim.checkpoint.
    checkpoint_bytes`), naming the pymoo that wrote it."""
    from pymoo.version import __version__ as pymoo_version

    return checkpoint_bytes(checkpoint, str(pymoo_version))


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
            raise InputError("optimisation", "generations", n_gen,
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
        generations=len(history), n_eval=int(algorithm.evaluator.n_eval),
        history=tuple(history),
        interrupted=interrupted, resumed_from=resumed_from, elapsed_s=time.perf_counter() - t0,
    )


__all__ = ["CHECKPOINT_NAME", "DEFAULT_NSGA2", "LEGACY_CHECKPOINT_NAME", "BatchFunction",
           "Checkpoint", "GenerationRecord", "NSGA2Run", "NSGA2Settings", "checkpoint_name",
           "find_checkpoint", "minimize_nsga2", "read_checkpoint"]
