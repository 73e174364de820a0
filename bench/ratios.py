#!/usr/bin/python3
"""Issue 15's speed figures in one run, each as a ratio of two things measured
in that run on this machine, beside its target.

    bench/ratios.py DEFAULT_BUILD PORTABLE_BUILD MODEL
    bench/ratios.py build build-portable models/reach-chain.rdbn

DEFAULT_BUILD is what scripts/build makes (-march=native: REACHDB_NATIVE=ON,
so "default against native" is 1 by construction; the script checks the
builds' CMakeCache), PORTABLE_BUILD one configured with -DREACHDB_NATIVE=OFF,
the build for any x86-64. Runs, back to back:

  synth_bench --quick --model MODEL --threads 1   in both builds
  synth_bench --quick --model MODEL --threads 2   in the default build
  reachdb_nn_bench                                in both builds
  nn_torch_bench --motions 20000 --epochs 2       (reachdb against PyTorch)
  threads_bench --samples 64000 --epochs 1 --rounds 3 (automatic threads against one)
  reachdb sweep (2,187 items) --threads 1 and 0 (all cores), alone and
                                                  with a busy loop on a core
  reachdb sweep (the same items) --method network and --method generator,
                                                  1 and 2 threads: items/s as the sweep reports them

then prints the table. Each bench's own output goes to stderr. Figures:
docs/RESULTS.md ("Issue 15's ratios in one run").
"""
import os
import re
import subprocess
import sys
import tempfile
import time

NUMBER = r"([\d.]+)"


def run(build, bench, *args):
    cmd = [f"{build}/bench/{bench}", *args]
    print("$", " ".join(cmd), file=sys.stderr, flush=True)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    print(out, file=sys.stderr, flush=True)
    return out


def figure(out, pattern, group=1):
    """The number PATTERN captures in a bench's output (it must be there)."""
    m = re.search(pattern, out)
    if not m:
        sys.exit(f"bench/ratios.py: no line matching {pattern!r} in the output above")
    return float(m.group(group))


def native_flag(build):
    with open(f"{build}/CMakeCache.txt") as f:
        m = re.search(r"^REACHDB_NATIVE:BOOL=(\w+)", f.read(), re.M)
    return m.group(1) if m else "?"


# 9 heights x 3 speeds x 9 x 3 x 3 goals.
SWEEP = ["--heights", "1.5:1.9:0.05", "--velocities", "0.6:1.4:0.4", "--goal-x=-0.4:0.4:0.1",
         "--goal-y", "0.8:1.4:0.3", "--goal-z", "0.3:0.6:0.15", "--quiet"]


def sweep_seconds(build, model, threads, folder):
    """Wall seconds of one sweep into a new library."""
    path = os.path.join(folder, f"sweep-{threads}-{time.monotonic_ns()}.db")
    cmd = [f"{build}/cli/reachdb", "sweep", path, "--model", model, *SWEEP,
           "--threads", str(threads)]
    print("$", " ".join(cmd), file=sys.stderr, flush=True)
    start = time.perf_counter()
    subprocess.run(cmd, check=True)
    seconds = time.perf_counter() - start
    os.remove(path)
    return seconds


def sweep_items_per_s(build, model, method, threads):
    """Items per second of one sweep into a new library, as its summary line gives them
    (the sweep's own clock: no process start or model load)."""
    with tempfile.TemporaryDirectory() as folder:
        chain = ["--model", model] if method == "network" else []
        cmd = [f"{build}/cli/reachdb", "sweep", os.path.join(folder, "s.db"), *chain,
               "--method", method, *SWEEP, "--threads", str(threads)]
        print("$", " ".join(cmd), file=sys.stderr, flush=True)
        # Exit 2 when some items failed (the generator rejects some): the summary still counts.
        done = subprocess.run(cmd, capture_output=True, text=True)
        print(done.stderr, file=sys.stderr, flush=True)
        if done.returncode not in (0, 2):
            sys.exit(f"bench/ratios.py: the sweep exited {done.returncode}")
        return figure(done.stderr, r"in [\d.]+ s, " + NUMBER + " items/s")


