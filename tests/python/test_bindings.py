"""The Python module: round trips, agreement with the CLI and the C++ validator, bad arguments."""
import json
import os
import subprocess
from pathlib import Path

import warnings

import numpy as np
import pytest

import edgebench as eb

CLI = os.environ.get("EDGEBENCH_CLI", "build/bin/edgebench")
CORPUS = Path(os.environ.get("EDGEBENCH_CORPUS", ".cache/corpus"))
TMP = Path(os.environ.get("EDGEBENCH_TEST_TMP", "/tmp")) / "python_bindings"

CUBE_V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], np.float32)
CUBE_F = np.array([[0, 1, 2], [0, 2, 3], [0, 4, 5], [0, 5, 1], [1, 5, 6], [1, 6, 2], [2, 6, 7], [2, 7, 3], [3, 7, 4],
                   [3, 4, 0], [4, 7, 6], [4, 6, 5]], np.int64)
CUBE_METO_RAW = [2, 502, 15, 502, 502, 15, 15, 15, 15, 15, 0, 15, 15, 502, 0, 15, 502, 15, 0, 502, 502, 15, 0, 502, 15,
                 15, 1, 502, 502, 502, 0, 502, 15, 502, 1, 15, 15, 502, 1, 15, 502, 502, 0, 15, 502, 15, 1, 502, 502, 15,
                 1, 502, 502, 502]


def grid(n, seed=0):
    rng = np.random.default_rng(seed)
    xs, ys = np.meshgrid(np.arange(n + 1), np.arange(n + 1))
    v = np.stack([xs.ravel(), ys.ravel(), rng.random(xs.size) * 0.3], axis=1).astype(np.float64)
    idx = lambda x, y: y * (n + 1) + x
    f = []
    for y in range(n):
        for x in range(n):
            f += [[idx(x, y), idx(x + 1, y), idx(x + 1, y + 1)], [idx(x, y), idx(x + 1, y + 1), idx(x, y + 1)]]
    return v, np.array(f, np.int32)


def canonical(v, f):
    tris = []
    for t in f:
        corners = [tuple(np.round(v[i], 6)) for i in t]
        k = min(range(3), key=lambda j: corners[j])
        tris.append(tuple(corners[(k + j) % 3] for j in range(3)))
    return sorted(tris)


def test_cube_meto_reference_vector():
    t = eb.tokenize(CUBE_V, CUBE_F, tokenizer="meto")
    assert t.dtype == np.int16
    assert (t.astype(int) - 3).tolist() == CUBE_METO_RAW
    t32 = eb.tokenize(CUBE_V, CUBE_F, tokenizer="meto", bos_eos=True, dtype="int32")
    assert t32.dtype == np.int32 and t32[0] == eb.BOS and t32[-1] == eb.EOS


@pytest.mark.parametrize("tokenizer", ["edgerunner", "meto", "naive", "amt"])
@pytest.mark.parametrize("n", [1, 5, 30])
def test_round_trip_on_generated_meshes(tokenizer, n):
    v, f = grid(n, seed=n)
    tokens = eb.tokenize(v, f, tokenizer=tokenizer)
    bins = 128 if tokenizer == "amt" else 512
    v2, f2 = eb.detokenize(tokens, tokenizer=tokenizer, bins=bins)
    assert v2.dtype == np.float32 and f2.dtype == np.int32 and len(f2) == len(f)
    s = eb.stats(v, f, tokenizer=tokenizer)
    assert s["roundtrip_exact"] and s["faces"] == len(f) and s["tokens"] == len(tokens)
    if tokenizer in ("edgerunner", "naive"):
        assert s["orientation_preserved"]
    if tokenizer == "edgerunner":
        assert len(tokens) == 4 * len(f) + 6 * s["subsequences"]


