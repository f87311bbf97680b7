#!/usr/bin/env python3
"""Runs qpath's benchmarks and prints where qpath stands against its speed and memory targets.

    tests/bench/perf_table.py BUILD_DIR [--json FILE] [--min-time SECONDS] [--repetitions N]

BUILD_DIR is a build with benchmarks (the default build: share/setup/bench.sh builds one). Every
figure comes from one run of the Google Benchmark programs in BUILD_DIR/tests/bench, on this
machine as it is now: on a shared machine the rates move by tens of percent from run to run, so
compare figures of one run (the CSV against std::to_chars, a sweep against processes). Each
figure is the median of N repetitions (3), but the 1e7-sample held path's time: that one is
measured once, in a process of its own, as its memory is cold only the first time (a repetition
would get the pages the last one freed, warm, and hide the cost the growth target includes). The
table goes to standard output; with --json also as a JSON list of {figure, measured, unit,
target, comparison, met}. Exit 0 when the benchmarks ran (whether or not the targets are met),
1 when one failed.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile


def run_benchmark(build, program, pattern, min_time, repetitions=1):
    """The benchmarks of program matching pattern, by name, from one run (JSON output); with
    repetitions > 1 each benchmark's median over them (its counters' medians too)."""
    binary = os.path.join(build, "tests", "bench", program)
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        command = [binary, f"--benchmark_filter={pattern}", f"--benchmark_min_time={min_time}",
                   f"--benchmark_repetitions={repetitions}",
                   "--benchmark_report_aggregates_only=true",
                   "--benchmark_format=console", f"--benchmark_out={out.name}",
                   "--benchmark_out_format=json"]
        done = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              text=True, check=False)
        if done.returncode != 0:
            raise RuntimeError(f"{program} failed: {done.stderr.strip()}")
        results = json.load(open(out.name))["benchmarks"]
    for b in results:
        if b.get("error_occurred"):
            raise RuntimeError(f"{program}: {b['name']}: {b.get('error_message')}")
    if repetitions == 1:
        return {b["name"]: b for b in results}
    return {b["run_name"]: b for b in results if b.get("aggregate_name") == "median"}


def milliseconds(b):
    """A benchmark's time per iteration [ms] (real time where it uses real time)."""
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
    return b["real_time"] * scale


