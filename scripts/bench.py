#!/usr/bin/python3
"""Run the hywave benchmarks and write docs/PERFORMANCE.md (issue 5).

  bench.py [--build DIR] [--quick] [--threads 1,2] [--channel | --channel-hybrid] [--out FILE]

1. Micro-benchmarks: BUILD/bench/hywave_micro_benchmarks (Google Benchmark, JSON output), once
   per thread count (OMP_NUM_THREADS).
2. Dam break: examples/bench_dambreak.yaml for its full 0.2 s at each thread count: wall time,
   steps, time per particle-step, phase times (summary.json phases_s), mean PPE iterations,
   peak memory (the child's own ru_maxrss, from os.wait4), surge front at the end.
3. Size sweep: the same dam break with --set spacing scaled to about 10k, 40k, 160k and 640k
   fluid particles. Each size runs twice, for W and for W + S steps; the per-step figures are
   the differences of the two runs' summaries divided by S, so particle generation, the first
   output frame and the first W steps (whose pressure solve starts from zero) are left out.
4. --channel: examples/channel_T1.0_h0.5.yaml at l0 = 0.005 m for 20 s on 2 threads, hybrid and
   with --set hybrid=false (hours; off by default). --channel-hybrid: the hybrid run only (about
   20 minutes), for the time target; the pure-MPS ratio is then reported as not run.
5. Profile: perf record of the bench dam break (1 thread, a short run) and perf report by symbol,
   grouped by phase; with the micro-benchmarks' PPE matrix-vector product and STREAM triad, how
   near the machine's memory bandwidth the step runs.

Runs go to out/bench/<run> (--quick: out/bench/quick/<run>), one at a time, and are not reused.
--quick runs only the small sizes and short runs (a smoke check of about a minute); its report
says so and goes to out/bench/quick/PERFORMANCE.md unless --out is given. Only a full run
(`make bench`) gives a report to commit.

Exit status: 1 when a run or benchmark failed (the report is written anyway and says which).
PASS/FAIL of the targets never changes the exit status; the report states them.
"""

import argparse
import csv
import datetime
import json
import os
import platform
import re
import shlex
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
ROOT = os.path.dirname(HERE)

import numpy as np  # noqa: E402
import yaml  # noqa: E402

import hywave_io  # noqa: E402
import waves  # noqa: E402
from report_format import fmt_s, pf  # noqa: E402

BENCH_CASE = "examples/bench_dambreak.yaml"
CHANNEL_CASE = "examples/channel_T1.0_h0.5.yaml"
# The channel's fast settings, run beside its defaults: a 1.5 ms step (the interface row's short-wave
# damping is a rate since 40303e4, so it keeps its strength per second) with the neighbour-count
# surface test, without which the fluid layer above the row flickers to P = 0 and the row leaks at
# that step (session 22: t = 11.4 s); the report gives both runs' waves (scripts/waves.py).
CHANNEL_FAST_SETS = ["time.dt_max=0.0015", "mps.surface_detection=neighbor_count"]
FRONT_DATA = "examples/data/dambreak_front.csv"
COLUMN_WIDTH = 1.0   # L of the benchmark column [m]
COLUMN_AREA = 2.0    # its area, 1 m x 2 m [m^2]; spacing = sqrt(area / fluid count)

# Targets of issue 5 (fixed by the issue, not by the results).
SWEEP_SMALL_MAX = 40000        # sweep sizes up to this many fluid particles are repeated
SWEEP_REPEATS_SMALL = 3
TARGET_WALL_1_THREAD_S = 24.0    # bench_dambreak, 0.2 s, 1 core
TARGET_SPEEDUP_2_THREADS = 1.7   # the same on 2 threads, at least this much faster
TARGET_SWEEP_RATIO = 1.5         # time per particle-step, 640k over 10k fluid particles
TARGET_CHANNEL_HYBRID_S = 20 * 60.0  # hybrid channel, l0 = 0.005 m, 20 s, 2 cores
TARGET_CHANNEL_RATIO = 6.0       # pure MPS wall time over hybrid wall time

# Phases of summary.json phases_s that make up a step (output is sampling probes and frames).
STEP_PHASES = ["neighbors", "solids", "explicit", "ppe_assembly", "ppe_solve", "correction"]

SETTINGS = {
    "full": {
        "micro_filter": None, "micro_min_time": None,
        "dambreak_end": 0.2,
        "sweep_sizes": [10000, 40000, 160000, 640000], "sweep_warm": 4, "sweep_steps": 10,
        "channel_spacing": 0.005, "channel_end": 20.0, "channel_threads": 2,
        "profile_end": 0.05,
    },
    "quick": {
        "micro_filter": "fluid:10000/|elements:500/", "micro_min_time": 0.05,
        "dambreak_end": 0.02,
        "sweep_sizes": [10000, 40000], "sweep_warm": 4, "sweep_steps": 8,
        "channel_spacing": 0.025, "channel_end": 1.0, "channel_threads": 2,
        "profile_end": 0.01,
    },
}

# perf symbols -> the phase of a step they belong to (first match wins; hypre is the AMG solve).
PROFILE_PHASES = [
    ("PPE solve: AMG set-up (hypre) and copying its hierarchy out", ("hypre_", "HYPRE_",
                                                                     "diagonal_block", "transpose",
                                                                     "VCycle::build")),
    ("PPE solve: AMG V-cycle (multigrid_cycle.cpp)",
     ("forward_sweep", "backward_sweep", "VCycle::", "pressure::(anonymous namespace)::multiply")),
    ("PPE solve: Krylov (matrix-vector products, vector updates)",
     ("CsrMatrix::multiply", "Cg::solve", "Bicgstab::solve", "Jacobi::", "HypreAmg::", "par::sum")),
    ("PPE assembly", ("assemble_ppe",)),
    ("pressure correction", ("pressure_correction",)),
    ("explicit step, number density, free surface",
     ("explicit_step", "update_number_density", "collisions", "detect_free_surface")),
    ("neighbour search and reordering", ("NeighborList", "permute", "compute_cell_order")),
    ("memory set/copy (libc)", ("memset", "memcpy", "memmove")),
]


