#!/usr/bin/env python3
"""Reads a C3D file with nothing but the standard library, apart from the C++ reader (motion/c3d.cpp), to check it.

  c3d_inspect.py params FILE             every parameter: GROUP:NAME, type, dimensions, offset, values
  c3d_inspect.py points FILE F,M ...     the raw stored samples (x, y, z, residual word) of frame F, marker M (0-based)
  c3d_inspect.py missing FILE            the samples whose residual word is negative, per marker
  c3d_inspect.py heights FILE            per marker, the lowest and median Z (the up axis) of its measured samples

Intel (84) and MIPS (86) files with float data, as the files in data/c3d are.
"""
import struct
import sys


class C3d:
    def __init__(self, path):
        self.bytes = open(path, 'rb').read()
        b = self.bytes
        start = (b[0] - 1) * 512
        self.processor = b[start + 3]
        self.order = '>' if self.processor == 86 else '<'
        self.groups = {}
        self.params = {}  # (GROUP, NAME) -> (type, dims, data bytes, offset)
        pending = []
        at = start + 4
        end = start + b[start + 2] * 512
        while at + 2 <= end:
            length = abs(struct.unpack('b', b[at:at + 1])[0])
            gid = struct.unpack('b', b[at + 1:at + 2])[0]
            if length == 0 or gid == 0:
                break
            name = b[at + 2:at + 2 + length].decode('latin-1').upper()
            link_at = at + 2 + length
            link = struct.unpack(self.order + 'h', b[link_at:link_at + 2])[0]
            if gid < 0:
                self.groups[-gid] = name
            else:
                ptype = struct.unpack('b', b[link_at + 2:link_at + 3])[0]
                ndims = b[link_at + 3]
                dims = list(b[link_at + 4:link_at + 4 + ndims])
                count = 1
                for d in dims:
                    count *= d
                data_at = link_at + 4 + ndims
                pending.append((gid, name, ptype, dims, b[data_at:data_at + abs(ptype) * count], data_at))
            if link == 0:
                break
            at = link_at + link
        for gid, name, ptype, dims, data, offset in pending:
            self.params[(self.groups.get(gid, '?'), name)] = (ptype, dims, data, offset)

    def values(self, group, name):
        ptype, dims, data, _ = self.params[(group, name)]
        if ptype == -1:
            if len(dims) >= 2 and dims[0] > 0:
                w = dims[0]
                return [data[i:i + w].decode('latin-1').strip() for i in range(0, len(data), w)]
            return [data.decode('latin-1').strip()]
        code = {1: 'B', 2: 'h', 4: 'f'}[ptype]
        return list(struct.unpack(self.order + code * (len(data) // abs(ptype)), data))

    def header_word(self, word):
        return struct.unpack(self.order + 'H', self.bytes[2 * (word - 1):2 * word])[0]

    def layout(self):
        points = self.values('POINT', 'USED')[0]
        scale = self.values('POINT', 'SCALE')[0]
        start = self.values('POINT', 'DATA_START')[0]
        word = 4 if scale < 0 else 2
        frame_bytes = (4 * points + self.header_word(3)) * word
        frames = (len(self.bytes) - (start - 1) * 512) // frame_bytes
        return points, scale, (start - 1) * 512, frame_bytes, frames

    def labels(self):
        points = self.values('POINT', 'USED')[0]
        return self.values('POINT', 'LABELS')[:points]

    def sample(self, frame, marker):
        points, scale, data, frame_bytes, _ = self.layout()
        at = data + frame * frame_bytes + marker * 4 * (4 if scale < 0 else 2)
        if scale < 0:
            return struct.unpack(self.order + '4f', self.bytes[at:at + 16])
        return tuple(v * (scale if k < 3 else 1) for k, v in enumerate(struct.unpack(self.order + '4h', self.bytes[at:at + 8])))


def main(argv):
    command, path = argv[1], argv[2]
    c3d = C3d(path)
    if command == 'params':
        print('processor', c3d.processor, 'bytes', len(c3d.bytes))
        for (group, name), (ptype, dims, _, offset) in c3d.params.items():
            print(f'{group}:{name} type {ptype} dims {dims} at {offset}: {str(c3d.values(group, name))[:200]}')
    elif command == 'points':
        labels = c3d.labels()
        scale = c3d.values('POINT', 'SCALE')[0]
        for spec in argv[3:]:
            frame, marker = map(int, spec.split(','))
            x, y, z, residual = c3d.sample(frame, marker)
            word = int(residual)
            print(f'frame {frame} marker {marker} {labels[marker]}: {x!r} {y!r} {z!r} residual word {residual!r}'
                  f' (residual {(word & 0xff) * abs(scale)!r}, cameras {(word >> 8) & 0x7f:#x})')
    elif command == 'missing':
        labels = c3d.labels()
        _, _, _, _, frames = c3d.layout()
        per_marker = {}
        for f in range(frames):
            for m in range(len(labels)):
                if c3d.sample(f, m)[3] < 0:
                    per_marker.setdefault(labels[m], []).append(f)
        print('missing samples', sum(len(v) for v in per_marker.values()))
        for label, missing in per_marker.items():
            print(f'{label}: {len(missing)} frames, first {missing[:5]}')
    elif command == 'heights':
        labels = c3d.labels()
        _, _, _, _, frames = c3d.layout()
        for m, label in enumerate(labels):
            z = sorted(c3d.sample(f, m)[2] for f in range(frames) if c3d.sample(f, m)[3] >= 0)
            if z:
                print(f'{label}: lowest {z[0]:.2f} median {z[len(z) // 2]:.2f} highest {z[-1]:.2f}')


if __name__ == '__main__':
    main(sys.argv)
