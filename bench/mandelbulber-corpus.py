#!/usr/bin/env python3
"""Mandelbulber 2's example library, rendered by both programs: which examples raymarch reads,
which it renders, whether the fractal covers the same pixels, and how long each program takes.

    python3 bench/mandelbulber-corpus.py [--only GLOB] [--limit N] [--shuffle] [--readable-first]
        [--jobs N] [--timeout S] [--refresh-mandelbulber] [--cached] [--mandelbulber-only] [--nice N]
        [--gallery N]
        [--examples DIR] [--out DIR] [--report FILE]

For every .fract file under the examples folder (default /usr/share/mandelbulber2/examples, the
422 files Mandelbulber 2.20 ships: those in folders named after their authors' collections
under CC-BY 4.0, the package's own at the top under GPL-3+), in the order of their paths:

1. Mandelbulber renders it headless at 256 x 256, one sample per pixel, as a 16-bit PNG with
   alpha (`mandelbulber2 -n -C -r 256x256 -f png16alpha -O KEY=VALUE#... -o OUT FILE`, which
   writes OUT.png). The overrides switch off what costs time without moving the fractal's
   surface: antialiasing, depth of field, volumetric and basic fog, glow, iteration fog, clouds
   (a setting 2.20 does not have: it warns and goes on), volumetric lights, ray-traced reflections,
   ambient occlusion, soft shadows and the lights' visible halos. The fog and glow matter for
   the comparison too: with them on, Mandelbulber's alpha is the fog's opacity, not sky or
   fractal. The formulas, their
   parameters, the camera and the detail level are the file's own. Its time is the "total time"
   it prints when the image is done ("9.6s", "1m 9.0s": 0.1 s steps, before the PNG is saved),
   the wall time of the whole process (starting Qt, loading textures, saving) and its CPU time.
   These renders are kept in OUT/mandelbulber/ (default bench/out/corpus/, git-ignored): the PNG,
   Mandelbulber's output, and a JSON file with the times, the load average, the date, the
   Mandelbulber version and the command. The next run reuses them while the example file and the
   command are the same (one that ran out of time is tried again with a longer --timeout);
   --refresh-mandelbulber renders them again, --mandelbulber-only renders only them, --cached
   starts no Mandelbulber (the examples without a kept render are compared with nothing).
2. raymarch reads and renders the same file, with the same settings switched off in a copy of it
   (with --as-shipped, the file as it is): `raymarch validate FILE.fract` says whether it reads
   it (and the message when it does not; each note on a setting it ignored or approximated is a
   line on the error stream), then `raymarch render FILE.fract --width 256 --height 256 --spp 1
   --alpha --threads N -q -o X.png --stats-json X.json` (the program named by the environment's
   RAYMARCH, default build/raymarch; RAYMARCH_COMMIT names the commit it was built from for the
   report, default this checkout's HEAD) into OUT/raymarch/. It records render_seconds from the
   statistics, the wall and CPU time, and a failure's message.
3. The masks: a pixel is fractal where its alpha is at least one half, sky otherwise, in each
   image; the mask difference is the share of the frame where the two disagree. A view filled with
   fractal (a camera among the folds) has no sky, so its masks agree whatever is drawn; the
   likeness, the correlation of the two pictures' brightness at 64 x 64, says whether the two
   programs show the same thing there (near 0: another view or shape).

Both programs use every core (nproc; Mandelbulber's limit_CPU_cores, raymarch's --threads; say
another number with --threads), one example at a time (--jobs runs several, which only makes
sense on a machine with cores to spare), each render stopped after --timeout seconds (180).

It writes the report, docs/mandelbulber-corpus.md (a summary, then one row per example), and all
the results as OUT/results.json. With --gallery N it also writes side-by-side pictures of N
examples (Mandelbulber, raymarch, where the masks differ) to images/corpus/ beside the report
and shows them, with their authors' collections, in the report: those that match (masks within
2 %, likeness 0.5 or more), those with the fractal filling a fifth to nine tenths of the frame
first, one per formula.

Needs Python 3.9+ with numpy and Pillow (`pip install numpy pillow` in a virtual environment;
the test command's build/venv has both), mandelbulber2 on PATH (MANDELBULBER names another) and,
but for --mandelbulber-only, a raymarch that reads .fract files.
"""
import argparse
import fnmatch
import hashlib
import json
import os
import re
import runpy
import shutil
import signal
import statistics
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES = '/usr/share/mandelbulber2/examples'
SIZE = 256
ALIKE = 0.5  # the likeness from which two pictures count as showing the same (see likeness())
# Settings that cost Mandelbulber time, or make its alpha something other than "fractal here",
# without moving the fractal's surface.
MB_OVERRIDES = [
    'antialiasing_enabled=0', 'DOF_enabled=0', 'DOF_monte_carlo=0', 'volumetric_fog_enabled=0',
    'basic_fog_enabled=0', 'glow_enabled=0', 'iteration_fog_enable=0', 'clouds_enable=0',
    'main_light_volumetric_enabled=0', 'aux_light_volumetric_enabled_1=0',
    'aux_light_volumetric_enabled_2=0', 'aux_light_volumetric_enabled_3=0',
    'aux_light_volumetric_enabled_4=0', 'raytraced_reflections=0', 'ambient_occlusion_enabled=0',
    'MC_soft_shadows_enable=0', 'aux_light_visibility=0', 'main_light_visibility=0',
]
# Mandelbulber 2.20's formula numbers (fractal_list.hpp's enum) and the names it gives them.
FORMULA_NAMES = os.path.join(ROOT, 'bench', 'mandelbulber-formulas.txt')


