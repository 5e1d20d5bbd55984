#!/usr/bin/python3
"""The metric presets against the re-implementations of their published scripts
(tests/python/test_presets.py) on meshes of any corpus: each mesh against a noisy copy of itself.
Prints the largest relative difference per preset and metric (figures in docs/METRICS.md).

Usage: PYTHONPATH=build/python scripts/check_presets_on_corpus.py CORPUS_DIR [MESHES=25]
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests" / "python"))
import test_presets as tp  # noqa: E402
import edgebench as eb  # noqa: E402

SUFFIXES = {".obj", ".3ds", ".ac", ".ply", ".glb", ".gltf", ".off", ".stl"}


def corpus_meshes(root, count):
    for path in sorted(root.rglob("*")):
        if count == 0:
            return
        if path.suffix.lower() not in SUFFIXES:
            continue
        try:
            v, f = eb.load_mesh(str(path))
        except ValueError:
            continue
        if 100 <= len(f) <= 20000:
            count -= 1
            yield path, v.astype(np.float64), f


def differences(v, f, noisy):
    for preset in ("ndc100k", "mav2", "bpt"):
        pred = (noisy, f)
        if preset == "mav2":  # MeshAnythingV2 takes the prediction in its [-0.5, 0.5] frame
            c, s = tp.box_frame(v, 0.5)
            pred = ((noisy - c) * s, f)
        r = eb.chamfer(pred, (v, f), preset=preset, seed=2, return_samples=True)
        want = tp.SCRIPTS[preset](r["samples_a"].astype(np.float64), r["samples_b"].astype(np.float64))
        for metric, value in want.items():
            yield (preset, metric), abs(r[metric] - value) / abs(value) if value else abs(r[metric])


def main(root, count):
    rng = np.random.default_rng(1)
    worst, used = {}, 0
    for path, v, f in corpus_meshes(root, count):
        noisy = v + rng.normal(0, 0.003 * np.ptp(v, 0).max(), v.shape)
        try:
            for key, d in differences(v, f, noisy):
                worst[key] = max(worst.get(key, 0.0), d)
            used += 1
        except ValueError as e:
            print(f"skipped {path}: {e}")
    print(f"{root}: {used} meshes")
    for (preset, metric), d in sorted(worst.items()):
        print(f"  {preset:8s} {metric:20s} largest relative difference {d:.2e}")


if __name__ == "__main__":
    main(Path(sys.argv[1]), int(sys.argv[2]) if len(sys.argv) > 2 else 25)
