#!/usr/bin/python3
"""Token vectors from the public BPT and DeepMesh serialization code, compared with edgebench's.

For every mesh file given (folders are walked), the float mesh edgebench loads
(`edgebench.load_mesh`: every triangle, node transforms applied) goes through the public code's
own preparation (`data_utils.process_mesh`, no augmentation: 7 bits for BPT as its
serializaiton.py demo, 9 for DeepMesh as its Sample_Dataset), `to_mesh` and serialization
(`BPT_serialize`, `serialize`), and through `edgebench.tokenize(v, f, tokenizer=...)`; the codes
must be equal (edgebench's model ids are the codes + 6). `--fixtures` instead writes the
generated fixture meshes of tests/golden/patch_fixtures.jsonl.gz with the public code's codes, the
vectors `tests/python/test_patch_tokenizers.py` checks on every CI run.

Needs the user's checkouts (nothing is downloaded): --bpt DIR (whaohan/bpt), --deepmesh DIR
(zhaorw02/DeepMesh), and Debian's python3-networkx and python3-six, which their data_utils
imports. trimesh is not packaged in Debian 12, so a stand-in module gives what the
serialization reads from trimesh.Trimesh(vertices, faces, process=False): `vertices` (float64),
`faces` (int64), `vertex_degree` (faces per vertex: trimesh sums its vertex-face incidence) and
`vertex_faces` (each vertex's faces padded with -1; the public code sorts what it takes from
them, so their order does not matter). Nothing else of trimesh is used on this path.

Usage:
  PYTHONPATH=build/python scripts/patch_golden.py --bpt BPT --deepmesh DEEPMESH PATH [PATH ...]
  PYTHONPATH=build/python scripts/patch_golden.py --bpt BPT --deepmesh DEEPMESH --fixtures OUT.jsonl.gz
Prints one line per corpus: meshes compared, equal, and every mesh that differs or that the
public code fails on, with the reason. Exit 1 when any differs.
"""
import argparse
import gzip
import importlib.util
import json
import os
import sys
import types

import numpy as np

EXTENSIONS = ('.obj', '.glb', '.gltf', '.ply', '.stl', '.fbx', '.dae', '.3ds', '.ac', '.md3', '.ase', '.off', '.x', '.lwo', '.ms3d', '.b3d')
# quantize_process_mesh builds a (vertices x 3 faces) boolean matrix: beyond this the public
# code needs gigabytes, so such meshes are reported as not compared.
MAX_PUBLIC_FACES = 60000


class StandInTrimesh:
    """What serializaiton.py reads from trimesh.Trimesh(vertices, faces, process=False)."""

    def __init__(self, vertices=None, faces=None, process=False, **_):
        self.vertices = np.asarray(vertices, dtype=np.float64)
        self.faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
        counts = np.bincount(self.faces.reshape(-1), minlength=len(self.vertices))
        self.vertex_degree = counts.astype(np.int64)
        rows = np.full((len(self.vertices), max(int(counts.max(initial=0)), 1)), -1, dtype=np.int64)
        fill = np.zeros(len(self.vertices), dtype=np.int64)
        for face_index, face in enumerate(self.faces):
            for v in face:
                rows[v, fill[v]] = face_index
                fill[v] += 1
        self.vertex_faces = rows


def load_public(checkout, package_dir, name):
    """The checkout's data_utils and serializaiton modules, without its package __init__ (which
    imports torch models)."""
    if "trimesh" not in sys.modules:
        stand_in = types.ModuleType("trimesh")
        stand_in.Trimesh = StandInTrimesh
        sys.modules["trimesh"] = stand_in
    package = types.ModuleType(name)
    package.__path__ = [os.path.join(checkout, package_dir)]
    sys.modules[name] = package
    modules = []
    for module in ("data_utils", "serializaiton"):
        path = os.path.join(checkout, package_dir, module + ".py")
        spec = importlib.util.spec_from_file_location(name + "." + module, path)
        loaded = importlib.util.module_from_spec(spec)
        sys.modules[name + "." + module] = loaded
        spec.loader.exec_module(loaded)
        modules.append(loaded)
    return modules


