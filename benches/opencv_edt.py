"""Times OpenCV's exact EDT (cv2.distanceTransform, DIST_L2, DIST_MASK_PRECISE) on the
benchmark's vase profiles, thresholded by the contract's rule (coverage >= 0.5 is solid).

Usage: python opencv_edt.py DIR [SIZE ...] -> prints "size median_ms" lines (distance to the
solid for every empty pixel, the same question the bake answers outside the shape); all four
sizes unless some are named.
"""
import sys
import time

import cv2
import numpy as np

def main(folder, sizes):
    print(f"# OpenCV {cv2.__version__}, threads {cv2.getNumThreads()}")
    for size in sizes:
        grey = cv2.imread(f"{folder}/vase_{size}.png", cv2.IMREAD_UNCHANGED)
        coverage = 1.0 - grey.astype(np.float64) / 65535.0
        # Non-zero pixels get their distance to the nearest zero pixel: zero = solid.
        empty = np.where(coverage >= 0.5, 0, 255).astype(np.uint8)
        runs = []
        for _ in range(max(5, 40 * 512 * 512 // (size * size))):
            start = time.perf_counter()
            cv2.distanceTransform(empty, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
            runs.append((time.perf_counter() - start) * 1000.0)
        print(f"{size} {np.median(runs):.3f}")

if __name__ == "__main__":
    main(sys.argv[1], [int(size) for size in sys.argv[2:]] or [512, 1024, 2048, 4096])