def sweep_threads(build, model, busy_loop):
    """(one thread, automatic) sweep seconds, with a CPU-bound process beside or not."""
    busy = subprocess.Popen([sys.executable, "-c", "while True: pass"]) if busy_loop else None
    try:
        with tempfile.TemporaryDirectory() as folder:
            return sweep_seconds(build, model, 1, folder), sweep_seconds(build, model, 0, folder)
    finally:
        if busy:
            busy.kill()
            busy.wait()


def synth_figures(out):
    generator_ms = figure(out, r"ground-truth generator, same requests: " + NUMBER + " ms/motion")
    written_ik = figure(out, r"written to a library .*, with IK: " + NUMBER + " motions/s")
    return {
        "keyframes": figure(out, r"keyframes only \(chain, batch \d+\): " + NUMBER + " motions/s"),
        "one_no_ik_ms": figure(out, r"single motion, no IK: " + NUMBER + " ms"),
        "one_ik_ms": figure(out, r"single motion, with IK: " + NUMBER + " ms"),
        "written_ik": written_ik,
        "generator_ms": generator_ms,
        # motions/s written by the chain over the generator's motions/s
        "written_over_generator": written_ik * generator_ms / 1000,
    }


def main():
    args = sys.argv[1:]
    if len(args) != 3:
        sys.exit(__doc__)
    default, portable, model = args
    flags = native_flag(default), native_flag(portable)
    if flags != ("ON", "OFF"):
        sys.exit(f"bench/ratios.py: REACHDB_NATIVE is {flags[0]} in {default} and {flags[1]} in "
                 f"{portable}; want ON (scripts/build's default) and OFF")
    with open("/proc/loadavg") as f:
        load_start = f.read().split()[0]
    start = time.time()
    synth = ["--quick", "--model", model]
    d1 = synth_figures(run(default, "synth_bench", *synth, "--threads", "1"))
    p1 = synth_figures(run(portable, "synth_bench", *synth, "--threads", "1"))
    d2 = synth_figures(run(default, "synth_bench", *synth, "--threads", "2"))
    train_rate = r"training: " + NUMBER + " samples/s"
    nn_default = run(default, "reachdb_nn_bench")
    nn_portable = run(portable, "reachdb_nn_bench")
    torch = run(default, "nn_torch_bench", "--motions", "20000", "--epochs", "2")
    threads = run(default, "threads_bench", "--samples", "64000", "--epochs", "1",
                  "--rounds", "3")
    sweep_alone = sweep_threads(default, model, False)
    sweep_busy = sweep_threads(default, model, True)
    sweeps = {(method, threads): sweep_items_per_s(default, model, method, threads)
              for method in ("network", "generator") for threads in (1, 2)}
    with open("/proc/loadavg") as f:
        load_end = f.read().split()[0]

    best = r"samples/s \(best epoch\): reachdb " + NUMBER + ", pytorch " + NUMBER
    ours, theirs = figure(torch, best, 1), figure(torch, best, 2)
    paper_h = figure(nn_default, r"x \d+ epochs x \d+ networks = " + NUMBER + " h")
    train_default, train_portable = figure(nn_default, train_rate), figure(nn_portable, train_rate)
    busy = re.search(r"with a busy loop beside\s+" + r"\s+".join([NUMBER + " s/s"] * 3), threads)
    alone = re.search(r"alone \(as the machine is\)\s+" + r"\s+".join([NUMBER + " s/s"] * 3),
                      threads)
    if not busy or not alone:
        sys.exit("bench/ratios.py: threads_bench printed no table")
    rows = [
        # figure, value, ratio text, target, met
        ("default ÷ portable build: keyframes, batch 500, 1 thread",
         f"{d1['keyframes']:,.0f} / {p1['keyframes']:,.0f} motions/s",
         d1["keyframes"] / p1["keyframes"], "> 1", d1["keyframes"] > p1["keyframes"]),
        ("default ÷ portable build: one motion with IK (speed)",
         f"{d1['one_ik_ms']:.2f} / {p1['one_ik_ms']:.2f} ms",
         p1["one_ik_ms"] / d1["one_ik_ms"], "> 1", p1["one_ik_ms"] > d1["one_ik_ms"]),
        ("default ÷ portable build: training, 1 network (speed)",
         f"{train_default:,.0f} / {train_portable:,.0f} samples/s",
         train_default / train_portable, "> 1", train_default > train_portable),
        ("one motion without IK", f"{d1['one_no_ik_ms']:.2f} ms", 1 / d1["one_no_ik_ms"],
         "≤ 1 ms (ratio: 1 ms ÷ it)", d1["one_no_ik_ms"] <= 1),
        ("one motion with IK", f"{d1['one_ik_ms']:.2f} ms", 2 / d1["one_ik_ms"],
         "≤ 2 ms (ratio: 2 ms ÷ it)", d1["one_ik_ms"] <= 2),
        ("keyframes, batch 500, 2 threads", f"{d2['keyframes']:,.0f} motions/s",
         d2["keyframes"] / 15000, "≥ 15,000/s (ratio: ÷ 15,000)", d2["keyframes"] >= 15000),
        ("written with IK + metrics ÷ generator, 1 thread",
         f"{d1['written_ik']:,.0f}/s vs {1000 / d1['generator_ms']:,.0f}/s",
         d1["written_over_generator"], "≥ 10", d1["written_over_generator"] >= 10),
        ("written with IK + metrics ÷ generator, 2 threads",
         f"{d2['written_ik']:,.0f}/s vs {1000 / d2['generator_ms']:,.0f}/s",
         d2["written_over_generator"], "≥ 10", d2["written_over_generator"] >= 10),
        *[(f"sweep of 2,187 items written, network ÷ generator, {t} thread{'s' if t > 1 else ''}",
           f"{sweeps['network', t]:,.0f} / {sweeps['generator', t]:,.0f} items/s",
           sweeps["network", t] / sweeps["generator", t], "≥ 10",
           sweeps["network", t] / sweeps["generator", t] >= 10) for t in (1, 2)],
        ("reachdb ÷ PyTorch 1.13: training samples/s, 2 threads",
         f"{ours:,.0f} / {theirs:,.0f}", ours / theirs, "> 1", ours > theirs),
        ("automatic threads ÷ one thread, training, a busy loop beside",
         f"{float(busy.group(3)):,.0f} / {float(busy.group(1)):,.0f} samples/s",
         float(busy.group(3)) / float(busy.group(1)), "≥ 0.95 (never loses)",
         float(busy.group(3)) / float(busy.group(1)) >= 0.95),
        ("automatic threads ÷ one thread, training, alone",
         f"{float(alone.group(3)):,.0f} / {float(alone.group(1)):,.0f} samples/s",
         float(alone.group(3)) / float(alone.group(1)), "≥ 0.95",
         float(alone.group(3)) / float(alone.group(1)) >= 0.95),
        ("automatic threads ÷ one thread, sweep of 2,187 items, a busy loop beside",
         f"{sweep_busy[1]:.2f} / {sweep_busy[0]:.2f} s", sweep_busy[0] / sweep_busy[1],
         "≥ 0.95 (never loses)", sweep_busy[0] / sweep_busy[1] >= 0.95),
        ("automatic threads ÷ one thread, sweep of 2,187 items, alone",
         f"{sweep_alone[1]:.2f} / {sweep_alone[0]:.2f} s", sweep_alone[0] / sweep_alone[1],
         "≥ 0.95", sweep_alone[0] / sweep_alone[1] >= 0.95),
        ("paper scale projected (600k × 100 epochs × 10 networks)", f"{paper_h:.1f} h",
         3 / paper_h, "≤ 3 h (ratio: 3 h ÷ it)", paper_h <= 3),
    ]
    print(f"load average {load_start} at the start, {load_end} at the end; "
          f"{time.time() - start:.0f} s; REACHDB_NATIVE {flags[0]} / {flags[1]}")
    print(f"| {'figure':<72} | {'measured':<30} | {'ratio':>7} | {'target':<28} | met |")
    print(f"|{'-' * 74}|{'-' * 32}|{'-' * 9}|{'-' * 30}|-----|")
    for name, value, ratio, target, met in rows:
        verdict = "yes" if met else "NO"
        print(f"| {name:<72} | {value:<30} | {ratio:7.2f} | {target:<28} | {verdict:<3} |")


if __name__ == "__main__":
    main()
