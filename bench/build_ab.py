#!/usr/bin/python3
"""One bench in two builds, back to back, and each figure as a ratio.

    bench/build_ab.py BUILD_A BUILD_B BENCH [ARGS...]
    bench/build_ab.py build-portable build synth_bench --quick --model m.rdbn --threads 1

runs BUILD_A/bench/BENCH ARGS, then BUILD_B/bench/BENCH ARGS, and prints,
line by line of the bench's output, the first figure of each run and B / A
(so for the default build against a portable one, above 1 is faster where
the figure is a rate, slower where it is a time). Lines are paired by their
text before the first ': '; a line that only one run printed is skipped.
Figures: docs/RESULTS.md ("Build flags").
"""
import re
import subprocess
import sys

FIGURE = re.compile(r"[-+]?\d[\d,]*\.?\d*")


def run(build, bench, args):
    cmd = [f"{build}/bench/{bench}", *args]
    print("$", " ".join(cmd), flush=True)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    lines = {}
    for line in out.splitlines():
        label, _, rest = line.partition(": ")
        figures = FIGURE.findall(rest)
        if rest and figures and label not in lines:
            lines[label] = (float(figures[0].replace(",", "")), line)
    return lines


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    a_build, b_build, bench, args = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    with open("/proc/loadavg") as f:
        print("load average:", f.read().strip())
    a = run(a_build, bench, args)
    b = run(b_build, bench, args)
    print(f"{'figure':<70} {a_build:>14} {b_build:>14} {'B / A':>7}")
    for label, (a_value, _) in a.items():
        if label not in b:
            continue
        b_value = b[label][0]
        ratio = b_value / a_value if a_value else float("nan")
        print(f"{label[:70]:<70} {a_value:>14.3f} {b_value:>14.3f} {ratio:>7.2f}")


if __name__ == "__main__":
    main()
