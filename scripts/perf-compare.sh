#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Side-by-side CPU-time comparison of two cmglab builds for issue 17 (docs/PERFORMANCE.md,
# "Round two"): each case runs alternately in BEFORE and AFTER, N times, and the best (lowest)
# CPU time of each is kept — the machine is shared, so CPU time of the process (user + system,
# getrusage of the child), not wall time; instruction counts with --callgrind.
#
#   scripts/perf-compare.sh BEFORE_BUILD AFTER_BUILD [N=5] [--callgrind]
#
# Prints a Markdown table and the machine, date and load average. Cases:
#   picosat three-axis slew (loop µs/tick from the summary's compute mean; whole process ×RT),
#   start-up (`--version`, a zero-length ECP run: CPU ms, peak RSS), the ECP multi-loop and
#   gyrobike recovery presets (whole-process real-time factor per CPU second), `ident --step`
#   and `ident --integrating` on a 1e6-row file, `ident --step` on the same rows without a step
#   (the CSV reader alone: read, then refused), and picosat_bench's three-axis slew.
set -euo pipefail
before="${1:?usage: perf-compare.sh BEFORE_BUILD AFTER_BUILD [N] [--callgrind]}"
after="${2:?usage: perf-compare.sh BEFORE_BUILD AFTER_BUILD [N] [--callgrind]}"
n="${3:-5}"
callgrind=0
for a in "$@"; do [ "$a" = "--callgrind" ] && callgrind=1; done
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
for b in "$before" "$after"; do
  [ -x "$b/cmglab" ] || { echo "perf-compare.sh: no $b/cmglab" >&2; exit 2; }
done
exec python3 - "$before" "$after" "$n" "$callgrind" "$here" <<'PY'
import json, os, platform, resource, subprocess, sys, tempfile, time, math, re

before, after, n, callgrind, here = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4] == "1", sys.argv[5]
res = os.path.join(here, "resources")
tmp = tempfile.mkdtemp(prefix="cmglab-perf-compare-")
env = dict(os.environ)
for k in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"):
    env.pop(k, None)
env["XDG_DATA_HOME"] = tmp  # runs written by a case stay in the scratch directory

