#!/usr/bin/env python3
"""Makes the explorer's screenshots for the docs, in headless Chromium at 1280x800:

    python3 scripts/explorer-screenshots.py BUILD/raymarch SOURCE_DIR [OUT_DIR]

docs/images/explorer.png: the Mandelbulb with the Parameters tab;
docs/images/explorer-keyframes.png: the Menger sponge with three keys, previewed between two.
OUT_DIR defaults to SOURCE_DIR/docs/images.
"""
import os
import shutil
import sys
import tempfile
import time



def wait_for(condition, timeout, what):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if condition():
            return
        time.sleep(0.1)
    raise RuntimeError(f'timed out after {timeout} s waiting for {what}')


def shoot(t, binary, scene, out_png, chromium, driver, prepare):
    root = tempfile.mkdtemp(prefix='explorer-shots-')
    server = browser = None
    try:
        server, url = t.start_server(binary, t.small_copy(scene, root, 320, 180), root)
        browser = t.start_browser(chromium, driver)
        browser.get(url)
        js = browser.execute_script
        wait_for(lambda: js('return window.rmState'), 30, 'the page')
        # The render size that fills the view, so that the image has no bars beside it.
        js('const r = document.getElementById("view").getBoundingClientRect();'
           'RM.setValue("render.width", String(Math.floor(r.width)));'
           'setTimeout(() => RM.setValue("render.height", String(Math.floor(r.height))), 300);')
        wait_for(lambda: js('const r = document.getElementById("view").getBoundingClientRect();'
                            'return window.rmState.height === Math.floor(r.height)'), 30, 'the new size')
        complete = lambda: js('return window.rmLastFrame && window.rmLastFrame.complete'
                              ' && window.rmLastFrame.generation === window.rmState.generation')
        wait_for(complete, 180, 'the first complete frame')
        prepare(browser)
        time.sleep(0.5)
        wait_for(complete, 180, 'a complete frame')
        js('document.activeElement && document.activeElement.blur(); RM.clearError()')
        browser.save_screenshot(out_png)
        print('wrote', out_png)
    finally:
        if browser:
            browser.quit()
        if server:
            server.terminate()
            server.wait(10)
        shutil.rmtree(root, ignore_errors=True)


def parameters_tab(browser):
    browser.execute_script('RM.orbitBy(-40, 10)')


def keyframes_tab(browser):
    js = browser.execute_script
    click = lambda element_id: browser.find_element('id', element_id).click()
    browser.find_element('css selector', '#tabs [data-tab="keys"]').click()
    for time_s, turn in ((0, 0), (2, 70), (4, 70)):
        if turn:
            js(f'RM.orbitBy({turn}, 10)')
            time.sleep(0.3)
        js(f'document.getElementById("key-time").value = {time_s}')
        count = len(js('return (window.rmState.animation || {keys: []}).keys'))
        click('key-add')
        wait_for(lambda: len(js('return (window.rmState.animation || {keys: []}).keys')) > count, 20, 'the key')
    js('RM.keys.goTo(3)')


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        sys.exit(2)
    binary, source = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    out = sys.argv[3] if len(sys.argv) > 3 else os.path.join(source, 'docs', 'images')
    sys.path.insert(0, os.path.join(source, 'tests'))
    import explorer_browser_test as t  # the test's helpers: server, browser, scene copy
    chromium, driver = t.find_browser()
    examples = os.path.join(source, 'examples')
    shoot(t, binary, os.path.join(examples, 'mandelbulb.yaml'), os.path.join(out, 'explorer.png'),
          chromium, driver, parameters_tab)
    shoot(t, binary, os.path.join(examples, 'menger.yaml'), os.path.join(out, 'explorer-keyframes.png'),
          chromium, driver, keyframes_tab)


if __name__ == '__main__':
    main()
