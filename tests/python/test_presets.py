"""Each metric preset against a small independent re-implementation of its published script.

The re-implementations below follow the scripts' text (numpy + scipy), not edgebench's code:
  ndc100k: NDC eval_cd_nc_f1_ecd_ef1.py, with the ground truth normalized as
           data_preprocessing/simplify_obj.py does (box centre, divided by the box diagonal);
  mav2:    MeshAnythingV2 meshanything_train/eval_cond_gpt.py (calc_chamfer_loss), the reference
           normalized as meshanything_train/loop_set_256.py does, the prediction not at all;
  bpt:     BPT metrics.py (point_cloud_utils' chamfer and Hausdorff) on utils.py's sample_pc,
           which normalizes every mesh into [-0.95, 0.95] (apply_normalize).
Sampling is not part of the comparison (trimesh's random stream is not reproducible here):
edgebench returns the samples it scored (return_samples=True) and each re-implementation scores
those same points, after checking edgebench used the map the script would have. Everything else
(maps, distances, squared or not, thresholds, the no-edge rules, what is averaged) must agree to
1e-9 relative.
"""
import os
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

import edgebench as eb

CORPUS = Path(os.environ.get("EDGEBENCH_CORPUS", ".cache/corpus"))


# --- the published rules, re-implemented -----------------------------------------------------

def box_frame(v, half):
    """Centre of the box, longest side 2 * half (loop_set_256.py: half 0.5; BPT apply_normalize: 0.95)."""
    lo, hi = v.min(0), v.max(0)
    return (lo + hi) / 2, 2 * half / (hi - lo).max()


def diagonal_frame(v):
    """simplify_obj.py: centre of the box, divided by the box diagonal."""
    lo, hi = v.min(0), v.max(0)
    return (lo + hi) / 2, 1 / np.sqrt(((hi - lo) ** 2).sum())


def ndc_edge_points(points, normals):
    """A point whose neighbours within 0.004 (inclusive, as query_radius) include one with |n.n'| < 0.2."""
    pairs = cKDTree(points).query_pairs(0.004, output_type="ndarray")
    flags = np.zeros(len(points), bool)
    if len(pairs):
        sharp = np.abs((normals[pairs[:, 0]] * normals[pairs[:, 1]]).sum(1)) < 0.2
        flags[pairs[sharp, 0]] = True
        flags[pairs[sharp, 1]] = True
    return points[flags]


def ndc_script(pred, gt):
    """eval_cd_nc_f1_ecd_ef1.py on (n, 6) arrays already in the ground truth's frame."""
    pp, pn, gp, gn = pred[:, :3], pred[:, 3:], gt[:, :3], gt[:, 3:]
    dist, inds = cKDTree(pp).query(gp, k=1)
    recall = np.mean(dist < 0.003)
    gt2pred_cd = np.mean(dist ** 2)
    gt2pred_nc = np.mean(np.abs((gn * pn[inds]).sum(1)))
    dist, inds = cKDTree(gp).query(pp, k=1)
    precision = np.mean(dist < 0.003)
    pred2gt_cd = np.mean(dist ** 2)
    pred2gt_nc = np.mean(np.abs((pn * gn[inds]).sum(1)))
    f1 = 2 * recall * precision / (recall + precision) if recall + precision > 0 else 0.0
    ge, pe = ndc_edge_points(gp, gn), ndc_edge_points(pp, pn)
    if len(pe) == 0:
        pe = np.zeros([486, 3])
    if len(ge) == 0:
        ecd, ef1 = 0.0, 1.0
    else:
        dist, _ = cKDTree(pe).query(ge, k=1)
        erecall, gt2pred_ecd = np.mean(dist < 0.005), np.mean(dist ** 2)
        dist, _ = cKDTree(ge).query(pe, k=1)
        eprecision, pred2gt_ecd = np.mean(dist < 0.005), np.mean(dist ** 2)
        ecd = gt2pred_ecd + pred2gt_ecd
        ef1 = 2 * erecall * eprecision / (erecall + eprecision) if erecall + eprecision > 0 else 0.0
    return {"chamfer": gt2pred_cd + pred2gt_cd, "normal_consistency": (gt2pred_nc + pred2gt_nc) / 2, "fscore": f1,
            "precision": precision, "recall": recall, "ecd": ecd, "ef1": ef1}


def mav2_script(gen, gt):
    """calc_chamfer_loss(gt_points, gen_points): L2, mean of each direction's minimum, summed."""
    d1, _ = cKDTree(gen[:, :3]).query(gt[:, :3], k=1)
    d2, _ = cKDTree(gt[:, :3]).query(gen[:, :3], k=1)
    return {"chamfer": d1.mean() + d2.mean()}


def bpt_script(sample, ref):
    """pcu.chamfer_distance (mean L2 both ways, summed) and pcu.hausdorff_distance (max of both)."""
    d1, _ = cKDTree(ref[:, :3]).query(sample[:, :3], k=1)
    d2, _ = cKDTree(sample[:, :3]).query(ref[:, :3], k=1)
    return {"chamfer": d1.mean() + d2.mean(), "hausdorff": max(d1.max(), d2.max())}


SCRIPTS = {"ndc100k": ndc_script, "mav2": mav2_script, "bpt": bpt_script}
POINTS = {"ndc100k": 100000, "mav2": 10000, "bpt": 1024}


def expected_maps(preset, pred_v, ref_v):
    if preset == "ndc100k":
        ref = diagonal_frame(ref_v)
        return ref, ref              # the prediction is in the ground truth's frame: the same map
    if preset == "mav2":
        return (np.zeros(3), 1.0), box_frame(ref_v, 0.5)   # the prediction is not re-normalized
    return box_frame(pred_v, 0.95), box_frame(ref_v, 0.95)


