"""Python tokenizing side by side: edgebench's `tokenize(..., tokenizer="meto")` against the
public EdgeRunner release's own binding (`_meto.Engine_LR_ABSCO`), in one process, on the same
loaded meshes (docs/BENCHMARKS.md).

The release binding is compiled from a checkout you give (its meto/src/bindings.cpp, with
Debian's pybind11 headers) into a temporary folder; nothing is downloaded. Without a checkout
the script says so and exits 0.

Run: PYTHONPATH=build/python /usr/bin/python3 bench/bench_python_release.py CHECKOUT [CORPUS] [PASSES]

What each side does per mesh, from the loaded float arrays:
  edgebench: weld + clean + bbox-normalize + quantize + meto encoding (SPEC 1 and 3), tokens as numpy
  release:   given the arrays with equal positions welded (as trimesh loads them; not timed),
             bbox-normalized in numpy (its Python helper's normalization), then its C++ encoder
             through its binding (lists in, lists out), tokens as numpy
So edgebench does more of the work (the release leaves cleaning to trimesh/pymeshlab). Token
equality (raw ids + 3 = model ids) is checked before timing on the meshes where both sides
encode the same mesh (cleaning and quantizing left the welded mesh as it was); the others are
timed but not compared.
"""
import os
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path

import numpy as np

import edgebench as eb


def build_release_binding(checkout: Path, into: Path) -> None:
    source = checkout / "meto" / "src" / "bindings.cpp"
    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    command = ["c++", "-O3", "-std=c++17", "-shared", "-fPIC", f"-I{sysconfig.get_paths()['include']}",
               f"-I{checkout / 'meto' / 'include'}", str(source), "-o", str(into / f"_meto{suffix}")]
    subprocess.run(command, check=True)


def load_meshes(corpus: Path):
    meshes = []
    for path in sorted(p for p in corpus.rglob("*") if p.suffix.lower() in {".obj", ".ac", ".3ds", ".b3d", ".ase", ".ply", ".stl"}):
        try:
            v, f = eb.load_mesh(str(path))
        except ValueError:
            continue
        if 1 <= eb.stats(v, f)["faces"] <= 4000:
            meshes.append((path, np.asarray(v, np.float32), np.asarray(f, np.int32)))
    return meshes


def welded(v: np.ndarray, f: np.ndarray):
    """Vertices with equal positions made one (the loaders split them per corner)."""
    unique, index = np.unique(v, axis=0, return_inverse=True)
    return unique, index.reshape(-1)[f]


def release_normalized(v: np.ndarray, bound: float = 0.95) -> np.ndarray:
    """The release helper's bbox normalization, in float64 as edgebench computes it (in float32
    a coordinate near a bin boundary can land one bin off)."""
    v = v.astype(np.float64)
    lo, hi = v.min(0), v.max(0)
    return (v - (lo + hi) / 2) * (2 * bound / np.max(hi - lo))


def main() -> int:
    checkout = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(os.environ.get("EDGERUNNER_CHECKOUT", ""))
    if not (checkout / "meto" / "src" / "bindings.cpp").is_file():
        print("bench_python_release: no EdgeRunner checkout given (bench/bench_python_release.py PATH); skipped")
        return 0
    corpus = Path(sys.argv[2]) if len(sys.argv) > 2 else Path(".cache/corpus")
    passes = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    with tempfile.TemporaryDirectory() as tmp:
        build_release_binding(checkout.resolve(), Path(tmp))
        sys.path.insert(0, tmp)
        import _meto  # noqa: E402 (built just above)

        engine = _meto.Engine_LR_ABSCO(512, False)
        meshes = load_meshes(corpus)
        faces = sum(len(f) for _, _, f in meshes)

        # The release is given the welded arrays (trimesh's loading welds); welding is not timed
        # on its side, only on edgebench's.
        inputs = {"edgebench": [(v, f) for _, v, f in meshes], "release": [welded(v, f) for _, v, f in meshes]}

        def ours(v, f):
            return eb.tokenize(v, f, tokenizer="meto")

        def release(w, g):
            tokens, _, _ = engine.encode(release_normalized(w), g)
            return np.asarray(tokens, np.int32)

        compared = differ = 0
        for (v, f), (w, g) in zip(inputs["edgebench"], inputs["release"]):
            s = eb.stats(v, f)
            if s["faces"] != len(f) or s["vertices"] != len(w):
                continue  # cleaning or quantizing changed the mesh: the two sides encode different inputs
            compared += 1
            differ += not np.array_equal(ours(v, f).astype(np.int32), release(w, g) + 3)
        print(f"corpus {corpus}: {len(meshes)} meshes, {faces} faces; tokens compared on {compared}: {differ} differ")

        times = {"edgebench": [], "release": []}
        for _ in range(passes):  # interleaved passes: both sides see the same machine
            for name, fn in (("edgebench", ours), ("release", release)):
                start = time.perf_counter()
                for a, b in inputs[name]:
                    fn(a, b)
                times[name].append(time.perf_counter() - start)
        mine, theirs = np.median(times["edgebench"]), np.median(times["release"])
        print(f"medians of {passes} interleaved passes, one thread:")
        print(f"edgebench {mine * 1e3:8.1f} ms ({faces / mine / 1e6:5.2f} M faces/s)  "
              f"release {theirs * 1e3:8.1f} ms ({faces / theirs / 1e6:5.2f} M faces/s)  ratio {theirs / mine:.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