# The CPU model (lscpu) and core count (nproc), as the explorer's latency benchmark reports them.
machine = runpy.run_path(os.path.join(ROOT, 'bench', 'explorer-latency.py'))['machine']


def formula_names():
    names = {}
    if os.path.exists(FORMULA_NAMES):
        for line in open(FORMULA_NAMES):
            parts = line.split()
            if len(parts) == 2 and parts[0].isdigit():
                names[int(parts[0])] = parts[1]
    return names


def first_formula(text, names):
    """The example's first formula, by Mandelbulber's name (2, the Mandelbulb, when it names none),
    and whether it is a hybrid."""
    m = re.search(r'^formula_1 (\d+);', text, re.M)
    number = int(m.group(1)) if m else 2
    hybrid = re.search(r'^hybrid_fractal_enable true;', text, re.M) is not None
    return names.get(number, f'formula {number}'), number, hybrid


def collection(rel):
    """The author of an example's collection, from its folder's name ("Graeme McLaren  collection -
    license ..."), or None for the examples at the top."""
    folder = os.path.dirname(rel)
    if not folder:
        return None
    return re.sub(r'\s+', ' ', folder.split(' collection')[0]).strip()


def safe_name(rel):
    """A file name for an example's outputs: the collection's author and the file's name, with
    anything but letters, digits, dots and dashes made an underscore."""
    base = os.path.basename(rel)
    base = base[:-len('.fract')] if base.endswith('.fract') else base
    author = collection(rel)
    name = (author + '--' if author else '') + base
    return re.sub(r'[^A-Za-z0-9.-]+', '_', name).strip('_') or 'example'


def run_timed(command, timeout, env=None, log=None):
    """Runs a command, its output into the log file; returns (exit status, or None when it ran out
    of time, wall seconds, CPU seconds (user + system, its threads and children together), output)."""
    log = log or os.devnull
    start = time.monotonic()
    with open(log, 'wb') as f:
        proc = subprocess.Popen(command, stdout=f, stderr=subprocess.STDOUT, env=env,
                                start_new_session=True)
        status = None
        try:
            while True:
                pid, code, usage = os.wait4(proc.pid, os.WNOHANG)
                if pid:
                    status = os.waitstatus_to_exitcode(code)
                    break
                if time.monotonic() - start > timeout:
                    os.killpg(proc.pid, signal.SIGKILL)
                    _, code, usage = os.wait4(proc.pid, 0)
                    break
                time.sleep(0.02)
        except BaseException:  # interrupted: the renderer (in a session of its own) goes too
            os.killpg(proc.pid, signal.SIGKILL)
            os.wait4(proc.pid, 0)
            raise
        proc.returncode = status if status is not None else -signal.SIGKILL
    wall = time.monotonic() - start
    text = open(log, 'rb').read().decode('utf-8', 'replace') if log != os.devnull else ''
    return status, wall, usage.ru_utime + usage.ru_stime, text


def mb_seconds(text):
    """Seconds from Mandelbulber's last "total time: ..." ("12.3s", or with "m" and "h" parts)."""
    found = re.findall(r'total time: ([0-9hms. ]+)', text)
    if not found:
        return None
    unit = {'h': 3600, 'm': 60, 's': 1}
    return round(sum(float(part[:-1]) * unit[part[-1]] for part in found[-1].split() if part[-1] in unit), 2)


_mb_version = None


def mb_version(binary):
    global _mb_version
    if _mb_version is None:
        try:
            out = subprocess.run([binary, '--version'], capture_output=True, text=True, timeout=60,
                                 env=dict(os.environ, QT_QPA_PLATFORM='offscreen')).stdout
            m = re.search(r'Mandelbulber [0-9.]+', out)
            _mb_version = m.group(0) if m else 'unknown version'
        except (OSError, subprocess.TimeoutExpired):
            _mb_version = 'unknown version'
    return _mb_version