def test_strided_and_other_dtypes_give_the_same_tokens():
    v, f = grid(6)
    base = eb.tokenize(v, f)
    wide = np.zeros((len(v), 6), np.float64)
    wide[:, ::2] = v
    assert (eb.tokenize(wide[:, ::2], f) == base).all()                 # strided view, no copy made by caller
    assert (eb.tokenize(v.astype(np.float32), f.astype(np.uint32)) == base).all()
    assert (eb.tokenize(np.asfortranarray(v), np.asfortranarray(f.astype(np.int64))) == base).all()


@pytest.mark.parametrize("v,f,error", [
    (np.zeros((3, 2)), np.array([[0, 1, 2]]), TypeError),                # wrong vertex shape
    (np.zeros((3, 3)), np.array([0, 1, 2]), TypeError),                  # faces not (F, 3)
    (np.array([[0, 0, 0], [np.nan, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]]), ValueError),
    (np.array([[0, 0, 0], [np.inf, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]]), ValueError),
    (np.eye(3), np.array([[0, 1, 7]]), ValueError),                      # index out of range
    (np.eye(3), np.array([[0, 1, -1]]), ValueError),                     # negative index
    (np.eye(3).astype(np.int32), np.array([[0, 1, 2]]), TypeError),      # integer vertices
    (np.eye(3), np.array([[0.0, 1.0, 2.0]]), TypeError),                 # float faces
])
def test_bad_arguments_raise(v, f, error):
    with pytest.raises(error):
        eb.tokenize(v, f)


def test_bad_tokenizer_name_and_dtype():
    with pytest.raises(ValueError):
        eb.tokenize(CUBE_V, CUBE_F, tokenizer="nope")
    with pytest.raises(ValueError):
        eb.tokenize(CUBE_V, CUBE_F, dtype="float32")


def test_detokenize_reports_where_a_sequence_breaks():
    t = eb.tokenize(CUBE_V, CUBE_F).astype(np.int64)
    bad = np.concatenate([t[:14], [999], t[14:]])
    with pytest.raises(ValueError, match="token 14"):
        eb.detokenize(bad)
    v, f = eb.detokenize(bad, strict=False)
    assert len(f) == 2
    for soup in ([], [-5], [2**40], [5], [6, 7, 8]):
        eb.detokenize(np.array(soup, np.int64), strict=False)  # never crashes
    with pytest.raises(TypeError):
        eb.detokenize(np.zeros((2, 2), np.int64))


def test_grammar_masks_agree_with_the_validator_on_random_prefixes():
    rng = np.random.default_rng(3)
    v, f = grid(8)
    base = np.concatenate([[eb.BOS], eb.tokenize(v, f).astype(np.int64), [eb.EOS]])
    for trial in range(300):
        prefix = base[: rng.integers(1, len(base))].copy()
        if trial % 3 == 0 and len(prefix) > 1:  # corrupt: maybe no longer a valid prefix
            prefix[rng.integers(1, len(prefix))] = rng.integers(0, 520)
        valid_prefix = eb.validate(prefix)["error_index"] in (None, len(prefix))
        mask = eb.batch_allowed([prefix])[0]
        assert mask.shape == (518,)
        if not valid_prefix:
            assert not mask.any()
            continue
        for t in rng.choice(518, 40, replace=False):
            r = eb.validate(np.append(prefix, t))
            accepted = r["valid"] or r["error_index"] == len(prefix) + 1
            assert accepted == bool(mask[t]), (prefix.tolist(), int(t), r)


def test_grammar_object_steps_and_masks():
    g = eb.Grammar()
    assert g.allowed().sum() == 1 and g.allowed()[eb.BOS]
    assert g.step(eb.BOS) and not g.step(eb.N)
    assert "before any B" in g.reject_reason(eb.N)
    assert g.step(eb.B) and g.allowed()[eb.COORD0:].all()