def fmt(v, spec=".3g"):
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "?"
    return format(v, spec)


def read_text(path):
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return ""


def machine_info():
    cpu = "?"
    for line in read_text("/proc/cpuinfo").splitlines():
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
    mem = "?"
    for line in read_text("/proc/meminfo").splitlines():
        if line.startswith("MemTotal"):
            mem = f"{int(line.split()[1]) / 2**20:.1f} GiB"
    nproc = len(os.sched_getaffinity(0))
    return {"cpu": cpu, "nproc": nproc, "memory": mem, "host": platform.node(),
            "kernel": platform.release()}


def load_average():
    parts = read_text("/proc/loadavg").split()
    return float(parts[0]) if parts else float("nan")


QUIET_LOAD = 0.5  # 1-min load average above which the report says other processes were running


def wait_for_quiet(max_wait_s=180.0):
    """Waits (at most max_wait_s) for the 1-min load average to fall to QUIET_LOAD: it decays with
    a 1-min time constant, so a build that has just ended leaves it near 2 for a while on 2 cores
    although nothing runs any more. Returns the load average it starts at."""
    waited = 0.0
    load = load_average()
    while load > QUIET_LOAD and waited < max_wait_s:
        if waited == 0.0:
            print(f"bench.py: load average {load:.2f}; waiting up to {max_wait_s:.0f} s for it to "
                  f"fall to {QUIET_LOAD}", file=sys.stderr)
        time.sleep(5.0)
        waited += 5.0
        load = load_average()
    return load


def git_revision():
    try:
        return subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty", "--abbrev=12"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


def build_info(build):
    cache = {}
    for line in read_text(os.path.join(build, "CMakeCache.txt")).splitlines():
        if ":" in line and "=" in line and not line.startswith(("#", "//")):
            key, value = line.split("=", 1)
            cache[key.split(":", 1)[0]] = value
    compiler = cache.get("CMAKE_CXX_COMPILER", "?")
    try:
        version = subprocess.run([compiler, "--version"], capture_output=True, text=True,
                                 check=True).stdout.splitlines()[0]
    except (OSError, subprocess.CalledProcessError, IndexError):
        version = compiler
    return {"type": cache.get("CMAKE_BUILD_TYPE", "?"), "compiler": version}


