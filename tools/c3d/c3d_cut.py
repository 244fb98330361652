#!/usr/bin/env python3
"""Writes the first N frames of an Intel C3D file with float data as a C3D file of its own (a small fuzz seed):
the header's last frame, POINT:FRAMES and POINT:LONG_FRAMES (where present) say N, the rest is copied unchanged.

  c3d_cut.py IN.c3d OUT.c3d N
"""
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from c3d_inspect import C3d  # noqa: E402


def main(argv):
    source, target, frames = argv[1], argv[2], int(argv[3])
    c3d = C3d(source)
    _, _, data, frame_bytes, held = c3d.layout()
    assert c3d.processor == 84 and frames <= held
    out = bytearray(c3d.bytes[:data + frames * frame_bytes])
    out[8:10] = struct.pack('<H', c3d.header_word(4) + frames - 1)
    if ('POINT', 'FRAMES') in c3d.params:
        offset = c3d.params[('POINT', 'FRAMES')][3]
        out[offset:offset + 2] = struct.pack('<H', frames)
    if ('POINT', 'LONG_FRAMES') in c3d.params:
        offset = c3d.params[('POINT', 'LONG_FRAMES')][3]
        out[offset:offset + 4] = struct.pack('<f', frames)
    open(target, 'wb').write(bytes(out))


if __name__ == '__main__':
    main(sys.argv)
