#!/usr/bin/env python3
"""OpenCV reference for vision's speed (kept outside CI; needs numpy and
opencv-python-headless from PyPI).

Times, on the same frames as `robosoccer bench --vision` (written by
`robosoccer vision render --seed 7 --count 30 --out DIR`), the classic pipeline
vision replaces: cvtColor to YUV, inRange for each of the four colour boxes, and
connectedComponentsWithStats on each mask; and, in the same run, one copy of each
frame, the reference all figures are given against.

    python3 opencv_reference.py DIR [--config calibration.toml] [--rounds 20]
"""
import argparse, glob, json, os, sys, time

import cv2
import numpy as np

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None

DEFAULT_BOXES = {
    "ball": ([90, 30, 170], [210, 95, 235]),
    "blue": ([35, 168, 60], [135, 245, 118]),
    "yellow": ([130, 0, 125], [255, 85, 172]),
    "pink": ([95, 128, 166], [215, 178, 220]),
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--config")
    ap.add_argument("--rounds", type=int, default=20)
    args = ap.parse_args()
    boxes = dict(DEFAULT_BOXES)
    if args.config and tomllib:
        with open(args.config, "rb") as f:
            colors = tomllib.load(f).get("colors", {})
        for k, v in colors.items():
            boxes[k] = (v["yuv_min"], v["yuv_max"])
    paths = sorted(glob.glob(os.path.join(args.dir, "*.png")))
    if not paths:
        sys.exit(f"error: {args.dir}: no PNG frames")
    frames = [cv2.cvtColor(cv2.imread(p, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB) for p in paths]
    cv2.setNumThreads(1)
    lo_hi = [(np.array(lo, np.uint8), np.array(hi, np.uint8)) for lo, hi in boxes.values()]

    def pipeline(rgb):
        yuv = cv2.cvtColor(rgb, cv2.COLOR_RGB2YUV)
        found = 0
        for lo, hi in lo_hi:
            mask = cv2.inRange(yuv, lo, hi)
            n, _, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=4)
            found += n
        return found

    def timed(f):
        best = float("inf")
        for _ in range(3):
            t = time.perf_counter()
            for _ in range(args.rounds):
                for fr in frames:
                    f(fr)
            best = min(best, (time.perf_counter() - t) / (args.rounds * len(frames)))
        return best * 1000.0

    out = np.empty_like(frames[0])
    copy_ms = timed(lambda fr: np.copyto(out, fr))
    opencv_ms = timed(pipeline)
    print(json.dumps({
        "frames": len(frames),
        "frame_bytes": int(frames[0].nbytes),
        "copy_ms": copy_ms,
        "opencv_ms": opencv_ms,
        "opencv_per_copy": opencv_ms / copy_ms,
        "opencv_version": cv2.__version__,
    }))


if __name__ == "__main__":
    main()
