#!/usr/bin/env python3
"""edgerunner-opt against meto on inconsistently wound data (docs/TOKENIZERS.md).

Reverses the winding of a random share of each mesh's faces and compares the sub-sequences
edgerunner-opt and meto need (meshes of 20..4,000 faces, loaded in helper processes).
Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/scramble_winding.py CORPUS_DIR [SHARE] [SEED]
"""
import os
import sys

import numpy as np

import edgebench as eb

EXTENSIONS = (".ac", ".acc", ".obj", ".3ds", ".md3", ".ase", ".b3d", ".ply", ".stl", ".off", ".glb", ".gltf")


def main():
    corpus, share = sys.argv[1], float(sys.argv[2]) if len(sys.argv) > 2 else 0.1
    rng = np.random.default_rng(int(sys.argv[3]) if len(sys.argv) > 3 else 1)
    meshes = meto_total = opt_total = 0
    for folder, _, files in sorted(os.walk(corpus)):
        for name in sorted(files):
            if not name.lower().endswith(EXTENSIONS):
                continue
            try:
                vertices, faces = eb.load_mesh(os.path.join(folder, name))
            except ValueError:
                continue
            if not 20 <= len(faces) <= 4000:
                continue
            faces = faces.copy()
            reverse = rng.random(len(faces)) < share
            faces[reverse] = faces[reverse][:, ::-1]
            try:
                meto = eb.stats(vertices, faces, tokenizer="meto")["subsequences"]
                opt = eb.stats(vertices, faces, tokenizer="edgerunner-opt")["subsequences"]
            except ValueError:
                continue
            meshes, meto_total, opt_total = meshes + 1, meto_total + meto, opt_total + opt
    print(f"{share:.2f} of faces reversed, {meshes} meshes: meto {meto_total}, edgerunner-opt {opt_total} "
          f"({100 * (1 - opt_total / max(1, meto_total)):.1f}% fewer)")


if __name__ == "__main__":
    main()
