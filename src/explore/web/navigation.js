// raymarch explorer: moving the camera. Orbit (left drag) around camera.target, pan (right drag or
// Shift+drag), zoom (wheel), click to pick a new target; fly mode (F) with WASD/QE and mouse look
// at a speed that follows the distance estimate; undo/redo of views; bookmarks; the help overlay.
'use strict';

(function () {
  const $ = RM.$;
  const DEG = Math.PI / 180;

  // --- small vector helpers ----------------------------------------------------------------
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const length = (a) => Math.sqrt(dot(a, a));
  const normalize = (a) => {
    const l = length(a);
    return l > 0 ? mul(a, 1 / l) : [0, 0, 0];
  };
  const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));
  const clone = (camera) => JSON.parse(JSON.stringify(camera));

  // Splits a vector into its angle around `up` and its elevation above the plane normal to `up`,
  // in a frame (h0, side, up) that stays fixed while the angles change; `direction(a, e)` goes back.
  function angles(v, up, reference) {
    const u = normalize(up);
    let h0 = sub(reference, mul(u, dot(reference, u)));
    if (length(h0) < 1e-9) h0 = Math.abs(u[0]) < 0.9 ? cross(u, [1, 0, 0]) : cross(u, [0, 1, 0]);
    h0 = normalize(h0);
    const side = cross(u, h0);
    const r = length(v) || 1;
    const elevation = Math.asin(clamp(dot(v, u) / r, -1, 1));
    const azimuth = Math.atan2(dot(v, side), dot(v, h0));
    const direction = (a, e) =>
      add(add(mul(h0, Math.cos(e) * Math.cos(a)), mul(side, Math.cos(e) * Math.sin(a))), mul(u, Math.sin(e)));
    return { azimuth, elevation, r, direction };
  }

  // Turns vector v by dAzimuth around `up` and by dElevation towards `up` (clamped short of it).
  function turn(v, up, dAzimuth, dElevation) {
    const a = angles(v, up, v);
    const e = clamp(a.elevation + dElevation, -89 * DEG, 89 * DEG);
    return mul(a.direction(a.azimuth + dAzimuth, e), a.r);
  }

  // --- the camera as the page holds it, and sending it ---------------------------------------
  RM.camera = null;
  let interacting = false;  // a drag, wheel burst or flight is going on: the page's camera leads

  const sendCameraNow = RM.coalesce(async (body) => {
    const result = await RM.input('camera', body);
    if (!result || !result.camera) return;
    if (!interacting && !sendCameraNow.busy()) RM.camera = Object.assign(RM.camera || {}, result.camera);
    RM.cameraChanged(result.camera, result.yaml);
  }, (a, b) => Object.assign(a, b));

  const VIEW_KEYS = ['position', 'target', 'up', 'fov', 'focus_distance', 'aperture'];

  // Sends some keys of RM.camera (by default position and target).
  RM.sendCamera = function (keys = ['position', 'target']) {
    const body = {};
    for (const key of keys) if (RM.camera[key] !== undefined) body[key] = RM.camera[key];
    sendCameraNow(body);
  };

  // A new STATE brings the camera as the scene has it; while the user moves the camera, the
  // page's position and target lead (the STATE may be older than the last move).
  RM.stateListeners.push((state) => {
    const camera = clone(state.camera);
    if (RM.camera && (interacting || sendCameraNow.busy())) {
      camera.position = RM.camera.position;
      camera.target = RM.camera.target;
    }
    RM.camera = camera;
  });

  // --- undo / redo of views ------------------------------------------------------------------
  const undoStack = [];
  const redoStack = [];

  RM.rememberView = function () {
    if (!RM.camera) return;
    undoStack.push(clone(RM.camera));
    if (undoStack.length > 200) undoStack.shift();
    redoStack.length = 0;
    updateUndoButtons();
  };

  RM.goToView = function (camera) {
    RM.camera = Object.assign(clone(RM.camera), clone(camera));
    RM.sendCamera(VIEW_KEYS);
  };

  function undo() {
    if (!undoStack.length) return;
    redoStack.push(clone(RM.camera));
    RM.goToView(undoStack.pop());
    updateUndoButtons();
  }

  function redo() {
    if (!redoStack.length) return;
    undoStack.push(clone(RM.camera));
    RM.goToView(redoStack.pop());
    updateUndoButtons();
  }

  function updateUndoButtons() {
    $('btn-undo').disabled = !undoStack.length;
    $('btn-redo').disabled = !redoStack.length;
  }

  // --- orbit, pan, zoom ----------------------------------------------------------------------
  function canvasHeight() {
    return $('canvas').getBoundingClientRect().height || 1;
  }

  function orbit(dx, dy) {
    const c = RM.camera;
    const k = Math.PI / canvasHeight();  // half a turn per image height
    const offset = turn(sub(c.position, c.target), c.up, -dx * k, dy * k);
    c.position = add(c.target, offset);
  }

  function pan(dx, dy) {
    const c = RM.camera;
    const toTarget = sub(c.target, c.position);
    const forward = normalize(toTarget);
    const right = normalize(cross(forward, c.up));
    const screenUp = cross(right, forward);
    // Scene units per screen pixel at the target's distance: the target follows the mouse.
    const perPixel = (2 * length(toTarget) * Math.tan((c.fov * DEG) / 2)) / canvasHeight();
    const move = add(mul(right, -dx * perPixel), mul(screenUp, dy * perPixel));
    c.position = add(c.position, move);
    c.target = add(c.target, move);
  }

  function zoom(steps) {
    const c = RM.camera;
    const offset = sub(c.position, c.target);
    const factor = Math.exp(steps * 0.0015);
    const r = Math.max(length(offset) * factor, 1e-9);
    c.position = add(c.target, mul(normalize(offset), r));
  }

  // One orbit step as a drag of (dx, dy) pixels would make, remembered for undo and sent (for
  // scripts: the latency benchmark and the tests).
  RM.orbitBy = function (dx, dy) {
    RM.rememberView();
    orbit(dx, dy);
    RM.sendCamera();
  };

  // --- mouse on the canvas -------------------------------------------------------------------
  let drag = null;  // {x, y, startX, startY, button, mode, moved, time}
  let wheelTimer = 0;

  function onMouseDown(event) {
    if (!RM.camera) return;
    $('canvas').focus({ preventScroll: true });
    const panning = event.button === 2 || event.button === 1 || (event.button === 0 && event.shiftKey);
    drag = {
      x: event.clientX, y: event.clientY, startX: event.clientX, startY: event.clientY,
      mode: fly.on ? 'look' : panning ? 'pan' : 'orbit', button: event.button, moved: false,
      time: performance.now(), alt: event.altKey,
    };
    if (fly.on) fly.capturePointer();
    event.preventDefault();
  }

  function onMouseMove(event) {
    if (fly.on && document.pointerLockElement === $('canvas')) {
      fly.look(event.movementX, event.movementY);
      return;
    }
    if (!drag) return;
    const dx = event.clientX - drag.x;
    const dy = event.clientY - drag.y;
    drag.x = event.clientX;
    drag.y = event.clientY;
    if (!drag.moved && Math.hypot(event.clientX - drag.startX, event.clientY - drag.startY) < 4) return;
    if (!drag.moved) {
      drag.moved = true;
      interacting = true;
      RM.rememberView();
    }
    if (drag.mode === 'look') fly.look(dx, dy);
    else if (drag.mode === 'pan') pan(dx, dy);
    else orbit(dx, dy);
    RM.sendCamera();
  }

  function onMouseUp(event) {
    if (!drag) return;
    const wasClick = !drag.moved && drag.button === 0 && drag.mode === 'orbit';
    const alt = drag.alt || event.altKey;
    if (drag.moved) {
      interacting = fly.on;
      RM.sendCamera();
    }
    drag = null;
    if (wasClick) pickAt(event, alt);
  }

  function onWheel(event) {
    if (!RM.camera) return;
    event.preventDefault();
    const steps = event.deltaY * (event.deltaMode === 1 ? 16 : event.deltaMode === 2 ? 400 : 1);
    if (fly.on) {
      fly.setSpeed(fly.speedFactor * Math.exp(-steps * 0.002));
      return;
    }
    if (!wheelTimer) RM.rememberView();
    clearTimeout(wheelTimer);
    interacting = true;
    wheelTimer = setTimeout(() => {
      wheelTimer = 0;
      interacting = false;
    }, 400);
    zoom(steps);
    RM.sendCamera();
  }

  // Click: the point under the mouse becomes the orbit target (Alt: and the focus distance).
  async function pickAt(event, setFocus) {
    const rect = $('canvas').getBoundingClientRect();
    const x = clamp((event.clientX - rect.left) / rect.width, 0, 1);
    const y = clamp((event.clientY - rect.top) / rect.height, 0, 1);
    try {
      const result = await RM.api('GET', RM.sessionPath(`pick?x=${x.toFixed(5)}&y=${y.toFixed(5)}`));
      if (!result.hit) {
        RM.showError('Nothing there to pick: the ray leaves the scene.');
        return;
      }
      showPickMarker(event.clientX - rect.left, event.clientY - rect.top);
      RM.rememberView();
      RM.camera.target = result.point;
      const keys = ['target'];
      if (setFocus) {
        RM.camera.focus_distance = result.distance;
        keys.push('focus_distance');
      }
      RM.sendCamera(keys);
    } catch (error) {
      RM.showError(error);
    }
  }

  function showPickMarker(x, y) {
    const marker = document.createElement('div');
    marker.className = 'pick-marker';
    const rect = $('canvas').getBoundingClientRect();
    const viewRect = $('view').getBoundingClientRect();
    marker.style.left = `${rect.left - viewRect.left + x}px`;
    marker.style.top = `${rect.top - viewRect.top + y}px`;
    $('view').appendChild(marker);
    setTimeout(() => marker.remove(), 700);
  }

  // --- fly mode ------------------------------------------------------------------------------
  const MOVE_KEYS = { KeyW: [1, 0, 0], KeyS: [-1, 0, 0], KeyD: [0, 1, 0], KeyA: [0, -1, 0], KeyE: [0, 0, 1], KeyQ: [0, 0, -1] };

  const fly = {
    on: false,
    speedFactor: Number(localStorage.getItem('raymarch-explorer-fly-speed')) || 0.5,
    keys: new Set(),
    estimate: null,       // the distance estimate at `estimateAt`
    estimateAt: null,     // the camera position it was measured at
    asking: false,
    askedAt: 0,
    lastTick: 0,
    movingSince: 0,

    toggle(on = !this.on) {
      if (on === this.on) return;
      this.on = on;
      $('btn-fly').setAttribute('aria-pressed', String(on));
      $('canvas').classList.toggle('flying', on);
      interacting = on;
      this.keys.clear();
      if (on) {
        this.estimate = null;
        this.askDistance();
        this.lastTick = performance.now();
        requestAnimationFrame((t) => this.tick(t));
      } else if (document.pointerLockElement) {
        document.exitPointerLock();
      }
      this.showStatus();
    },

    capturePointer() {
      const canvas = $('canvas');
      if (document.pointerLockElement === canvas || !canvas.requestPointerLock) return;
      try {
        const promise = canvas.requestPointerLock();
        if (promise && promise.catch) promise.catch(() => {});  // e.g. headless: drag instead
      } catch (e) { /* no pointer lock: dragging looks around */ }
    },

    look(dx, dy) {
      const c = RM.camera;
      const k = 0.15 * DEG;  // degrees per pixel of mouse movement
      const toTarget = sub(c.target, c.position);
      c.target = add(c.position, turn(toTarget, c.up, -dx * k, -dy * k));
      RM.sendCamera();
    },

    setSpeed(factor) {
      this.speedFactor = clamp(factor, 0.01, 5);
      localStorage.setItem('raymarch-explorer-fly-speed', String(this.speedFactor));
      this.showStatus();
    },

    // The distance estimate at the camera, asked for at most 5 times a second and only when no
    // camera update is on its way (so it is measured where the server's camera is).
    async askDistance() {
      if (this.asking || sendCameraNow.busy() || performance.now() - this.askedAt < 200) return;
      this.asking = true;
      this.askedAt = performance.now();
      const at = RM.camera.position.slice();
      try {
        const result = await RM.api('GET', RM.sessionPath('distance'));
        this.estimate = result.distance;
        this.estimateAt = at;
      } catch (error) {
        RM.showError(error);
      }
      this.asking = false;
      this.showStatus();
    },

    // One animation frame: moves the camera along the pressed keys' directions. The camera goes
    // at most half the distance estimate away from where that estimate was measured, so it slows
    // down near the surface and does not pass through it; then it waits for a new estimate.
    tick(now) {
      if (!this.on) return;
      const dt = Math.min(0.1, (now - this.lastTick) / 1000);
      this.lastTick = now;
      const wish = [0, 0, 0];
      for (const code of this.keys) {
        const k = MOVE_KEYS[code];
        if (k) for (let i = 0; i < 3; i++) wish[i] += k[i];
      }
      if (length(wish) > 0 && RM.camera) {
        if (!this.movingSince) {
          this.movingSince = now;
          RM.rememberView();
        }
        this.move(wish, dt);
      } else {
        this.movingSince = 0;
      }
      if (this.movingSince || this.estimate === null) this.askDistance();
      requestAnimationFrame((t) => this.tick(t));
    },

    move(wish, dt) {
      if (this.estimate === null || !this.estimateAt) return;
      const c = RM.camera;
      const forward = normalize(sub(c.target, c.position));
      const right = normalize(cross(forward, c.up));
      const up = normalize(c.up);
      const direction = normalize(add(add(mul(forward, wish[0]), mul(right, wish[1])), mul(up, wish[2])));
      const reach = Math.max(this.estimate, 1e-6);
      let step = mul(direction, reach * this.speedFactor * dt);
      // Keep within half the estimate of the point where it was measured.
      const next = add(c.position, step);
      const away = length(sub(next, this.estimateAt));
      if (away > 0.5 * reach) {
        const now = length(sub(c.position, this.estimateAt));
        if (away >= now) return;  // wait for a new estimate before going further
      }
      c.position = next;
      c.target = add(c.target, step);
      RM.sendCamera();
    },

    showStatus() {
      RM.statusExtras.fly = this.on
        ? `fly \u00d7${this.speedFactor.toPrecision(2)}` + (this.estimate !== null ? `, distance ${this.estimate.toPrecision(3)}` : '')
        : '';
      $('fly-speed').textContent = this.on ? `speed \u00d7${this.speedFactor.toPrecision(2)}` : '';
      RM.refreshStatus();
    },
  };
  RM.fly = fly;

  // --- bookmarks -----------------------------------------------------------------------------
  const bookmarkKey = () => `raymarch-explorer-bookmarks:${(RM.state && RM.state.file) || '(unsaved scene)'}`;

  function loadBookmarks() {
    try {
      return JSON.parse(localStorage.getItem(bookmarkKey())) || [];
    } catch (e) {
      return [];
    }
  }

  function saveBookmarks(list) {
    localStorage.setItem(bookmarkKey(), JSON.stringify(list));
    showBookmarks();
  }

  function addBookmark() {
    const input = $('bookmark-name');
    const list = loadBookmarks();
    const name = input.value.trim() || `view ${list.length + 1}`;
    list.push({ name, camera: clone(RM.camera) });
    saveBookmarks(list);
    input.value = '';
  }

  function showBookmarks() {
    const ul = $('bookmark-list');
    ul.replaceChildren();
    const list = loadBookmarks();
    if (!list.length) ul.append(RM.el('li', { className: 'hint' }, 'No bookmarks yet.'));
    list.forEach((mark, i) => {
      const go = RM.el('button', { className: 'link', title: 'Go to this view' }, mark.name);
      go.addEventListener('click', () => {
        RM.rememberView();
        RM.goToView(mark.camera);
      });
      const remove = RM.el('button', { className: 'small danger', title: 'Delete this bookmark' }, '\u00d7');
      remove.addEventListener('click', () => saveBookmarks(list.filter((_, j) => j !== i)));
      ul.append(RM.el('li', {}, go, remove));
    });
  }

  let bookmarkFile = null;
  RM.stateListeners.push((state) => {
    if (state.file !== bookmarkFile) {
      bookmarkFile = state.file;
      showBookmarks();
    }
  });

  // --- keys ----------------------------------------------------------------------------------
  function toggleHelp(show = $('help').hidden) {
    $('help').hidden = !show;
  }

  function onKeyDown(event) {
    if (RM.isTyping(event)) return;
    const ctrl = event.ctrlKey || event.metaKey;
    const key = event.key;
    if (ctrl && (key === 'z' || key === 'Z')) {
      event.shiftKey ? redo() : undo();
    } else if (ctrl && (key === 'y' || key === 'Y')) {
      redo();
    } else if (ctrl || event.altKey) {
      return;  // leave the browser's own shortcuts alone
    } else if (key === '?') {
      toggleHelp();
    } else if (key === 'Escape' && !$('help').hidden) {
      toggleHelp(false);
    } else if (key === 'f' || key === 'F') {
      fly.toggle();
    } else if (fly.on && key === '[') {
      fly.setSpeed(fly.speedFactor / 1.25);
    } else if (fly.on && key === ']') {
      fly.setSpeed(fly.speedFactor * 1.25);
    } else if (fly.on && MOVE_KEYS[event.code]) {
      fly.keys.add(event.code);
    } else {
      return;
    }
    event.preventDefault();
  }

  function onKeyUp(event) {
    fly.keys.delete(event.code);
  }

  // --- wiring --------------------------------------------------------------------------------
  RM.startHooks.push(() => {
    const canvas = $('canvas');
    canvas.addEventListener('mousedown', onMouseDown);
    window.addEventListener('mousemove', onMouseMove);
    window.addEventListener('mouseup', onMouseUp);
    canvas.addEventListener('wheel', onWheel, { passive: false });
    canvas.addEventListener('contextmenu', (event) => event.preventDefault());
    window.addEventListener('keydown', onKeyDown);
    window.addEventListener('keyup', onKeyUp);
    window.addEventListener('blur', () => fly.keys.clear());
    $('btn-undo').addEventListener('click', undo);
    $('btn-redo').addEventListener('click', redo);
    $('btn-fly').addEventListener('click', () => fly.toggle());
    $('btn-help').addEventListener('click', () => toggleHelp());
    $('help').addEventListener('click', () => toggleHelp(false));
    $('bookmark-add').addEventListener('click', addBookmark);
    $('bookmark-name').addEventListener('keydown', (event) => event.key === 'Enter' && addBookmark());
    updateUndoButtons();
    showBookmarks();
  });
})();
