"""Fixed cost of one case of a study: a 1 s run of the reference car in a warm process, with and without plots.

    python benchmarks/bench_case_cost.py [repeats]

A study's worker process imports railsim and loads the compiled kernels once; each case then validates,
builds the model, finds its equilibrium, solves, extracts the channels and writes its folder. Here the
reference scenario runs for 1 s of simulated time (its solve about 0.1 s), ``repeats`` times each with
``scenario.output.plots`` true (the report's PNG plots) and false (report.html with its tables alone),
after one warm-up run; medians, min and max of the whole case, and the solve's median.
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main(repeats: int = 5) -> dict:
    from railsim.jobs.run import run_scenario

    scenario = ROOT / "examples" / "irico_dmu_tangent_fra5.yaml"
    out: dict = {}
    with tempfile.TemporaryDirectory() as folder:
        run_scenario(scenario, Path(folder) / "warm", ["scenario.duration=1 s"], progress=False)
        for plots in ("true", "false"):
            walls, solves = [], []
            for k in range(repeats):
                started = time.perf_counter()
                summary = run_scenario(scenario, Path(folder) / f"{plots}{k}",
                                       ["scenario.duration=1 s", f"scenario.output.plots={plots}"], progress=False)
                walls.append(time.perf_counter() - started)
                solves.append(summary["wall_time_s"])
            out[f"plots_{plots}"] = {"case_s_median": statistics.median(walls), "case_s_min": min(walls),
                                     "case_s_max": max(walls), "solve_s_median": statistics.median(solves)}
            print(f"1 s case, plots {plots:5s}: {statistics.median(walls):.2f} s (median of {repeats}; min "
                  f"{min(walls):.2f}, max {max(walls):.2f}), of which the solve {statistics.median(solves):.2f} s")
    return out


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
