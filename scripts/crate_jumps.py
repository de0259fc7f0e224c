#!/usr/bin/env python3
# crate_jumps.py TRACE: the crate hits and crate jumps of an `saccade eval --trace` file (rooftop agent),
# from the trace's truth (a hit is the true speed dropping to 0.6-0.8x between two agent frames) and
# the agent's notepad. Prints per speed band (working px/s at the press) the crate jumps and how many
# had a hit or a death before the next press or landed on the next roof; then the hits by the agent's
# state just before them (under a ceiling, airborne, within 1 s of a press, running); then, per game
# that died, the hits of its last 10 s (speed, time since the last landing, a press at the crate
# being hit). A crate press within 60 ms of a true hit is counted apart: it is at the crate being hit.
import collections, json, sys

games = collections.defaultdict(list)
for line in open(sys.argv[1]):
    f = json.loads(line)
    games[f['seed']].append(f)

def ground(f):  # the truth edge under the runner's feet (frame px), or None
    cx, cy = f['truth_runner_frame_px']
    for x0, x1, y in f['truth_edges_frame_px']:
        if abs(cy + 24 - y) <= 2 and cx + 12 >= x0 and cx - 12 <= x1: return y
    return None

def hit(fr, m): return fr[m - 1]['truth_speed'] > 0 and 0.6 < fr[m]['truth_speed'] / fr[m - 1]['truth_speed'] < 0.8

jumps = collections.defaultdict(collections.Counter)
hits = collections.Counter()
for fr in games.values():
    presses = [i for i, f in enumerate(fr) if f['keys'] > 0 and f['notes'].get('plan') in ('press', 'max-jump')]
    death = next((i for i, f in enumerate(fr) if f['dead']), None)
    for k, i in enumerate(presses):
        f = fr[i]
        if not f['notes'].get('obstacle', '').startswith('crate'): continue
        v = f['truth_speed'] * 2.1333
        c = jumps['<700' if v < 700 else '700-1000' if v < 1000 else '>=1000']
        nxt = presses[k + 1] if k + 1 < len(presses) else len(fr)
        if any(hit(fr, m) and abs(fr[m]['t_ms'] - f['t_ms']) <= 60 for m in range(max(1, i - 10), min(len(fr), i + 10))):
            c['at the crate being hit'] += 1
            continue
        c['jumps'] += 1
        c['hit before next press'] += any(hit(fr, m) for m in range(i + 1, nxt))
        c['died before next press'] += death is not None and i < death <= nxt
        land = next((m for m in range(i + 1, nxt) if fr[m]['t_ms'] > f['t_ms'] + 100 and ground(fr[m]) is not None), None)
        c['landed on the next roof'] += land is not None and ground(f) is not None and ground(fr[land]) != ground(f)
    last = -1e9
    for m in range(1, len(fr)):
        if m in presses: last = fr[m]['t_ms']
        if not hit(fr, m): continue
        n = fr[m - 1]['notes']
        hits['under a ceiling' if n.get('ceiling') == 'yes' else 'airborne' if n.get('airborne') == 'yes'
             else 'within 1 s of a press' if fr[m]['t_ms'] - last < 1000 else 'running'] += 1
    if death is None: continue
    landed, off = [], 0  # truth landings: on a roof after >= 5 frames off every roof
    for m, f in enumerate(fr[:death]):
        if ground(f) is None: off += 1
        else:
            if off >= 5: landed.append(f['t_ms'])
            off = 0
    td = fr[death]['t_ms']
    print(f"seed {fr[0]['seed']}: {fr[death]['t_ms'] / 1000:.1f} s, hits of the last 10 s:")
    for m in range(1, death + 1):
        if not hit(fr, m) or fr[m]['t_ms'] < td - 10000: continue
        t, n = fr[m]['t_ms'], fr[m - 1]['notes']
        since = max((l for l in landed if l <= t), default=None)
        press = any(fr[k]['keys'] > 0 and fr[k]['notes'].get('obstacle', '').startswith('crate') and abs(fr[k]['t_ms'] - t) <= 60
                    for k in range(max(0, m - 10), m + 1))
        print(f"  {(t - td) / 1000:+.2f} s  {fr[m - 1]['truth_speed'] * 2.1333:.0f} -> {fr[m]['truth_speed'] * 2.1333:.0f} px/s"
              f"  {'%.2f s after a landing' % ((t - since) / 1000) if since is not None else 'no landing'}"
              f"{'  under a ceiling' if n.get('ceiling') == 'yes' else ''}{'  pressed at it' if press else ''}")
for band in ('<700', '700-1000', '>=1000'):
    print(f"crate jumps at {band} px/s:", dict(jumps[band]))
print(f"crate hits ({sum(hits.values())}):", dict(hits))
