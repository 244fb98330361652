#!/usr/bin/env python3
"""Writes a C3D file's markers as Qualisys Track Manager's 3-D TSV export, for the TSV reader's tests and seeds.

  c3d_to_qtm_tsv.py IN.c3d OUT.tsv [--first F] [--count N] [--markers M] [--no-columns] [--missing empty|zero|nan]
                    [--crlf]

Frames F to F+N-1 (0-based in the file), the first M markers; millimetres with three decimals, Z up, as stored.
With the Frame and Time columns and their column line (QTM 2.x and later), or with --no-columns neither (older QTM).
A sample whose residual word is negative is written as empty fields (QTM), 0.000 0.000 0.000 (older QTM) or NaN.
NO_OF_CAMERAS, DESCRIPTION and TIME_STAMP are not in a C3D: they are written as 0, '--' and '--'.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from c3d_inspect import C3d  # noqa: E402


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('c3d')
    parser.add_argument('tsv')
    parser.add_argument('--first', type=int, default=0)
    parser.add_argument('--count', type=int)
    parser.add_argument('--markers', type=int)
    parser.add_argument('--no-columns', action='store_true')
    parser.add_argument('--missing', choices=['empty', 'zero', 'nan'], default='empty')
    parser.add_argument('--crlf', action='store_true')
    args = parser.parse_args()

    c3d = C3d(args.c3d)
    labels = c3d.labels()[:args.markers]
    _, _, _, _, frames = c3d.layout()
    count = args.count if args.count is not None else frames - args.first
    rate = c3d.values('POINT', 'RATE')[0]
    first_number = c3d.header_word(4) + args.first
    analog = c3d.values('ANALOG', 'USED')[0] if ('ANALOG', 'USED') in c3d.params else 0
    analog_rate = c3d.values('ANALOG', 'RATE')[0] if ('ANALOG', 'RATE') in c3d.params else 0
    gap = {'empty': ['', '', ''], 'zero': ['0.000'] * 3, 'nan': ['NaN'] * 3}[args.missing]

    lines = [f'NO_OF_FRAMES\t{count}', 'NO_OF_CAMERAS\t0', f'NO_OF_MARKERS\t{len(labels)}', f'FREQUENCY\t{rate:g}',
             f'NO_OF_ANALOG\t{analog}', f'ANALOG_FREQUENCY\t{analog_rate:g}', 'DESCRIPTION\t--', 'TIME_STAMP\t--',
             'DATA_INCLUDED\t3D', 'MARKER_NAMES\t' + '\t'.join(labels),
             'TRAJECTORY_TYPES\t' + '\t'.join(['Measured'] * len(labels))]
    if not args.no_columns:
        lines.append('\t'.join(['Frame', 'Time'] + [f'{label} {axis}' for label in labels for axis in 'XYZ']))
    for f in range(args.first, args.first + count):
        fields = [] if args.no_columns else [str(first_number + f - args.first), f'{(first_number + f - args.first - 1) / rate:.5f}']
        for m in range(len(labels)):
            x, y, z, residual = c3d.sample(f, m)
            fields += gap if residual < 0 else [f'{x:.3f}', f'{y:.3f}', f'{z:.3f}']
        lines.append('\t'.join(fields))
    newline = '\r\n' if args.crlf else '\n'
    with open(args.tsv, 'w', newline='') as out:
        out.write(newline.join(lines) + newline)


if __name__ == '__main__':
    main()
