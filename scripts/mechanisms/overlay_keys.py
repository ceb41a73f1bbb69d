#!/usr/bin/env python3
"""An overlay's keys (a partial scenario, such as scenarios/mechanisms/NAME.json or
scenarios/calibrated.json) as dotted keys and values, its name and description left out.

usage: scripts/mechanisms/overlay_keys.py OVERLAY.json   (prints `--set` and `key=value` lines)
"""
import json
import sys


def leaves(value, prefix=''):
    """(dotted key, value) of every leaf of a partial scenario."""
    for key, inner in value.items():
        if not prefix and key in ('name', 'description'):
            continue
        path = f'{prefix}.{key}' if prefix else key
        if isinstance(inner, dict):
            yield from leaves(inner, path)
        else:
            yield path, inner


if __name__ == '__main__':
    for key, value in leaves(json.load(open(sys.argv[1]))):
        print('--set')
        print(f'{key}={json.dumps(value)}')
