#!/usr/bin/env python3
"""Writes the small seed inputs of the fuzz targets from the real files in data/ (run from anywhere).

Seeds are short on purpose: a fuzzer mutates small inputs much faster. The native JSON seed
(native_json/walk_turn.json) is hand-written, not made here; the other score targets start from data/laban.
"""
import pathlib

root = pathlib.Path(__file__).resolve().parents[2]
data = root / "data"
out = pathlib.Path(__file__).resolve().parent


def head_frames(amc_text, frames):
    """The AMC header and its first `frames` frames."""
    lines = amc_text.replace("\r\n", "\n").split("\n")
    kept, seen = [], 0
    for line in lines:
        if line.strip().isdigit():
            seen += 1
            if seen > frames:
                break
        kept.append(line)
    return "\n".join(kept) + "\n"


def write(folder, name, text):
    (out / folder / name).write_bytes(text.encode("latin-1"))


for asf, amc, name in [("cmu86/86.asf", "cmu86/86_01.amc", "cmu86_3frames"),
                       ("hdm05/HDM_bd.asf", "hdm05/HDM_bd_03-03_01_120.amc", "hdm05_3frames")]:
    asf_text = (data / "amc" / asf).read_bytes().decode("latin-1")
    amc_text = (data / "amc" / amc).read_bytes().decode("latin-1")
    write("asf_amc", name + ".txt", asf_text + "\n%%AMC%%\n" + head_frames(amc_text, 3))

bvh = (data / "bvh/cmu05/005_02.bvh").read_bytes().decode("latin-1").replace("\r\n", "\n")
header, motion = bvh.split("MOTION\n", 1)
frames = motion.split("\n")[2:5]
write("bvh", "cmu05_3frames.bvh", header + "MOTION\nFrames: 3\nFrame Time: 0.008333\n" + "\n".join(frames) + "\n")

for csv in ["Ges01_wavehand.csv"]:
    lines = (data / "laban/labanotationsuite/kinect" / csv).read_bytes().decode("latin-1").splitlines()
    write("kinect_csv", "ges01_20frames.csv", "\n".join(lines[:20]) + "\n")

write("manifest", "basic.csv", "path,dance,performer,date,tags\nwalk.bvh,Walk,Ann,2024-01-02,\"a, b\"\n")
write("manifest", "bom_upper.csv", "\ufeffPATH,Dance,Licence\r\n86_01.amc,\"Walk \"\"one\"\"\",CC0\r\n".encode("utf-8").decode("latin-1"))
write("manifest", "asf_column.csv", "path,asf,unit,notes\namc/86_01.amc,amc/86.asf,cm,\"two\nlines\"\n")