def figures(build, min_time, repetitions):
    """(figure, measured, unit, target, comparison[, repetitions]) rows (repetitions: where the
    figure is not the median of all)."""
    rows = []
    # The cold one first, once, before any other run frees memory for it.
    cold = run_benchmark(build, "bench_path", "BM_GeneratePath/10000000$", min_time)
    path = run_benchmark(build, "bench_path",
                         "BM_GeneratePath/(100000|1000000)$|Streamed|WritePathCsv|ToChars",
                         min_time, repetitions)
    generate = {n: path[f"BM_GeneratePath/{n}"] for n in (100000, 1000000)}
    generate[10000000] = cold["BM_GeneratePath/10000000"]
    rows.append(("path generation, 1e6 samples, no output",
                 generate[1000000]["items_per_second"] / 1e6, "M samples/s", 30.0, ">="))
    csv = path["BM_WritePathCsv"]["bytes_per_second"] / 1e6
    to_chars = path["BM_ToCharsSameNumbers"]["bytes_per_second"] / 1e6
    rows.append(("path CSV writing", csv, "MB/s", 300.0, ">="))
    rows.append(("path CSV / std::to_chars on the same numbers, same run", csv / to_chars, "",
                 0.6, ">="))
    times = [milliseconds(generate[n]) for n in (100000, 1000000, 10000000)]
    rows.append(("growth 1e5 -> 1e6 samples (cold memory included)", times[1] / times[0], "x",
                 11.0, "<="))
    rows.append(("growth 1e6 -> 1e7 samples (cold memory included)", times[2] / times[1], "x",
                 11.0, "<=", 1))
    streamed = {n: path[f"BM_GeneratePathStreamed/{n}"] for n in (100000, 1000000, 10000000)}
    rows.append(("path generation streamed (pathc -o CSV), 1e6 samples",
                 streamed[1000000]["items_per_second"] / 1e6, "M samples/s", 30.0, ">="))
    times = [milliseconds(streamed[n]) for n in (100000, 1000000, 10000000)]
    rows.append(("growth streamed 1e5 -> 1e6 samples", times[1] / times[0], "x", 11.0, "<="))
    rows.append(("growth streamed 1e6 -> 1e7 samples", times[2] / times[1], "x", 11.0, "<="))
    memory = run_benchmark(build, "bench_memory", "MemoryPerSample", min_time, repetitions)
    rows.append(("memory per path sample held, pathc",
                 memory["BM_MemoryPerSample/pathc/iterations:1"]["B_per_sample"], "B", 64.0,
                 "<="))
    rows.append(("memory per path sample held, pathcheck",
                 memory["BM_MemoryPerSample/pathcheck/iterations:1"]["B_per_sample"], "B", 96.0,
                 "<="))
    feasibility = run_benchmark(build, "bench_feasibility", "Vmax_RaceTrack|Fit_RaceTrack",
                                min_time, repetitions)
    rows.append(("pathcheck --vmax, race track at 1 cm",
                 milliseconds(feasibility["BM_Vmax_RaceTrack"]), "ms", 2.0, "<="))
    rows.append(("fit, race track at 8 m/s", milliseconds(feasibility["BM_Fit_RaceTrack"]), "ms",
                 25.0, "<="))
    sim = run_benchmark(build, "bench_sim", "RaceTrackLap", min_time, repetitions)
    rows.append(("pathsim, race-track lap at 1 kHz, CSV log (100 Hz), no commit",
                 sim["BM_RaceTrackLap_CsvLog/100"]["rtf"], "x real time", 5000.0, ">="))
    rows.append(("pathsim, race-track lap at 1 kHz, no log",
                 sim["BM_RaceTrackLap_NoLog"]["rtf"], "x real time", 8000.0, ">="))
    solver = run_benchmark(build, "bench_solver", "gate_course", min_time, repetitions)
    rows.append(("solve the 5-gate closed course (2 threads)",
                 milliseconds(solver["solve/gate_course/threads:2/process_time/real_time"]), "ms",
                 200.0, "<="))
    rows.append(("solve and fit it at 7 m/s",
                 milliseconds(solver["solve_and_fit/gate_course_7mps/iterations:1/process_time/"
                                     "real_time"]), "ms", 1000.0, "<="))
    sweep = run_benchmark(build, "bench_sweep", "", min_time, repetitions)
    processes = milliseconds(sweep["BM_Processes/real_time"])
    rows.append(("16 race-track flights: processes / one sweep on 2 threads",
                 processes / milliseconds(sweep["BM_Sweep/threads:2/real_time"]), "x", 3.0, ">="))
    return rows


def number(value):
    """A figure with three significant digits, without an exponent below a million."""
    if abs(value) >= 100:
        return f"{value:.0f}"
    return f"{value:.3g}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build", help="a build folder with the benchmarks")
    parser.add_argument("--json", help="also write the table as JSON here")
    parser.add_argument("--min-time", type=float, default=0.5,
                        help="Google Benchmark's --benchmark_min_time per benchmark [s]")
    parser.add_argument("--repetitions", type=int, default=3,
                        help="repetitions of each benchmark, of which the median is shown")
    args = parser.parse_args()
    if args.repetitions < 1:
        parser.error("--repetitions: expected a whole number >= 1")
    try:
        rows = figures(args.build, args.min_time, args.repetitions)
    except (RuntimeError, OSError, KeyError) as error:
        print(f"perf_table: {error}", file=sys.stderr)
        return 1
    table = []
    for figure, measured, unit, target, comparison, *repeated in rows:
        met = measured >= target if comparison == ">=" else measured <= target
        table.append({"figure": figure, "measured": measured, "unit": unit, "target": target,
                      "comparison": comparison, "met": met,
                      "repetitions": repeated[0] if repeated else args.repetitions})
    width = max(len(r["figure"]) for r in table)
    print(f"{'figure':<{width}}  {'measured':>22}  {'target':>22}  met")
    for r in table:
        measured = f"{number(r['measured'])} {r['unit']}".strip()
        target = f"{r['comparison']} {number(r['target'])} {r['unit']}".strip()
        print(f"{r['figure']:<{width}}  {measured:>22}  {target:>22}  {'yes' if r['met'] else 'NO'}")
    print(f"{sum(r['met'] for r in table)} of {len(table)} targets met "
          f"(one run on {os.cpu_count()} cores, medians of {args.repetitions}; shared machines vary "
          "by tens of percent)")
    if args.json:
        with open(args.json, "w") as out:
            json.dump(table, out, indent=1)
            out.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
