"""Cost of the solver's track-frame look-ups (railsim.track.geometry.TrackFrames) on a curved layout.

    python benchmarks/bench_track.py [repeats]

``frame`` (origin and axes at an arc length) runs per wheelset per solver stage on the readable path,
``locate`` (nearest centreline point, three Newton steps) per wheelset per stage as well; both plain Python.
Per call, the median of ``repeats`` runs of 2000 random points on an R 250 m S-curve with clothoids and cant.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

from railsim.track import geometry as geo

LAYOUT = [geo.Segment("tangent", 100.3), geo.Segment("transition", 60.7),
          geo.Segment("curve", 300.1, 250, 0.15, "right"), geo.Segment("transition", 80.2),
          geo.Segment("curve", 200.4, 250, 0.12, "left"), geo.Segment("transition", 60.3),
          geo.Segment("tangent", 50.05)]


def main(repeats: int = 7) -> dict:
    frames = geo.TrackFrames(geo.TrackGeometry(LAYOUT))
    points = np.random.default_rng(1).uniform(0.0, frames.length, 2000).tolist()
    plans = [frames.frame(p)[0][:2] for p in points]
    costs: dict = {"frame": [], "locate": []}
    for _ in range(repeats):
        started = time.perf_counter()
        for p in points:
            frames.frame(p)
        costs["frame"].append((time.perf_counter() - started) / len(points))
        started = time.perf_counter()
        for p, (x, y) in zip(points, plans):
            frames.locate(x, y, p + 0.05)
        costs["locate"].append((time.perf_counter() - started) / len(points))
    result = {f"{name}_us_median": statistics.median(values) * 1e6 for name, values in costs.items()}
    result.update({f"{name}_us_min": min(values) * 1e6 for name, values in costs.items()})
    print(f"TrackFrames.frame  {result['frame_us_median']:.2f} us per call (median of {repeats}; "
          f"min {result['frame_us_min']:.2f})")
    print(f"TrackFrames.locate {result['locate_us_median']:.2f} us per call (median of {repeats}; "
          f"min {result['locate_us_min']:.2f})")
    return result


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 7)