class Bench:
    def __init__(self, args):
        self.args = args
        self.mode = "quick" if args.quick else "full"
        self.cfg = SETTINGS[self.mode]
        self.build = os.path.abspath(args.build)
        self.hywave = os.path.join(self.build, "hywave")
        self.micro = os.path.join(self.build, "bench", "hywave_micro_benchmarks")
        base = os.path.join(ROOT, "out", "bench")
        self.out_base = os.path.join(base, "quick") if args.quick else base
        self.threads = args.threads
        self.failures = []   # (what, message)
        self.commands = []   # (env, argv) of every program run, in order
        # The benchmark case as hywave resolves it (every default filled in; `hywave check`
        # prints it as YAML, its summary lines as comments).
        check = subprocess.run([self.hywave, "check", BENCH_CASE], cwd=ROOT, text=True,
                               capture_output=True)
        if check.returncode != 0:
            sys.exit(f"bench.py: {self.hywave} check {BENCH_CASE} failed:\n{check.stderr}")
        self.bench_case = yaml.safe_load(check.stdout)
        self.sweep_dt = sweep_step(self.bench_case, self.cfg["sweep_sizes"])

    # -- running ---------------------------------------------------------------------------

    def execute(self, argv, threads, log_path, capture=False):
        """Run argv with OMP_NUM_THREADS=threads; stdout (unless captured) and stderr to log_path.
        Returns (exit code, wall seconds, peak resident memory of that child [bytes], stdout)."""
        env = dict(os.environ, OMP_NUM_THREADS=str(threads))
        self.commands.append((f"OMP_NUM_THREADS={threads}", argv))
        print("+", f"OMP_NUM_THREADS={threads}", shlex.join(argv), flush=True)
        os.makedirs(os.path.dirname(log_path), exist_ok=True)
        with open(log_path, "w") as log:
            t0 = time.perf_counter()
            try:
                p = subprocess.Popen(argv, cwd=ROOT, env=env, stderr=log,
                                     stdout=subprocess.PIPE if capture else log, text=True)
            except OSError as e:
                return None, 0.0, 0, str(e)
            out = ""
            if capture:
                out = p.stdout.read()
                p.stdout.close()
            # wait4 gives this child's own rusage; RUSAGE_CHILDREN would be the maximum over all
            # children so far.
            _, status, usage = os.wait4(p.pid, 0)
            wall = time.perf_counter() - t0
        p.returncode = os.waitstatus_to_exitcode(status)
        return p.returncode, wall, usage.ru_maxrss * 1024, out

    def run_case(self, name, case_file, threads, end_time, sets=()):
        """hywave run; returns a dict of what was measured (status 'completed' or why not)."""
        outdir = os.path.join(self.out_base, name)
        shutil.rmtree(outdir, ignore_errors=True)
        argv = [self.hywave, "run", case_file, "-o", os.path.relpath(outdir, ROOT),
                "--end-time", repr(end_time), "--threads", str(threads)]
        for s in sets:
            argv += ["--set", s]
        rc, wall, rss, _ = self.execute(argv, threads, outdir + ".log")
        r = {"name": name, "outdir": outdir, "threads": threads, "rc": rc, "wall": wall,
             "rss": rss, "summary": None, "status": "failed", "message": ""}
        try:
            r["summary"] = hywave_io.read_summary(outdir)
        except (OSError, ValueError) as e:
            r["message"] = f"no summary.json ({e})"
        if r["summary"]:
            r["status"] = r["summary"].get("status", "?")
            r["message"] = r["summary"].get("message", "")
        if rc != 0 or r["status"] != "completed":
            if not r["summary"]:
                # No summary: the program stopped before its run (bad input); its log says why.
                log_lines = [s for s in read_text(outdir + ".log").splitlines() if s.strip()]
                r["message"] = log_lines[-1].strip() if log_lines else r["message"]
            r["status"] = "failed"
            r["message"] = f"exit code {rc}: {r['message']}"
            self.failures.append((name, r["message"] + f" (log: {os.path.relpath(outdir, ROOT)}.log)"))
        return r

    # -- 1. micro-benchmarks ---------------------------------------------------------------

    def micro_benchmarks(self):
        results = {}
        for t in self.threads:
            argv = [self.micro, "--benchmark_format=json"]
            if self.cfg["micro_filter"]:
                argv.append(f"--benchmark_filter={self.cfg['micro_filter']}")
            if self.cfg["micro_min_time"]:
                argv.append(f"--benchmark_min_time={self.cfg['micro_min_time']}")
            log = os.path.join(self.out_base, f"micro_{t}t.log")
            rc, wall, _, out = self.execute(argv, t, log, capture=True)
            entry = {"rc": rc, "wall": wall, "benchmarks": [], "context": {}, "error": None}
            try:
                data = json.loads(out)
                entry["benchmarks"] = data.get("benchmarks", [])
                entry["context"] = data.get("context", {})
            except ValueError as e:
                entry["error"] = f"no JSON output ({e})"
            if rc != 0:
                entry["error"] = f"exit code {rc}" + (f"; {entry['error']}" if entry["error"] else "")
            for b in entry["benchmarks"]:
                if b.get("error_occurred"):
                    self.failures.append((f"micro {b['name']} ({t} threads)", b.get("error_message", "")))
            if entry["error"]:
                self.failures.append((f"micro-benchmarks ({t} threads)",
                                      f"{entry['error']} (log: {os.path.relpath(log, ROOT)})"))
            results[t] = entry
        return results

    # -- 2. dam break ----------------------------------------------------------------------

    def dambreak(self):
        end = self.cfg["dambreak_end"]
        runs = {}
        for t in self.threads:
            r = self.run_case(f"dambreak_{t}t", BENCH_CASE, t, end)
            r["front"] = None
            if r["status"] == "completed":
                try:
                    probes = hywave_io.read_probes(r["outdir"])
                    r["front"] = float(probes["front"][-1])
                    r["front_t"] = float(probes["t"][-1])
                except (OSError, KeyError, ValueError, IndexError) as e:
                    r["front_error"] = str(e)
            runs[t] = r
        return runs

    # -- 5. profile -------------------------------------------------------------------------

    def profile(self):
        """perf record (sampling) of the bench dam break on 1 thread for a short run, then
        perf report by symbol. Returns {'rows': [(percent, dso, symbol)], 'error': ...}."""
        perf = shutil.which("perf")
        if not perf:
            return {"error": "perf not found (Debian package linux-perf)", "rows": []}
        end = self.cfg["profile_end"]
        outdir = os.path.join(self.out_base, "profile")
        data = os.path.join(self.out_base, "profile.perf.data")
        shutil.rmtree(outdir, ignore_errors=True)
        argv = [perf, "record", "-F", "999", "-o", os.path.relpath(data, ROOT), "--",
                self.hywave, "run", BENCH_CASE, "-o", os.path.relpath(outdir, ROOT),
                "--end-time", repr(end), "--threads", "1"]
        rc, wall, _, _ = self.execute(argv, 1, outdir + ".log")
        if rc != 0:
            msg = f"perf record exit code {rc} (log: {os.path.relpath(outdir, ROOT)}.log)"
            self.failures.append(("profile", msg))
            return {"error": msg, "rows": []}
        argv = [perf, "report", "-i", os.path.relpath(data, ROOT), "--stdio", "--no-children",
                "--sort", "dso,symbol", "--percent-limit", "0.3"]
        rc, _, _, out = self.execute(argv, 1, os.path.join(self.out_base, "profile_report.log"),
                                     capture=True)
        rows = []
        for line in out.splitlines():
            m = re.match(r"\s*([0-9.]+)%\s+(\S+)\s+\[[.k]\]\s+(.+?)\s*$", line)
            if m:
                rows.append((float(m.group(1)), m.group(2), re.split(r"\s{2,}", m.group(3).strip())[0]))
        if rc != 0 or not rows:
            msg = f"perf report exit code {rc}, {len(rows)} symbols"
            self.failures.append(("profile", msg))
            return {"error": msg, "rows": rows}
        return {"error": None, "rows": rows, "end": end, "wall": wall}

    # -- 3. size sweep ---------------------------------------------------------------------

    def sweep(self):
        dt = self.sweep_dt
        warm, steps = self.cfg["sweep_warm"], self.cfg["sweep_steps"]
        rows = []
        for n in self.cfg["sweep_sizes"]:
            spacing = float(f"{np.sqrt(COLUMN_AREA / n):.6g}")
            # The small sets' window is a fraction of a second, within the host's timing jitter:
            # they run several times and the run with the median step time is reported.
            repeats = SWEEP_REPEATS_SMALL if n <= SWEEP_SMALL_MAX else 1
            for t in self.threads:
                tries = [self.sweep_pair(n, spacing, t, warm, steps, dt,
                                         "" if k == 0 else f"_r{k}") for k in range(repeats)]
                ok = sorted((r for r in tries if r["ok"]), key=lambda r: r["us"]["step"])
                row = ok[len(ok) // 2] if len(ok) == len(tries) else next(r for r in tries
                                                                          if not r["ok"])
                row["repeats"] = repeats
                rows.append(row)
        return rows

    def sweep_pair(self, n, spacing, t, warm, steps, dt, tag):
        """One W-step and one (W + S)-step run of a sweep size; the per-step figures."""
        # One fixed step dt for all sizes (sweep_step), so that every size runs exactly W and
        # W + S steps (the adaptive step of the finer sets differs, and a different number of
        # steps from rest is a different regime of the collapse).
        fixed = [f"spacing={spacing!r}", f"time.dt={dt!r}"]
        a = self.run_case(f"sweep_{n}_{t}t_a{tag}", BENCH_CASE, t, warm * dt, fixed)
        b = self.run_case(f"sweep_{n}_{t}t_b{tag}", BENCH_CASE, t, (warm + steps) * dt, fixed)
        row = {"n": n, "spacing": spacing, "threads": t, "a": a, "b": b, "ok": False}
        if a["status"] != "completed" or b["status"] != "completed":
            return row
        sa, sb = a["summary"], b["summary"]
        ds = sb["n_steps"] - sa["n_steps"]
        np_ = sb["n_particles"]["total"]
        if ds <= 0:
            self.failures.append((f"sweep {n} ({t} threads)",
                                  f"the two runs took {sa['n_steps']} and {sb['n_steps']} steps"))
            return row
        row["ok"] = True
        row["steps"] = ds
        row["particles"] = np_
        row["fluid"] = sb["n_particles"]["fluid"]
        row["us"] = {p: 1e6 * (sb["phases_s"][p] - sa["phases_s"][p]) / (ds * np_)
                     for p in STEP_PHASES + ["output"]}
        row["us"]["step"] = sum(row["us"][p] for p in STEP_PHASES)
        row["us"]["loop"] = 1e6 * (sb["wall_time_s"] - sa["wall_time_s"]) / (ds * np_)
        it_a = sa["ppe_iterations_mean"] * sa["n_steps"]
        it_b = sb["ppe_iterations_mean"] * sb["n_steps"]
        row["ppe_it"] = (it_b - it_a) / ds
        row["ppe_it_warm"] = sa["ppe_iterations_mean"]
        row["start_s"] = a["wall"]
        row["rss"] = b["rss"]
        row["lost"] = sb.get("lost_particles", 0)
        return row

    # -- 4. hybrid channel -----------------------------------------------------------------

    def channel(self, pure_mps=True):
        c = self.cfg
        sets = [f"spacing={c['channel_spacing']!r}"]
        hybrid = self.run_case("channel_hybrid", CHANNEL_CASE, c["channel_threads"], c["channel_end"], sets)
        fast = self.run_case("channel_hybrid_fast", CHANNEL_CASE, c["channel_threads"],
                             c["channel_end"], sets + CHANNEL_FAST_SETS)
        pure = (self.run_case("channel_pure", CHANNEL_CASE, c["channel_threads"], c["channel_end"],
                              sets + ["hybrid=false"]) if pure_mps else None)
        return {"hybrid": hybrid, "hybrid_fast": fast, "pure": pure}