def run(argv, stdout=subprocess.DEVNULL, limit=None):
    """CPU seconds (user + sys), peak RSS KiB and stdout of one child process."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.Popen(argv, stdout=subprocess.PIPE if stdout is None else stdout,
                         stderr=subprocess.DEVNULL, env=env)
    try:
        out, _ = p.communicate(timeout=limit)
    except subprocess.TimeoutExpired:  # a case that runs away (the former --integrating fit)
        p.kill()
        out, _ = p.communicate()
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return cpu, r1.ru_maxrss, out, p.returncode

def instructions(argv):
    out = os.path.join(tmp, "cg.out")
    r = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out] + argv,
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, text=True)
    m = re.search(r"Collected\s*:\s*(\d+)", r.stderr)
    return int(m.group(1)) if m else float("nan")

# A 1e6-row step test (first-order, settles): `ident --step` parses it; `--integrating` must
# refuse it.
csv = os.path.join(tmp, "step-1e6.csv")
with open(csv, "w") as f:
    f.write("t,u,y\n")
    for k in range(1000000):
        t = k * 1e-5
        u = 1.0 if t >= 1.0 else 0.0
        y = 2.0 * (1.0 - math.exp(-(t - 1.0) / 0.5)) if t >= 1.0 else 0.0
        f.write("%.5f,%g,%.9g\n" % (t, u, y + 1e-4 * math.sin(1e3 * t)))

# The same rows with the input held (no step): `ident --step` reads the file, then refuses it —
# the CSV reader alone.
flat = os.path.join(tmp, "flat-1e6.csv")
with open(csv) as src, open(flat, "w") as f:
    f.write(src.readline())
    for line in src:
        t, u, y = line.rstrip("\n").split(",")
        f.write("%s,0,%s\n" % (t, y))

seq = lambda rig, name: os.path.join(res, "sequences", rig, name + ".json")
cases = [
    ("picosat three-axis slew", ["run", "--rig", "picosat", "--sequence", seq("picosat", "three-axis-slew"), "--summary", "-"], "run"),
    ("cmglab --version", ["--version"], "cpu"),
    ("cmglab run --rig ecp750 --duration 0", ["run", "--rig", "ecp750", "--duration", "0"], "cpu"),
    ("ECP 750 multi-loop", ["run", "--rig", "ecp750", "--sequence", seq("ecp750", "multi-loop"), "--summary", "-"], "run"),
    ("gyrobike recovery", ["run", "--rig", "gyrobike", "--sequence", seq("gyrobike", "recovery"), "--summary", "-"], "run"),
    ("ident --step, 1e6 rows", ["ident", "--step", csv], "cpu"),
    ("ident --integrating, 1e6-row settling response", ["ident", "--step", csv, "--integrating"], "once"),
    ("CSV reader alone: ident --step, 1e6 rows without a step", ["ident", "--step", flat], "cpu"),
]

load0 = " ".join(open("/proc/loadavg").read().split()[0:3])
best = {}
for rep in range(n):
    for label, args, kind in cases:
        if kind == "once" and rep > 0:
            continue  # tens of CPU seconds before the change: measured once, capped at 120 s
        for side, build in (("before", before), ("after", after)) if rep % 2 == 0 else (("after", after), ("before", before)):
            cpu, rss, out, rc = run([os.path.join(build, "cmglab")] + args,
                                    stdout=None if kind == "run" else subprocess.DEVNULL,
                                    limit=120 if kind == "once" else None)
            rec = {"cpu": cpu, "rc": rc}
            if kind == "run" and out:
                s = json.loads(out)
                rec["sim"] = s["sim_time_s"]
                rec["loop_us"] = s["timing"]["compute_s"]["mean"] * 1e6
            key = (label, side)
            if key not in best or cpu < best[key]["cpu"]:
                best[key] = rec

def peak_rss(build, args):
    rss = []
    for _ in range(3):
        p = subprocess.Popen([os.path.join(build, "cmglab")] + args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        _, _, ru = os.wait4(p.pid, 0)
        rss.append(ru.ru_maxrss)
    return min(rss)

def bench(build):
    exe = os.path.join(build, "tests", "bench", "picosat", "picosat_bench")
    if not os.path.exists(exe):
        return "not built"
    r = subprocess.run([exe, "--benchmark_filter=ThreeAxis", "--benchmark_format=json"], capture_output=True, text=True)
    if r.returncode != 0:
        return "aborts (exit %d)" % r.returncode
    j = json.loads(r.stdout)
    return "runs, %.0f× real time per CPU s" % j["benchmarks"][0]["realtime_factor"]

rows = []
def fmt_run(rec):
    return "loop %.2f µs/tick; whole process %.0f× real time (%.0f ms CPU)" % (rec["loop_us"], rec["sim"] / rec["cpu"], rec["cpu"] * 1e3)
for label, args, kind in cases:
    b, a = best[(label, "before")], best[(label, "after")]
    if kind == "run":
        rows.append((label, fmt_run(b), fmt_run(a), "%.2f× (loop), %.2f× (process)" % (b["loop_us"] / a["loop_us"], b["cpu"] / a["cpu"])))
    else:
        rows.append((label, "%.1f ms CPU (exit %d)" % (b["cpu"] * 1e3, b["rc"]), "%.1f ms CPU (exit %d)" % (a["cpu"] * 1e3, a["rc"]), "%.2f×" % (b["cpu"] / a["cpu"])))
zero = ["run", "--rig", "ecp750", "--duration", "0"]
rb, ra = peak_rss(before, zero), peak_rss(after, zero)
vb, va = peak_rss(before, ["--version"]), peak_rss(after, ["--version"])
rows.append(("peak RSS: --version / zero-length run", "%d / %d KiB" % (vb, rb), "%d / %d KiB" % (va, ra), "run set-up %+d KiB" % ((ra - va) - (rb - vb))))
def libs(build):
    out = subprocess.run(["ldd", os.path.join(build, "cmglab")], capture_output=True, text=True).stdout
    return "%d shared libraries, Qt %s, HDF5 %s" % (len(out.strip().splitlines()), "yes" if "libQt5" in out else "no", "yes" if "libhdf5" in out else "no")
rows.append(("cmglab links", libs(before), libs(after), ""))
rows.append(("picosat_bench BM_ThreeAxisSlewHeadless", bench(before), bench(after), ""))
if callgrind:
    for label, args in (("instructions: picosat three-axis slew", cases[0][1]),
                        ("instructions: picosat zero-length run", ["run", "--rig", "picosat", "--duration", "0"]),
                        ("instructions: gyrobike recovery", cases[4][1]),
                        ("instructions: cmglab --version", ["--version"])):
        ib, ia = instructions([os.path.join(before, "cmglab")] + args), instructions([os.path.join(after, "cmglab")] + args)
        rows.append((label, "%.3g" % ib, "%.3g" % ia, "%.2f×" % (ib / ia)))

cpu = "unknown"
for line in open("/proc/cpuinfo"):
    if line.startswith("model name"):
        cpu = line.split(":", 1)[1].strip()
        break
load1 = " ".join(open("/proc/loadavg").read().split()[0:3])
print("Machine: %s, %d vCPU, %s; %s UTC; load average at start / end: %s / %s; best of %d "
      "interleaved runs, CPU time (user + system) of the process." % (
          cpu, os.cpu_count(), platform.platform(), time.strftime("%Y-%m-%d %H:%M", time.gmtime()),
          load0, load1, n))
print()
print("| case | before (%s) | after (%s) | speed-up |" % (before, after))
print("|---|---|---|---|")
for r in rows:
    print("| %s | %s | %s | %s |" % r)
subprocess.run(["rm", "-rf", tmp])
PY
