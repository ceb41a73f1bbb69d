#!/usr/bin/env python3
"""Mechanism x claim picture: each cell the change of the claim's miss (0 = the paper's result)
against the default model, green closer, red further; text = the miss. usage: picture.py OUT.svg NAME..."""
import csv, os, sys
sys.path.insert(0, os.path.dirname(__file__))
ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), '..', '..'))
PAPER = os.path.join(ROOT, 'results', 'paper')
RUNS = os.path.join(ROOT, 'results', 'mechanisms', 'runs')
def load(base, exp):
    return list(csv.DictReader(open(os.path.join(base, exp, 'summary.csv'))))
def root(name):
    return PAPER if name == 'base' else (f'{PAPER}/calibrated' if name == 'calibrated' else f'{RUNS}/{name}/calibrated')
def misses(name):
    b = root(name)
    g = {r['compliance.g']: r for r in load(b, 'g_sweep')}
    x = {(r['compliance.g'], r['gait.spatial_freq']): r for r in load(b, 'xi_sweep')}
    a = {(r['compliance.g'], r['gait.amplitude_deg']): r for r in load(b, 'amplitude_sweep')}
    o = {r['gait.temporal_freq_hz']: r for r in load(b, 'omega_sweep')}
    c = {r['compliance.feedback']: r for r in load(b, 'controller')}
    t = lambda r: int(r['traversed']); j = lambda r: int(r['jammed']); m = lambda r: int(r['motor_failure']); v = lambda r: float(r['mean_speed_m_s'])
    low = [g['0.0'], g['0.25'], g['0.5']]
    jl, ml = sum(map(j, low)), sum(map(m, low))
    cnt = lambda rows: sum(1 for r in rows if t(r) >= 15)
    out = [
        (30 - t(g['1.0'])) / 30,
        1 - jl / max(1, jl + ml),
        sum(min(1, max(0, v(g[k]) / v(g['1.0']) - 0.5) / 0.5) for k in ('1.25', '1.5')) / 2,
        max(0, cnt([x[('0.0', s)] for s in ('0.3','0.6','0.9','1.2')]) - cnt([x[('1.0', s)] for s in ('0.3','0.6','0.9','1.2')]) + 1) / 4,
        (t(x[('0.0','1.2')]) + t(x[('1.0','1.2')])) / 60,
        max(0, cnt([a[('0.0', s)] for s in ('40','55','70')]) - cnt([a[('1.0', s)] for s in ('40','55','70')]) + 1) / 3,
        max(0, 27 - t(a[('0.0','55')])) / 27,
        min(1, abs(v(o['0.075']) / 0.062 - 1)),
        sum(max(0, 15 - j(o[w]) - m(o[w])) / 15 for w in ('0.125', '0.15')) / 2,
        (30 - t(c['true'])) / 30,
    ]
    return out
names = sys.argv[2:]
base = misses('base')
claims = ['1 G=1 best', '2 low-G jams', '3 G>1 slower', '4 xi range', '5 xi=1.2 none', '6 A range', '7 A55 G0', '8 speed 0.062', '9 jams >=0.1Hz', '10 controller']
cw, ch, lw, top = 78, 22, 150, 60
W, H = lw + cw * len(claims) + 10, top + ch * len(names) + 40
s = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="11">',
     f'<rect width="{W}" height="{H}" fill="white"/>',
     f'<text x="5" y="14" font-size="12">miss per claim (0 = as the paper); cell colour: change against the default model (green closer, red further)</text>']
for k, cl in enumerate(claims):
    s.append(f'<text x="{lw + k*cw + 3}" y="{top - 8}" font-size="10">{cl}</text>')
for i, n in enumerate(names):
    mi = misses(n); y = top + i * ch
    s.append(f'<text x="5" y="{y + 15}">{n}</text>')
    for k in range(len(claims)):
        d = mi[k] - base[k]
        if n == 'base' or abs(d) < 0.05: col = '#eeeeee'
        elif d < 0: col = f'rgb({int(230 - 150*min(1,-d/0.5))},230,{int(230 - 150*min(1,-d/0.5))})'
        else: col = f'rgb(240,{int(230 - 150*min(1,d/0.5))},{int(230 - 150*min(1,d/0.5))})'
        s.append(f'<rect x="{lw + k*cw}" y="{y}" width="{cw-2}" height="{ch-2}" fill="{col}"/>')
        s.append(f'<text x="{lw + k*cw + 25}" y="{y + 15}">{mi[k]:.2f}</text>')
s.append('</svg>')
open(sys.argv[1], 'w').write('\n'.join(s))