def test_logits_processor_masks_numpy_logits():
    proc = eb.EdgeRunnerLogitsProcessor()
    ids = np.array([[eb.PAD, eb.BOS, eb.B], [eb.BOS, eb.PAD, eb.PAD]])
    scores = np.zeros((2, 520), np.float32)
    out = proc(ids, scores)
    assert np.isfinite(out[0, eb.COORD0:518]).all() and np.isinf(out[0, :eb.COORD0]).all()
    assert np.isinf(out[0, 518:]).all(), "ids beyond the grammar's vocabulary are forbidden"
    assert np.isinf(out[1]).all(), "PAD after BOS is not a valid prefix"


def test_sample_points_is_seeded_and_on_the_surface():
    a = eb.sample_points(CUBE_V, CUBE_F, 1000, seed=4)
    b = eb.sample_points(CUBE_V, CUBE_F, 1000, seed=4)
    assert a.shape == (1000, 6) and a.dtype == np.float32 and (a == b).all()
    on_face = np.isclose(a[:, :3], 0, atol=1e-6) | np.isclose(a[:, :3], 1, atol=1e-6)
    assert on_face.any(axis=1).all()
    assert np.allclose(np.linalg.norm(a[:, 3:], axis=1), 1)


def test_same_tokens_as_the_cli_on_the_development_corpus():
    assert CORPUS.is_dir(), "development corpus missing: run scripts/fetch-corpus.sh"
    out = TMP / "prep"
    subprocess.run(["rm", "-rf", str(out)], check=True)
    TMP.mkdir(parents=True, exist_ok=True)
    subprocess.run([CLI, "prep", "--quiet", "--input", str(CORPUS), "--out", str(out), "--points", "16"], check=True)
    checked = 0
    for sample in eb.read_shards(str(out)):
        data = sample["mesh_ply"]
        end = data.index(b"end_header\n") + 11
        header = data[:end].decode()
        nv = int(header.split("element vertex ")[1].split()[0])
        nf = int(header.split("element face ")[1].split()[0])
        q = np.frombuffer(data, "<u2", 3 * nv, end).reshape(nv, 3)
        faces = np.frombuffer(data, np.dtype([("n", "u1"), ("v", "<i4", (3,))]), nf, end + 6 * nv)["v"]
        v = ((q.astype(np.float32) + 0.5) / 512 * 2 - 1).astype(np.float32)
        ours = eb.tokenize(v, faces, normalize=False)
        assert (ours == sample["tokens"]).all(), sample["key"]
        v2, f2 = eb.detokenize(ours)
        assert canonical(v2, f2) == canonical(v, faces), sample["key"]
        checked += 1
    assert checked > 500


def test_chamfer_presets_from_python():
    v, f = grid(10)
    same = eb.chamfer((v, f), (v, f), preset="bpt")
    assert same["preset"] == "bpt" and same["points"] == 1024 and same["chamfer"] < 0.2
    still = eb.chamfer((v, f), (v, f), preset="ndc100k", points=5000)
    moved = eb.chamfer((v + [3, 0, 0], f), (v, f), preset="ndc100k", points=5000)   # offset seen in the joint frame
    assert moved["points"] == 5000 and moved["chamfer"] > 100 * still["chamfer"]
    a = np.array([[0, 0, 0, 0, 0, 1]], np.float32)
    b = np.array([[0.1, 0, 0, 0, 0, 1]], np.float32)
    assert eb.chamfer(a, b, preset="ndc100k")["chamfer"] == pytest.approx(0.02, rel=1e-6)   # squared L2
    assert eb.chamfer(a, b, preset="mav2")["chamfer"] == pytest.approx(0.2, rel=1e-6)       # L2
    with pytest.raises(ValueError):
        eb.chamfer(a, b, preset="nope")
    with pytest.raises(TypeError):
        eb.chamfer(a, (v, f))
    with pytest.raises(TypeError):
        eb.chamfer(np.zeros((3, 3), np.float32), b)


def test_version_is_the_cli_version():
    cli = os.environ.get("EDGEBENCH_CLI")
    if not cli:
        pytest.skip("EDGEBENCH_CLI not set")
    out = subprocess.run([cli, "--version"], stdout=subprocess.PIPE, text=True, check=True).stdout
    assert out == f"edgebench {eb.__version__}\n"