def public_codes(schemes, name, vertices, faces):
    data_utils, serialization, bits, serialize = schemes[name]
    processed = data_utils.process_mesh(np.asarray(vertices, dtype=np.float64), np.asarray(faces, dtype=np.int64),
                                        quantization_bits=bits, augment=False)
    mesh = data_utils.to_mesh(processed["vertices"], np.array(processed["faces"]), transpose=True)
    return [int(c) for c in getattr(serialization, serialize)(mesh)]


def our_codes(edgebench, name, vertices, faces):
    ids = edgebench.tokenize(vertices, faces, tokenizer=name, bos_eos=False)
    return [int(t) - 6 for t in ids]


def fixtures():
    """Small generated meshes that exercise the walk's rules: closed and open fans, fans split by
    non-manifold vertices, duplicate and opposite faces, inconsistent winding, unused vertices,
    collapsed and zero-area faces, a random soup."""
    rng = np.random.default_rng(20261221)
    out = []

    def sphere(rings, segments):
        v = [[0, 0, 1]]
        for i in range(1, rings):
            t = np.pi * i / rings
            for j in range(segments):
                p = 2 * np.pi * j / segments
                v.append([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)])
        v.append([0, 0, -1])
        f = []
        for j in range(segments):
            f.append([0, 1 + j, 1 + (j + 1) % segments])
        for i in range(rings - 2):
            for j in range(segments):
                a, b = 1 + i * segments + j, 1 + i * segments + (j + 1) % segments
                f += [[a, a + segments, b], [b, a + segments, b + segments]]
        last = len(v) - 1
        for j in range(segments):
            a, b = 1 + (rings - 2) * segments + j, 1 + (rings - 2) * segments + (j + 1) % segments
            f.append([a, last, b])
        return np.array(v, dtype=np.float32), np.array(f, dtype=np.int32)

    def grid(n):
        xs, ys = np.meshgrid(np.linspace(-1, 1, n + 1), np.linspace(-0.6, 0.6, n + 1))
        v = np.stack([xs.ravel(), ys.ravel(), 0.1 * np.sin(3 * xs.ravel())], axis=1)
        f = []
        for i in range(n):
            for j in range(n):
                a = i * (n + 1) + j
                f += [[a, a + 1, a + n + 2], [a, a + n + 2, a + n + 1]]
        return v.astype(np.float32), np.array(f, dtype=np.int32)

    out.append(("sphere_8x12", *sphere(8, 12)))
    out.append(("sphere_20x30", *sphere(20, 30)))
    v, f = grid(10)
    out.append(("grid_10", v, f))
    flipped = f.copy()
    mask = rng.random(len(f)) < 0.3
    flipped[mask] = flipped[mask][:, ::-1]
    out.append(("grid_10_mixed_winding", v, flipped))
    shuffled = f[rng.permutation(len(f))]
    out.append(("grid_10_shuffled_faces", v, shuffled))
    # Two cones sharing their apex (a non-manifold vertex: two fans), plus a fin on one edge.
    ring = [[np.cos(a), np.sin(a), 0.3] for a in np.linspace(0, 2 * np.pi, 9)[:-1]]
    v = np.array([[0, 0, 0]] + ring + [[x, y, -z] for x, y, z in ring] + [[0, 2, 2]], dtype=np.float32)
    f = [[0, 1 + i, 1 + (i + 1) % 8] for i in range(8)] + [[0, 9 + (i + 1) % 8, 9 + i] for i in range(8)] + [[1, 2, 17]]
    out.append(("bowtie_cones_with_fin", v, np.array(f, dtype=np.int32)))
    # Duplicates: a face twice, a face with its reverse, unused vertices, a face that quantizes
    # to a point, a zero-area (collinear) face.
    sv, sf = sphere(6, 8)
    extra_v = np.array([[5, 5, 5], [0.2, 0.2, 0.2], [0.2000001, 0.2, 0.2], [0.2, 0.2000001, 0.2], [-1, -1, -1], [-0.5, -0.5, -0.5], [0, 0, 0]], dtype=np.float32)
    v = np.concatenate([sv, extra_v])
    n = len(sv)
    f = np.concatenate([sf, sf[:3], sf[3:6, ::-1], [[n + 1, n + 2, n + 3], [n + 4, n + 5, n + 6]]]).astype(np.int32)
    out.append(("sphere_with_duplicates_and_degenerates", v, f))
    # A random soup: faces over few vertices, heavily non-manifold.
    v = rng.uniform(-1, 1, size=(40, 3)).astype(np.float32)
    f = []
    while len(f) < 150:
        t = rng.choice(40, size=3, replace=False)
        f.append(t.tolist())
    out.append(("random_soup", v, np.array(f, dtype=np.int32)))
    # Fine detail: a sphere whose vertices merge at 128 bins but not at 512.
    sv, sf = sphere(24, 40)
    out.append(("dense_sphere_24x40", sv * np.float32(0.8), sf))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bpt", help="a checkout of whaohan/bpt")
    parser.add_argument("--deepmesh", help="a checkout of zhaorw02/DeepMesh")
    parser.add_argument("--fixtures", help="write the fixture meshes and the public codes to this .jsonl")
    parser.add_argument("paths", nargs="*")
    args = parser.parse_args()
    schemes = {}
    if args.bpt:
        schemes["bpt"] = (*load_public(args.bpt, "model", "public_bpt"), 7, "BPT_serialize")
    if args.deepmesh:
        schemes["deepmesh"] = (*load_public(args.deepmesh, os.path.join("sft", "datasets"), "public_deepmesh"), 9, "serialize")
    if not schemes:
        print("no checkout given (--bpt, --deepmesh): nothing to compare", file=sys.stderr)
        return 0
    if args.fixtures:
        opener = gzip.open if args.fixtures.endswith(".gz") else open
        with opener(args.fixtures, "wt") as out:
            for name, v, f in fixtures():
                # float32 vertices in their shortest decimal form (read back as float32, exact)
                shortest = [[float(np.format_float_positional(c, unique=True)) for c in p] for p in v.astype(np.float32)]
                row = {"name": name, "vertices": shortest, "faces": f.tolist()}
                for scheme in schemes:
                    row[scheme] = public_codes(schemes, scheme, v, f)
                out.write(json.dumps(row) + "\n")
        print("wrote %s" % args.fixtures)
        return 0
    import edgebench
    differ = 0
    for root in args.paths:
        files = [root] if os.path.isfile(root) else sorted(
            os.path.join(d, name) for d, _, names in os.walk(root) for name in names if name.lower().endswith(EXTENSIONS))
        counts = {s: [0, 0] for s in schemes}
        notes = []
        unloadable = 0
        for path in files:
            try:
                v, f = edgebench.load_mesh(path)[:2]
            except (ValueError, RuntimeError):
                unloadable += 1
                continue
            if len(f) == 0:
                unloadable += 1
                continue
            for scheme in schemes:
                if len(f) > MAX_PUBLIC_FACES:
                    notes.append("%s %s: not compared (%d faces: the public code's preparation needs O(V F) memory)" % (scheme, path, len(f)))
                    continue
                try:
                    expected = public_codes(schemes, scheme, v, f)
                except Exception as e:  # the public code's own failure, reported with its reason
                    notes.append("%s %s: the public code fails: %s: %s" % (scheme, path, type(e).__name__, e))
                    continue
                got = our_codes(edgebench, scheme, v, f)
                counts[scheme][0] += 1
                if got == expected:
                    counts[scheme][1] += 1
                else:
                    differ += 1
                    at = next((i for i, (a, b) in enumerate(zip(got, expected)) if a != b), min(len(got), len(expected)))
                    notes.append("%s %s: DIFFERS at token %d of %d (ours %d)" % (scheme, path, at, len(expected), len(got)))
        for scheme, (compared, equal) in counts.items():
            print("%s: %s: %d meshes compared, %d token-identical (%d files not loadable or empty)" % (
                root, scheme, compared, equal, unloadable), flush=True)
        for note in notes:
            print("  " + note, flush=True)
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