# -- report ----------------------------------------------------------------------------------


def martin_moyce_at(T):
    """Z = x_front / L of the Martin & Moyce (1952) experiment at dimensionless time T, or None."""
    with open(os.path.join(ROOT, FRONT_DATA)) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    pts = sorted((float(r["T"]), float(r["Z"])) for r in rows if r["source"] == "martin_moyce")
    Ts, Zs = np.array([p[0] for p in pts]), np.array([p[1] for p in pts])
    if len(Ts) < 2 or T < Ts[0] or T > Ts[-1]:
        return None
    return float(np.interp(T, Ts, Zs))


def split_benchmark_name(full):
    """('BM_PpeSolve/cg_amg', 'fluid:10000') from 'BM_PpeSolve/cg_amg/fluid:10000/real_time'."""
    parts = [p for p in full.split("/") if p != "real_time"]
    size = next((p for p in parts if ":" in p), "")
    return "/".join(p for p in parts if p != size), size


def micro_section(micro):
    out = ["## 1. Micro-benchmarks", "",
           "`hywave_micro_benchmarks` (bench/micro_benchmarks.cpp, Google Benchmark): the library's "
           "per-step code paths on the particle sets of `examples/bench_dambreak.yaml` scaled to the "
           "fluid counts shown, after 4 steps from rest (the PPE solve is warm-started from the "
           "previous step's pressure, as in a run), and the hybrid channel's lower-region BEM "
           "(5 m long, 0.5 m deep, interface at d = 0.15 m, meshed as the interface meshes it; 500 and 1000 interface elements, i.e. l0 = 0.01 and 0.005 m). Wall-clock "
           "time per call; per item = per particle (all kinds) for MPS, per interface node for the BEM. "
           "BM_PpeSolve/cg_amg sets its AMG hierarchy up at every call (pressure.amg_reuse = 1, the "
           "worst case); BM_MpsStep runs the case's defaults (solver auto: AMG from 4000 unknowns, "
           "one hierarchy for up to pressure.amg_reuse = 32 steps). BM_PpeMatvec and BM_StreamTriad give memory traffic: "
           "the least the matrix-vector product must move, against what this machine's memory gives.",
           ""]
    for t, entry in micro.items():
        out.append(f"### {t} thread{'s' if t > 1 else ''}")
        out.append("")
        if entry["error"]:
            out += [f"**The benchmark program failed: {entry['error']}.** What it reported before "
                    "failing, if anything, is below.", ""]
        ctx = entry.get("context", {})
        if ctx.get("library_build_type") == "debug":
            out += ["(Google Benchmark reports that its own library, Debian's libbenchmark, was built "
                    "without NDEBUG; this affects only its timing loop, not the code measured.)", ""]
        out += ["| benchmark | size | particles | time per call | per item | counters |",
                "|---|---:|---:|---:|---:|---|"]
        for b in entry["benchmarks"]:
            if b.get("run_type") == "aggregate":
                continue
            name, size = split_benchmark_name(b["name"])
            if b.get("error_occurred"):
                out.append(f"| {name} | {size} | | **error: {b.get('error_message', '')}** | | |")
                continue
            unit = b.get("time_unit", "ns")
            ips = b.get("items_per_second")
            per_item = f"{1e9 / ips:.1f} ns" if ips else "?"
            counters = ", ".join(
                f"{k} {b[k]:.4g}" for k in ("cg_iterations", "relative_residual", "ppe_iterations",
                                            "rows", "nonzeros_per_row", "pairs_per_particle",
                                            "interface_nodes", "nodes")
                if k in b)
            if b.get("bytes_per_second"):
                counters += (", " if counters else "") + f"memory traffic {b['bytes_per_second'] / 1e9:.2f} GB/s"
            particles = f"{b['particles']:.0f}" if "particles" in b else ""
            out.append(f"| {name} | {size} | {particles} | {b['real_time']:.4g} {unit} | "
                       f"{per_item} | {counters} |")
        out.append("")
    return out


