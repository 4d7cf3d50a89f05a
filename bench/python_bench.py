#!/usr/bin/env python3
"""python_bench: the cost of calling choreo from Python (docs/python.md, "Speed").

    cmake --build build --target choreo_python bench_audio
    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--runs N] [--build DIR]

1. For every clip of >= 20 s in ../shared/data/music: choreo.analyze(path) (decode, resample,
   the whole analysis, the numpy dict), median thread CPU time of N runs, against the C++
   in-process time of the same work, `bench_audio`'s `total` column (decode + resample +
   analysis, median thread CPU time of N runs), measured in the same run. Target: within 5%.
2. The folder (every clip, 4 copies) through choreo.music_features from one Python thread and
   from two (the GIL is released while choreo works). Target: two threads >= 1.8x one, which
   needs two idle cores; the load average is printed with it.
"""
import argparse
import os
import pathlib
import queue
import statistics
import subprocess
import sys
import threading
import time

import choreo

REPO = pathlib.Path(__file__).resolve().parents[1]


def cpp_totals(build, music, runs):
    """bench_audio's `total` (ms) per clip name (the table truncates names to 26 characters)."""
    binary = build / "bench" / "bench_audio"
    out = subprocess.run([str(binary), "--runs", str(runs), "--music", str(music)], check=True,
                         capture_output=True, text=True).stdout
    header = None
    totals = {}
    for line in out.splitlines():
        fields = line.split()
        if fields[:2] == ["clip", "decode"]:
            header = fields
        elif header and len(fields) == len(header):
            totals[fields[0]] = float(fields[header.index("total")])
        elif header and not fields:
            if totals:
                break
    return totals


def python_total(path, runs):
    times = []
    for _ in range(runs):
        start = time.thread_time()
        result = choreo.analyze(path)
        times.append(1e3 * (time.thread_time() - start))
        assert result["mfcc"].shape[1] > 0
    return statistics.median(times)


def folder_seconds(jobs, threads):
    """Wall seconds for the folder from `threads` Python threads, and each thread's (start, end)
    intervals inside choreo."""
    work = queue.Queue()
    for job in jobs:
        work.put(job)
    intervals = [[] for _ in range(threads)]

    def worker(index):
        while True:
            try:
                path = work.get_nowait()
            except queue.Empty:
                return
            start = time.perf_counter()
            choreo.music_features(path)
            intervals[index].append((start, time.perf_counter()))

    start = time.perf_counter()
    workers = [threading.Thread(target=worker, args=(i,)) for i in range(threads)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    return time.perf_counter() - start, intervals


def overlap_share(intervals, wall):
    """Share of the wall time during which both threads were inside a choreo call at once: near
    0 if a call held the GIL, near 1 when both run whatever the cores are doing."""
    both = 0.0
    for a0, a1 in intervals[0]:
        for b0, b1 in intervals[1]:
            both += max(0.0, min(a1, b1) - max(a0, b0))
    return both / wall


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--build", type=pathlib.Path, default=REPO / "build")
    parser.add_argument("--music", type=pathlib.Path,
                        default=pathlib.Path(os.environ.get("CHOREO_SHARED", REPO.parent / "shared"))
                        / "data" / "music")
    args = parser.parse_args()
    if not args.music.is_dir():
        sys.exit(f"python_bench: {args.music} not found (set CHOREO_SHARED or --music)")
    # Interleaved rounds (C++ then Python, twice), so a change in the machine's load between
    # the two measurements does not pass for a difference between them.
    cpp_rounds, python_rounds = [], []
    for _ in range(2):
        cpp_rounds.append(cpp_totals(args.build, args.music, args.runs))  # clips of >= 20 s
        songs = [p for p in sorted(args.music.iterdir()) if p.name[:26] in cpp_rounds[0]]
        python_rounds.append({p.name[:26]: python_total(p, args.runs) for p in songs})
    cpp = {n: statistics.median(r[n] for r in cpp_rounds) for n in cpp_rounds[0]}
    mine_of = {n: statistics.median(r[n] for r in python_rounds) for n in python_rounds[0]}
    print(f"choreo.analyze(path) vs the C++ in-process analysis (bench_audio), 60 fps, one "
          f"thread,\nmedian of 2 x {args.runs} runs, ms of thread CPU time (decode + resample + "
          f"analysis)\n")
    print(f"{'clip':<26} {'C++':>8} {'Python':>8} {'ratio':>7}")
    ratios = []
    for song in songs:
        name = song.name[:26]
        mine = mine_of[name]
        ratio = mine / cpp[name]
        ratios.append(ratio)
        print(f"{name:<26} {cpp[name]:8.2f} {mine:8.2f} {ratio:7.3f}")
    print(f"\nmedian ratio Python / C++: {statistics.median(ratios):.3f} (target <= 1.05)")

    jobs = songs * 4
    one, two, overlaps = [], [], []
    for _ in range(max(3, args.runs // 2)):
        one.append(folder_seconds(jobs, 1)[0])
        wall, intervals = folder_seconds(jobs, 2)
        two.append(wall)
        overlaps.append(overlap_share(intervals, wall))
    t1, t2 = statistics.median(one), statistics.median(two)
    print(f"\nfolder of {len(jobs)} files through choreo.music_features, median of {len(one)} runs "
          f"(load average now {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores):")
    print(f"  1 Python thread : {t1:6.2f} s, {len(jobs) / t1:6.1f} files/s")
    print(f"  2 Python threads: {t2:6.2f} s, {len(jobs) / t2:6.1f} files/s, speed-up {t1 / t2:.2f} "
          f"(target >= 1.8)")
    print(f"  both threads inside choreo at once: {100 * statistics.median(overlaps):.0f}% of the "
          f"two-thread wall time (the GIL is released)")


if __name__ == "__main__":
    main()
