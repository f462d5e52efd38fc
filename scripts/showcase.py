#!/usr/bin/env python3
"""The showcase at the top of docs/gallery.md: twenty views at 1920 x 1080, eleven of them
Mandelbulber 2 example files opened as they are shipped and nine of raymarch's own example scenes,
each rendered by raymarch with adaptive sampling and saved as a JPEG.

    python3 scripts/showcase.py [--raymarch build/raymarch] [--examples DIR]
        [--width 1920] [--height 1080] [--spp 16] [--only NAME] [--timeout 1800]

Writes docs/images/showcase/NAME.jpg and the part of docs/gallery.md between the showcase
markers. Each view is rendered at --spp samples a pixel at most, the samples spent where the
picture is noisy (render.adaptive, noise target 0.01), to a PNG that Pillow saves as a JPEG of
quality 90 (a tenth of the PNG's size). The Mandelbulber files (CC-BY 4.0, from Debian's
mandelbulber2 package) are read from --examples; without that package the views from them are
left as they are. --only renders the views whose name contains the text, and keeps the others'
pictures.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES = '/usr/share/mandelbulber2/examples'
GRAEME = 'Graeme McLaren  collection - license Creative Commons  (CC-BY 4.0)'
MARCZAK = 'Krzysztof Marczak collection - license Creative Commons (CC-BY 4.0)'
PANCOAST = 'Robert Pancoast collection - license Creative Commons (CC-BY 4.0)'
BEGIN = '<!-- showcase: begin (made by scripts/showcase.py; edit the script, not this part) -->'
END = '<!-- showcase: end -->'

# (name, source, title, words). A source in a collection folder is a Mandelbulber example file,
# one under examples/ a scene of raymarch's own.
VIEWS = [
    ('kleinian_ring', f'{GRAEME}/Jos Leys Kleinian sphereInversion.fract',
     'Kleinian ring',
     'A Jos Leys Kleinian group seen through a sphere inversion: a necklace of ever smaller beads.'),
    ('kali_bulb', f'{GRAEME}/mandelbulb_kali_p8.fract', 'Kali Mandelbulb',
     "A power-8 Mandelbulb with Kali's folds: gilded petals around a crown."),
    ('spheroids_on_sticks', f'{GRAEME}/asurf_spheroids_on_sticks.fract', 'Spheroids on sticks',
     'An amazing-surf hybrid grown into a forest of domes on stalks, on a plain to the horizon.'),
    ('inverted_sponge', f'{GRAEME}/sphere_invert_menger_sponge.fract', 'Inverted sponge',
     'A Menger sponge turned inside out by a sphere inversion: four petals around a cross.'),
    ('fold_bulb_towers', f'{GRAEME}/boxFoldBulb_v2_twice.fract', 'Box-fold bulb towers',
     'Two box-fold bulbs one after the other: towers of jewelled machinery in a pale haze.'),
    ('aexion_spires', f'{MARCZAK}/aexion02.fract', 'Aexion spires',
     "Aexion's four-dimensional formula as a range of white spires rising out of a mist."),
    ('trumpets', f'{GRAEME}/abox_mod11_rotVaryV1.fract', 'Trumpets',
     'A modified amazing box whose rotation varies with each iteration: trumpets under a blue sky.'),
    ('sin_cos_ridge', f'{GRAEME}/sinCos_abox11.fract', 'Sine-cosine ridge',
     'A modified amazing box with a sine-cosine fold: a painted ridge under the sky.'),
    ('kleinian_dome', f'{GRAEME}/pseudo kleinian maxiter10.fract', 'Pseudo-Kleinian dome',
     "A pseudo-Kleinian at ten iterations: a tiled dome in a hall of gold on blue."),
    ('caves', f'{PANCOAST}/Caves-PseudoKleinianMod2.fract', 'Caves',
     'Inside a modified pseudo-Kleinian: a cave of pale terraces around a still pool.'),
    ('green_globe', f'{MARCZAK}/hybrid23.fract', 'Green globe',
     'A hybrid of the power-2 Mandelbulb and a kaleidoscopic IFS: a pale globe studded with green '
     'growths, in a hall of the same.'),
    ('mandelbulb', 'examples/mandelbulb.yaml', 'Mandelbulb',
     'The power-8 Mandelbulb of the 2016 proposal, the default scene: a warm key light, a cool '
     'fill, ambient occlusion.'),
    ('palette', 'examples/palette.yaml', 'Mandelbulb in a palette',
     'The same Mandelbulb coloured by a five-stop palette on its orbit trap.'),
    ('apollonian', 'examples/apollonian.yaml', 'Apollonian gasket',
     'Inside the Apollonian gasket: spheres packed in spheres, down to the limit of detail.'),
    ('juliabulb', 'examples/juliabulb.yaml', 'Juliabulb', 'A Julia set of the Mandelbulb.'),
    ('icosahedral_kifs', 'examples/icosahedral_kifs.yaml', 'Icosahedral IFS',
     'A kaleidoscopic IFS with icosahedral symmetry, casting its shadow on the floor.'),
    ('menger_kifs', 'examples/menger_kifs.yaml', 'Menger IFS',
     "A Menger sponge as a kaleidoscopic IFS, with a twist in the folds."),
    ('pseudo_kleinian', 'examples/pseudo_kleinian.yaml', 'Pseudo-Kleinian hall',
     'A pseudo-Kleinian of our own: arches going on into the distance.'),
    ('quaternion_julia', 'examples/quaternion_julia.yaml', 'Quaternion Julia set',
     'A quaternion Julia set, sliced through the fourth dimension.'),
    ('bulbbox', 'examples/bulbbox.yaml', 'Bulb box',
     'A hybrid of the Mandelbulb and the Mandelbox, one step of each per iteration.'),
]


def credit(source):
    """Who made a view: the author of a Mandelbulber example's collection, or None for ours."""
    if source.startswith('examples/'):
        return None
    return re.sub(r'\s+', ' ', source.split(' collection')[0]).strip()


