#!/usr/bin/env python3
"""Headless-browser test of `raymarch explore`: the server and the page together.

    python3 tests/explorer_browser_test.py BUILD/raymarch SOURCE_DIR [--screenshots DIR]

Starts the server on a free port in a temporary copy of examples/mandelbulb.yaml (at 320x180, to be
quick), opens the page in headless Chromium and checks that it shows an image, that dragging
orbits the camera, that a slider changes a fractal parameter, that a bad YAML edit shows its
line:column, that requests without the token are refused, and that the explorer's final still is
the same file, byte for byte, as `raymarch render` of the saved scene.

Needs Chromium, chromedriver and Selenium (Debian: chromium chromium-driver python3-selenium);
without them it says so and exits with 77 (skipped).
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.error
import urllib.request

SKIP = 77


def read(path, mode='r'):
    with open(path, mode) as f:
        return f.read()


def find_browser():
    """The Chromium and chromedriver executables, or exit 77 if they or Selenium are missing."""
    try:
        import selenium  # noqa: F401
    except ImportError:
        print('skipped: Selenium is not installed (Debian: apt install python3-selenium)')
        sys.exit(SKIP)
    chromium = next((shutil.which(n) for n in ('chromium', 'chromium-browser', 'google-chrome') if shutil.which(n)), None)
    driver = shutil.which('chromedriver')
    if not chromium or not driver:
        print('skipped: Chromium and chromedriver are needed (Debian: apt install chromium chromium-driver)')
        sys.exit(SKIP)
    return chromium, driver


def with_size(text, width, height):
    """A scene's YAML text with render.width and render.height set (the render section written
    in block style, as the examples are)."""
    match = re.search(r'(?m)^render:[ \t]*\n((?:[ \t]+.*\n?)*)', text)
    if not match:
        return f'render:\n  width: {width}\n  height: {height}\n' + text
    body = match.group(1)
    for key, value in (('width', width), ('height', height)):
        body, count = re.subn(rf'(?m)^([ \t]+){key}:.*$', rf'\g<1>{key}: {value}', body, count=1)
        if not count:
            body = f'  {key}: {value}\n' + body
    return text[:match.start(1)] + body + text[match.end(1):]


def small_copy(source_scene, root, width=320, height=180):
    """Copies a scene into root as scene.yaml with its render size set to width x height."""
    path = os.path.join(root, 'scene.yaml')
    with open(path, 'w') as f:
        f.write(with_size(read(source_scene), width, height))
    return path


def start_server(binary, scene, root):
    """Starts `raymarch explore` on a free port; returns the process and the URL it printed."""
    process = subprocess.Popen([binary, 'explore', scene, '--port', '0', '--root', root],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 30
    while time.time() < deadline:
        line = process.stdout.readline()
        if not line:
            break
        match = re.search(r'open (http://\S+)', line)
        if match:
            return process, match.group(1)
    process.kill()
    raise RuntimeError('raymarch explore printed no URL: ' + process.stderr.read())


def start_browser(chromium, driver_path, width=1280, height=800):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for arg in ('--headless=new', '--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage',
                '--hide-scrollbars', f'--window-size={width},{height}'):
        options.add_argument(arg)
    browser = webdriver.Chrome(service=Service(driver_path), options=options)
    # The page's own size, whatever the window's frame takes.
    browser.execute_cdp_cmd('Emulation.setDeviceMetricsOverride',
                            {'width': width, 'height': height, 'deviceScaleFactor': 1, 'mobile': False})
    return browser


def camera_of(yaml_text):
    """The camera position and target of a scene's YAML text (block style, as the server writes)."""
    section = re.search(r'(?ms)^camera:\s*\n((?:[ \t]+.*\n?)+)', yaml_text).group(1)
    vector = lambda key: [float(x) for x in re.search(rf'{key}:\s*\[([^\]]*)\]', section).group(1).split(',')]
    return vector('position'), vector('target')


def azimuth(position, target):
    return math.degrees(math.atan2(position[1] - target[1], position[0] - target[0]))


