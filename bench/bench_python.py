"""Tokenizing from Python vs the same work in C++ (docs/BENCHMARKS.md).

Run: PYTHONPATH=build/python /usr/bin/python3 bench/bench_python.py [CORPUS]
Compare with: build/bin/bench_tokenizer --benchmark_filter=PrepareAndEncode
Both time weld + clean + normalize + quantize + edgerunner encoding from raw loaded arrays.
"""
import sys
import time
from pathlib import Path

import numpy as np

import edgebench as eb

corpus = Path(sys.argv[1] if len(sys.argv) > 1 else ".cache/corpus")
meshes = []
for path in sorted(p for p in corpus.rglob("*") if p.suffix.lower() in {".obj", ".ac", ".3ds", ".b3d", ".ase"}):
    try:
        v, f = eb.load_mesh(str(path))
    except ValueError:
        continue
    if 1 <= eb.stats(v, f)["faces"] <= 4000:
        meshes.append((v, f))
faces = sum(eb.stats(v, f)["faces"] for v, f in meshes)


def best_of(runs, fn):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


corpus_time = best_of(5, lambda: [eb.tokenize(v, f) for v, f in meshes])
print(f"corpus: {len(meshes)} meshes, {faces} faces: {corpus_time * 1e3:.1f} ms per pass, "
      f"{faces / corpus_time / 1e6:.2f} M faces/s, {len(meshes) / corpus_time:.0f} meshes/s")

xs, ys = np.meshgrid(np.arange(21), np.arange(26))
v = np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1).astype(np.float32) / 25
f = np.array([[y * 21 + x, y * 21 + x + 1, (y + 1) * 21 + x + 1] for y in range(25) for x in range(20)] +
             [[y * 21 + x, (y + 1) * 21 + x + 1, (y + 1) * 21 + x] for y in range(25) for x in range(20)], np.int32)
assert len(f) == 1000
calls = 2000
per_call = best_of(5, lambda: [eb.tokenize(v, f) for _ in range(calls)]) / calls
print(f"1,000-face grid: {per_call * 1e6:.1f} us per eb.tokenize call")

tri_v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
tri_f = np.array([[0, 1, 2]], np.int32)
per_tiny = best_of(5, lambda: [eb.tokenize(tri_v, tri_f) for _ in range(20000)]) / 20000
print(f"1-face mesh: {per_tiny * 1e6:.2f} us per eb.tokenize call (the fixed cost of a call)")
