#!/usr/bin/python3
"""Chamfer's far queries on real meshes (docs/BENCHMARKS.md): for every mesh of each corpus
folder, two samples in the ndc100k frame (`--points`, default 30000), scored as (n, 6) arrays
with the mav2 preset (taken as given: nearest neighbours both ways and their terms), overlapping
against the second moved 1 unit along x and shrunk to half about the origin. Process CPU time,
the best of 2 calls each; prints the median and the three worst ratios per corpus, and how many
files could not be loaded.

Usage: PYTHONPATH=build/python bench/bench_chamfer_apart.py [--points N] DIR [DIR ...]
"""
import argparse
import os
import statistics
import time

import edgebench

EXTENSIONS = ('.obj', '.glb', '.gltf', '.ply', '.stl', '.fbx', '.dae', '.3ds', '.ac', '.md3', '.ase', '.off')


def cpu_seconds(a, b):
    best = float("inf")
    for _ in range(2):
        start = time.process_time()
        edgebench.chamfer(a, b, preset="mav2")
        best = min(best, time.process_time() - start)
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=30000)
    parser.add_argument("corpora", nargs="+")
    args = parser.parse_args()
    for corpus in args.corpora:
        files = sorted(os.path.join(d, f) for d, _, names in os.walk(corpus) for f in names if f.lower().endswith(EXTENSIONS))
        rows, failed = [], 0
        for path in files:
            try:
                mesh = edgebench.load_mesh(path)[:2]
                samples = edgebench.chamfer(mesh, mesh, preset="ndc100k", points=args.points, return_samples=True)
            except (ValueError, RuntimeError):
                failed += 1
                continue
            a, b = samples["samples_a"], samples["samples_b"]
            moved, shrunk = b.copy(), b.copy()
            moved[:, 0] += 1
            shrunk[:, :3] *= 0.5
            base = cpu_seconds(a, b)
            rows.append((cpu_seconds(a, moved) / base, cpu_seconds(a, shrunk) / base, base, os.path.relpath(path, corpus)))
        for column, name in ((0, "x + 1"), (1, "shrunk to 1/2")):
            worst = sorted(rows, key=lambda r: r[column])[-3:][::-1]
            print("%s: %d meshes (%d not loaded), %s: median %.2fx, worst %s" % (
                corpus, len(rows), failed, name, statistics.median(r[column] for r in rows),
                ", ".join("%.2fx %s (overlapping %.0f ms)" % (r[column], r[3], 1000 * r[2]) for r in worst)), flush=True)


if __name__ == "__main__":
    main()
