#!/usr/bin/python3
"""precision = mixed against double: T_H, T_V and kappa at several Gamma, over several seeds.

Each seed is one pair of whole runs (`shaker run default --set seed=S`, 100 equilibrated and 100 averaged
cycles, the scene's defaults otherwise) in double and in mixed storage. Per seed the two runs start from the
same layer and part ways within cycles (the dynamics is chaotic), so the difference is a statistical one;
its mean over seeds, with the standard error of that mean, is the storage's systematic error. Compared
with the statistical error of one 100-cycle average (the runs' own error bars). A seed that a watchdog stops
(exit status 3) in either precision is left out of both, and listed.

    bench/precision_error.py [--shaker build/release/shaker] [--gammas 6,2,1,0.8] [--seeds 1,2,3,4]
"""
import argparse
import json
import math
import statistics
import subprocess


def run(shaker, gamma, seed, precision):
    """The run's summary, or None when a watchdog stopped it (exit status 3)."""
    done = subprocess.run(
        [shaker, "run", "default", "--set", f"Gamma={gamma}", "--set", f"seed={seed}", "--set",
         f"precision={precision}", "--json", "--quiet"], capture_output=True, text=True)
    if done.returncode == 3:
        return None
    done.check_returncode()
    return json.loads(done.stdout)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--shaker", default="build/release/shaker")
    p.add_argument("--gammas", default="6,2,1,0.8")
    p.add_argument("--seeds", default="1,2,3,4")
    a = p.parse_args()
    seeds = [int(s) for s in a.seeds.split(",")]
    print("| Γ | observable | double (mean over seeds) | mixed − double, mean ± s.e. | in units of one run's error |"
          " one run's error |")
    print("| --- | --- | --- | --- | --- | --- |")
    for gamma in [float(g) for g in a.gammas.split(",")]:
        pairs = [(run(a.shaker, gamma, s, "double"), run(a.shaker, gamma, s, "mixed")) for s in seeds]
        stopped = [s for s, (d, m) in zip(seeds, pairs) if d is None or m is None]
        pairs = [(d, m) for d, m in pairs if d is not None and m is not None]
        if stopped:  # a seed a watchdog stopped in either precision is left out of both
            print(f"| {gamma:g} | seeds stopped by a watchdog, left out | {stopped} | | | |", flush=True)
        for key, name in (("T_H", "T_H"), ("T_V", "T_V"), ("kurtosis", "κ")):
            diffs = [m[key] - d[key] for d, m in pairs]
            mean = statistics.mean(diffs)
            se = statistics.stdev(diffs) / math.sqrt(len(diffs)) if len(diffs) > 1 else float("nan")
            one_run = statistics.mean(d[key + "_err"] for d, _ in pairs)
            ref = statistics.mean(d[key] for d, _ in pairs)
            print(f"| {gamma:g} | {name} | {ref:.4g} | {mean:+.3g} ± {se:.2g} | {mean / one_run:+.2f} |"
                  f" {one_run:.2g} |", flush=True)
        speed = [m["speed"]["particle_steps_per_second"] / d["speed"]["particle_steps_per_second"]
                 for d, m in pairs]
        print(f"| {gamma:g} | speed, mixed / double | | median {statistics.median(speed):.2f} | | |", flush=True)


if __name__ == "__main__":
    main()
