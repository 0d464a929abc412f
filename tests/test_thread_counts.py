"""The optimiser gives the same result, bit for bit, whatever the number of BLAS and numba
threads: a study must not choose another design on a machine with more cores.

Each run is a fresh process, because both thread counts are fixed when the libraries load.
The problem is small but goes through every stage that calls BLAS: the feasibility stage
and the polishes (SLSQP), NSGA-II and the decision. Without the one-thread BLAS limit of
the searches, one and two OpenBLAS threads chose different fronts here.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import threadpoolctl

from hardpoint.blas import one_blas_thread

RUN = """
import hashlib
from hardpoint.io.corner_file import load_preset
from hardpoint.optim.optimize import optimize
from hardpoint.optim.nsga2 import NSGA2Settings
result = optimize(load_preset("lunar-rover"), "all", restarts=1, feasibility_starts=3,
                  nsga2=NSGA2Settings(population=16, generations=4, seed=3))
print(hashlib.sha256(result.to_frame().to_csv(index=False).encode()).hexdigest())
"""


def _digest(blas_threads: int, numba_threads: int) -> str:
    src = Path(__file__).resolve().parents[1] / "src"
    env = dict(os.environ, OPENBLAS_NUM_THREADS=str(blas_threads),
               NUMBA_NUM_THREADS=str(numba_threads),
               PYTHONPATH=os.pathsep.join([str(src), os.environ.get("PYTHONPATH", "")]))
    env.pop("OMP_NUM_THREADS", None)
    done = subprocess.run([sys.executable, "-c", RUN], env=env, capture_output=True,
                          text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    return done.stdout.strip().splitlines()[-1]


def test_optimum_does_not_depend_on_the_thread_counts() -> None:
    one = _digest(1, 1)
    assert len(one) == 64
    assert _digest(2, 1) == one, "the number of BLAS threads changed the result"
    assert _digest(1, 2) == one, "the number of numba threads changed the result"


def test_one_blas_thread_sets_and_restores_the_limit() -> None:
    import scipy.linalg  # noqa: F401  the BLAS libraries numpy and scipy bring

    def blas_threads() -> list[int]:
        return [int(p["num_threads"]) for p in threadpoolctl.threadpool_info()
                if p["user_api"] == "blas"]

    before = blas_threads()
    assert before
    with one_blas_thread():
        assert blas_threads() == [1] * len(before)
    assert blas_threads() == before
    with pytest.raises(RuntimeError), one_blas_thread():
        raise RuntimeError("restored on an error too")
    assert blas_threads() == before


def test_the_cli_limit_leaves_scipy_unimported() -> None:
    src = Path(__file__).resolve().parents[1] / "src"
    code = ("import sys\nfrom hardpoint.blas import one_blas_thread\n"
            "with one_blas_thread(load_scipy=False):\n    pass\n"
            "print('scipy' in sys.modules)\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(src),
                                                        os.environ.get("PYTHONPATH", "")]))
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip() == "False"
