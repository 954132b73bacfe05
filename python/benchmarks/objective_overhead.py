"""The cost of a Python objective against the same objective in C++: EGO on the first NMPC step
of the paper's UAV problem (eq. 16, d = h = 7), the problem `egompc bench ego --problems uav7`
solves, timed per solve over several seeds, both modes, interleaved with the C++ benchmark.
Usage: python3 objective_overhead.py EGOMPC_BINARY [--seeds 20] [--rounds 3]"""
import argparse
import json
import math
import statistics
import subprocess
import time

import egompc


def uav_cost(u, h=7, delta=0.5, v0=2.5, goal=(15.0, 25.0)):
    # The unicycle of eq. 15 by one RK4 step per control step, from [2, 3] heading 1 rad.
    x, y, th = 2.0, 3.0, 1.0
    total = 0.0
    for k in range(h):
        w = float(u[k])
        k1 = (v0 * math.cos(th), v0 * math.sin(th))
        t2 = th + 0.5 * delta * w
        k2 = (v0 * math.cos(t2), v0 * math.sin(t2))
        k4t = th + delta * w
        k4 = (v0 * math.cos(k4t), v0 * math.sin(k4t))
        x += delta / 6.0 * (k1[0] + 4.0 * k2[0] + k4[0])
        y += delta / 6.0 * (k1[1] + 4.0 * k2[1] + k4[1])
        th = k4t
        total += (x - goal[0]) ** 2 + (y - goal[1]) ** 2 + w * w
    return total


def python_round(mode, seeds):
    ms, gaps = [], []
    for s in range(1, seeds + 1):
        t0 = time.perf_counter()
        r = egompc.ego_minimize(uav_cost, [-1] * 7, [1] * 7, mode=mode, seed=s)
        ms.append(1000 * (time.perf_counter() - t0))
        gaps.append(r.y_best - 3001.060519)
    return statistics.median(ms), statistics.median(gaps)


def cpp_round(binary, mode, seeds):
    out = subprocess.run([binary, "bench", "ego", "--problems", "uav7", "--modes", mode, "--seeds", str(seeds), "--json"],
                         capture_output=True, text=True, check=True).stdout
    row = json.loads(out)[0]
    return row["median_ms"], row["median_gap"]


def main():
    a = argparse.ArgumentParser()
    a.add_argument("binary")
    a.add_argument("--seeds", type=int, default=20)
    a.add_argument("--rounds", type=int, default=3)
    o = a.parse_args()
    # The Python cost is the C++ one: the same value at a point.
    print(f"python cost at u = 0: {uav_cost([0] * 7):.6f}")
    for mode in ("paper", "ml"):
        ratios = []
        for _ in range(o.rounds):
            c_ms, c_gap = cpp_round(o.binary, mode, o.seeds)
            p_ms, p_gap = python_round(mode, o.seeds)
            ratios.append(p_ms / c_ms)
            print(f"{mode:5s}  C++ {c_ms:8.2f} ms (gap {c_gap:.3f})   Python {p_ms:8.2f} ms (gap {p_gap:.3f})"
                  f"   ratio {p_ms / c_ms:.2f}")
        print(f"{mode:5s}  median ratio Python / C++ over {o.rounds} interleaved rounds: {statistics.median(ratios):.2f}")


if __name__ == "__main__":
    main()
