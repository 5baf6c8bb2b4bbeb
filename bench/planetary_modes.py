#!/usr/bin/env python3
"""Wall-clock of `rotordrive modes --method fem` on the shipped compound-split
model, beside the same command on the tree model it was derived from
(further model files may follow N on the command line: they replace the
default pair).
Whole process (file reading and JSON writing included); run from the
package root after `cargo build --release`. Prints median and minimum of N runs."""
import statistics
import subprocess
import sys
import time

N = int(sys.argv[1]) if len(sys.argv) > 1 else 40
EXE = "./target/release/rotordrive"


def timed(model):
    cmd = [EXE, "modes", model, "--method", "fem", "--count", "7",
           "--format", "json", "-o", "/tmp/planetary_bench.json"]
    runs = []
    for _ in range(N):
        t = time.perf_counter()
        subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL)
        runs.append(time.perf_counter() - t)
    return statistics.median(runs) * 1e3, min(runs) * 1e3


with open("/proc/loadavg") as f:
    print("load average:", f.read().split()[:3])
MODELS = sys.argv[2:] or ["models/uh60a_compound_split.toml", "models/uh60a.toml"]
for model in MODELS:
    med, low = timed(model)
    print(f"{model}: median {med:.2f} ms, min {low:.2f} ms over {N} runs")