def mandelbulber(args, path, rel, cache):
    """Mandelbulber's render of one example, from the cache when it holds one for this file and
    command."""
    name = safe_name(rel)
    png, meta, log = (os.path.join(cache, name + ext) for ext in ('.png', '.json', '.log'))
    digest = hashlib.sha256(open(path, 'rb').read()).hexdigest()
    threads = str(args.threads)
    command = [args.mandelbulber, '-n', '-C', '-r', f'{SIZE}x{SIZE}', '-f', 'png16alpha',
               '-O', '#'.join(MB_OVERRIDES + [f'limit_CPU_cores={threads}']),
               '-o', os.path.join(cache, name), path]
    if not args.refresh_mandelbulber and os.path.exists(meta):
        try:
            old = json.load(open(meta))
            same = old.get('sha256') == digest and old.get('command') == command
            # A render that ran out of time is tried again when the limit is now longer (but for
            # --cached, which starts none).
            if same and (not old.get('timed_out') or old.get('timeout', 0) >= args.timeout or args.cached):
                return old
        except (ValueError, OSError):
            pass
    if args.cached:  # none kept: the row says so
        return {'file': rel, 'missing': True, 'rendered': False, 'timed_out': False, 'render_seconds': None,
                'cpu_seconds': None, 'png': None}
    if os.path.exists(png):
        os.remove(png)
    nice = ['nice', '-n', str(args.nice)] if args.nice else []
    env = dict(os.environ, QT_QPA_PLATFORM='offscreen')
    status, wall, cpu, text = run_timed(nice + command, args.timeout, env, log)
    result = {
        'file': rel, 'sha256': digest, 'version': mb_version(args.mandelbulber), 'command': command,
        'nice': args.nice, 'threads': args.threads, 'timeout': args.timeout,
        'timed_out': status is None, 'exit_status': status,
        'rendered': status == 0 and os.path.exists(png), 'png': os.path.basename(png),
        'render_seconds': mb_seconds(text), 'wall_seconds': round(wall, 2),
        'cpu_seconds': round(cpu, 2),
        'load': os.getloadavg()[0], 'date': time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime()),
    }
    with open(meta, 'w') as f:
        json.dump(result, f, indent=1)
    return result


def with_overrides(path, out):
    """A copy of the example with the settings MB_OVERRIDES switches off written into it, as a
    .fract file says them ("DOF_enabled false;"), so that raymarch renders what Mandelbulber does.
    Returns the copy's path and, for each of its lines, the original's line number (None where
    the line is new)."""
    switched = [o.split('=')[0] for o in MB_OVERRIDES if o != 'clouds_enable=0']  # not in 2.20
    keys = set(switched)
    lines = [(number, line) for number, line in enumerate(open(path, errors='replace').read().splitlines(), 1)
             if line.split(' ', 1)[0] not in keys]
    at = next((i + 1 for i, (_, line) in enumerate(lines) if line == '[main_parameters]'), len(lines))
    lines[at:at] = [(None, f'{key} false;') for key in switched]
    with open(out, 'w') as f:
        f.write('\n'.join(line for _, line in lines) + '\n')
    return out, [number for number, _ in lines]


def raymarch(args, path, rel, out):
    """raymarch's reading and render of one example: `validate` says whether it reads the file (and
    its notes on what it ignored or approximated), then `render` draws it."""
    name = safe_name(rel)
    png, stats = os.path.join(out, name + '.png'), os.path.join(out, name + '.json')
    for f in (png, stats):
        if os.path.exists(f):
            os.remove(f)
    original = None
    if not args.as_shipped:
        path, original = with_overrides(path, os.path.join(out, name + '.fract'))
    result = {'file': rel, 'imported': False, 'rendered': False, 'import_error': None,
              'render_error': None, 'notes': None, 'render_seconds': None, 'wall_seconds': None,
              'cpu_seconds': None, 'png': None}
    try:
        proc = subprocess.run([args.raymarch, 'validate', path], capture_output=True, text=True,
                              timeout=args.timeout)
    except subprocess.TimeoutExpired:
        result['import_error'] = f'reading it took more than {args.timeout:g} s'
        return result
    # The messages without the (copy's) path in front: "note: FILE:12: KEY: ..." reads "12: KEY: ...".
    lines = [line.replace(path + ':', '', 1) for line in proc.stderr.splitlines() if line.strip()]
    if original:  # the copy's line numbers as the example's
        def line_of(m):
            n = int(m.group(2))
            return m.group(1) + str(original[n - 1] if 0 < n <= len(original) and original[n - 1] else n)
        lines = [re.sub(r'^((?:note: )?)(\d+)', line_of, line) for line in lines]
    clean = [re.sub(r'^(\d+(:\d+)*: )?(error|note|warning): ', r'\1', line) for line in lines]
    if proc.returncode != 0:
        message = ' '.join(c for c, line in zip(clean, lines) if not line.startswith('note:'))
        result['import_error'] = message[:600] or f'exit status {proc.returncode}'
        return result
    result['imported'] = True
    # One note a setting left out or approximated.
    notes = [c for c, line in zip(clean, lines) if line.startswith('note:')]
    result['note_lines'] = notes
    # Not counted either: the line listing the settings that do not change a still picture, and
    # the notes on the settings this script switched off in the copy.
    switched = set() if args.as_shipped else set(o.split('=')[0] for o in MB_OVERRIDES)
    result['notes'] = sum('do not change a still picture' not in n and
                          re.sub(r'^\d+: ', '', n).split(':')[0] not in switched for n in notes)
    command = [args.raymarch, 'render', path, '--width', str(SIZE), '--height', str(SIZE),
               '--spp', '1', '--alpha', '--threads', str(args.threads), '-q', '-o', png,
               '--stats-json', stats]
    status, wall, cpu, text = run_timed(command, args.timeout, log=os.path.join(out, name + '.log'))
    result['wall_seconds'], result['cpu_seconds'] = round(wall, 3), round(cpu, 3)
    if status is None:
        result['render_error'] = f'ran out of time ({args.timeout:g} s)'
    elif status != 0 or not os.path.exists(png):
        lines = [line for line in text.splitlines() if line.strip()]
        result['render_error'] = ' '.join(lines[-3:]) or f'exit status {status}'
    else:
        result['rendered'] = True
        result['png'] = os.path.basename(png)
        try:
            result['render_seconds'] = round(json.load(open(stats))['render_seconds'], 4)
        except (OSError, ValueError, KeyError):
            pass
    return result


