#!/usr/bin/python3
"""One bench in two builds, back to back, and each figure as a ratio.

    bench/build_ab.py BUILD_A BUILD_B BENCH [ARGS...]
    bench/build_ab.py build-portable build synth_bench --quick --model m.rdbn --threads 1

runs BUILD_A/bench/BENCH ARGS, then BUILD_B/bench/BENCH ARGS, and prints,
line by line of the bench's output, the first figure of each run and B / A, and the same for the line's
CPU-time figure (per CPU-s or CPU-ms)
(so for the default build against a portable one, above 1 is faster where
the figure is a rate, slower where it is a time). Lines are paired by their
text before the first ': '; a line that only one run printed is skipped.
Figures: docs/RESULTS.md ("Build flags").
"""
import re
import subprocess
import sys

FIGURE = re.compile(r"[-+]?\d[\d,]*\.?\d*")
# The CPU-time figure of a line (per CPU-s or CPU-ms): what the code costs
# when other processes share the cores.
CPU_FIGURE = re.compile(r"([\d.]+) (?:per CPU-s|CPU-ms)")


def run(build, bench, args):
    cmd = [f"{build}/bench/{bench}", *args]
    print("$", " ".join(cmd), flush=True)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    print(out, flush=True)
    lines = {}
    for line in out.splitlines():
        label, _, rest = line.partition(": ")
        figures = FIGURE.findall(rest)
        if rest and figures and label not in lines:
            cpu = CPU_FIGURE.search(rest)
            lines[label] = (float(figures[0].replace(",", "")), float(cpu.group(1)) if cpu else None)
    return lines


def ratio(a, b):
    return f"{b / a:7.2f}" if a and b is not None else "       "


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    a_build, b_build, bench, args = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    with open("/proc/loadavg") as f:
        print("load average:", f.read().strip())
    a = run(a_build, bench, args)
    b = run(b_build, bench, args)
    print(f"{'figure':<58} {'A':>10} {'B':>10} {'B / A':>7} {'A CPU':>9} {'B CPU':>9} {'B / A':>7}")
    for label, (a_value, a_cpu) in a.items():
        if label not in b:
            continue
        b_value, b_cpu = b[label]
        cpu = f"{a_cpu:>9.2f} {b_cpu:>9.2f} {ratio(a_cpu, b_cpu)}" if a_cpu and b_cpu else ""
        print(f"{label[:58]:<58} {a_value:>10.2f} {b_value:>10.2f} {ratio(a_value, b_value)} {cpu}")

if __name__ == "__main__":
    main()