def dambreak_section(runs, end, quick):
    out = ["## 2. Dam break: examples/bench_dambreak.yaml", "",
           f"Column 1 m x 2 m in a tank 4 m x 3 m, l0 = 0.01 m, {end:g} s simulated"
           + (" (**--quick: shortened**)" if quick else "") + ". "
           "Wall = the whole `hywave run` process (set-up and output included); loop = the time loop "
           "as summary.json `wall_time_s` counts it; us per particle-step = loop / (steps x particles); "
           "peak memory = the process's maximum resident set.", "",
           "| threads | status | wall | loop | steps | particles | us / particle-step | "
           "PPE iterations / step | peak memory | bytes / particle | front at end |",
           "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for t, r in runs.items():
        s = r["summary"] or {}
        if r["status"] != "completed":
            out.append(f"| {t} | **failed**: {r['message']} | {fmt_s(r['wall'])} | | | | | | | | |")
            continue
        n = s["n_particles"]["total"]
        front = f"{r['front']:.4f} m" if r.get("front") is not None else "?"
        out.append(f"| {t} | completed | {fmt_s(r['wall'])} | {fmt_s(s['wall_time_s'])} | "
                   f"{s['n_steps']} | {n} | {s['us_per_particle_step']:.3g} | "
                   f"{s['ppe_iterations_mean']:.1f} | {r['rss'] / 2**20:.0f} MiB | "
                   f"{r['rss'] / n:.0f} | {front} |")
    out.append("")
    done = {t: r for t, r in runs.items() if r["status"] == "completed"}
    if done:
        out += ["Time per phase (summary.json `phases_s`):", "",
                "| phase | " + " | ".join(f"{t} thread{'s' if t > 1 else ''}" for t in done) + " |",
                "|---|" + "---:|" * len(done)]
        phases = list(next(iter(done.values()))["summary"]["phases_s"].keys())
        for p in phases:
            cells = []
            for r in done.values():
                v = r["summary"]["phases_s"].get(p, float("nan"))
                share = v / r["summary"]["wall_time_s"] if r["summary"]["wall_time_s"] else float("nan")
                cells.append(f"{v:.2f} s ({100 * share:.0f}%)")
            out.append(f"| {p} | " + " | ".join(cells) + " |")
        out.append("")
        ref_t = min(done)
        ref = done[ref_t]
        if ref.get("front") is not None:
            T = ref["front_t"] * np.sqrt(2 * 9.81 / COLUMN_WIDTH)
            mm = martin_moyce_at(T)
            line = (f"Surge front at t = {ref['front_t']:.3g} s (T = t sqrt(2g/L) = {T:.3f}): "
                    f"{ref['front']:.4f} m, Z = x/L = {ref['front'] / COLUMN_WIDTH:.3f} on {ref_t} thread(s)")
            for t, r in done.items():
                if t != ref_t and r.get("front") is not None:
                    line += f"; {t} threads: {r['front']:.4f} m ({r['front'] - ref['front']:+.4f} m)"
            line += "."
            if mm is not None:
                line += (f" Martin & Moyce (1952) at the same T ({FRONT_DATA}, interpolated): Z = {mm:.3f}. "
                         "Information only; the dam break is validated in docs/VALIDATION.md.")
            out += [line, ""]
    return out


def sweep_step(case, sizes):
    """The sweep's fixed step: time.dt_max, or less where the finest set's pressure limit
    (time.pressure_cfl, docs/case-format.md) at the column's hydrostatic bottom pressure asks for
    less, so that no size runs past its own stability limit. `case`: the resolved bench case."""
    t = case["time"]
    z_lo, z_hi = case["geometry"]["fluid"][0]["rectangle"]["z"]
    finest = np.sqrt(COLUMN_AREA / max(sizes))
    limit = float(t["pressure_cfl"]) * finest / np.sqrt(float(case["gravity"]) * (z_hi - z_lo))
    return float(f"{min(float(t['dt_max']), limit):.3g}")


def sweep_section(rows, cfg, threads, dt_max):
    warm, steps = cfg["sweep_warm"], cfg["sweep_steps"]
    out = ["## 3. Size sweep", "",
           f"`examples/bench_dambreak.yaml` with `--set spacing=sqrt(2 m^2 / N)`. Each size runs for "
           f"{warm} and for {warm + steps} steps of a fixed step `--set time.dt` = {1e3 * dt_max:g} ms "
           f"(time.dt_max, or the pressure limit time.pressure_cfl l0 / sqrt(g H) of the finest set, "
           f"H = 2 m, where that is less), `--end-time` = steps x dt; the figures are the difference of the two runs per measured step and "
           f"particle, so set-up, the first frame and the first {warm} steps (cold start of the "
           f"pressure solve) are left out. Columns: us per particle-step of each phase; step = their "
           f"sum; loop = the whole time loop (output included). This early in the collapse the "
           f"particles move less than the half-skin (l0/4) that triggers a neighbour-list rebuild "
           f"(free fall over {warm + steps} steps of {1e3 * dt_max:g} ms: "
           f"{1e3 * 0.5 * 9.81 * ((warm + steps) * dt_max) ** 2:.2g} mm), so the list is rarely if "
           f"ever rebuilt in the window: the neighbors column is then the difference of the two runs' "
           f"initial builds, i.e. timing noise (it can come out negative). The cost of one rebuild is "
           f"BM_NeighborRebuild in section 1. Sizes up to {SWEEP_SMALL_MAX // 1000}k run "
           f"{SWEEP_REPEATS_SMALL} times (their window is a fraction of a second, within this "
           f"host's timing jitter) and the run with the median step time is shown. lost = fluid particles the longer run removed "
           f"because they left the tank (summary.json lost_particles): where it is not 0 the "
           f"window holds that event, and its figures are not those of a calm collapse.", ""]
    for t in threads:
        out += [f"### {t} thread{'s' if t > 1 else ''}", "",
                "| fluid | particles | l0 [m] | steps | neighbors | explicit | ppe_assembly | "
                "ppe_solve | correction | step | loop | PPE it / step | start-up run | peak memory | "
                "lost |",
                "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for r in rows:
            if r["threads"] != t:
                continue
            if not r["ok"]:
                why = r["a"]["message"] if r["a"]["status"] != "completed" else r["b"]["message"]
                out.append(f"| ~{r['n']} | | {r['spacing']:g} | **failed**: {why or 'step counts'} "
                           "| | | | | | | | | | | |")
                continue
            u = r["us"]
            out.append(f"| {r['fluid']} | {r['particles']} | {r['spacing']:g} | {r['steps']} | "
                       f"{u['neighbors']:.3g} | {u['explicit']:.3g} | {u['ppe_assembly']:.3g} | "
                       f"{u['ppe_solve']:.3g} | {u['correction']:.3g} | **{u['step']:.3g}** | "
                       f"{u['loop']:.3g} | {r['ppe_it']:.0f} | {fmt_s(r['start_s'])} | "
                       f"{r['rss'] / 2**20:.0f} MiB | {r['lost']} |")
        out.append("")
    return out


def sweep_ratio(rows, t, sizes):
    by_n = {r["n"]: r for r in rows if r["threads"] == t and r["ok"]}
    lo, hi = min(sizes), max(sizes)
    if (lo in by_n and hi in by_n and by_n[lo]["us"]["step"] > 0
            and by_n[lo]["steps"] == by_n[hi]["steps"]):
        return by_n[hi]["us"]["step"] / by_n[lo]["us"]["step"], lo, hi
    return None, lo, hi


def channel_section(ch, cfg, quick):
    out = ["## 4. Hybrid channel", ""]
    if ch is None:
        return out + ["Not run: `scripts/bench.py --channel` runs it (hours).", ""]
    out += [f"`{CHANNEL_CASE}` with `--set spacing={cfg['channel_spacing']}`, {cfg['channel_end']:g} s "
            f"simulated, {cfg['channel_threads']} threads" + (" (**--quick: coarse and short**)" if quick else "")
            + "; hybrid (BEM below z = -d) with the case's settings, hybrid with the fast settings "
            f"(`--set {' --set '.join(CHANNEL_FAST_SETS)}`), and with `--set hybrid=false` "
            "(particles to the bottom). The waves of each run by `scripts/waves.py` (gauges 0.4-2.6 m "
            "before the far wall's reflection): wavelength against linear theory, mean height, "
            "height decay per wavelength.", "",
            "| run | status | wall | steps | particles | us / particle-step | PPE iterations / step | "
            "bem_solve | peak memory | wavelength error | mean H | decay per wavelength |",
            "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for key in ("hybrid", "hybrid_fast", "pure"):
        r = ch.get(key)
        if r is None:
            out.append(f"| {key} | not run (`--channel-hybrid`; `--channel` runs it too) |"
                       + " |" * 10)
            continue
        s = r["summary"] or {}
        if r["status"] != "completed":
            out.append(f"| {key} | **failed**: {r['message']} | {fmt_s(r['wall'])} |" + " |" * 9)
            continue
        bem = s["phases_s"].get("bem_solve")
        try:
            w = waves.analyse_run(r["outdir"])
            wave = (f"{100 * w['wavelength_error']:+.2f} % | {1e3 * w['mean_height']:.1f} mm | "
                    f"{100 * w['height_decay_per_wavelength']:.2f} %")
        except (Exception, SystemExit) as e:  # noqa: BLE001 - reported in the table
            wave = f"analysis: {e} | | "
        out.append(f"| {key} | completed | {fmt_s(r['wall'])} | {s['n_steps']} | "
                   f"{s['n_particles']['total']} | {s['us_per_particle_step']:.3g} | "
                   f"{s['ppe_iterations_mean']:.1f} | {fmt_s(bem) if bem is not None else '-'} | "
                   f"{r['rss'] / 2**20:.0f} MiB | {wave} |")
    out.append("")
    return out


def profile_phase(symbol):
    for phase, keys in PROFILE_PHASES:
        if any(k in symbol for k in keys):
            return phase
    return "other"


def micro_value(micro, threads, name, size, key):
    for b in micro.get(threads, {}).get("benchmarks", []):
        n, sz = split_benchmark_name(b["name"])
        if n == name and sz == size and not b.get("error_occurred"):
            return b.get(key)
    return None


def profile_section(prof, micro, quick):
    out = ["## 5. Profile", ""]
    if prof is None:
        return []
    if prof["error"]:
        return out + [f"Not available: {prof['error']}.", ""]
    rows = prof["rows"]
    total = sum(r[0] for r in rows)
    out += [f"`perf record` (sampling at 999 Hz) of `examples/bench_dambreak.yaml` on 1 thread for "
            f"{prof['end']:g} s simulated (every step alike: the profile of one step, averaged), "
            f"`perf report` by symbol; symbols under 0.3 % left out ({100 - total:.1f} % in all).", ""]
    phases = {}
    for pct, dso, sym in rows:
        phases[profile_phase(sym)] = phases.get(profile_phase(sym), 0.0) + pct
    out += ["| phase | share of samples |", "|---|---:|"]
    ranked = sorted(phases.items(), key=lambda kv: -kv[1])
    out += [f"| {ph} | {pct:.1f} % |" for ph, pct in ranked]
    out += ["", "| share | library | symbol | phase |", "|---:|---|---|---|"]
    for pct, dso, sym in rows[:20]:
        out.append(f"| {pct:.2f} % | {dso} | `{sym[:90]}` | {profile_phase(sym)} |")
    out.append("")
    # Bandwidth: the matrix-vector product against the STREAM triad, per thread count.
    lines = []
    for t in sorted(micro):
        triad = micro_value(micro, t, "BM_StreamTriad", "", "bytes_per_second")
        for size in ("fluid:160000", "fluid:640000"):
            mv = micro_value(micro, t, "BM_PpeMatvec", size, "bytes_per_second")
            if triad and mv:
                lines.append(f"- {t} thread(s), {size}: the PPE matrix-vector product moves at least "
                             f"{mv / 1e9:.2f} GB/s, {100 * mv / triad:.0f} % of the STREAM triad's "
                             f"{triad / 1e9:.2f} GB/s.")
    # What a second thread can give at most on this machine: compute alone, cache and memory
    # bandwidth, each at 2 threads against 1.
    ceiling = []
    if 1 in micro and 2 in micro:
        for label, name, size, key in (
                ("compute (BM_ComputeCeiling: multiply-adds in registers)", "BM_ComputeCeiling", "",
                 "items_per_second"),
                ("L2-sized triad (BM_CacheTriad, 384 KiB per thread)", "BM_CacheTriad",
                 "KiB_per_thread:384", "bytes_per_second"),
                ("L3-sized triad (BM_CacheTriad, 6 MiB per thread)", "BM_CacheTriad",
                 "KiB_per_thread:6144", "bytes_per_second"),
                ("memory triad (BM_StreamTriad, 96 MiB)", "BM_StreamTriad", "", "bytes_per_second"),
                ("PPE matrix-vector product, 160k fluid", "BM_PpeMatvec", "fluid:160000",
                 "bytes_per_second"),
                ("whole MPS step, 10k fluid (BM_MpsStep)", "BM_MpsStep", "fluid:10000",
                 "items_per_second"),
                ("whole MPS step, 40k fluid (BM_MpsStep)", "BM_MpsStep", "fluid:40000",
                 "items_per_second")):
            one, two = micro_value(micro, 1, name, size, key), micro_value(micro, 2, name, size, key)
            if one and two:
                ceiling.append(f"| {label} | {two / one:.2f}x |")
    top = ranked[0][0] if ranked else "?"
    out += [f"**The limit now:** {top} ({ranked[0][1]:.0f} % of the samples)." if ranked else ""]
    out += ["", "Memory bandwidth (bench/micro_benchmarks.cpp, BM_PpeMatvec and BM_StreamTriad):", ""]
    out += lines or ["- not measured (micro-benchmarks missing)."]
    if ceiling:
        out += ["", "What the second thread gives (throughput at 2 threads over 1 thread; the "
                "first four are the machine's ceilings: a phase bound by that resource cannot "
                "scale better):", "", "| kernel | 2 threads / 1 thread |", "|---|---:|"] + ceiling
    out += ["", "The AMG V-cycle (Gauss-Seidel sweeps, matrix products on each level) streams the "
            "same matrix entries as the product and so is bound by the same bandwidth; the set-up "
            "(coarsening, Galerkin products) is integer- and allocation-heavy rather than "
            "bandwidth-bound. Debian's hypre has no OpenMP, so the set-up runs on one thread at any "
            "--threads; the V-cycle is hywave's own, threaded (src/hywave/pressure/"
            "multigrid_cycle.cpp).", ""]
    return out


def write_report(bench, info, results, path):
    cfg, quick = bench.cfg, bench.args.quick
    mach, build = info["machine"], info["build"]
    lines = ["# Performance", "",
             "<!-- Generated by scripts/bench.py; never edit by hand. Regenerate with `make bench`. -->",
             "", "Generated by `scripts/bench.py` (`make bench`); do not edit by hand.", ""]
    if quick:
        lines += ["> **Smoke run (`--quick`)**: small sizes and short runs only. The numbers show that "
                  "the benchmarks work, not how fast hywave is; the issue's targets are not assessed.", ""]
    lines += [
        f"- command: `{info['command']}`",
        f"- date: {info['date']}; total time {fmt_s(info['elapsed'])}",
        f"- machine: {mach['cpu']}, nproc {mach['nproc']}, {mach['memory']} memory ({mach['host']}, "
        f"Linux {mach['kernel']})",
        f"- build: {build['type']}, {build['compiler']}; git {info['git']}",
        f"- load average (1 min) before / after: {info['load_before']:.2f} / {info['load_after']:.2f}",
    ]
    if info["load_before"] > QUIET_LOAD or info["load_after"] > QUIET_LOAD + max(bench.threads):
        lines.append("- **Other processes were running on this machine**: the timings below are "
                     "slowed by them and are not representative.")
    if build["type"] != "Release":
        lines.append(f"- **The build is not Release ({build['type']})**: timings are not representative.")
    lines.append("")

    # Targets.
    lines += ["## Targets (issue 5)", "", "| target | measured | result |", "|---|---|---|"]
    db = results.get("dambreak", {})
    one = db.get(1)
    two = db.get(2)
    na = "not assessed (--quick)"
    if one is not None:
        ok = one["status"] == "completed"
        meas = f"{fmt_s(one['wall'])}" if ok else f"run failed ({one['message']})"
        res = na if quick else (pf(ok and one["wall"] < TARGET_WALL_1_THREAD_S) if ok else "FAIL (run failed)")
        lines.append(f"| bench_dambreak, 0.2 s, 1 thread: under {TARGET_WALL_1_THREAD_S:g} s | {meas} | {res} |")
    else:
        lines.append(f"| bench_dambreak, 0.2 s, 1 thread: under {TARGET_WALL_1_THREAD_S:g} s | "
                     "not run (1 not in --threads) | - |")
    if one is not None and two is not None:
        ok = one["status"] == "completed" and two["status"] == "completed"
        sp = one["wall"] / two["wall"] if ok and two["wall"] > 0 else None
        meas = f"{sp:.2f}x ({fmt_s(one['wall'])} / {fmt_s(two['wall'])})" if sp else "a run failed"
        res = na if quick else (pf(sp >= TARGET_SPEEDUP_2_THREADS) if sp else "FAIL (run failed)")
        lines.append(f"| bench_dambreak, 2 threads at least {TARGET_SPEEDUP_2_THREADS:g}x faster than 1 | "
                     f"{meas} | {res} |")
    else:
        lines.append(f"| bench_dambreak, 2 threads at least {TARGET_SPEEDUP_2_THREADS:g}x faster than 1 | "
                     "not run (--threads must include 1 and 2) | - |")
    sizes = cfg["sweep_sizes"]
    for t in bench.threads:
        ratio, lo, hi = sweep_ratio(results.get("sweep", []), t, sizes)
        what = f"size sweep, {t} thread(s): time per particle-step {hi // 1000}k / {lo // 1000}k < {TARGET_SWEEP_RATIO:g}"
        if ratio is None:
            lines.append(f"| {what} | a run failed | {na if quick else 'FAIL (run failed)'} |")
        else:
            lost = sum(r.get("lost", 0) for r in results.get("sweep", [])
                       if r["threads"] == t and r["ok"] and r["n"] in (lo, hi))
            note = f" ({lost} particles lost in the window, see section 3)" if lost else ""
            lines.append(f"| {what} | {ratio:.2f}{note} | "
                         f"{na if quick else pf(ratio < TARGET_SWEEP_RATIO)} |")
    ch = results.get("channel")
    h_what = f"hybrid channel, l0 = 0.005 m, 20 s, 2 threads: under {TARGET_CHANNEL_HYBRID_S / 60:g} min"
    r_what = f"pure MPS / hybrid wall time at least {TARGET_CHANNEL_RATIO:g}"
    if ch is None:
        lines += [f"| {h_what} | not run (needs --channel) | - |", f"| {r_what} | not run (needs --channel) | - |"]
    else:
        h, p = ch["hybrid"], ch["pure"]
        hok, pok = h["status"] == "completed", p is not None and p["status"] == "completed"
        for run, label in ((h, "case settings"), (ch["hybrid_fast"], "fast settings")):
            ok = run["status"] == "completed"
            meas = fmt_s(run["wall"]) if ok else f"run failed ({run['message']})"
            res = na if quick else (pf(run["wall"] < TARGET_CHANNEL_HYBRID_S) if ok
                                    else "FAIL (run failed)")
            lines.append(f"| {h_what}, {label} | {meas} | {res} |")
        if p is None:
            lines.append(f"| {r_what} | not run (--channel-hybrid: the pure-MPS run needs --channel) | - |")
        elif hok and pok:
            ratio = p["wall"] / h["wall"]
            lines.append(f"| {r_what} | {ratio:.2f} ({fmt_s(p['wall'])} / {fmt_s(h['wall'])}) | "
                         f"{na if quick else pf(ratio >= TARGET_CHANNEL_RATIO)} |")
        else:
            lines.append(f"| {r_what} | a run failed | {na if quick else 'FAIL (run failed)'} |")
    lines.append("")

    if bench.failures:
        lines += ["## Failures", ""]
        lines += [f"- {what}: {msg}" for what, msg in bench.failures]
        lines.append("")

    lines += micro_section(results["micro"]) if "micro" in results else []
    lines += dambreak_section(db, cfg["dambreak_end"], quick) if db else []
    lines += sweep_section(results["sweep"], cfg, bench.threads,
                           bench.sweep_dt) if "sweep" in results else []
    lines += channel_section(ch, cfg, quick)
    lines += profile_section(results.get("profile"), results.get("micro", {}), quick)

    lines += ["## Commands", "", "Every program the script ran, in order (from the repository root):", "", "```"]
    lines += [f"{env} {shlex.join([os.path.relpath(a, ROOT) if os.path.isabs(a) else a for a in argv])}"
              for env, argv in bench.commands]
    lines += ["```", ""]
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(lines))
    print(f"report: {path}")


def parse_threads(text):
    try:
        values = sorted({int(v) for v in text.split(",") if v.strip()})
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a comma-separated list of integers: {text!r}")
    if not values or min(values) < 1:
        raise argparse.ArgumentTypeError("thread counts must be >= 1")
    return values


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build", help="CMake build folder with -DHYWAVE_BUILD_BENCH=ON (default: build)")
    ap.add_argument("--quick", action="store_true", help="small sizes and short runs: a smoke check")
    ap.add_argument("--threads", type=parse_threads, default=[1, 2],
                    help="comma-separated OpenMP thread counts (default: 1,2)")
    chan = ap.add_mutually_exclusive_group()
    chan.add_argument("--channel", action="store_true", help="also run the hybrid and pure-MPS channel (hours)")
    chan.add_argument("--channel-hybrid", action="store_true",
                      help="also run the hybrid channel alone (about 20 minutes)")
    ap.add_argument("--out", help="report file (default: docs/PERFORMANCE.md; --quick: "
                                  "out/bench/quick/PERFORMANCE.md)")
    args = ap.parse_args(argv)
    out = args.out or (os.path.join(ROOT, "out", "bench", "quick", "PERFORMANCE.md") if args.quick
                       else os.path.join(ROOT, "docs", "PERFORMANCE.md"))

    bench = Bench(args)
    for exe in (bench.hywave, bench.micro):
        if not os.access(exe, os.X_OK):
            print(f"bench.py: {exe} not found; build with -DHYWAVE_BUILD_BENCH=ON (make bench)", file=sys.stderr)
            return 2
    load_before = wait_for_quiet()
    start = time.perf_counter()
    info = {"command": shlex.join(["scripts/bench.py"] + (argv if argv is not None else sys.argv[1:])),
            "date": datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z"),
            "machine": machine_info(), "build": build_info(bench.build), "git": git_revision(),
            "load_before": load_before}
    results = {"micro": bench.micro_benchmarks(), "dambreak": bench.dambreak(), "sweep": bench.sweep(),
               "profile": bench.profile()}
    if args.channel or args.channel_hybrid:
        results["channel"] = bench.channel(pure_mps=args.channel)
    info["load_after"] = load_average()
    info["elapsed"] = time.perf_counter() - start
    write_report(bench, info, results, out)
    for what, msg in bench.failures:
        print(f"bench.py: FAILED {what}: {msg}", file=sys.stderr)
    return 1 if bench.failures else 0


if __name__ == "__main__":
    sys.exit(main())
