#!/usr/bin/python3
"""PSNR of edgebench's studio views against Blender's renders of the same scene.

Usage: bench/render_psnr.py EDGEBENCH_OBJECT_FOLDER BLENDER_FOLDER [--index INDEX_JSON]

EDGEBENCH_OBJECT_FOLDER holds NNNNN.png from `edgebench render --shading studio`; BLENDER_FOLDER
the linear RGBA NNNNN.exr that bench/blender_views.py STUDIO wrote from the same cameras. The
Blender colour gets edgebench's tone curve (exposure, white point from index.json, then sRGB),
both images are compared as sRGB values in [0, 1] on the pixels both cover fully (edgebench's
alpha 255, Blender's >= 0.999: silhouettes are left out, where the two filters differ), and the
PSNR is printed per view and pooled over all views (the mean squared error of every compared
pixel). Needs Debian's python3-opencv and python3-numpy.
"""
import argparse
import glob
import json
import math
import os
import sys

os.environ.setdefault("OPENCV_IO_ENABLE_OPENEXR", "1")
import cv2  # noqa: E402
import numpy as np  # noqa: E402


def tone(x, exposure, white):
    x = np.maximum(x * exposure, 0.0)
    return np.minimum(x * (1 + x / (white * white)) / (1 + x), 1.0)


def srgb(c):
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("edgebench")
    parser.add_argument("blender")
    parser.add_argument("--index", help="the render's index.json (default: EDGEBENCH_OBJECT_FOLDER/../index.json)")
    a = parser.parse_args()
    index = a.index or os.path.join(a.edgebench, os.pardir, "index.json")
    lights = json.load(open(index))["options"]["lights"]
    total_error, total_pixels, rows = 0.0, 0, []
    for exr in sorted(glob.glob(os.path.join(a.blender, "[0-9]" * 5 + ".exr"))):
        view = os.path.basename(exr)[:-4]
        png = os.path.join(a.edgebench, view + ".png")
        ours = cv2.imread(png, cv2.IMREAD_UNCHANGED)
        theirs = cv2.imread(exr, cv2.IMREAD_UNCHANGED)
        if ours is None or theirs is None or ours.shape[:2] != theirs.shape[:2] or theirs.shape[2] != 4:
            sys.exit(f"render_psnr: {png} or {exr} unreadable, or of another size")
        ours = ours.astype(np.float64) / 255.0  # BGRA
        theirs = theirs.astype(np.float64)
        mask = (ours[..., 3] == 1.0) & (theirs[..., 3] >= 0.999)
        pixels = int(mask.sum())
        if pixels == 0:
            rows.append((view, 0, float("nan")))
            continue
        reference = srgb(tone(theirs[..., :3] / np.maximum(theirs[..., 3:4], 1e-6), lights["exposure"], lights["white"]))
        error = float(((ours[..., :3][mask] - reference[mask]) ** 2).sum()) / 3
        total_error += error
        total_pixels += pixels
        rows.append((view, pixels, 10 * math.log10(pixels / max(error, 1e-30))))
    if not rows:
        sys.exit(f"render_psnr: no NNNNN.exr in {a.blender}")
    for view, pixels, psnr in rows:
        print(f"{view}: {pixels:7d} px  PSNR {psnr:6.2f} dB")
    values = sorted(p for _, _, p in rows if not math.isnan(p))
    pooled = 10 * math.log10(total_pixels / max(total_error, 1e-30)) if total_pixels else float("nan")
    print(f"views {len(rows)}, pixels {total_pixels}, PSNR pooled {pooled:.2f} dB, median {values[len(values) // 2]:.2f}, "
          f"min {values[0]:.2f} dB")


if __name__ == "__main__":
    main()
