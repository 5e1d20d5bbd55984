#!/usr/bin/python3
"""Chamfer side by side: edgebench, scipy cKDTree(workers=2) and (when installed) Open3D, on the
same points in one run (docs/BENCHMARKS.md). Each scores both directions with normals and
F-score: nearest neighbours a->b and b->a, mean L2, share within tau, mean |n.n'|.

Usage: PYTHONPATH=build/python bench/bench_chamfer.py [--sizes 100000,1000000] [--repeat 5]
The points are surface samples of two spheres of different tessellation (a prediction and a
reference that differ a little), normalized into [-0.5, 0.5].
"""
import argparse
import statistics
import time

import numpy as np

import edgebench as eb

TAU = 0.003


def sphere(rings, segments):
    t = np.pi * (np.arange(1, rings) / rings)
    p = 2 * np.pi * np.arange(segments) / segments
    ring = np.stack([np.outer(np.sin(t), np.cos(p)), np.outer(np.sin(t), np.sin(p)),
                     np.outer(np.cos(t), np.ones_like(p))], -1).reshape(-1, 3)
    v = np.concatenate([[[0, 0, 1]], ring, [[0, 0, -1]]]) * 0.5
    idx = lambda i, j: 1 + (i - 1) * segments + j % segments
    f = [[0, idx(1, j), idx(1, j + 1)] for j in range(segments)]
    f += [[len(v) - 1, idx(rings - 1, j + 1), idx(rings - 1, j)] for j in range(segments)]
    for i in range(1, rings - 1):
        for j in range(segments):
            f += [[idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)], [idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)]]
    return v.astype(np.float32), np.array(f, np.int32)


def finish(a, b, da, ia, db, ib):
    """The metrics from both directions' neighbours: the same arithmetic for scipy and Open3D."""
    nc = (np.abs((a[:, 3:] * b[ia, 3:]).sum(1)).mean() + np.abs((b[:, 3:] * a[ib, 3:]).sum(1)).mean()) / 2
    p, r = (da < TAU).mean(), (db < TAU).mean()
    return {"chamfer": da.mean() + db.mean(), "fscore": 2 * p * r / (p + r) if p + r else 0.0, "nc": nc}


def run_edgebench(a, b):
    r = eb.chamfer(a, b, preset="mav2")
    return {"chamfer": r["chamfer"], "fscore": r["fscore"], "nc": r["normal_consistency"]}


def run_scipy(a, b):
    from scipy.spatial import cKDTree
    ta, tb = cKDTree(a[:, :3]), cKDTree(b[:, :3])
    da, ia = tb.query(a[:, :3], k=1, workers=2)
    db, ib = ta.query(b[:, :3], k=1, workers=2)
    return finish(a, b, da, ia, db, ib)


def run_open3d(a, b):
    import open3d.core as o3c
    pa, pb = o3c.Tensor(np.ascontiguousarray(a[:, :3])), o3c.Tensor(np.ascontiguousarray(b[:, :3]))
    na, nb = o3c.nns.NearestNeighborSearch(pa), o3c.nns.NearestNeighborSearch(pb)
    na.knn_index()
    nb.knn_index()
    ia, da = nb.knn_search(pa, 1)
    ib, db = na.knn_search(pb, 1)
    return finish(a, b, np.sqrt(da.numpy().ravel()), ia.numpy().ravel(), np.sqrt(db.numpy().ravel()), ib.numpy().ravel())


def timed(fn, a, b, repeat):
    times, result = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        result = fn(a, b)
        times.append(time.perf_counter() - t)
    return statistics.median(times), min(times), result


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="100000,1000000")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    runners = {"edgebench": run_edgebench, "scipy cKDTree(workers=2)": run_scipy}
    try:
        import open3d  # noqa: F401
        runners["Open3D (core.nns)"] = run_open3d
    except ImportError:
        print("Open3D not installed (Debian: python3-open3d): skipped")
    (va, fa), (vb, fb) = sphere(120, 180), sphere(30, 45)
    for n in (int(s) for s in args.sizes.split(",")):
        a, b = eb.sample_points(va, fa, n, seed=1), eb.sample_points(vb, fb, n, seed=2)
        print(f"\n{n:,} x {n:,} points, both directions, normals and F-score (median of {args.repeat}):")
        base = None
        for name, fn in runners.items():
            med, best, r = timed(fn, a, b, args.repeat)
            base = base or med
            print(f"  {name:26s} median {med * 1e3:8.1f} ms  min {best * 1e3:8.1f} ms  {med / base:5.2f}x edgebench's time"
                  f"  (chamfer {r['chamfer']:.9g}, F {r['fscore']:.6f}, NC {r['nc']:.9f})")


if __name__ == "__main__":
    main()
