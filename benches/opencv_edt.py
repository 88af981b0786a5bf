"""Times OpenCV's exact EDT (cv2.distanceTransform, DIST_L2, DIST_MASK_PRECISE) on the
benchmark's stress profiles (`cargo run --release -p profile_painter --example bench_profiles
DIR` writes them), thresholded by the contract's rule (coverage >= 0.5 is solid).

Usage: python opencv_edt.py DIR [--kind KIND] [--signed] [SIZE ...] -> prints "size median_ms"
lines; all four sizes unless some are named. KIND is vase (the default), noise, blocks, text or
photo. One EDT gives every empty pixel its distance to the solid; --signed times the signed
distance a shape map needs: that EDT and the one of the inverse mask.
"""
import sys
import time

import cv2
import numpy as np


def main(folder, kind, signed, sizes):
    print(f"# OpenCV {cv2.__version__}, threads {cv2.getNumThreads()}, {kind}, {'signed (two EDTs)' if signed else 'one EDT'}")
    for size in sizes:
        grey = cv2.imread(f"{folder}/{kind}_{size}.png", cv2.IMREAD_UNCHANGED)
        coverage = 1.0 - grey.astype(np.float64) / 65535.0
        # Non-zero pixels get their distance to the nearest zero pixel: zero = solid.
        empty = np.where(coverage >= 0.5, 0, 255).astype(np.uint8)
        solid = 255 - empty
        runs = []
        for _ in range(max(5, 40 * 512 * 512 // (size * size))):
            start = time.perf_counter()
            cv2.distanceTransform(empty, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
            if signed:
                cv2.distanceTransform(solid, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
            runs.append((time.perf_counter() - start) * 1000.0)
        print(f"{size} {np.median(runs):.3f}")


if __name__ == "__main__":
    args = sys.argv[2:]
    kind, signed = "vase", False
    if "--signed" in args:
        args.remove("--signed")
        signed = True
    if "--kind" in args:
        at = args.index("--kind")
        kind = args[at + 1]
        del args[at : at + 2]
    main(sys.argv[1], kind, signed, [int(size) for size in args] or [512, 1024, 2048, 4096])
