"""The whole study: ``hardpoint study --preset lunar-rover``, cold and warm, per stage.

Run:  python benchmarks/bench_study.py [--runs 1] [--keep DIR] [--figure-workers N]

Runs the study command in a child process twice with a fresh numba cache folder
(``NUMBA_CACHE_DIR``): the first run compiles every kernel (cold), the next ones load them
from the cache (warm, the usual case). Each run writes into its own temporary folder. The
per-stage wall times are the ones the study prints itself; the PNG figures are drawn by
the study's background processes meanwhile (``--figure-workers 0``: by the study process,
within each stage's time). The CPU time counts those processes too: it is the busy time of
every core during the run (``/proc/stat``; the machine should be otherwise idle), because
the figure workers are children of a fork server that the study process never waits for,
so its resource usage does not count them. Peak memory is the largest resident set of the
child processes. The last line is ``warm_seconds=<float>
cold_seconds=<float> peak_rss_mb=<float>`` (warm: the best of ``--runs`` warm runs).
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

STAGE = re.compile(r"^  (\S.*?)\s+([0-9.]+) s$")


def busy_seconds() -> float | None:
    """CPU seconds spent by every core since boot (user, nice, system, irq, softirq), or
    None without ``/proc/stat``."""
    try:
        fields = Path("/proc/stat").read_text().splitlines()[0].split()[1:8]
    except OSError:
        return None
    user, nice, system, _idle, _iowait, irq, softirq = (int(f) for f in fields)
    return (user + nice + system + irq + softirq) / os.sysconf("SC_CLK_TCK")


def run_study(out: Path, cache: Path, figure_workers: int | None
              ) -> tuple[float, float, list[tuple[str, float]], str]:
    """Wall time, CPU time (all threads and the figure processes) of one study run, its
    per-stage table and its line on the background figures."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), COLUMNS="100")
    src = Path(__file__).resolve().parents[1] / "src"
    env["PYTHONPATH"] = os.pathsep.join([str(src), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    cmd = [sys.executable, "-c", "import sys; from hardpoint.cli import main; "
           "sys.exit(main(sys.argv[1:]))", "study", "--preset", "lunar-rover", "--out", str(out)]
    if figure_workers is not None:
        cmd += ["--figure-workers", str(figure_workers)]
    t0 = time.perf_counter()
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    b0 = busy_seconds()
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, check=False)
    seconds = time.perf_counter() - t0
    b1 = busy_seconds()
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (b1 - b0 if b0 is not None and b1 is not None
           else r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
    if done.returncode != 0:
        raise SystemExit(f"study failed ({done.returncode}):\n{done.stdout[-2000:]}\n"
                         f"{done.stderr[-2000:]}")
    stages = [(m.group(1), float(m.group(2))) for line in done.stdout.splitlines()
              if (m := STAGE.match(line))]
    figures = next((line.strip() for line in done.stdout.splitlines()
                    if "PNG figures drawn by" in line), "figures drawn in the study process")
    return seconds, cpu, stages, figures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1, help="warm runs")
    parser.add_argument("--keep", type=Path, default=None, help="keep the outputs here")
    parser.add_argument("--figure-workers", type=int, default=None,
                        help="passed to the study (default: the command's own default)")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory(prefix="bench_study_") as tmp:
        root = args.keep if args.keep is not None else Path(tmp)
        cache = Path(tmp) / "numba_cache"
        cold_s, cold_cpu, cold, _ = run_study(root / "cold", cache, args.figure_workers)
        warm = [run_study(root / f"warm{k}", cache, args.figure_workers)
                for k in range(args.runs)]
    warm_s, warm_cpu, stages, figures = min(warm)
    peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
    width = max(len(t) for t, _ in stages)
    print(f"{'stage':<{width}}  {'warm, s':>8}  {'cold, s':>8}")
    cold_d = dict(cold)
    for title, seconds in stages:
        print(f"{title:<{width}}  {seconds:8.1f}  {cold_d.get(title, float('nan')):8.1f}")
    print(f"{'process (imports included)':<{width}}  {warm_s:8.1f}  {cold_s:8.1f}")
    print(f"{'cpu time (every core)':<{width}}  {warm_cpu:8.1f}  {cold_cpu:8.1f}")
    print(f"warm run: {figures}")
    print(f"cores {os.cpu_count()}; peak memory (max RSS of a run) {peak_mb:.0f} MB")
    print(f"warm_seconds={warm_s:.2f} cold_seconds={cold_s:.2f} peak_rss_mb={peak_mb:.0f}")


if __name__ == "__main__":
    main()
