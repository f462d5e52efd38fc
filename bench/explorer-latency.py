#!/usr/bin/env python3
"""Input latency of `raymarch explore`, measured in a headless browser.

    python3 bench/explorer-latency.py BUILD/raymarch SOURCE_DIR [--inputs 15] [--size 960x540]
                                      [--scenes mandelbulb,menger,mandelbox]

For each example scene (a temporary copy at the given render size) it starts the server, opens the
explorer page in headless Chromium and makes a number of orbit steps, one at a time: each waits for
the full-resolution frame of the last before the next starts. It prints a markdown table of the
medians of input -> first frame and input -> first full-resolution frame, as the page measures
them (from sending the camera to drawing the frame, performance marks) and as the server reports
them (X-Input-Ms: from the input arriving to the frame being ready), with the machine and its load.
"""
import argparse
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def machine():
    """The CPU model name and core count, as lscpu and nproc give them."""
    model = platform.processor() or 'unknown CPU'
    try:
        for line in subprocess.run(['lscpu'], capture_output=True, text=True).stdout.splitlines():
            if line.startswith('Model name:'):
                model = line.split(':', 1)[1].strip()
    except OSError:
        pass
    return model, len(os.sched_getaffinity(0)) if hasattr(os, 'sched_getaffinity') else os.cpu_count()


def wait_for(condition, timeout, what):
    deadline = time.time() + timeout
    while time.time() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.02)
    raise RuntimeError(f'timed out after {timeout} s waiting for {what}')


def measure(t, binary, scene_file, size, inputs, chromium, driver):
    """Runs the orbit steps on one scene; returns the page's latency entries."""
    root = tempfile.mkdtemp(prefix='explorer-latency-')
    server = browser = None
    try:
        scene = t.small_copy(scene_file, root, *size)
        server, url = t.start_server(binary, scene, root)
        browser = t.start_browser(chromium, driver)
        js = browser.execute_script
        browser.get(url)
        wait_for(lambda: js('return window.rmLastFrame && window.rmLastFrame.scale === 1'), 120, 'the first full frame')
        time.sleep(0.5)
        entries = []
        for _ in range(inputs):
            count = js('return window.rmLatency.length')
            js('RM.orbitBy(24, 0)')
            entry = wait_for(lambda: js('const e = window.rmLatency[arguments[0]];'
                                        'return e && e.fullMs !== null ? e : null;', count),
                             120, 'the full-resolution frame of an orbit step')
            entries.append(entry)
            time.sleep(0.3)
        return entries
    finally:
        if browser:
            browser.quit()
        if server:
            server.terminate()
            try:
                server.wait(10)
            except subprocess.TimeoutExpired:
                server.kill()
        shutil.rmtree(root, ignore_errors=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('binary')
    parser.add_argument('source')
    parser.add_argument('--inputs', type=int, default=15)
    parser.add_argument('--size', default='960x540')
    parser.add_argument('--scenes', default='mandelbulb,menger,mandelbox')
    args = parser.parse_args()
    sys.path.insert(0, os.path.join(args.source, 'tests'))
    import explorer_browser_test as t  # the test's helpers: server, browser, scene copy
    chromium, driver = t.find_browser()
    size = tuple(int(x) for x in args.size.split('x'))
    binary = os.path.abspath(args.binary)

    rows = []
    for name in args.scenes.split(','):
        entries = measure(t, binary, os.path.join(args.source, 'examples', f'{name}.yaml'), size,
                          args.inputs, chromium, driver)
        median = lambda key: statistics.median(e[key] for e in entries if e[key] is not None)
        rows.append((name, median('firstMs'), median('fullMs'), median('serverFirstMs'), median('serverFullMs'),
                     median('firstArrivedMs')))
        print(f'{name}: {len(entries)} inputs', file=sys.stderr)

    model, cores = machine()
    load = ', '.join(f'{x:.2f}' for x in os.getloadavg())
    print(f'Explorer input latency, {size[0]}x{size[1]}, median of {args.inputs} orbit steps per scene '
          f'(headless Chromium on the same machine).\n')
    print(f'Machine: {model}, {cores} cores (nproc); load average {load}; '
          f'{time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}.\n')
    print('| scene | page: input → first frame | page: input → full-res frame '
          '| server: input → first frame | server: input → full-res frame | page: first frame received |')
    print('|---|---:|---:|---:|---:|---:|')
    for name, first, full, server_first, server_full, arrived in rows:
        print(f'| {name} | {first:.0f} ms | {full:.0f} ms | {server_first:.0f} ms | {server_full:.0f} ms '
              f'| {arrived:.0f} ms |')
    print('\nPage: from sending the camera to drawing the frame; "received": to its response arriving, '
          'before decoding and drawing. Server: X-Input-Ms, from the input arriving to the frame being ready.')


if __name__ == '__main__':
    main()