def masks(mb_png, rm_png):
    """Both images' fractal masks (alpha at least one half) and the share of pixels where they
    differ, in percent; None when an image is missing or the sizes differ."""
    import numpy as np
    from PIL import Image
    a = np.asarray(Image.open(mb_png).convert('RGBA'))[..., 3] >= 128
    b = np.asarray(Image.open(rm_png).convert('RGBA'))[..., 3] >= 128
    if a.shape != b.shape:
        return a, b, None
    return a, b, float(100.0 * (a != b).mean())


def likeness(mb_png, rm_png):
    """How alike the two pictures are where the masks cannot tell (a view filled with fractal): the
    correlation of their brightness, each shrunk to 64 x 64, from -1 to 1. The programs light and
    colour differently, so it is a rough signal: another view gives about 0, the same view of the
    same shape 0.5 or more, a near shape (a hybrid drawn with its first formula only) can reach
    0.47."""
    import numpy as np
    from PIL import Image
    a, b = (np.asarray(Image.open(f).convert('L').resize((64, 64), Image.BOX), np.float64).ravel()
            for f in (mb_png, rm_png))
    if a.std() < 1e-6 or b.std() < 1e-6:
        return 0.0
    return float(np.corrcoef(a, b)[0, 1])


def gallery_picture(mb_png, rm_png, out_png):
    """Mandelbulber's image, raymarch's, and where their masks differ (white: fractal in both;
    orange: in Mandelbulber's only; blue: in raymarch's only), side by side."""
    import numpy as np
    from PIL import Image
    a, b, _ = masks(mb_png, rm_png)
    diff = np.zeros(a.shape + (3,), np.uint8)
    diff[a & b] = (235, 235, 235)
    diff[a & ~b] = (255, 140, 0)
    diff[~a & b] = (40, 120, 255)
    panels = [Image.open(mb_png).convert('RGB'), Image.open(rm_png).convert('RGB'), Image.fromarray(diff)]
    w, h = panels[0].size
    sheet = Image.new('RGB', (3 * w + 8, h), (255, 255, 255))
    for i, panel in enumerate(panels):
        sheet.paste(panel.resize((w, h)), (i * (w + 4), 0))
    sheet.save(out_png, optimize=True)


def examples(args):
    found = []
    for dirpath, _, files in os.walk(args.examples):
        for f in files:
            if f.endswith('.fract'):
                path = os.path.join(dirpath, f)
                found.append((os.path.relpath(path, args.examples), path))
    found.sort()
    if args.only:
        found = [(rel, path) for rel, path in found
                 if fnmatch.fnmatch(rel, args.only) or fnmatch.fnmatch(os.path.basename(rel), args.only)]
    return found[:args.limit] if args.limit else found


def median(values):
    return statistics.median(values) if values else None


def cell(text, width=90):
    """A table cell: one line, no column bars, at most `width` characters."""
    text = re.sub(r'\s+', ' ', str(text)).replace('|', '/')
    return text if len(text) <= width else text[:width - 1] + '…'


def seconds(value):
    return '' if value is None else f'{value:.2f}' if value < 10 else f'{value:.1f}'


