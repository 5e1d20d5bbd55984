"""bpt and deepmesh from Python against codes the public BPT and DeepMesh serialization wrote
(tests/golden/patch_fixtures.jsonl.gz, made by scripts/patch_golden.py from generated meshes:
closed and open fans, non-manifold vertices, duplicate and reversed faces, mixed winding,
shuffled faces, unused vertices, collapsed and zero-area faces, a random soup), then the
round trip, the validator and the grammar's mask."""
import gzip
import json
from pathlib import Path

import numpy as np
import pytest

import edgebench as eb

FIXTURES = Path(__file__).resolve().parent.parent / "golden" / "patch_fixtures.jsonl.gz"
COORD0 = 6


def fixtures():
    with gzip.open(FIXTURES, "rt") as f:
        return [json.loads(line) for line in f]


@pytest.mark.parametrize("tokenizer", ["bpt", "deepmesh"])
def test_codes_equal_the_public_codes_on_every_fixture(tokenizer):
    rows = fixtures()
    assert len(rows) >= 9
    for row in rows:
        v = np.array(row["vertices"], dtype=np.float32)
        f = np.array(row["faces"], dtype=np.int32)
        ids = eb.tokenize(v, f, tokenizer=tokenizer, bos_eos=False)
        assert (np.asarray(ids) - COORD0).tolist() == row[tokenizer], row["name"]


@pytest.mark.parametrize("tokenizer,bins", [("bpt", 128), ("deepmesh", 512)])
def test_sequences_round_trip_and_follow_the_grammar(tokenizer, bins):
    for row in fixtures():
        v = np.array(row["vertices"], dtype=np.float32)
        f = np.array(row["faces"], dtype=np.int32)
        ids = np.asarray(eb.tokenize(v, f, tokenizer=tokenizer, bos_eos=True))
        check = eb.validate(ids, require_bos_eos=True, tokenizer=tokenizer)
        assert check["valid"], (row["name"], check)
        stats = eb.stats(v, f, tokenizer=tokenizer)
        assert stats["roundtrip_exact"], row["name"]
        dv, df = eb.detokenize(ids, tokenizer=tokenizer)
        assert len(df) == check["faces"], row["name"]
        # Decoded vertices sit at bin centres of [-1, 1].
        assert np.all(np.abs(dv) <= 1) and np.allclose((dv + 1) / 2 * bins - 0.5, np.round((dv + 1) / 2 * bins - 0.5), atol=1e-4)


@pytest.mark.parametrize("tokenizer", ["bpt", "deepmesh"])
def test_grammar_mask_allows_each_next_token_and_refuses_a_corruption(tokenizer):
    row = fixtures()[0]
    ids = np.asarray(eb.tokenize(np.array(row["vertices"], dtype=np.float32), np.array(row["faces"], dtype=np.int32),
                                 tokenizer=tokenizer, bos_eos=True))
    g = eb.PatchGrammar(tokenizer)
    assert g.vocabulary_size == COORD0 + {"bpt": 5120, "deepmesh": 4736}[tokenizer]
    for t in ids[:200]:
        mask = g.allowed()
        assert mask[t], t
        assert g.step(int(t))
    bad = ids.copy()
    bad[7] = g.vocabulary_size  # outside the vocabulary
    result = eb.validate(bad, tokenizer=tokenizer)
    assert not result["valid"] and result["error_index"] == 7 and "vocabulary" in result["reason"]
    with pytest.raises(ValueError):
        eb.PatchGrammar("meto")


def test_edgerunner_compact_round_trips_with_winding_and_its_grammar():
    total_tokens = total_faces = 0
    for row in fixtures():
        v = np.array(row["vertices"], dtype=np.float32)
        f = np.array(row["faces"], dtype=np.int32)
        ids = np.asarray(eb.tokenize(v, f, tokenizer="edgerunner-compact", bos_eos=True))
        check = eb.validate(ids, require_bos_eos=True, tokenizer="edgerunner-compact")
        assert check["valid"], (row["name"], check)
        stats = eb.stats(v, f, tokenizer="edgerunner-compact")
        assert stats["roundtrip_exact"] and stats["orientation_preserved"], row["name"]
        total_tokens += stats["tokens"]
        total_faces += stats["faces"]
        g = eb.CompactGrammar()
        assert g.vocabulary_size == 22534
        for t in ids[:60]:
            assert g.allowed()[t]
            assert g.step(int(t))
        bad = ids.copy()
        bad[3] = g.vocabulary_size
        assert eb.validate(bad, tokenizer="edgerunner-compact")["error_index"] == 3
    assert total_tokens < 2 * total_faces  # a vertex in about one token


@pytest.mark.parametrize("tokenizer", ["bpt", "deepmesh", "edgerunner-compact"])
def test_sampling_through_the_mask_always_decodes_within_the_face_bounds(tokenizer):
    """Random sequences drawn token by token from the allowed set (as a constrained sampler
    draws them, via the logits processor) never reach a dead end, always validate and decode,
    and end with a face count inside [min_faces, max_faces]."""
    rng = np.random.default_rng(3)
    processor = eb.EdgeRunnerLogitsProcessor(tokenizer=tokenizer, min_faces=3, max_faces=12)
    for _ in range(25):
        seq = [eb.BOS]
        while seq[-1] != eb.EOS:
            scores = processor(np.array([seq]), np.zeros((1, 23000), dtype=np.float32))[0]
            allowed = np.flatnonzero(np.isfinite(scores))
            assert len(allowed) > 0, ("a dead end", seq)
            # EOS once in a while, so sequences end before max_faces as well as at it
            seq.append(int(eb.EOS) if eb.EOS in allowed and rng.random() < 0.3 else int(rng.choice(allowed)))
        check = eb.validate(np.array(seq), require_bos_eos=True, tokenizer=tokenizer)
        assert check["valid"], (check, seq)
        assert 3 <= check["faces"] <= 12
        _, faces = eb.detokenize(np.array(seq), tokenizer=tokenizer)
        assert len(faces) == check["faces"]