# --- inputs ------------------------------------------------------------------------------------

def box(lo, hi):
    v = np.array([[x, y, z] for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])], np.float64)
    f = np.array([[0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4], [2, 6, 7], [2, 7, 3],
                  [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5]], np.int32)
    return v, f


def sphere(rings=40, segments=60, radius=0.45):
    verts = [[0, 0, radius]]
    for i in range(1, rings):
        t = np.pi * i / rings
        for j in range(segments):
            p = 2 * np.pi * j / segments
            verts.append([radius * np.sin(t) * np.cos(p), radius * np.sin(t) * np.sin(p), radius * np.cos(t)])
    verts.append([0, 0, -radius])
    faces, ring = [], lambda i, j: 1 + (i - 1) * segments + j % segments
    for j in range(segments):
        faces.append([0, ring(1, j), ring(1, j + 1)])
        faces.append([len(verts) - 1, ring(rings - 1, j + 1), ring(rings - 1, j)])
    for i in range(1, rings - 1):
        for j in range(segments):
            faces.append([ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)])
            faces.append([ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)])
    return np.array(verts, np.float64), np.array(faces, np.int32)


def corpus_mesh():
    files = sorted(CORPUS.rglob("*.obj")) if CORPUS.is_dir() else []
    for path in files:
        v, f = eb.load_mesh(str(path))
        if 300 <= len(f) <= 3000:
            return v.astype(np.float64), f
    pytest.skip("development corpus missing: run scripts/fetch-corpus.sh")


def cases():
    ref_box = box([-0.2, 0.1, 0.3], [0.6, 0.5, 0.9])
    yield "box vs scaled, shifted box", (ref_box[0] * 0.7 + [0.2, 0, 0], ref_box[1]), ref_box
    yield "sphere (no edge points) vs box", sphere(), box([-0.3, -0.3, -0.3], [0.3, 0.3, 0.3])
    yield "box vs sphere (reference without edge points)", box([-0.3, -0.3, -0.3], [0.3, 0.3, 0.3]), sphere()
    v, f = corpus_mesh()
    rng = np.random.default_rng(7)
    noisy = v + rng.normal(0, 0.002 * np.ptp(v, 0).max(), v.shape)
    yield "corpus mesh vs noisy copy", (noisy, f), (v, f)


def relative(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


@pytest.mark.parametrize("preset", ["ndc100k", "mav2", "bpt"])
def test_each_preset_matches_its_published_script(preset):
    for name, pred, ref in cases():
        r = eb.chamfer(pred, ref, preset=preset, seed=3, return_samples=True)
        assert r["samples_a"].shape == (POINTS[preset], 6) and r["samples_b"].shape == (POINTS[preset], 6)
        (pc, ps), (rc, rs) = expected_maps(preset, pred[0].astype(np.float32).astype(np.float64),
                                           ref[0].astype(np.float32).astype(np.float64))
        for got, (c, s) in ((r["normalization_a"], (pc, ps)), (r["normalization_b"], (rc, rs))):
            assert np.allclose(got["center"], c, rtol=0, atol=1e-12 * max(1, np.abs(c).max())), name
            assert relative(got["scale"], s) < 1e-12, name
        want = SCRIPTS[preset](r["samples_a"].astype(np.float64), r["samples_b"].astype(np.float64))
        for metric, value in want.items():
            assert relative(r[metric], value) < 1e-9 or abs(r[metric] - value) < 1e-15, (name, metric, r[metric], value)


def test_a_scaled_or_shifted_copy_scores_worse_where_the_protocol_penalizes_it():
    v, f = box([-0.2, 0.1, 0.3], [0.6, 0.5, 0.9])
    # mav2 takes the prediction as given, in its [-0.5, 0.5] frame: put the reference's copy there.
    c, s = box_frame(v, 0.5)
    in_frame = (v - c) * s
    for preset, perfect in (("ndc100k", v), ("mav2", in_frame)):
        exact = eb.chamfer((perfect, f), (v, f), preset=preset, seed=1)["chamfer"]
        for copy in (perfect * 0.7, perfect + [0.2, 0, 0]):
            moved = eb.chamfer((copy, f), (v, f), preset=preset, seed=1)
            assert moved["chamfer"] > 3 * exact, preset   # sampling noise alone is `exact`
            aligned = eb.chamfer((copy, f), (v, f), preset=preset, seed=1, align="bbox")
            assert aligned["chamfer"] == pytest.approx(exact, rel=1e-4), preset
    # BPT's script normalizes every mesh (utils.py sample_pc -> apply_normalize): scale and offset
    # are invisible to it, and edgebench says so instead of penalizing them.
    exact = eb.chamfer((v, f), (v, f), preset="bpt", seed=1)["chamfer"]
    assert eb.chamfer((v * 0.7 + 0.2, f), (v, f), preset="bpt", seed=1)["chamfer"] == pytest.approx(exact, rel=1e-4)


def test_the_result_states_what_it_used():
    v, f = box([0, 0, 0], [1, 2, 3])
    r = eb.chamfer((v, f), (v, f), preset="mav2", points=500, align="bbox")
    assert r["align"] == "bbox" and r["points"] == 500 and r["points_a"] == 500
    assert r["normalization_b"]["scale"] == pytest.approx(1 / 3)
    with pytest.raises(ValueError, match="align"):
        eb.chamfer((v, f), (v, f), align="unit")