def summarise(rows):
    both = [r for r in rows if r['mask_difference'] is not None]
    matched = [r for r in both if r['mask_difference'] <= 5]
    timed = [r for r in matched if r['mandelbulber']['render_seconds'] and r['raymarch']['render_seconds']]
    return {
        'files': len(rows),
        'mandelbulber_rendered': sum(r['mandelbulber']['rendered'] for r in rows),
        'mandelbulber_timed_out': sum(r['mandelbulber']['timed_out'] for r in rows),
        'mandelbulber_missing': sum(bool(r['mandelbulber'].get('missing')) for r in rows),
        'imported': sum(bool(r['raymarch'] and r['raymarch']['imported']) for r in rows),
        'rendered': sum(bool(r['raymarch'] and r['raymarch']['rendered']) for r in rows),
        'compared': len(both),
        'within_2_percent': sum(r['mask_difference'] <= 2 for r in both),
        'within_5_percent': len(matched),
        'filled': sum(r['coverage'] >= 99.99 and r['mask_difference'] <= 0.01 for r in both),
        'outline_within_2_percent': sum(r['mask_difference'] <= 2 and not (
            r['coverage'] >= 99.99 and r['mask_difference'] <= 0.01) for r in both),
        'filled_alike': sum(r['coverage'] >= 99.99 and r['mask_difference'] <= 0.01
                            and r['likeness'] >= ALIKE for r in both),
        'missing_unread': sum(bool(r['mandelbulber'].get('missing')) and not (
            r['raymarch'] and r['raymarch']['imported']) for r in rows),
        'median_ratio': median([r['mandelbulber']['render_seconds'] / r['raymarch']['render_seconds']
                                for r in timed]),
        'median_cpu_ratio': median([r['mandelbulber']['cpu_seconds'] / r['raymarch']['cpu_seconds']
                                    for r in timed if r['raymarch'].get('cpu_seconds')]),
        'timed': len(timed),
        'median_ratio_alike': median([r['mandelbulber']['render_seconds'] / r['raymarch']['render_seconds']
                                      for r in timed if r['likeness'] >= ALIKE]),
        'timed_alike': sum(r['likeness'] >= ALIKE for r in timed),
    }


def choose_gallery(rows, count):
    """Examples that match: masks within 2 % and a likeness of ALIKE or more, those with the fractal
    filling a fifth to nine tenths of the frame first (their outline shows), one per first formula,
    the likest first; then, short of pictures, the next likest of any formula. Only the authors'
    collections (CC-BY 4.0) are pictured, not the package's own GPL-3+ examples."""
    good = [r for r in rows if r['mask_difference'] is not None and r['mask_difference'] <= 2
            and r['likeness'] >= ALIKE and collection(r['file'])]
    good.sort(key=lambda r: (not 20 <= r['coverage'] <= 90, -r['likeness']))
    chosen, formulas = [], set()
    for r in good:
        if r['formula'] not in formulas:
            chosen.append(r)
            formulas.add(r['formula'])
    for r in good:
        if len(chosen) < count and r not in chosen:
            chosen.append(r)
    return chosen[:count]


