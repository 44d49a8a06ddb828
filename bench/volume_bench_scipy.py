# bench/volume_bench_scipy.py: scipy/skimage timings for bench/volume_bench.c, same volume.
#
#     /usr/bin/python3 bench/volume_bench_scipy.py volume.u8 n repeat
#
# Reads the n³ uint8 binary volume_bench wrote and times, best of `repeat`, the calls the
# reference's curvature chain makes for each kernel; prints "name seconds" lines.
import sys
import time

import numpy as np
import scipy.ndimage as ndi
import scipy.interpolate as interp
import skimage.morphology as morph


def best(f, repeat):
    t = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        t = min(t, time.perf_counter() - t0)
    return t


def main():
    path, n, repeat = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    pos = np.fromfile(path, np.uint8).reshape(n, n, n) > 0
    neg = np.logical_not(pos)

    def sdf():
        return -(ndi.distance_transform_edt(neg) * neg - (ndi.distance_transform_edt(pos) - 1) * pos)

    phi = sdf()
    rng = np.random.default_rng(0)
    pts = rng.random((1000000, 3)) * (n - 1)
    grid = tuple(np.arange(n) for _ in range(3))
    timings = {
        "edt": lambda: ndi.distance_transform_edt(pos),
        "signed_distance": sdf,
        "gaussian_s3": lambda: ndi.gaussian_filter(phi, 3),
        "gradient": lambda: np.gradient(phi, axis=0),
        "dilate_ball2": lambda: morph.binary_dilation(pos, morph.ball(2)),
        "fill_holes": lambda: ndi.binary_fill_holes(pos),
        "interp3_1M": lambda: interp.RegularGridInterpolator(grid, phi, method="linear", bounds_error=False,
                                                             fill_value=0)(pts),
    }
    for name, f in timings.items():
        print(name, best(f, repeat), flush=True)


if __name__ == "__main__":
    main()