def test_chamfer_warns_when_the_prediction_lies_outside_the_presets_frame():
    # mav2 takes the prediction as given in the reference's unit box: the same mesh in file
    # coordinates (0..10) is scored far off, with the warning eval and `metrics chamfer` give.
    v, f = grid(10)
    with pytest.warns(UserWarning, match="outside mav2-custom's frame"):   # custom: points given
        far = eb.chamfer((v, f), (v, f), preset="mav2", points=2000)
    assert far["warning"] and "reaches |10|" in far["warning"]
    inside = (v - 5) / 20   # within [-0.25, 0.25]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        near = eb.chamfer((inside, f), (v, f), preset="mav2", points=2000)
        aligned = eb.chamfer((v, f), (v, f), preset="mav2", points=2000, align="bbox")
        joint = eb.chamfer((v, f), (v, f), preset="ndc100k", points=2000)   # normalizes both: no frame to miss
    assert near["warning"] is None and aligned["warning"] is None and joint["warning"] is None


def test_chamfer_refuses_what_it_cannot_score():
    # An empty point array crashed the interpreter, a NaN gave NaN, a mesh without faces was
    # sampled at the origin: each is a ValueError naming the problem.
    a = np.array([[0, 0, 0, 0, 0, 1], [1, 0, 0, 0, 0, 1]], np.float32)
    with pytest.raises(ValueError, match="point set a is empty"):
        eb.chamfer(np.zeros((0, 6), np.float32), a)
    with pytest.raises(ValueError, match="NaN or infinite"):
        eb.chamfer(a, np.array([[0, 0, np.nan, 0, 0, 1]], np.float32))
    with pytest.raises(ValueError, match="NaN or infinite"):
        eb.chamfer(a, np.array([[0, 0, np.inf, 0, 0, 1]], np.float32))
    v, f = grid(4)
    with pytest.raises(ValueError, match="mesh b has no faces"):
        eb.chamfer((v, f), (v, np.zeros((0, 3), np.int32)))
    r = eb.chamfer(a, a[:1])
    assert r["points"] is None and r["points_a"] == 2 and r["points_b"] == 1   # what was compared
    r = eb.chamfer((v, f), (v, f), preset="bpt", points=300)
    assert r["points"] == 300 and r["points_a"] == 300 and r["points_b"] == 300
    assert r["preset"] == "bpt-custom"   # not the published 1,024


def test_bins_above_the_int16_range_raise():
    v, f = grid(3)
    assert eb.tokenize(v, f, bins=32762).min() >= 0
    with pytest.raises(ValueError, match="bins must be at most 32762"):
        eb.tokenize(v, f, bins=32763)