class ExplorerTest(unittest.TestCase):
    binary = source = screenshots = None

    @classmethod
    def setUpClass(cls):
        chromium, driver = find_browser()
        cls.root = tempfile.mkdtemp(prefix='explorer-test-')
        cls.scene = small_copy(os.path.join(cls.source, 'examples', 'mandelbulb.yaml'), cls.root)
        cls.server, cls.url = start_server(cls.binary, cls.scene, cls.root)
        cls.base = cls.url.split('/?')[0]
        cls.token = cls.url.split('token=')[1]
        cls.browser = start_browser(chromium, driver)
        cls.browser.get(cls.url)
        cls.wait_for(lambda: cls.js('return window.rmLastFrame && window.rmLastFrame.scale === 1'), 20,
                     'a full-size frame')

    @classmethod
    def tearDownClass(cls):
        cls.browser.quit()
        cls.server.terminate()
        try:
            cls.server.wait(10)
        except subprocess.TimeoutExpired:
            cls.server.kill()
        shutil.rmtree(cls.root, ignore_errors=True)

    # --- helpers ---------------------------------------------------------------------------------
    @classmethod
    def js(cls, script, *args):
        return cls.browser.execute_script(script, *args)

    @classmethod
    def wait_for(cls, condition, timeout=10, what='the condition'):
        deadline = time.time() + timeout
        while time.time() < deadline:
            value = condition()
            if value:
                return value
            time.sleep(0.05)
        raise AssertionError(f'timed out after {timeout} s waiting for {what}')

    def pixels(self):
        """The canvas as a list of grey levels, 64x36."""
        return self.js("""
            const c = document.getElementById('canvas');
            const small = document.createElement('canvas');
            small.width = 64; small.height = 36;
            const g = small.getContext('2d');
            g.drawImage(c, 0, 0, 64, 36);
            const d = g.getImageData(0, 0, 64, 36).data;
            const out = [];
            for (let i = 0; i < d.length; i += 4) out.push((d[i] + d[i + 1] + d[i + 2]) / 3);
            return out;""")

    def wait_settled(self, after_generation):
        """Waits for a complete frame (all samples) of a generation after the one given."""
        return self.wait_for(lambda: self.js(
            'const f = window.rmLastFrame; return f && f.generation > arguments[0] && f.complete;',
            after_generation), 20, f'a complete frame after generation {after_generation}')

    def generation(self):
        return self.js('return window.rmLastFrame.generation')

    def tab(self, name):
        self.browser.find_element('css selector', f'#tabs [data-tab="{name}"]').click()

    def field(self, key):
        return next(f for f in self.js('return window.rmState.fields') if f['key'] == key)

    def save_as(self, name):
        self.tab('files')
        box = self.browser.find_element('id', 'save-path')
        box.clear()
        box.send_keys(name)
        self.browser.find_element('id', 'save-btn').click()
        path = os.path.join(self.root, name)
        self.wait_for(lambda: self.js('return window.rmState.file') == name and os.path.exists(path), 10,
                      f'{name} to be saved')
        return read(path)

    def get(self, path, token=None):
        """Status and body of a GET to the server, with the token header when given."""
        request = urllib.request.Request(self.base + path)
        if token:
            request.add_header('X-Raymarch-Token', token)
        try:
            with urllib.request.urlopen(request, timeout=10) as response:
                return response.status, response.read()
        except urllib.error.HTTPError as error:
            return error.code, error.read()

    # --- the checks, in order ----------------------------------------------------------------------
    def test_1_page_shows_an_image(self):
        grey = self.pixels()
        mean = sum(grey) / len(grey)
        variance = sum((g - mean) ** 2 for g in grey) / len(grey)
        self.assertGreater(variance, 50, 'the canvas looks uniform')
        self.assertGreater(self.js('return window.rmFrames'), 0)
        state = self.js('return window.rmState')
        self.assertEqual((state['width'], state['height']), (320, 180))
        if self.screenshots:
            self.browser.save_screenshot(os.path.join(self.screenshots, 'explorer-test.png'))

    def test_2_drag_orbits(self):
        from selenium.webdriver.common.action_chains import ActionChains
        before = self.pixels()
        generation = self.generation()
        canvas = self.browser.find_element('id', 'canvas')
        ActionChains(self.browser).move_to_element(canvas).click_and_hold() \
            .move_by_offset(40, 0).move_by_offset(40, 0).move_by_offset(40, 0).release().perform()
        self.wait_settled(generation)
        after = self.pixels()
        self.assertGreater(sum(abs(a - b) for a, b in zip(before, after)) / len(after), 1, 'the image did not change')
        saved = self.save_as('orbited.yaml')
        position, target = camera_of(saved)
        original_position, original_target = camera_of(read(self.scene))
        turned = abs((azimuth(position, target) - azimuth(original_position, original_target) + 180) % 360 - 180)
        self.assertGreater(turned, 5, f'the azimuth changed by {turned:.2f} degrees only')
        for a, b in zip(target, original_target):
            self.assertAlmostEqual(a, b, places=6, msg='the orbit moved the target')

    def test_3_slider_changes_the_power(self):
        from selenium.webdriver.common.action_chains import ActionChains
        key = 'object.mandelbulb.power'
        old = self.field(key)['value']
        before = self.pixels()
        generation = self.generation()
        self.tab('params')
        slider = self.browser.find_element('css selector', f'[data-key="{key}"] input[type=range]')
        ActionChains(self.browser).move_to_element_with_offset(slider, slider.size['width'] // 4, 0).click().perform()
        new = self.wait_for(lambda: (v := self.field(key)['value']) != old and v, 10, 'the power to change')
        self.assertRegex(self.js('return window.rmState.yaml'), rf'power:\s*{re.escape(str(new))}\b')
        self.wait_settled(generation)
        after = self.pixels()
        self.assertGreater(sum(abs(a - b) for a, b in zip(before, after)) / len(after), 0.5, 'the image did not change')

    def test_4_bad_yaml_shows_line_and_column(self):
        self.tab('scene')
        text = self.browser.find_element('id', 'yaml-text')
        good = text.get_attribute('value')
        lines = good.split('\n')
        number = next(i for i, line in enumerate(lines) if re.match(r'\s+fov:', line))
        lines[number] = re.sub(r'fov:.*', 'fov: -5', lines[number])
        bad = '\n'.join(lines)
        self.js('arguments[0].value = arguments[1]; arguments[0].dispatchEvent(new Event("input"));', text, bad)
        self.browser.find_element('id', 'yaml-apply').click()
        box = self.browser.find_element('id', 'yaml-error')
        self.wait_for(box.is_displayed, 10, 'the YAML error')
        where = re.search(r'(\d+):(\d+)', box.find_element('css selector', '.where').text)
        self.assertIsNotNone(where, box.text)
        self.assertEqual(int(where.group(1)), number + 1, box.text)
        self.assertEqual(text.get_attribute('value'), bad, 'the text was not kept as typed')
        caret = self.js('return arguments[0].selectionStart', text)
        self.assertEqual(bad[:caret].count('\n'), number, 'the caret is not on the error line')
        self.browser.find_element('id', 'yaml-revert').click()
        self.assertEqual(text.get_attribute('value'), self.js('return window.rmState.yaml'))

    def test_5_token_is_needed(self):
        self.assertEqual(self.get('/api/files')[0], 403)
        self.assertEqual(self.get('/api/files', 'wrong')[0], 403)
        self.assertEqual(self.get('/explorer.js')[0], 403)
        status, body = self.get('/api/files', self.token)
        self.assertEqual(status, 200)
        self.assertIn('files', json.loads(body))

    def test_6_final_still_matches_the_cli(self):
        self.tab('files')
        self.save_as('final.yaml')
        output = self.browser.find_element('id', 'render-output')
        output.clear()
        output.send_keys('renders/final.png')
        self.browser.find_element('id', 'render-still').click()
        link = self.wait_for(lambda: self.browser.find_elements('css selector', '#job-list .job-done a.download'),
                             40, 'the still to be rendered')[0]
        status, explorer_png = self.get('/api/download?path=renders/final.png&token=' + self.token)
        self.assertEqual(status, 200)
        self.assertIn('renders/final.png', link.get_attribute('href').replace('%2F', '/'))
        self.assertEqual(read(os.path.join(self.root, 'renders', 'final.png'), 'rb'), explorer_png)
        cli = os.path.join(self.root, 'cli.png')
        subprocess.run([self.binary, 'render', os.path.join(self.root, 'final.yaml'), '-o', cli],
                       check=True, capture_output=True, timeout=60)
        self.assertTrue(read(cli, 'rb') == explorer_png, 'the CLI render differs from the explorer still')


def main():
    args = sys.argv[1:]
    if '--screenshots' in args:
        i = args.index('--screenshots')
        ExplorerTest.screenshots = args[i + 1]
        del args[i:i + 2]
    if len(args) < 2:
        print(__doc__)
        sys.exit(2)
    ExplorerTest.binary, ExplorerTest.source = os.path.abspath(args[0]), os.path.abspath(args[1])
    find_browser()
    unittest.main(argv=[sys.argv[0]] + args[2:], verbosity=2)


if __name__ == '__main__':
    main()
