"""bench/cmcf_bench_scipy.py: the reference's per-step solve (scipy.sparse.linalg.spsolve on
A = M - delta L with three right-hand sides, a fresh factorisation every call, as
u-Unwrap3D's solver='scipy') on the system cmcf_bench --dump DIR wrote.
Run with /usr/bin/python3 (numpy + scipy):  /usr/bin/python3 bench/cmcf_bench_scipy.py DIR"""
import sys
import time

import scipy.io
import scipy.sparse.linalg as sla

d = sys.argv[1]
A = scipy.io.mmread(d + "/A.mtx").tocsc()
B = scipy.io.mmread(d + "/B.mtx")
t, c = [], []
for _ in range(3):
    t0, c0 = time.perf_counter(), time.process_time()
    X = sla.spsolve(A, B)
    t.append(time.perf_counter() - t0)
    c.append(time.process_time() - c0)
print("scipy spsolve n=%d: %.3f s wall, %.3f s CPU per step (min of 3; the reference's solve alone)"
      % (A.shape[0], min(t), min(c)))
