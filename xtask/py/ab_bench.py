#!/usr/bin/env python3
"""A/B of our side of the benchmark cases between two builds (no peers, no Python packages):

    python3 xtask/py/ab_bench.py OLD_XTASK NEW_XTASK ROUNDS RUNS [CASE,CASE...]

OLD_XTASK and NEW_XTASK are `target/release/xtask` of two checkouts (their `xtask/src/bench/
cases.rs` give each side's cases; only cases both have are run). Each round runs
`xtask bench-case NAME INPUT RUNS` once per build, alternating which goes first, so that a
noisy, shared machine loads both alike; a case's time is the median over rounds of each
process's median. The 1M-face inputs are those `cargo xtask bench` generates under
`target/bench-data/` of the new checkout, the dev meshes come from `MERIDIAN_DATA` (default
`../shared/meshes`). Prints one line per case and writes `target/ab-bench.json`.
"""
import json, re, subprocess, sys, statistics, os
old, new, rounds, runs = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
only = sys.argv[5].split(",") if len(sys.argv) > 5 else None
def cases(tree):
    s = open(os.path.join(tree, "xtask/src/bench/cases.rs")).read()
    out = {}
    for m in re.finditer(r'name: "([^"]+)",\s*what:.*?input: Input::(\w+)(?:\("([^"]*)"\))?,\s*ours: (Some|None)', s, re.S):
        out[m.group(1)] = (m.group(2), m.group(3), m.group(4) == "Some")
    return out
told = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(old))))
tnew = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(new))))
co, cn = cases(told), cases(tnew)
names = [n for n in cn if n in co and cn[n][2] and co[n][2] and (only is None or any(o in n for o in only))]
data = os.environ.get("MERIDIAN_DATA", os.path.join(tnew, "..", "shared", "meshes"))
def inp(kind, arg):
    if kind == "Obj1M": return os.path.join(tnew, "target", "bench-data", "igea_sub1.obj")
    if kind == "Ply1M": return os.path.join(tnew, "target", "bench-data", "igea_sub1.ply")
    if kind == "Dev": return os.path.join(data, arg)
    return arg
res = {}
for n in names:
    kind, arg, _ = cn[n]
    meds = {"old": [], "new": []}; rss = {"old": [], "new": []}
    for r in range(rounds):
        order = [("old", old), ("new", new)] if r % 2 == 0 else [("new", new), ("old", old)]
        for side, exe in order:
            p = subprocess.run([exe, "bench-case", n, inp(kind, arg), str(runs)], capture_output=True, text=True)
            if p.returncode != 0:
                print(n, side, "FAILED", p.stderr[-400:], file=sys.stderr); continue
            j = json.loads(p.stdout.strip().splitlines()[-1])
            meds[side].append(statistics.median(j["times"])); rss[side].append(j.get("peak_rss_kib") or 0)
    if meds["old"] and meds["new"]:
        o, w = statistics.median(meds["old"]), statistics.median(meds["new"])
        res[n] = {"old": o, "new": w, "ratio": w / o, "rss_old": max(rss["old"]), "rss_new": max(rss["new"])}
        print(f"{n:32s} old {o*1e3:10.2f} ms  new {w*1e3:10.2f} ms  new/old {w/o:6.3f}", flush=True)
json.dump(res, open(os.path.join(tnew, "target", "ab-bench.json"), "w"), indent=1)
