import csv, json, sys, math
def rows(p): return list(csv.DictReader(open(p)))
o, n = rows(sys.argv[1]+'/evaluations.csv'), rows(sys.argv[2]+'/evaluations.csv')
assert len(o) == len(n), (len(o), len(n))
only_o = set(o[0]) - set(n[0]); only_n = set(n[0]) - set(o[0])
print('rows', len(o), 'columns only old', only_o, 'only new', only_n)
diff = {}; recoded = {}
for a, b in zip(o, n):
    for k in a:
        if k not in b: continue
        if a[k] != b[k]:
            if a[k] in ('NaN', 'inf', '') and b[k] in ('', 'NaN'):
                recoded[k] = recoded.get(k, 0) + 1
            else:
                diff.setdefault(k, []).append((a['evaluation'], a[k], b[k]))
print('cells differing', {k: len(v) for k, v in diff.items()}, 'examples', [v[0] for v in diff.values()][:5])
print('not-measured recoded (old NaN/inf -> new empty)', recoded)
print('terminations', sorted({r['status'] + ':' + r['termination'] for r in n}))
jo, jn = json.load(open(sys.argv[1]+'/archive.json')), json.load(open(sys.argv[2]+'/archive.json'))
def flat(x, p=''):
    if isinstance(x, dict):
        for k, v in x.items(): yield from flat(v, p + '.' + k)
    elif isinstance(x, list):
        for i, v in enumerate(x): yield from flat(v, p + f'[{i}]')
    else: yield p, x
fo, fn = dict(flat(jo)), dict(flat(jn))
print('archive.json fields old', len(fo), 'new', len(fn))
print('keys only old', sorted(set(fo) - set(fn))[:12]); print('keys only new', sorted(set(fn) - set(fo))[:12])
d = [(k, fo[k], fn[k]) for k in fo if k in fn and fo[k] != fn[k]]
print('common fields differing', len(d), d[:8])
