#!/usr/bin/python3
"""A small eval run on development-corpus meshes, for the eval page's screenshot (docs/).

Usage: scripts/eval_report_demo.py CORPUS_DIR OUT_DIR   (needs build/python on PYTHONPATH)
Writes OUT_DIR/ref (reference meshes, copied) and OUT_DIR/pred: EdgeRunner token predictions of
each reference with coordinate noise of growing strength, one cut short (no EOS), one missing,
one unreadable; a stand-in for a model's outputs with a spread of quality and every failure kind.
"""
import shutil
import sys
from pathlib import Path

import numpy as np

import edgebench as eb


def main(corpus, out):
    ref, pred = out / "ref", out / "pred"
    for d in (ref, pred):
        shutil.rmtree(d, ignore_errors=True)
        d.mkdir(parents=True)
    meshes = []
    for path in sorted(corpus.rglob("*.obj")):
        v, f = eb.load_mesh(str(path))
        if 200 <= len(f) <= 2000:
            meshes.append((path, v, f))
        if len(meshes) == 14:
            break
    rng = np.random.default_rng(0)
    for i, (path, v, f) in enumerate(meshes):
        uid = f"{i:02d}_{path.stem}"
        shutil.copy(path, ref / f"{uid}.obj")
        if i == 12:
            continue  # a missing prediction
        if i == 13:
            (pred / f"{uid}.obj").write_text("not a mesh\n")
            continue
        tokens = eb.tokenize(v, f, bos_eos=True).astype(np.int64)
        coords = tokens >= eb.COORD0
        noise = rng.integers(-i, i + 1, size=tokens.shape) if i else 0
        tokens[coords] = np.clip(tokens[coords] + (noise[coords] if i else 0), eb.COORD0, eb.COORD0 + 511)
        if i == 11:
            tokens = tokens[: len(tokens) // 2]  # an unfinished generation: BOS, no EOS
        np.save(pred / f"{uid}.npy", tokens.astype(np.int16))


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
