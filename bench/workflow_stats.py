#!/usr/bin/env python3
"""bench/workflow_stats.py PROVENANCE.json [--wall S]: the per-stage figures of one run.

Prints every stage that ran (or was a hit) sorted by wall time: wall, CPU, peak memory
(the child's ru_maxrss, MB), then the critical path — the longest chain of stages through
the workflow's graph, weighted by the stages' wall times, the least wall time any scheduler
could reach with unlimited cores — and how the run's wall time compares with it.  The
engine's own time is the part of the run's wall time during which no stage was running
(planning, hashing outputs into the store, publishing, provenance, the RO-Crate); --wall is
the run's wall time as measured outside (else provenance's started..finished).
"""
import argparse
import datetime
import json
import sys


def iso(t):
    return datetime.datetime.strptime(t.replace("Z", "+0000"), "%Y-%m-%dT%H:%M:%S.%f%z").timestamp()


def critical_path(stages, field="wall_s"):
    """Longest path (sum of `field`) over the edges input.from -> stage; returns (seconds, ids)."""
    by_id = {s["id"]: s for s in stages}
    best = {}

    def finish(sid, seen=()):
        if sid in best:
            return best[sid]
        s = by_id[sid]
        prev = (0.0, [])
        for inp in (s.get("inputs") or {}).values():
            src = inp.get("from", "").split(".")[0] if isinstance(inp, dict) else ""
            if src in by_id and src not in seen:
                cand = finish(src, seen + (sid,))
                if cand[0] > prev[0]:
                    prev = cand
        best[sid] = (prev[0] + float(s.get(field) or 0), prev[1] + [sid])
        return best[sid]

    return max((finish(s["id"]) for s in stages), key=lambda x: x[0], default=(0.0, []))


def busy_union(stages):
    """Seconds during which at least one stage ran (the union of [start, start + wall])."""
    iv = sorted((iso(s["start"]), iso(s["start"]) + float(s["wall_s"])) for s in stages if s.get("start"))
    total, end = 0.0, None
    lo = None
    for a, b in iv:
        if end is None or a > end:
            if end is not None:
                total += end - lo
            lo, end = a, b
        else:
            end = max(end, b)
    if end is not None:
        total += end - lo
    return total


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("provenance")
    ap.add_argument("--wall", type=float, help="the run's wall time measured outside (s)")
    a = ap.parse_args()
    p = json.load(open(a.provenance))
    ran = [s for s in p["stages"] if s.get("cache") == "miss"]
    if not ran:
        print("workflow_stats: no stage ran in this run (all cache hits)", file=sys.stderr)
        return 1
    print("%-22s %-40s %9s %9s %9s" % ("stage", "function", "wall_s", "cpu_s", "peak_MB"))
    for s in sorted(ran, key=lambda s: -float(s["wall_s"])):
        print("%-22s %-40s %9.3f %9.3f %9.1f" % (s["id"], s["stage"], s["wall_s"], s["cpu_s"],
                                                 s["peak_rss_kb"] / 1024.0))
    peak = max(ran, key=lambda s: s["peak_rss_kb"])
    total_wall = sum(float(s["wall_s"]) for s in ran)
    total_cpu = sum(float(s["cpu_s"]) for s in ran)
    wall = a.wall if a.wall else iso(p["finished"]) - iso(p["started"])
    cp_s, cp = critical_path(ran)
    busy = busy_union(ran)
    print("stages run: %d; sum of stage wall %.2f s, of stage CPU %.2f s; largest peak %.1f MB (%s)"
          % (len(ran), total_wall, total_cpu, peak["peak_rss_kb"] / 1024.0, peak["id"]))
    print("critical path: %.2f s over %d stages: %s" % (cp_s, len(cp), " > ".join(cp)))
    cpu_cp_s, cpu_cp = critical_path(ran, "cpu_s")
    print("critical path by CPU time: %.2f s of the %.2f s of stage CPU (%s); the rest can overlap it"
          % (cpu_cp_s, total_cpu, "the same stages" if cpu_cp == cp else " > ".join(cpu_cp)))
    print("run wall %.2f s = %.2f x the critical path; stages running %.2f s, engine alone %.2f s"
          % (wall, wall / cp_s if cp_s > 0 else 0, busy, max(0.0, wall - busy)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