def write_report(args, rows, summary, gallery, started):
    model, cores = machine()
    load = ', '.join(f'{x:.2f}' for x in os.getloadavg())
    try:
        version = subprocess.run([args.raymarch, '--version'], capture_output=True, text=True).stdout.strip()
    except OSError:
        version = 'unknown version'
    commit = os.environ.get('RAYMARCH_COMMIT') or subprocess.run(
        ['git', '-C', ROOT, 'rev-parse', '--short', 'HEAD'], capture_output=True, text=True).stdout.strip() \
        or 'unknown commit'
    command = ' '.join(['python3', 'bench/mandelbulber-corpus.py'] + [
        a if re.fullmatch(r'[A-Za-z0-9_./=,:-]+', a) else "'" + a + "'" for a in sys.argv[1:]])
    ratio = summary['median_ratio']
    out = []
    w = out.append
    w('# Mandelbulber 2\'s example library in raymarch\n')
    w(f'Example files that Mandelbulber 2 ships ({summary["files"]} .fract files: its authors\' '
      'collections under CC-BY 4.0, the package\'s own examples under GPL-3+), rendered '
      f'at {SIZE} x {SIZE}, one sample per pixel, by Mandelbulber and by raymarch, which reads the .fract '
      'file itself. Made by `bench/mandelbulber-corpus.py`; its opening comment says how each number is '
      'taken.\n')
    w('## Summary\n')
    w('| | examples |')
    w('|---|---:|')
    w(f'| example files | {summary["files"]} |')
    missing = summary['mandelbulber_missing']
    unread = summary['missing_unread']
    if missing and unread == missing:
        missing = f', not rendered: the {missing} files raymarch does not read'
    elif missing:
        missing = f', {missing} not rendered yet' + (f', {unread} of them files raymarch does not '
                                                     'read' if unread else '')
    else:
        missing = ''
    w(f'| rendered by Mandelbulber | {summary["mandelbulber_rendered"]} '
      f'({summary["mandelbulber_timed_out"]} ran out of time{missing}) |')
    w(f'| read by raymarch | {summary["imported"]} |')
    w(f'| rendered by raymarch | {summary["rendered"]} |')
    w(f'| fractal and sky on the same pixels, within 2 % of the frame | {summary["within_2_percent"]} '
      f'of {summary["compared"]} rendered by both |')
    w(f'| of those, the fractal\'s outline in view (not filling the frame in both) | '
      f'{summary["outline_within_2_percent"]} |')
    w(f'| within 5 % | {summary["within_5_percent"]} |')
    w(f'| of those, views filled with fractal in both (the masks cannot differ) | {summary["filled"]} '
      f'({summary["filled_alike"]} with a likeness of {ALIKE} or more) |')
    w('| median render time, Mandelbulber / raymarch | ' + (f'{ratio:.1f}x over the {summary["timed"]} '
      'examples within 5 %' if ratio else 'none to compare yet') + ' |')
    if summary['median_ratio_alike']:
        w(f'| the same, over the {summary["timed_alike"]} of them with a likeness of {ALIKE} or more | '
          f'{summary["median_ratio_alike"]:.1f}x |')
    if summary['median_cpu_ratio']:
        w('| median CPU time (user + system, whole process), Mandelbulber / raymarch | '
          f'{summary["median_cpu_ratio"]:.1f}x |')
    w('')
    nices = sorted({r['mandelbulber'].get('nice', 0) for r in rows if r['mandelbulber']['rendered']})
    loads = [r['mandelbulber']['load'] for r in rows if r['mandelbulber'].get('load') is not None]
    busy = sum(load > cores + 1 for load in loads)
    if any(nices):
        w(f'**The clock times are not comparable in this run.** Mandelbulber ran under nice -n '
          f'{"/".join(map(str, nices))} (beside other work: load average {min(loads):.1f} to '
          f'{max(loads):.1f} on {cores} cores while it rendered), raymarch at normal priority, so '
          'Mandelbulber\'s clock times are stretched many times over and some renders ran out of time '
          'that would not have on a quiet machine. The CPU-time ratio, which counts only the work each '
          'process did, is the one to read.\n')
    elif loads:
        w(f'Load: the one-minute load average as each Mandelbulber render ended was {min(loads):.1f} '
          f'to {max(loads):.1f} on {cores} cores (median {median(loads):.1f}: its own {cores} '
          f'threads); {busy} of the {len(loads)} renders ended above {cores + 1}, with other work '
          'beside them, which can stretch their clock time up to about twice. The CPU-time ratio, '
          'which counts only the work each process did, is unaffected.\n')
    w(f'Command: `{command}`, with {version or "raymarch"} (commit {commit}) and '
      f'{mb_version(args.mandelbulber)}; {args.threads} threads for each program.\n')
    w(f'Machine: {model}, {cores} cores (nproc); load average {load} at the end; started {started}, '
      f'finished {time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}. The Mandelbulber renders are '
      'reused from earlier runs while the example file and the command are the same: each one\'s date and '
      'load average are in its JSON file.\n')
    w('Mandelbulber renders with these settings switched off: ' + ', '.join(
        f'`{o.split("=")[0]}`' for o in MB_OVERRIDES) + '. None moves the fractal\'s surface; with fog or '
      'glow on, its alpha channel holds the fog\'s opacity instead of where the fractal is. The mask '
      'difference is the share of the frame where one program shows fractal (alpha at least one half) '
      'and the other sky. The likeness is the correlation of the two pictures\' brightness (shrunk to '
      '64 x 64, from -1 to 1): the programs light and colour differently, so it is a rough signal, to '
      'read with the pictures: another view gives about 0, the same view of the same shape '
      f'{ALIKE} or more; it is what tells a view filled with fractal, whose masks always agree, drawn '
      'right from one drawn wrong. Times are each program\'s own: '
      'Mandelbulber\'s "total time" (0.1 s steps) and '
      'raymarch\'s render_seconds, the render alone, without starting up or saving the picture; the '
      'ratio is Mandelbulber\'s over raymarch\'s. The CPU ratio is that of the whole processes\' CPU '
      'time (user + system: starting, reading, rendering, saving), which other work on the machine '
      'does not stretch.\n')
    if gallery:
        w('## Side by side\n')
        w('Left Mandelbulber, middle raymarch, right where the fractal is: white in both, orange in '
          'Mandelbulber\'s picture only, blue in raymarch\'s only. The examples are from Mandelbulber '
          '2\'s example library, by the authors named.\n')
        for r in gallery:
            author = collection(r['file'])
            credit = (f'{author}\'s collection, CC-BY 4.0' if author else
                      'Mandelbulber 2\'s own examples, the Mandelbulber authors, GPL-3+')
            w(f'**{os.path.basename(r["file"])[:-6]}** ({r["formula"]}; {credit}, from '
              f'Mandelbulber 2\'s example library): masks differ on {r["mask_difference"]:.2f} % '
              f'of the frame, likeness {r["likeness"]:.2f}.\n')
            w(f'![{os.path.basename(r["file"])[:-6]}, Mandelbulber and raymarch]'
              f'(images/corpus/{r["gallery"]})\n')
    w('## Every example\n')
    w('| file | first formula | read? | rendered? | masks differ | likeness | Mandelbulber s | raymarch s '
      '| ratio | CPU ratio |')
    w('|---|---|---|---|---:|---:|---:|---:|---:|---:|')
    for r in rows:
        m, rm = r['mandelbulber'], r['raymarch']
        formula = r['formula'] + (' (hybrid)' if r['hybrid'] else '')
        if not rm:
            read, drawn = 'not tried', ''
        elif not rm['imported']:
            read, drawn = 'no: ' + cell(rm['import_error']), ''
        else:
            read = 'yes' + (f' ({rm["notes"]} note{"s" if rm["notes"] > 1 else ""})' if rm['notes'] else '')
            drawn = 'yes' if rm['rendered'] else 'no: ' + cell(rm['render_error'])
        mb_time = seconds(m['render_seconds']) if m['rendered'] else \
            f'ran out ({m["timeout"]:g})' if m['timed_out'] else 'not yet' if m.get('missing') else 'failed'
        rm_time = seconds(rm['render_seconds']) if rm and rm['rendered'] else ''
        diff = '' if r['mask_difference'] is None else f'{r["mask_difference"]:.2f} %'
        alike = '' if r['likeness'] is None else f'{r["likeness"]:.2f}'
        ratio = cpu = ''
        if m['rendered'] and m['render_seconds'] and rm and rm['rendered'] and rm['render_seconds']:
            ratio = f'{m["render_seconds"] / rm["render_seconds"]:.1f}'
            if m.get('cpu_seconds') and rm.get('cpu_seconds'):
                cpu = f'{m["cpu_seconds"] / rm["cpu_seconds"]:.1f}'
        w(f'| {cell(r["file"], 120)} | {formula} | {read} | {drawn} | {diff} | {alike} | {mb_time} '
          f'| {rm_time} | {ratio} | {cpu} |')
    w('')
    with open(args.report, 'w') as f:
        f.write('\n'.join(out))


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    p.add_argument('--examples', default=EXAMPLES, help='the folder of .fract files (default %(default)s)')
    p.add_argument('--only', help='only the examples whose path (or file name) matches this pattern')
    p.add_argument('--limit', type=int, help='only the first N examples (after --only)')
    p.add_argument('--shuffle', action='store_true',
                   help='render the examples in a mixed order (the same every time), so that a run '
                   'stopped early has some of every collection; the report keeps the order of paths')
    p.add_argument('--readable-first', action='store_true',
                   help='render first the examples raymarch reads (raymarch validate), then the others')
    p.add_argument('--jobs', type=int, default=1,
                   help='examples at a time (default 1: each program already uses every core)')
    p.add_argument('--timeout', type=float, default=180, help='seconds each render may take (default 180)')
    p.add_argument('--threads', type=int, default=machine()[1],
                   help='threads for each program (default: nproc)')
    p.add_argument('--nice', type=int, default=0, help='run Mandelbulber under nice -n N (default 0)')
    p.add_argument('--refresh-mandelbulber', action='store_true', help='render the Mandelbulber images again')
    p.add_argument('--cached', action='store_true',
                   help='start no Mandelbulber: its renders kept already, and for the others none')
    p.add_argument('--as-shipped', action='store_true',
                   help='raymarch reads the example files as they are, with the settings Mandelbulber\'s '
                   'renders switch off (fog, depth of field, ...) still on')
    p.add_argument('--mandelbulber-only', action='store_true',
                   help='only the Mandelbulber renders (to fill the cache), no raymarch, no report')
    p.add_argument('--gallery', type=int, default=0, metavar='N',
                   help='also write side-by-side pictures of N examples to images/corpus/ beside the report')
    p.add_argument('--out', default=os.path.join(ROOT, 'bench', 'out', 'corpus'),
                   help='where renders and results go (default bench/out/corpus: mandelbulber/, the kept '
                   'Mandelbulber renders; raymarch/; results.json)')
    p.add_argument('--report', default=os.path.join(ROOT, 'docs', 'mandelbulber-corpus.md'),
                   help='the markdown report (default docs/mandelbulber-corpus.md)')
    args = p.parse_args()
    args.mandelbulber = os.environ.get('MANDELBULBER', 'mandelbulber2')
    args.raymarch = os.environ.get('RAYMARCH', os.path.join(ROOT, 'build', 'raymarch'))
    mb_out, rm_out = os.path.join(args.out, 'mandelbulber'), os.path.join(args.out, 'raymarch')
    os.makedirs(mb_out, exist_ok=True)
    os.makedirs(rm_out, exist_ok=True)
    if not shutil.which(args.mandelbulber):
        sys.exit(f'no {args.mandelbulber} on PATH (MANDELBULBER names another)')
    if (args.readable_first or not args.mandelbulber_only) and not os.access(args.raymarch, os.X_OK):
        sys.exit(f'no raymarch program at {args.raymarch}; build it (cmake --preset release && cmake --build '
                 '--preset release --target raymarch) or name it with RAYMARCH')
    todo = examples(args)
    if not todo:
        sys.exit(f'no .fract files under {args.examples}' + (f' matching {args.only}' if args.only else ''))
    names = formula_names()
    started = time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())

    def one(item):
        index, (rel, path) = item
        formula, number, hybrid = first_formula(open(path, errors='replace').read(), names)
        row = {'file': rel, 'formula': formula, 'formula_number': number, 'hybrid': hybrid,
               'mask_difference': None, 'coverage': None, 'likeness': None, 'raymarch': None}
        row['mandelbulber'] = m = mandelbulber(args, path, rel, mb_out)
        mb_said = ('ran out of time' if m['timed_out'] else f"{m['render_seconds']} s" if m['rendered']
                   else 'not rendered (--cached)' if m.get('missing') else 'failed')
        line = f'[{index + 1}/{len(todo)}] {rel} ({formula}): Mandelbulber {mb_said}'
        if not args.mandelbulber_only:
            row['raymarch'] = rm = raymarch(args, path, rel, rm_out)
            if not rm['imported']:
                line += ', raymarch does not read it: ' + cell(rm['import_error'], 100)
            elif not rm['rendered']:
                line += ', raymarch did not render it: ' + cell(rm['render_error'], 100)
            else:
                line += f", raymarch {rm['render_seconds']} s"
                if m['rendered']:
                    a, b, diff = masks(os.path.join(mb_out, m['png']), os.path.join(rm_out, rm['png']))
                    if diff is None:  # a stereo pair, drawn by Mandelbulber side by side
                        line += (f', the pictures differ in size ({a.shape[1]} x {a.shape[0]} '
                                 f'and {b.shape[1]} x {b.shape[0]})')
                        print(line, file=sys.stderr, flush=True)
                        return row
                    row['mask_difference'] = diff
                    row['coverage'] = float(100.0 * a.mean())
                    row['likeness'] = likeness(os.path.join(mb_out, m['png']),
                                               os.path.join(rm_out, rm['png']))
                    line += f', masks differ on {diff:.2f} %, likeness {row["likeness"]:.2f}'
        print(line, file=sys.stderr, flush=True)
        return row

    signal.signal(signal.SIGTERM, lambda *_: sys.exit('stopped'))  # so that the renders running stop too
    order = list(enumerate(todo))
    if args.shuffle:
        order.sort(key=lambda item: hashlib.sha256(item[1][0].encode()).hexdigest())
    if args.readable_first:
        def unreadable(item):
            return subprocess.run([args.raymarch, 'validate', item[1][1]], capture_output=True).returncode
        order.sort(key=lambda item: unreadable(item) != 0)
    if args.jobs > 1:
        with ThreadPoolExecutor(max_workers=args.jobs) as pool:
            rows = list(pool.map(one, order))
    else:
        rows = list(map(one, order))
    rows.sort(key=lambda r: r['file'])
    if args.mandelbulber_only:
        return
    summary = summarise(rows)
    gallery = choose_gallery(rows, args.gallery) if args.gallery else []
    if gallery:
        folder = os.path.join(os.path.dirname(os.path.abspath(args.report)), 'images', 'corpus')
        os.makedirs(folder, exist_ok=True)
        for r in gallery:
            r['gallery'] = safe_name(r['file']) + '.png'
            gallery_picture(os.path.join(mb_out, r['mandelbulber']['png']),
                            os.path.join(rm_out, r['raymarch']['png']), os.path.join(folder, r['gallery']))
    with open(os.path.join(args.out, 'results.json'), 'w') as f:
        json.dump({'summary': summary, 'command': sys.argv, 'started': started, 'machine': machine(),
                   'examples': rows}, f, indent=1)
    write_report(args, rows, summary, gallery, started)
    ratio = f'{summary["median_ratio"]:.2f}' if summary['median_ratio'] else 'none to compare'
    print(f'{summary["files"]} examples: {summary["imported"]} read, {summary["rendered"]} rendered, masks '
          f'within 2 %: {summary["within_2_percent"]}, within 5 %: {summary["within_5_percent"]}; median '
          f'render time Mandelbulber / raymarch: {ratio}\nreport: {args.report}; results: '
          f'{os.path.join(args.out, "results.json")}')


if __name__ == '__main__':
    main()
