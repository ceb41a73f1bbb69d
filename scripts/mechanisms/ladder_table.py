#!/usr/bin/env python3
"""The dt ladder side by side (scripts/mechanisms/dt_ladder.sh): per configuration, the outcome
counts at every step, and whether the coarsest step and the one a quarter of it agree by the
project's rule (crates/aquamilr-sweep/src/convergence.rs: the traversed share and the event
share, jams and motor failures, each inside the other step's Wilson 95 % interval), on all the
ladder's trials and on its first 30 (the sweep's own seeds, as benches/convergence.sh runs).

usage: scripts/mechanisms/ladder_table.py results/mechanisms/convergence/ladder/LABEL [REFERENCE.csv]
  With REFERENCE.csv (another ladder's dt_<dt>.csv, such as the default model's at 1.25 ms), the
  coarsest step is compared with it instead of with its own quarter step.
"""
import csv
import math
import random
import sys
from pathlib import Path

Z = 1.959963984540054


def wilson(k, n):
    if n == 0:
        return 0.0, 1.0
    p = k / n
    denominator = 1 + Z * Z / n
    centre = (p + Z * Z / (2 * n)) / denominator
    half = Z * math.sqrt(p * (1 - p) / n + Z * Z / (4 * n * n)) / denominator
    low = 0.0 if k == 0 else max(centre - half, 0.0)
    high = 1.0 if k == n else min(centre + half, 1.0)
    return low, high


def shares_agree(a, n, b, m):
    def inside(k, total, interval):
        share = k / total
        return interval[0] - 1e-12 <= share <= interval[1] + 1e-12
    return inside(a, n, wilson(b, m)) and inside(b, m, wilson(a, n))


def holm(p_values):
    """Holm's step-down adjustment of p_values (a dict), the family-wise error controlled."""
    ordered = sorted(p_values.items(), key=lambda item: item[1])
    adjusted, running = {}, 0.0
    for rank, (key, p) in enumerate(ordered):
        running = max(running, min(1.0, (len(ordered) - rank) * p))
        adjusted[key] = running
    return adjusted


def read_trials(csv_file):
    """Each configuration's outcomes by trial index, from a dt_<dt>_trials.csv."""
    trials = {}
    if csv_file.is_file():
        for row in csv.DictReader(open(csv_file)):
            trials.setdefault((row['experiment'], row['configuration']), {})[int(row['trial'])] = row['outcome']
    return trials


def mcnemar_exact(pairs, test):
    """The exact McNemar test (two-sided) of paired outcomes: trial t at one step against trial t
    at the other, on the same seed. Only the discordant pairs count."""
    b = sum(1 for x, y in pairs if test(x) and not test(y))
    c = sum(1 for x, y in pairs if test(y) and not test(x))
    n, k = b + c, min(b, c)
    if n == 0:
        return 1.0
    return min(1.0, 2 * sum(math.comb(n, i) for i in range(0, k + 1)) / 2 ** n)


def swapped_flags(pairs_by_key, draws=2000, seed=1):
    """How many configurations the interval rule flags on average when the step does not matter:
    each trial's two outcomes (same seed, two steps) swapped at random, which keeps how much the
    seed alone decides. What the rule gives on noise alone, for these trials."""
    rng = random.Random(seed)
    expected = 0.0
    for pairs in pairs_by_key.values():
        n = len(pairs)
        flagged = 0
        for _ in range(draws):
            left = right = left_events = right_events = 0
            for x, y in pairs:
                if rng.random() < 0.5:
                    x, y = y, x
                left += x == 'traversed'
                right += y == 'traversed'
                left_events += x in ('jammed', 'motor_failure')
                right_events += y in ('jammed', 'motor_failure')
            flagged += not (shares_agree(left, n, right, n) and shares_agree(left_events, n, right_events, n))
        expected += flagged / draws
    return expected


def print_smallest(p_values, test):
    """The five smallest p-values of the shares' tests, beside their Holm adjustment."""
    adjusted = holm(p_values)
    print(f'\n{test}, the {len(p_values)} tests Holm-adjusted; the smallest:\n')
    print('| experiment | configuration | share | p | p, Holm-adjusted |')
    print('|---|---|---|---|---|')
    for (key, share), p in sorted(p_values.items(), key=lambda item: item[1])[:5]:
        print(f'| {key[0]} | {key[1]} | {share} | {p:.2g} | {adjusted[(key, share)]:.2g} |')


def agree(x, y):
    n, m = int(x['trials']), int(y['trials'])
    ex = int(x['jammed']) + int(x['motor_failure'])
    ey = int(y['jammed']) + int(y['motor_failure'])
    return shares_agree(int(x['traversed']), n, int(y['traversed']), m) and shares_agree(ex, n, ey, m)


