# bench/marching_cubes_bench_skimage.py: skimage timings for bench/marching_cubes_bench.c.
#
#     /usr/bin/python3 bench/marching_cubes_bench_skimage.py binary.u8 smooth.f32 n repeat
#
# Times skimage.measure.marching_cubes(method='lewiner'), best of `repeat`, on the n³ uint8
# 0/1 volume at level 0.5 and on the float32 field at level 0 that the C benchmark wrote;
# prints "binary seconds" and "smooth seconds".
import sys
import time

import numpy as np
from skimage.measure import marching_cubes


def best(f, repeat):
    t = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        t = min(t, time.perf_counter() - t0)
    return t


def main():
    pb, pf, n, repeat = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    b = np.fromfile(pb, np.uint8).reshape(n, n, n)
    f = np.fromfile(pf, np.float32).reshape(n, n, n)
    # skimage converts to float32 itself; that conversion is part of its call
    print("binary", best(lambda: marching_cubes(b, 0.5, method="lewiner"), repeat))
    print("smooth", best(lambda: marching_cubes(f, 0.0, method="lewiner"), repeat))


if __name__ == "__main__":
    main()
