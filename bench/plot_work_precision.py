#!/usr/bin/env python3
# The work-precision figure of docs/performance.md from the JSON output of bench_mujoco:
#   build/bench/bench_mujoco --benchmark_out=mj.json --benchmark_out_format=json
#   python3 bench/plot_work_precision.py mj.json docs/img/work_precision_chain.svg
# (gnuplot; prints the points as text too). With repetitions, each point is the median.
import collections, json, os, subprocess, sys, tempfile
j = json.load(open(sys.argv[1]))
series = collections.defaultdict(list)
medians = any(b.get("aggregate_name") == "median" for b in j["benchmarks"])
for b in j["benchmarks"]:
    name = b.get("run_name", b["name"])
    if medians != (b.get("aggregate_name") == "median"): continue
    cpu = b["cpu_time"] / 1000.0 if b["time_unit"] == "ms" else b["cpu_time"]  # s
    if name.startswith("BM_MujocoRk4_10s/"):
        n, k = name.split("/")[1:3]
        series[("MuJoCo RK4", n)].append((cpu, b["error"], "h=1e-%g" % (int(k) / 2)))
    elif name.startswith("BM_KanedynSimulate10s/"):
        n, k, m = name.split("/")[1:4]
        series[("kanedyn " + ["bdf", "adams", "erk"][int(m)], n)].append((cpu, b["error"], "rtol 1e-" + k))
out = sys.argv[2]
plots = []
styles = {"MuJoCo RK4": 7, "kanedyn bdf": 5, "kanedyn adams": 9, "kanedyn erk": 13}
colors = {"8": "#1f77b4", "16": "#d62728"}
for (label, n), pts in sorted(series.items()):
    fn = os.path.join(tempfile.gettempdir(), "wp_%s_%s.dat" % (label.replace(" ", "_"), n))
    with open(fn, "w") as f:
        for c, e, tag in sorted(pts):
            f.write("%g %g %s\n" % (c, max(e, 1e-16), tag))
    plots.append("'%s' using 1:2 with linespoints pt %d lc rgb '%s' title '%s, N = %s'" % (fn, styles[label], colors[n], label, n))
script = """set terminal svg size 640,420 font 'sans,11'
set output '%s'
set logscale xy
set format x '10^{%%L}'
set format y '10^{%%L}'
set xlabel 'CPU time of the 10 s run (s)'
set ylabel 'max |q_i(10) - q_i^{ref}(10)| (rad)'
set key outside right top
set grid
plot %s
""" % (out, ", ".join(plots))
subprocess.run(["gnuplot"], input=script.encode(), check=True)
for (label, n), pts in sorted(series.items()):
    print(label, n, " ".join("%s: %.3g s, %.2g" % (t, c, e) for c, e, t in sorted(pts, key=lambda p: p[2])))