def render(args, name, path):
    """Renders one view to docs/images/showcase/NAME.jpg; returns the seconds it took."""
    from PIL import Image
    out = os.path.join(ROOT, 'docs', 'images', 'showcase', name + '.jpg')
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        png = os.path.join(tmp, name + '.png')
        command = [args.raymarch, 'render', path, '-q', '-o', png, '--width', str(args.width),
                   '--height', str(args.height), '--spp', str(args.spp),
                   '--set', 'render.adaptive=0.01']
        start = time.monotonic()
        subprocess.run(command, check=True, timeout=args.timeout)
        seconds = time.monotonic() - start
        partial = out + '.partial'
        Image.open(png).convert('RGB').save(partial, 'JPEG', quality=90, optimize=True)
        os.replace(partial, out)
    return seconds


def count(n):
    """A count to open a sentence with: a word up to twenty."""
    words = ('No', 'One', 'Two', 'Three', 'Four', 'Five', 'Six', 'Seven', 'Eight', 'Nine', 'Ten',
             'Eleven', 'Twelve', 'Thirteen', 'Fourteen', 'Fifteen', 'Sixteen', 'Seventeen',
             'Eighteen', 'Nineteen', 'Twenty')
    return words[n] if n < len(words) else str(n)


def section(args):
    """The markdown of the showcase, for the views whose pictures exist."""
    shown = [v for v in VIEWS
             if os.path.exists(os.path.join(ROOT, 'docs', 'images', 'showcase', v[0] + '.jpg'))]
    theirs = sum(1 for v in shown if credit(v[1]))
    lines = [BEGIN, '', '## Showcase', '',
             f'{count(len(shown))} views at {args.width} x {args.height}, rendered by raymarch with adaptive '
             f'sampling (at most {args.spp} samples a pixel, where the picture is noisy) and '
             'saved as JPEGs; `python3 scripts/showcase.py` makes them again. The first '
             f'{theirs} ' "are example files of Mandelbulber 2's own library (Mandelbulber 2.20, as Debian's "
             '`mandelbulber2` package installs them, under CC-BY 4.0, by the authors named), '
             'opened by raymarch as they are shipped: their camera, formulas, lights, colours '
             f'and fog. The other {len(shown) - theirs} are scenes of [`examples/`](../examples).', '']
    for name, source, title, words in shown:
        picture = os.path.join('images', 'showcase', name + '.jpg')
        lines.append(f'### {title}')
        lines.append('')
        lines.append(f'![{title}]({picture})')
        lines.append('')
        who = credit(source)
        if who:
            lines.append(f'{words} *{os.path.basename(source)[:-6]}* by {who} (CC-BY 4.0), '
                         "from Mandelbulber 2's example library.")
        else:
            lines.append(f'{words} [`{source}`](../{source}).')
        lines.append('')
    lines.append(END)
    return '\n'.join(lines)


def write_gallery(args):
    path = os.path.join(ROOT, 'docs', 'gallery.md')
    text = open(path, encoding='utf-8').read()
    if BEGIN in text and END in text:
        head, rest = text.split(BEGIN, 1)
        tail = rest.split(END, 1)[1]
    else:  # the first time: after the page's introduction, before its first scene
        cut = text.index('\n## ')
        head, tail = text[:cut + 1], '\n\n' + text[cut + 1:]
    new = head + section(args) + tail
    partial = path + '.partial'
    with open(partial, 'w', encoding='utf-8') as f:
        f.write(new)
    os.replace(partial, path)


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    p.add_argument('--raymarch', default=os.path.join(ROOT, 'build', 'raymarch'))
    p.add_argument('--examples', default=EXAMPLES)
    p.add_argument('--width', type=int, default=1920)
    p.add_argument('--height', type=int, default=1080)
    p.add_argument('--spp', type=int, default=16)
    p.add_argument('--only', default='')
    p.add_argument('--timeout', type=float, default=1800)
    args = p.parse_args()
    for name, source, _, _ in VIEWS:
        if args.only not in name:
            continue
        path = os.path.join(ROOT, source) if credit(source) is None else \
            os.path.join(args.examples, source)
        if not os.path.exists(path):
            print(f'{name}: {path} not found, left as it is', file=sys.stderr)
            continue
        seconds = render(args, name, path)
        print(f'{name}: {seconds:.1f} s', flush=True)
    write_gallery(args)


if __name__ == '__main__':
    main()