def main():
    folder = Path(sys.argv[1])
    steps = [(float(p.stem[3:]), p) for p in folder.glob('dt_*.csv') if not p.stem.endswith(('_first30', '_trials'))]
    steps.sort(key=lambda s: -s[0])
    tables = {dt: {(r['experiment'], r['configuration']): r for r in csv.DictReader(open(p))} for dt, p in steps}
    first30 = {}
    for dt, p in steps:
        f = p.with_name(p.stem + '_first30.csv')
        if f.is_file():
            first30[dt] = {(r['experiment'], r['configuration']): r for r in csv.DictReader(open(f))}
    coarse = steps[0][0]
    quarter = next((dt for dt, _ in steps if abs(dt - coarse / 4) < 1e-12), None)
    if len(sys.argv) > 2:
        reference = Path(sys.argv[2])
        quarter = f'{reference.parent.name} {float(reference.stem[3:]) * 1e3:g} ms'
        tables[quarter] = {(r['experiment'], r['configuration']): r for r in csv.DictReader(open(reference))}
        steps.append((quarter, reference))
        first30_file = reference.with_name(reference.stem + '_first30.csv')
        if first30_file.is_file():
            first30[quarter] = {(r['experiment'], r['configuration']): r for r in csv.DictReader(open(first30_file))}
    def step_name(dt):
        return dt if isinstance(dt, str) else f'{dt * 1e3:g} ms'
    header = ['experiment', 'configuration'] + [f'{step_name(dt)}: traversed/jams/motor failures' for dt, _ in steps]
    if quarter:
        trials = int(next(iter(tables[coarse].values()))['trials'])
        header.append(f'{step_name(coarse)} against {step_name(quarter)} agree ({trials} trials)')
        if coarse in first30 and quarter in first30:
            header.append(f'first 30 (the sweep\'s own seeds): traversed at {step_name(coarse)} and {step_name(quarter)}, agree')
    print('| ' + ' | '.join(header) + ' |')
    print('|' + '---|' * len(header))
    disagree = disagree30 = 0
    for key, row in tables[coarse].items():
        cells = list(key)
        for dt, _ in steps:
            r = tables[dt].get(key)
            cells.append(f"{r['traversed']}/{r['jammed']}/{r['motor_failure']} of {r['trials']}" if r else '-')
        if quarter:
            ok = agree(row, tables[quarter][key])
            disagree += not ok
            cells.append('yes' if ok else '**no**')
            if coarse in first30 and quarter in first30:
                a, b = first30[coarse][key], first30[quarter][key]
                ok30 = agree(a, b)
                disagree30 += not ok30
                cells.append(f"{a['traversed']} and {b['traversed']}: {'yes' if ok30 else '**no**'}")
        print('| ' + ' | '.join(cells) + ' |')
    if quarter:
        keys = list(tables[coarse])
        trial_files = {dt: path.with_name(path.stem + '_trials.csv') for dt, path in steps}
        coarse_trials, quarter_trials = read_trials(trial_files[coarse]), read_trials(trial_files[quarter])
        if not (coarse_trials and quarter_trials):
            sys.exit(f'no dt_<dt>_trials.csv for {step_name(coarse)} and {step_name(quarter)}: run dt_ladder.sh again')
        pairs = {key: [(coarse_trials[key][t], quarter_trials[key][t]) for t in sorted(coarse_trials[key])]
                 for key in keys}
        p_values = {}
        for key in keys:
            p_values[(key, 'traversed')] = mcnemar_exact(pairs[key], lambda o: o == 'traversed')
            p_values[(key, 'events')] = mcnemar_exact(pairs[key], lambda o: o in ('jammed', 'motor_failure'))
        print_smallest(p_values, 'The exact McNemar test of each share (traversed; jams and motor failures), trial by '
                       f'trial on the same seeds, {step_name(coarse)} against {step_name(quarter)}')
        everything = [pair for key in keys for pair in pairs[key]]
        lost = sum(1 for x, y in everything if x == 'traversed' and y != 'traversed')
        gained = sum(1 for x, y in everything if y == 'traversed' and x != 'traversed')
        print(f'\nAll configurations pooled: {lost} trials traverse at {step_name(coarse)} only and {gained} at '
              f'{step_name(quarter)} only (exact McNemar p = {mcnemar_exact(everything, lambda o: o == "traversed"):.2g}).')
        same = sum(x == y for key in keys for x, y in pairs[key])
        total = sum(len(pairs[key]) for key in keys)
        print(f'\n{same} of {total} trials end the same way at both steps.')
        expected = swapped_flags(pairs)
        expected30 = swapped_flags({key: value[:30] for key, value in pairs.items()})
        print(f'\nThe interval rule flags {expected:.1f} of {len(keys)} configurations on average when the step does not matter '
              f'(each trial\'s two outcomes swapped at random, 2000 draws), and {expected30:.1f} on the first 30 trials.')
        print(f'\n{disagree} of {len(tables[coarse])} configurations disagree at {step_name(coarse)} against {step_name(quarter)} '
              f'on all the trials, {disagree30} on the first 30.')


if __name__ == '__main__':
    main()