def test_read_shards_yields_the_manifest_metadata():
    out = TMP / "metadata"
    subprocess.run(["rm", "-rf", str(out)], check=True)
    inputs = TMP / "metadata_in"
    inputs.mkdir(parents=True, exist_ok=True)
    rows = []
    for i in range(3):
        (inputs / f"m{i}.obj").write_text(f"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 {i + 1}\nf 1 2 3\nf 1 3 4\nf 1 4 2\n")
        rows.append({"uid": f"u{i}", "path": f"m{i}.obj", "caption": f"a tetrahedron, {i + 1} tall", "license": "cc0",
                     "score": 5.5 + i, "tags": ["a", str(i)]})
    (inputs / "list.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    subprocess.run([CLI, "prep", "--quiet", "--input", str(inputs / "list.jsonl"), "--out", str(out), "--points", "16"], check=True)
    got = {s["meta"]["uid"]: s["metadata"] for s in eb.read_shards(str(out))}
    assert got == {r["uid"]: {k: v for k, v in r.items() if k not in ("uid", "path")} for r in rows}
    status = [json.loads(line) for line in (out / "status.jsonl").read_text().splitlines()]
    assert [(r["uid"], r["prep_outcome"], r["caption"]) for r in status] == [(r["uid"], "sample", r["caption"]) for r in rows]


def test_read_shards_takes_the_index_and_refuses_stray_shards():
    out = TMP / "stray"
    subprocess.run(["rm", "-rf", str(out)], check=True)
    TMP.mkdir(parents=True, exist_ok=True)
    inputs = TMP / "stray_in"
    inputs.mkdir(exist_ok=True)
    for i in range(3):
        (inputs / f"m{i}.obj").write_text(f"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 {i + 1}\nf 1 2 3\nf 1 3 4\nf 1 4 2\n")
    subprocess.run([CLI, "prep", "--quiet", "--input", str(inputs), "--out", str(out), "--points", "16"], check=True)
    keys = [s["key"] for s in eb.read_shards(str(out))]
    assert len(keys) == 3
    (out / "shard-000042.tar").write_bytes((out / "shard-000000.tar").read_bytes())  # copied in by hand
    assert [s["key"] for s in eb.read_shards(str(out))] == keys, "the folder reads what index.json lists"
    with pytest.raises(ValueError, match="shard-000042.tar"):
        list(eb.read_shards(str(out / "shard-*.tar")))
    with pytest.raises(ValueError, match="matches no shard"):
        list(eb.read_shards(str(out / "nothing-*.tar")))


def test_read_shards_opens_only_files_of_the_folder_its_index_names():
    out, inputs = TMP / "shard_names", TMP / "shard_names_in"
    subprocess.run(["rm", "-rf", str(out)], check=True)
    inputs.mkdir(parents=True, exist_ok=True)
    (inputs / "m.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\n")
    subprocess.run([CLI, "prep", "--quiet", "--input", str(inputs), "--out", str(out), "--points", "16"], check=True)
    index = json.loads((out / "index.json").read_text())
    secret = TMP / "outside.tar"
    secret.write_bytes((out / "shard-000000.tar").read_bytes())
    for name, why in [("../outside.tar", "not a file name"), (str(secret), "not a file name"), ("link.tar", "leading out")]:
        if name == "link.tar":
            (out / "link.tar").unlink(missing_ok=True)
            (out / "link.tar").symlink_to(secret)
        (out / "index.json").write_text(json.dumps(dict(index, shards=[dict(index["shards"][0], name=name)])))
        with pytest.raises(ValueError, match=why):
            list(eb.read_shards(str(out)))
    (out / "index.json").write_text(json.dumps(index))
    assert len(list(eb.read_shards(str(out)))) == 1


def test_load_mesh_survives_an_importer_crash():
    path = TMP / "crash_me.obj"
    TMP.mkdir(parents=True, exist_ok=True)
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    v, f = eb.load_mesh(str(path))
    assert v.shape == (3, 3) and f.shape == (1, 3)
    env = dict(os.environ, EDGEBENCH_LOAD_WORKER_FAULT="crash:crash_me")
    code = ("import edgebench as eb, sys\n"
            "try:\n    eb.load_mesh(sys.argv[1])\nexcept ValueError as e:\n    print('ValueError:', e)\n")
    r = subprocess.run(["/usr/bin/python3", "-c", code, str(path)], env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "the loader helper crashed" in r.stdout, r.stdout + r.stderr


GOLDEN = Path(os.environ.get("EDGEBENCH_GOLDEN", "../shared/golden/dev-reference.jsonl.gz"))


def test_amt_on_float64_arrays_equals_every_golden_vector():
    import gzip
    assert GOLDEN.is_file(), f"golden vectors missing at {GOLDEN}"
    checked = 0
    with gzip.open(GOLDEN, "rt") as lines:
        for line in lines:
            g = json.loads(line)
            v = np.array(g["amt_vertices"], np.float64)
            f = np.array(g["amt_faces"], np.int64)
            ids = eb.tokenize(v, f, tokenizer="amt", dtype="int32")
            raw = np.where(ids == eb.B, 128, ids - eb.COORD0)
            assert raw.tolist() == g["amt"], g["name"]
            # AMT normalizes itself: normalize=False and a copy scaled by 4 (exact in float64) give
            # the same tokens.
            assert (eb.tokenize(v * 4, f, tokenizer="amt", normalize=False, dtype="int32") == ids).all(), g["name"]
            checked += 1
    assert checked == 508


def test_normalize_false_refuses_coordinates_outside_the_unit_cube():
    with pytest.raises(ValueError, match=r"outside \[-1, 1\]"):
        eb.tokenize(CUBE_V * 1.5, CUBE_F, normalize=False)
    assert len(eb.tokenize(CUBE_V * 0.5, CUBE_F, normalize=False)) > 0  # inside is fine


def sample_with_random_logits(proc, rng, limit=600):
    seq = [eb.BOS]
    while seq[-1] != eb.EOS and len(seq) < limit:
        scores = proc(np.array([seq]), rng.normal(size=(1, 518)).astype(np.float32))
        seq.append(int(np.argmax(scores[0])))
    return np.array(seq)


def test_min_faces_keeps_random_sampling_from_empty_meshes():
    rng = np.random.default_rng(5)
    for _ in range(8):
        seq = sample_with_random_logits(eb.EdgeRunnerLogitsProcessor(min_faces=10), rng)
        v, f = eb.detokenize(seq, strict=False)
        assert len(f) >= 10 or seq[-1] != eb.EOS, seq[:20]
        assert seq[-1] != eb.EOS or eb.validate(seq, require_bos_eos=True)["faces"] >= 10
    free = [sample_with_random_logits(eb.EdgeRunnerLogitsProcessor(), rng) for _ in range(8)]
    assert any(eb.validate(s)["faces"] < 10 for s in free), "without the bound random logits stop early"


def test_max_faces_forces_eos_and_buckets_give_the_bounds():
    rng = np.random.default_rng(6)
    lo, hi = eb.face_count_bucket_range(0)
    assert (lo, hi) == (1, 1000) and eb.face_count_bucket_range(3)[1] is None
    assert eb.face_count_bucket(1000) == 0 and eb.face_count_bucket(1001) == 1
    with pytest.raises(ValueError):
        eb.face_count_bucket_range(4)
    for _ in range(4):
        seq = sample_with_random_logits(eb.EdgeRunnerLogitsProcessor(min_faces=3, max_faces=5), rng)
        r = eb.validate(seq, require_bos_eos=True)
        assert r["valid"] and 3 <= r["faces"] <= 5, seq
    g = eb.Grammar(min_faces=1, max_faces=1)
    assert g.step(eb.BOS) and not g.is_allowed(eb.EOS) and g.step(eb.B)
    for _ in range(9):
        assert g.step(eb.COORD0)
    assert g.faces == 1 and g.allowed().sum() == 1 and g.allowed()[eb.EOS]
    assert "max_faces" in g.reject_reason(eb.N)
    with pytest.raises(ValueError, match="above max_faces"):
        eb.Grammar(min_faces=3, max_faces=2)


def test_orient_repairs_an_inside_out_mesh_and_leaves_a_good_one():
    v, f = CUBE_V.astype(np.float64), CUBE_F
    p0, p1, p2 = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    outward = f if (p0 * np.cross(p1, p2)).sum() > 0 else f[:, ::-1]   # positive signed volume
    inside_out = outward[:, ::-1]
    want = eb.tokenize(v, outward)
    assert np.array_equal(eb.tokenize(v, outward, orient="outward"), want)      # nothing to repair: same tokens
    assert not np.array_equal(eb.tokenize(v, inside_out), want)                 # keep (default): the file's winding
    assert np.array_equal(eb.tokenize(v, inside_out, orient="outward"), want)   # repaired
    assert np.array_equal(eb.tokenize(v, inside_out, orient="consistent"), eb.tokenize(v, inside_out))
    with pytest.raises(ValueError, match="orient must be one of"):
        eb.tokenize(v, f, orient="inward")
