"""Timing harness of the peers' benchmark cases (imported by every bench_<area>.py)."""

import json
import resource
import time


def main(cases, argv):
    name, path, runs = argv[0], argv[1], int(argv[2])
    timed = cases[name](path)
    if getattr(timed, "single", False):
        # A case of minutes per run (marked `run.single = True`): timed once, no warm-up,
        # whatever --runs says (the record's `times` then holds one value).
        runs = 1
    else:
        timed()  # warm-up: page cache, lazy imports
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        timed()
        times.append(time.perf_counter() - t0)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB on Linux
    print(json.dumps({"times": times, "peak_rss_kib": peak}))
