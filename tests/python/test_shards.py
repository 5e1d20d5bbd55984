"""Reads edgebench prep shards the way a PyTorch trainer would: plain tarfile + numpy.load.

Every field is checked against what the C++ side wrote (samples.jsonl, KEY.json, KEY.mesh.ply),
and every token sequence is decoded by an independent Python reading of SPEC 3.
"""
import io
import json
import os
import subprocess
import tarfile
from pathlib import Path

import numpy as np
import pytest

CLI = os.environ.get("EDGEBENCH_CLI", "build/bin/edgebench")
CORPUS = Path(os.environ.get("EDGEBENCH_CORPUS", ".cache/corpus"))
TMP = Path(os.environ.get("EDGEBENCH_TEST_TMP", "/tmp")) / "python_shards"

B, N, P, COORD0 = 5, 3, 4, 6


def decode(tokens):
    """SPEC 3's detokenizer: triangles as tuples of coordinate triples."""
    faces, i = [], 0
    while i < len(tokens):
        op = tokens[i]
        if op == B:
            v0, v1, v2 = (tuple(tokens[i + 1 + 3 * k: i + 4 + 3 * k] - COORD0) for k in range(3))
            faces.append((v0, v1, v2))
            i += 10
        else:
            assert op in (N, P), f"unexpected token {op} at {i}"
            w = tuple(tokens[i + 1: i + 4] - COORD0)
            if op == N:
                faces.append((w, v0, v2))
                v1, v0 = v0, w
            else:
                faces.append((w, v1, v0))
                v2, v0 = v0, w
            i += 4
    return faces


def read_ply(data):
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    nv = int(header.split("element vertex ")[1].split()[0])
    nf = int(header.split("element face ")[1].split()[0])
    coords = np.frombuffer(data, dtype="<u2", count=3 * nv, offset=end).reshape(nv, 3)
    face_rec = np.dtype([("n", "u1"), ("v", "<i4", (3,))])
    faces = np.frombuffer(data, dtype=face_rec, count=nf, offset=end + 6 * nv)
    assert (faces["n"] == 3).all()
    return coords, faces["v"]


def canonical(triangles):
    """Rotate each triangle to start at its smallest corner (keeps winding), then sort."""
    out = []
    for t in triangles:
        k = min(range(3), key=lambda j: t[j])
        out.append(tuple(t[(k + j) % 3] for j in range(3)))
    return sorted(out)


@pytest.fixture(scope="module")
def prep_output():
    assert CORPUS.is_dir(), "development corpus missing: run scripts/fetch-corpus.sh"
    TMP.mkdir(parents=True, exist_ok=True)
    out = TMP / "out"
    subprocess.run(["rm", "-rf", str(out)], check=True)
    config = TMP / "config.json"
    config.write_text(json.dumps({"points": 2048, "shard_max_samples": 100, "augment": 1}))
    subprocess.run([CLI, "prep", "--quiet", "--input", str(CORPUS), "--out", str(out), "--config", str(config)],
                   check=True)
    return out


def samples_by_key(shard_path):
    grouped = {}
    with tarfile.open(shard_path) as tar:
        for member in tar.getmembers():
            assert member.isfile() and "/" not in member.name
            key, field = member.name.split(".", 1)
            grouped.setdefault(key, {})[field] = tar.extractfile(member).read()
    return grouped


def test_every_field_matches_the_cpp_side(prep_output):
    index = json.loads((prep_output / "index.json").read_text())
    listed = [json.loads(line) for line in (prep_output / "samples.jsonl").read_text().splitlines()]
    seen = []
    for shard in index["shards"]:
        samples = samples_by_key(prep_output / shard["name"])
        assert len(samples) == shard["samples"]
        for key, fields in samples.items():
            assert set(fields) == {"tokens.npy", "points.npy", "json", "mesh.ply"}
            meta = json.loads(fields["json"])
            tokens = np.load(io.BytesIO(fields["tokens.npy"]))
            points = np.load(io.BytesIO(fields["points.npy"]))
            coords, faces = read_ply(fields["mesh.ply"])

            assert meta["key"] == key
            assert tokens.dtype == np.int16 and tokens.ndim == 1 and len(tokens) == meta["tokens"]
            assert tokens.min() >= N and tokens.max() < COORD0 + 512, "no BOS/EOS/PAD inside"
            assert points.dtype == np.float32 and points.shape == (2048, 6)
            assert np.abs(points[:, :3]).max() <= 1.0
            assert np.allclose(np.linalg.norm(points[:, 3:], axis=1), 1.0, atol=1e-5)
            assert len(faces) == meta["faces"] and len(coords) == meta["vertices"]
            bucket = 0 if meta["faces"] <= 1000 else 1 if meta["faces"] <= 2000 else 2 if meta["faces"] <= 4000 else 3
            assert meta["face_count_bucket"] == bucket
            assert meta["subsequences"] == int((tokens == B).sum())
            assert len(tokens) == 4 * meta["faces"] + 6 * meta["subsequences"]
            assert meta["compression_ratio"] == pytest.approx(len(tokens) / (9 * meta["faces"]), rel=1e-12)
            assert len(meta["content_hash"]) == 16
            assert meta["augmentation"]["bound"] <= 0.95 and meta["variant"] in (0, 1)
            decoded = decode(tokens.astype(np.int64))
            stored = [tuple(tuple(int(c) for c in coords[v]) for v in f) for f in faces]
            assert canonical(decoded) == canonical([tuple(tuple(int(c) for c in v) for v in t) for t in stored]), key
            seen.append((shard["name"], key, meta["uid"], meta["variant"]))
    assert [(s["shard"], s["key"], s["uid"], s["variant"]) for s in listed] == seen
    assert len(seen) == index["samples"] and len(seen) > 900
