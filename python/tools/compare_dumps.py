#!/usr/bin/env python3
"""Compares the raw-double dumps of two `network_scale --dump PREFIX` runs (issue 16.6:
results of a new build against a baseline build, where the bits may differ).

    compare_dumps.py PREFIX_A PREFIX_B

For every PREFIX_A.<what>.bin with a partner PREFIX_B.<what>.bin prints
max |a - b| / max |a| and the 2-norm ratio |a - b| / |a|; exits 1 if a pair differs in
length or holds a non-finite value, 0 otherwise (the tolerance is the reader's call).
"""
import glob
import math
import os
import sys
from array import array


def load(path):
    a = array('d')
    with open(path, 'rb') as f:
        a.frombytes(f.read())
    return a


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    pa, pb = sys.argv[1], sys.argv[2]
    bad = 0
    found = 0
    for fa in sorted(glob.glob(pa + '.*.bin')):
        what = fa[len(pa) + 1:-len('.bin')]
        fb = f'{pb}.{what}.bin'
        if not os.path.exists(fb):
            print(f'{what}: only in {pa}')
            continue
        found += 1
        a, b = load(fa), load(fb)
        if len(a) != len(b):
            print(f'{what}: lengths differ ({len(a)} vs {len(b)})')
            bad = 1
            continue
        if not all(math.isfinite(x) for x in a) or not all(math.isfinite(x) for x in b):
            print(f'{what}: non-finite values')
            bad = 1
            continue
        amax = max((abs(x) for x in a), default=0.0)
        dmax = max((abs(x - y) for x, y in zip(a, b)), default=0.0)
        an = math.sqrt(sum(x * x for x in a))
        dn = math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))
        same = sum(1 for x, y in zip(a, b) if x == y)
        print(f'{what}: n = {len(a)}, max|a-b|/max|a| = {dmax / amax if amax else dmax:.3e}, '
              f'|a-b|/|a| = {dn / an if an else dn:.3e}, bitwise equal entries {same}/{len(a)}')
    if not found:
        print(f'no dumps {pa}.*.bin with partners {pb}.*.bin', file=sys.stderr)
        return 2
    return bad


if __name__ == '__main__':
    sys.exit(main())
