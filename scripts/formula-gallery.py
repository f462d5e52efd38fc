#!/usr/bin/env python3
"""Pictures of Mandelbulber's formulas as raymarch draws them: for every Mandelbulber formula step
raymarch has (the table in docs/scene-format.md), an example of Mandelbulber 2's own library that
uses it, read and rendered by raymarch. Writes docs/formulas.md and docs/images/formulas/STEP.png.

    python3 scripts/formula-gallery.py [--raymarch build/raymarch] [--examples DIR]
        [--width 384] [--spp 4] [--timeout 180]

For each example file (default /usr/share/mandelbulber2/examples: the 422 files of Debian's
mandelbulber2 package: the authors' collections under CC-BY 4.0, preferred, and the package's own
examples under GPL-3+) it runs `raymarch import FILE` and notes the steps the scene it
becomes uses. For each step it takes the examples that use it, those with the fewest other
formula steps first (a single formula shows the formula best), then those with fewer notes on
settings left out (boolean mode, which raymarch draws with the first formula only, last); it renders a 64-pixel probe of each with --alpha and keeps the first whose
fractal covers between a tenth and 97 % of the frame (a camera outside the fractal, looking at
it; else one whose view is filled with it, as Kleinian views are), examples not already shown
for another step first, then renders that one at --width pixels (the file's own aspect ratio), --spp samples a
pixel. The examples are drawn as they are shipped, their fog and glow included, at the file's
own settings but for the size and the samples.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES = '/usr/share/mandelbulber2/examples'


def formula_steps():
    """The Mandelbulber formula steps, in the order of docs/scene-format.md's table."""
    text = open(os.path.join(ROOT, 'docs', 'scene-format.md'), encoding='utf-8').read()
    start = text.index("| step | keys (defaults) | Mandelbulber's formula (source) |")
    steps = []
    for line in text[start:].splitlines()[2:]:
        if not line.startswith('| `'):
            break
        steps.append(line.split('`')[1])
    return steps


def collection(rel):
    """The author of an example's collection, from its folder's name, or Krzysztof Marczak's for
    the files at the top (the package's own examples)."""
    folder = os.path.dirname(rel)
    if not folder:
        return 'Krzysztof Marczak'
    return re.sub(r'\s+', ' ', folder.split(' collection')[0]).strip()


def cc_by(rel):
    """Whether an example is one of the authors' collections (CC-BY 4.0, as Debian's copyright
    file for the package says); the files at the top of the folder are the package's own, GPL-3+."""
    return bool(os.path.dirname(rel))


def credit(rel):
    """Who made an example, and its licence."""
    if cc_by(rel):
        return f'{collection(rel)}, CC-BY 4.0'
    return 'the Mandelbulber authors, GPL-3+'


def imported(raymarch, path):
    """(steps used, number of notes, first formula's comment, width, height) of an example, or
    None where raymarch does not read it."""
    try:
        r = subprocess.run([raymarch, 'import', path], capture_output=True, text=True, timeout=60)
    except subprocess.TimeoutExpired:
        return None
    if r.returncode != 0:
        return None
    steps = re.findall(r'^\s*- \{(\w+):', r.stdout, re.M)
    formula = re.search(r'# formula_1: (.*)$', r.stdout, re.M)
    width = re.search(r'^  width: (\d+)', r.stdout, re.M)
    height = re.search(r'^  height: (\d+)', r.stdout, re.M)
    # Notes: one line each; a file in boolean mode is drawn with its first formula only.
    notes = r.stderr.count('\n') + (1000 if 'boolean_operators' in r.stderr else 0)
    return (steps, notes, formula.group(1) if formula else '',
            int(width.group(1)) if width else 800, int(height.group(1)) if height else 600)


def coverage(png):
    """The share of the picture's pixels with alpha at least one half, or 0 where those pixels
    are nearly black (a view too dark to show its formula)."""
    import numpy as np
    from PIL import Image
    im = np.asarray(Image.open(png).convert('RGBA'), np.float64) / 255.0
    covered = im[..., 3] >= 0.5
    if not covered.any() or im[covered][:, :3].mean() < 0.04:
        return 0.0
    return float(covered.mean())


