"""edgebench: EdgeRunner-family mesh tokenizers, grammar and shard reading for PyTorch trainers.

    import edgebench
    tokens = edgebench.tokenize(vertices, faces)            # int16 EdgeRunner model ids
    vertices, faces = edgebench.detokenize(tokens)         # ValueError names the first bad token
    g = edgebench.Grammar(); g.step(edgebench.BOS); g.allowed()   # (518,) bool
    edgebench.tokenize(v, f, tokenizer="bpt")               # also deepmesh, amt, meto, ...; PatchGrammar("bpt") masks theirs
    processor = edgebench.EdgeRunnerLogitsProcessor()      # masks logits while sampling
    for sample in edgebench.read_shards("out"): ...        # a prep or merge output folder
    edgebench.chamfer((v1, f1), (v2, f2), preset="ndc100k")   # named metric presets (docs/METRICS.md)
    edgebench.set_metrics(generated, references)           # COV, MMD, 1-NNA, JSD as PointFlow defines them

The C++ core releases the GIL in every long call.
"""
import glob
import io
import json
import os
import tarfile

import numpy as np

from ._core import __version__
from ._core import (B, BOS, COORD0, EOS, N, P, PAD, VOCABULARY_SIZE, CompactGrammar, Grammar, PatchGrammar, batch_allowed, chamfer, detokenize,
                    face_count_bucket, face_count_bucket_range, load_mesh, sample_points, set_metrics, stats, tokenize,
                    validate)

__all__ = ["__version__", "B", "BOS", "COORD0", "EOS", "N", "P", "PAD", "VOCABULARY_SIZE", "CompactGrammar", "Grammar", "PatchGrammar", "batch_allowed", "chamfer",
           "detokenize", "face_count_bucket", "face_count_bucket_range", "load_mesh", "sample_points", "set_metrics", "stats", "tokenize", "validate", "EdgeRunnerLogitsProcessor",
           "read_shards"]


class EdgeRunnerLogitsProcessor:
    """Constrained sampling: sets the logits of tokens the grammar forbids to -inf.

    Call it like a Hugging Face LogitsProcessor: ``scores = processor(input_ids, scores)`` with
    input_ids (batch, length) and scores (batch, vocabulary); numpy arrays or torch tensors.
    Sequences are read from their first BOS on, so left padding or a condition prefix is fine.
    The vocabulary may be larger than the grammar's (extra ids are forbidden).
    ``min_faces`` keeps EOS masked until that many faces are complete (so no empty mesh);
    ``max_faces`` forces EOS once that many are; ``face_count_bucket_range(b)`` gives both for
    the paper's face-count condition bucket b. ``tokenizer`` picks the grammar: EdgeRunner's
    (default; edgerunner, meto, edgerunner-opt), or that of ``bpt``, ``deepmesh`` or
    ``edgerunner-compact`` (their vocabularies; ``bins`` is then ignored).
    """

    def __init__(self, bins=512, min_faces=0, max_faces=None, tokenizer="edgerunner"):
        batch_allowed([], bins, min_faces, max_faces, tokenizer)  # checks the bounds and the name now, not at the first call
        self.bins = bins
        self.min_faces = min_faces
        self.max_faces = max_faces
        self.tokenizer = tokenizer

    def __call__(self, input_ids, scores):
        ids = input_ids.detach().cpu().numpy() if hasattr(input_ids, "detach") else np.asarray(input_ids)
        prefixes = []
        for row in ids.reshape(ids.shape[0], -1):
            starts = np.flatnonzero(row == BOS)
            prefixes.append(np.ascontiguousarray(row[starts[0]:] if len(starts) else row[:0], dtype=np.int64))
        allowed = batch_allowed(prefixes, self.bins, self.min_faces, self.max_faces, self.tokenizer)
        vocabulary = scores.shape[-1]
        mask = np.zeros((len(prefixes), vocabulary), dtype=bool)
        width = min(vocabulary, allowed.shape[1])
        mask[:, :width] = allowed[:, :width]
        if hasattr(scores, "masked_fill"):  # torch
            import torch
            forbid = torch.from_numpy(~mask).to(scores.device)
            return scores.masked_fill(forbid, float("-inf"))
        out = np.array(scores, dtype=np.result_type(scores, np.float32), copy=True)
        out[~mask] = -np.inf
        return out


