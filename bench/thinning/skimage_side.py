#!/usr/bin/env python3
"""The scikit-image side of compare_skimage.sh: thins every volume that
bench_thinning wrote with skimage.morphology.skeletonize_3d (Lee 1994),
counts ending points and junction clusters by the same rule as ours
(26-neighbours in the skeleton: 1 = ending; >2 = intersection, clusters by
26-connectivity), counts ours from the .ours.npy files the same way, and
prints the side-by-side table."""
import sys
import time

import numpy as np
from scipy import ndimage
from skimage.morphology import skeletonize_3d


def counts(skel):
    s = (skel > 0).astype(np.uint8)
    nb = ndimage.convolve(s, np.ones((3, 3, 3), np.uint8), mode="constant") - s
    ends = int(np.count_nonzero((s == 1) & (nb == 1)))
    inter = (s == 1) & (nb > 2)
    _, clusters = ndimage.label(inter, structure=np.ones((3, 3, 3)))
    return ends, int(clusters), int(np.count_nonzero(s))


def main(folder, repeat):
    rows = [line.rstrip("\n").split("\t") for line in open(f"{folder}/ours.tsv")]
    print(f"{'shape':<18} {'voxels':>7} {'ours ms':>8} {'skimage ms':>10} "
          f"{'ours e/j':>9} {'skimage e/j':>11} {'ours vox':>8} {'skimage vox':>11}")
    for name, voxels, ours_ms, _, _, _ in rows:
        vol = np.load(f"{folder}/{name}.npy")
        times = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            sk = skeletonize_3d(vol)
            times.append((time.perf_counter() - t0) * 1e3)
        times.sort()
        e_s, j_s, n_s = counts(sk)
        e_o, j_o, n_o = counts(np.load(f"{folder}/{name}.ours.npy"))
        print(f"{name:<18} {int(voxels):>7} {float(ours_ms):>8.2f} {times[len(times) // 2]:>10.2f} "
              f"{f'{e_o}/{j_o}':>9} {f'{e_s}/{j_s}':>11} {n_o:>8} {n_s:>11}")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 3)
