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
from skimage.measure import euler_number
from skimage.morphology import skeletonize_3d


def counts(skel):
    s = (skel > 0).astype(np.uint8)
    nb = ndimage.convolve(s, np.ones((3, 3, 3), np.uint8), mode="constant") - s
    ends = int(np.count_nonzero((s == 1) & (nb == 1)))
    inter = (s == 1) & (nb > 2)
    _, clusters = ndimage.label(inter, structure=np.ones((3, 3, 3)))
    return ends, int(clusters), int(np.count_nonzero(s))


def topology(vol):
    """(26-components of the object, 6-components of the background,
    Euler characteristic for 26/6 connectivity): the invariants that thinning
    must keep."""
    s = np.pad(vol > 0, 1)
    _, objects = ndimage.label(s, structure=np.ones((3, 3, 3)))
    _, background = ndimage.label(~s)
    return objects, background, int(euler_number(s, connectivity=3))


def main(folder, repeat):
    rows = [line.rstrip("\n").split("\t") for line in open(f"{folder}/ours.tsv")]
    print(f"{'shape':<18} {'voxels':>7} {'ours ms':>8} {'skimage ms':>10} {'ratio':>6} "
          f"{'ours e/j':>9} {'skimage e/j':>11} {'ours vox':>8} {'skimage vox':>11} "
          f"{'input c/b/X':>11} {'ours':>9} {'skimage':>9}")
    for name, voxels, ours_ms, _, _, _ in rows:
        vol = np.load(f"{folder}/{name}.npy")
        times = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            sk = skeletonize_3d(vol)
            times.append((time.perf_counter() - t0) * 1e3)
        times.sort()
        e_s, j_s, n_s = counts(sk)
        ours = np.load(f"{folder}/{name}.ours.npy")
        e_o, j_o, n_o = counts(ours)
        sk_ms = times[len(times) // 2]
        t_in, t_o, t_s = (topology(v) for v in (vol, ours, sk))

        def shown(t, ref):
            return "/".join(map(str, t)) + ("" if t == ref else "!")

        print(f"{name:<18} {int(voxels):>7} {float(ours_ms):>8.2f} {sk_ms:>10.2f} "
              f"{sk_ms / max(float(ours_ms), 1e-6):>6.1f} "
              f"{f'{e_o}/{j_o}':>9} {f'{e_s}/{j_s}':>11} {n_o:>8} {n_s:>11} "
              f"{shown(t_in, t_in):>11} {shown(t_o, t_in):>9} {shown(t_s, t_in):>9}")
    print("ratio = skimage ms / ours ms; c/b/X = 26-components, background 6-components, "
          "Euler characteristic; '!' marks a skeleton whose topology differs from its input's.")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 3)