def _shard_in(folder, name):
    """`folder`/`name` for a shard index.json lists: a plain file name that stays inside the folder
    (an index.json naming ../x, /etc/passwd or a symlink leading out is not followed)."""
    if not isinstance(name, str) or not name or name in (".", "..") or "/" in name or "\\" in name or "\0" in name:
        raise ValueError(f"{folder}/index.json names the shard {name!r}, not a file name in that folder")
    path = os.path.join(folder, name)
    inside = os.path.realpath(folder)
    if os.path.commonpath([inside, os.path.realpath(path)]) != inside:
        raise ValueError(f"{path}: a symlink leading out of {folder} (refused)")
    return path


def _shard_paths(source):
    """The shard files of `source`: a folder's index.json list, or the given paths/glob, checked
    against the index.json beside them (a stray shard-*.tar must not join a training set)."""
    if isinstance(source, (str, os.PathLike)) and os.path.isdir(source):
        index_path = os.path.join(source, "index.json")
        if not os.path.exists(index_path):
            raise ValueError(f"{source}: no index.json (not a finished prep or merge output; resume the run)")
        with open(index_path) as f:
            names = [s["name"] for s in json.load(f)["shards"]]
        return [_shard_in(source, name) for name in names]
    if isinstance(source, (str, os.PathLike)):
        paths = sorted(glob.glob(os.fspath(source)))
        if not paths:
            raise ValueError(f"{source}: matches no shard file")
    else:
        paths = [os.fspath(p) for p in source]
    listed = {}
    for path in paths:
        folder = os.path.dirname(os.path.abspath(path))
        if folder not in listed:
            index_path = os.path.join(folder, "index.json")
            listed[folder] = None
            if os.path.exists(index_path):
                with open(index_path) as f:
                    listed[folder] = {s["name"] for s in json.load(f)["shards"]}
    strays = [p for p in paths if listed[os.path.dirname(os.path.abspath(p))] is not None
              and os.path.basename(p) not in listed[os.path.dirname(os.path.abspath(p))]]
    if strays:
        raise ValueError(f"{strays[0]} (and {len(strays) - 1} more) not listed in the index.json beside it: "
                         "not part of that output; read the folder instead (read_shards(FOLDER))")
    return paths


def read_shards(source):
    """Yields one dict per sample of `edgebench prep` shards (plain tarfile + numpy).

    Keys: "key", "tokens" (int16), "points" (float32 N x 6), "meta" (the sample's JSON),
    "metadata" (the input's manifest columns and joined metadata: caption, license, ...; {} when
    it has none; the same as meta["metadata"]) and, when present, "mesh_ply" (bytes). `source`
    is a prep or merge output folder (the shards its index.json lists: the documented way), or a
    path, a glob, or a list of paths of shard files; a file that the index.json beside it does
    not list raises ValueError.
    """
    paths = _shard_paths(source)
    for path in paths:
        with tarfile.open(path) as tar:
            sample, current = {}, None
            for member in tar:
                if not member.isfile():
                    continue
                key, field = member.name.split(".", 1)
                if key != current and sample:
                    yield sample
                    sample = {}
                current = key
                data = tar.extractfile(member).read()
                sample["key"] = key
                if field == "tokens.npy":
                    sample["tokens"] = np.load(io.BytesIO(data))
                elif field == "points.npy":
                    sample["points"] = np.load(io.BytesIO(data))
                elif field == "json":
                    sample["meta"] = json.loads(data)
                    sample["metadata"] = sample["meta"].get("metadata", {})
                elif field == "mesh.ply":
                    sample["mesh_ply"] = data
            if sample:
                yield sample
