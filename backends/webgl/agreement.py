#!/usr/bin/env python3
"""backends/webgl/agreement.py OHREF NAME=DIR:SUFFIX ... : the per-pass agreement table of
docs/backends.md §5c, for one or more renderers side by side.

For every renderer NAME, DIR holds <job>.<SUFFIX>.exr and <job>.ref.exr (ohref's) per golden job
(what diff_golden.sh leaves). Each pair is diffed three times with `OHREF diff --json`: as
docs/gles.md measures (HDR layers in display units after ACES + 1/2.2; no shift) for the max and
mean absolute error, raw with one step of the format allowed (HALF: 1 ulp; LDR: 1 code; depth: 1
code of 2^24 - 1; masks, view depth, IDs: none) for the share over one step, and raw exact for
the bit-exact share. No shift anywhere: edges count. Prints one markdown row per layer: the worst
job's max, the mean over jobs of the mean error, the worst job's share over one step and the
lowest bit-exact share, for each renderer."""
import json
import os
import subprocess
import sys
import tempfile

DEPTH_STEP = 1.0 / (2**24 - 1) * 1.01
LDR = ('ldr_tonemap', 'ldr_fxaa', 'final')
FLOAT_EXACT = ('view_depth', 'skin_mask', 'background_mask', 'triangle_id')


def tolerances(step):
    layers = {'triangle_id': {'allowMissing': True}}
    if step:
        for l in ('depth', 'shadow_depth'):
            layers[l] = {'fail': DEPTH_STEP}
        for l in LDR:
            layers[l] = {'fail': 1.0 / 255.0}
        return {'default': {'fail': 0, 'ulp': 1}, 'layers': layers}
    return {'default': {'fail': 0, 'ulp': 0}, 'layers': layers}


def diff(ohref, test, ref, tol, raw, tmp):
    out = os.path.join(tmp, 'diff.json')
    cmd = [ohref, 'diff', test, ref, '--layer', 'all', '--tolerances', tol, '--json', out]
    if raw:
        cmd.append('--raw')
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(out) as f:
        return {l['layer']: l for l in json.load(f)['layers']}


def measure(ohref, directory, suffix, tmp, tol_step, tol_exact):
    jobs = sorted(f[:-len('.ref.exr')] for f in os.listdir(directory) if f.endswith('.ref.exr'))
    rows = {}
    for job in jobs:
        test = os.path.join(directory, f'{job}.{suffix}.exr')
        if not os.path.exists(test):
            continue
        ref = os.path.join(directory, f'{job}.ref.exr')
        shown = diff(ohref, test, ref, tol_exact, False, tmp)
        step = diff(ohref, test, ref, tol_step, True, tmp)
        exact = diff(ohref, test, ref, tol_exact, True, tmp)
        for name, l in shown.items():
            r = rows.setdefault(name, {'max': 0.0, 'means': [], 'step': 0.0, 'exact': 1.0, 'size': f"{l['width']}x{l['height']}"})
            r['max'] = max(r['max'], max(c['maxAbs'] for c in l['channels']))
            r['means'].append(sum(c['meanAbs'] for c in l['channels']) / len(l['channels']))
            r['step'] = max(r['step'], step[name]['failShare'])
            r['exact'] = min(r['exact'], 1.0 - exact[name]['failShare'])
    return rows, len(jobs)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    ohref = sys.argv[1]
    with tempfile.TemporaryDirectory(prefix='ohref-agreement-') as tmp:
        tol_step, tol_exact = os.path.join(tmp, 'step.json'), os.path.join(tmp, 'exact.json')
        with open(tol_step, 'w') as f:
            json.dump(tolerances(True), f)
        with open(tol_exact, 'w') as f:
            json.dump(tolerances(False), f)
        results, names = [], []
        for arg in sys.argv[2:]:
            name, spec = arg.split('=', 1)
            directory, suffix = spec.rsplit(':', 1)
            rows, jobs = measure(ohref, directory, suffix, tmp, tol_step, tol_exact)
            results.append(rows)
            names.append(f'{name} ({jobs} jobs)')
    order = list(results[0])
    head = '| layer | ' + ' | '.join(f'{n}: max / mean / > 1 step / bit-exact' for n in names) + ' |'
    print(head)
    print('|---|' + '---|' * len(names))
    for layer in order:
        cells = []
        for rows in results:
            r = rows.get(layer)
            if not r:
                cells.append('—')
                continue
            mean = sum(r['means']) / len(r['means'])
            cells.append(f"{r['max']:.3g} / {mean:.3g} / {100 * r['step']:.3g} % / {100 * r['exact']:.4g} %")
        print(f'| `{layer}` | ' + ' | '.join(cells) + ' |')


if __name__ == '__main__':
    main()
