#!/usr/bin/env python3
"""compare.py A B: every file of output folder A (scripts/bitcheck/outputs.sh) in B, byte for
byte, except wall-clock figures: metrics.json and run.json keys about latency, real-time factor,
memory, seconds and throughput; timing.csv's *_ms columns; run.log and the commands' output."""
import csv, io, json, os, re, sys, filecmp
A, B = sys.argv[1], sys.argv[2]
TIMEY = re.compile(r'(latency|realtime|rss|seconds|throughput|_ms$|wall)')
def strip(o):
    if isinstance(o, dict):
        return {k: strip(v) for k, v in o.items() if not TIMEY.search(k)}
    if isinstance(o, list):
        return [strip(v) for v in o]
    return o
bad = 0; n = 0
for root, dirs, files in os.walk(A, followlinks=True):
    for f in files:
        a = os.path.join(root, f); rel = os.path.relpath(a, A); b = os.path.join(B, rel)
        if f.endswith(('.stdout', '.stderr', 'rc.txt', 'run.log')): continue
        n += 1
        if not os.path.exists(b):
            print('missing', rel); bad += 1; continue
        if filecmp.cmp(a, b, shallow=False): continue
        if f.endswith('.json'):
            if strip(json.load(open(a))) == strip(json.load(open(b))): continue
        elif f == 'timing.csv':
            def rows(p):
                r = list(csv.reader(open(p)))
                keep = [i for i, h in enumerate(r[0]) if not h.endswith('_ms')]
                return [[row[i] for i in keep] for row in r]
            if rows(a) == rows(b): continue
        print('differs', rel); bad += 1
for root, dirs, files in os.walk(B, followlinks=True):
    for f in files:
        rel = os.path.relpath(os.path.join(root, f), B)
        if not os.path.exists(os.path.join(A, rel)) and not f.endswith(('.stdout','.stderr','rc.txt')):
            print('extra', rel); bad += 1
print(f'{n} files compared, {bad} differ')