def render(raymarch, path, out, width, height, spp, timeout, alpha=False):
    args = [raymarch, 'render', path, '--width', str(width), '--height', str(height), '--spp',
            str(spp), '-q', '-o', out]
    if alpha:
        args.append('--alpha')
    try:
        return subprocess.run(args, capture_output=True, timeout=timeout).returncode == 0
    except subprocess.TimeoutExpired:
        return False


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--raymarch', default=os.path.join(ROOT, 'build', 'raymarch'))
    ap.add_argument('--examples', default=EXAMPLES)
    ap.add_argument('--width', type=int, default=384)
    ap.add_argument('--spp', type=int, default=4)
    ap.add_argument('--timeout', type=float, default=180)
    args = ap.parse_args()
    if not os.path.isdir(args.examples):
        sys.exit(f'formula-gallery: no examples folder {args.examples} (install mandelbulber2)')
    steps = formula_steps()
    files = sorted(os.path.relpath(os.path.join(d, f), args.examples)
                   for d, _, fs in os.walk(args.examples) for f in fs if f.endswith('.fract'))
    print(f'reading {len(files)} examples', file=sys.stderr)
    info = {}
    for rel in files:
        got = imported(args.raymarch, os.path.join(args.examples, rel))
        if got:
            info[rel] = got
    images = os.path.join(ROOT, 'docs', 'images', 'formulas')
    os.makedirs(images, exist_ok=True)
    rows = []
    used = set()
    with tempfile.TemporaryDirectory() as tmp:
        for step in steps:
            users = [rel for rel, (s, *_rest) in info.items() if step in s]
            users.sort(key=lambda rel: (len(set(info[rel][0]) & set(steps)), info[rel][1], rel))
            chosen = None
            out = os.path.join(images, step + '.png')
            # Examples not pictured for another step first; then the probes: a view of the
            # fractal from outside, or else one among its folds (Kleinian views are inside).
            users.sort(key=lambda rel: rel in used)
            users.sort(key=lambda rel: not cc_by(rel))  # the collections' CC-BY files first
            probed = []
            for rel in users[:8]:
                path = os.path.join(args.examples, rel)
                _, _, _, w, h = info[rel]
                probe = os.path.join(tmp, 'probe.png')
                if render(args.raymarch, path, probe, 64, max(1, round(64 * h / w)), 1,
                          args.timeout, alpha=True):
                    probed.append((rel, coverage(probe)))
            ranked = [r for r, c in probed if 0.1 <= c <= 0.97] + \
                [r for r, c in probed if c > 0.97]
            for rel in ranked[:2]:
                _, _, _, w, h = info[rel]
                height = max(1, round(args.width * h / w))
                if render(args.raymarch, os.path.join(args.examples, rel), out, args.width,
                          height, args.spp, args.timeout):
                    chosen = rel
                    used.add(rel)
                    print(f'{step}: {rel}', file=sys.stderr)
                    break
            if not chosen and os.path.exists(out):
                os.remove(out)
            rows.append((step, chosen, len(users)))
    write_page(rows, info, args)


def write_page(rows, info, args):
    lines = [
        "# Mandelbulber's formulas in raymarch",
        '',
        "Each formula step that reproduces one of Mandelbulber 2's formulas (their keys and sources"
        " are in [scene-format.md](scene-format.md#fractal)), drawn by raymarch from"
        " an example file of Mandelbulber's own library that uses it: the file read as it is"
        f" shipped, at {args.width} pixels wide and {args.spp} samples a pixel. The examples come"
        " from Mandelbulber 2.20's example library (Debian's mandelbulber2 package), by the"
        " authors named: the authors' collections, under CC-BY 4.0, are used wherever one of"
        " their files uses the step; the package's own examples, under GPL-3+, only where none"
        " does. Several formulas appear only inside hybrids, so a picture shows the whole"
        " hybrid.",
        '',
        'Made by `python3 scripts/formula-gallery.py` (it needs the mandelbulber2 package for the'
        ' example files).',
        '',
    ]
    for step, rel, users in rows:
        lines.append(f'## `{step}`')
        lines.append('')
        if rel:
            name = os.path.splitext(os.path.basename(rel))[0]
            lines.append(f'![{step}: {name}](images/formulas/{step}.png)')
            lines.append('')
            lines.append(f'*{name}* ({credit(rel)}; first formula: '
                         f'{info[rel][2] or "?"}); {users} example file'
                         f'{"s" if users != 1 else ""} of the library use the step.')
        elif users:
            lines.append(f'{users} example file{"s" if users != 1 else ""} of the library use the'
                         ' step, none with a view from outside the fractal that raymarch draws'
                         ' yet.')
        else:
            lines.append('No example file of the library that raymarch reads uses the step.')
        lines.append('')
    with open(os.path.join(ROOT, 'docs', 'formulas.md'), 'w', encoding='utf-8') as f:
        f.write('\n'.join(lines))


if __name__ == '__main__':
    main()
