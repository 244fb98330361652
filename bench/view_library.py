#!/usr/bin/env python3
"""Writes the BVH files of the viewer benchmark's library (bench/view_bench.sh): COUNT files of FRAMES frames each,
made from real takes. File k is base take k mod B (B = the base takes given) with its frames repeated in order until
FRAMES are written, the root moved on the floor by (k * 37, k * 53) file units: the motion is the take's own, but
every file's bytes (and so its SHA-256, which import dedups by) differ, so all of them are imported.

Usage: bench/view_library.py OUT_DIR COUNT FRAMES BASE.bvh [BASE.bvh...]"""
import os
import sys


def read_bvh(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read().replace("\r\n", "\n")
    head, motion = text.split("\nMOTION\n", 1)
    lines = [line for line in motion.split("\n") if line.strip()]
    frame_time = next(line for line in lines[:3] if line.startswith("Frame Time:"))
    frames = [line.split() for line in lines if not line.startswith(("Frames:", "Frame Time:"))]
    # The root's first CHANNELS line says where its X and Z positions are among the frame's first values.
    channels = next(line.split() for line in head.split("\n") if line.strip().startswith("CHANNELS"))
    names = channels[2:]
    return head, frame_time, frames, names.index("Xposition"), names.index("Zposition")


def main():
    out_dir, count, frames_per_file, bases = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4:]
    os.makedirs(out_dir, exist_ok=True)
    takes = [read_bvh(path) for path in bases]
    for k in range(count):
        head, frame_time, frames, x, z = takes[k % len(takes)]
        dx, dz = k * 37.0, k * 53.0
        name = "%s-%03d.bvh" % (os.path.splitext(os.path.basename(bases[k % len(bases)]))[0], k)
        with open(os.path.join(out_dir, name), "w", encoding="utf-8") as out:
            out.write(head + "\nMOTION\nFrames: %d\n%s\n" % (frames_per_file, frame_time))
            for i in range(frames_per_file):
                values = list(frames[i % len(frames)])
                values[x] = "%.4f" % (float(values[x]) + dx)
                values[z] = "%.4f" % (float(values[z]) + dz)
                out.write(" ".join(values) + "\n")


if __name__ == "__main__":
    main()
