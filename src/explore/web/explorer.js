// raymarch explorer: the core of the page. It talks to the server (`raymarch explore`, the API in
// docs of the server), keeps the session and its STATE, runs the frame loop that draws the
// rendered frames into the canvas, measures input latency and shows the status line.
//
// The other scripts (navigation.js, panel.js, files.js) add to the same `RM` object; they are
// loaded with `defer`, in order, so all of them are there when DOMContentLoaded calls RM.start().
'use strict';

const RM = (window.RM = {
  token: document.querySelector('meta[name="raymarch-token"]').content,
  session: null,       // the session id
  state: null,         // the latest STATE
  formulas: [],        // [{name, description}]
  backend: '',
  stateListeners: [],  // functions called with each new STATE
  frameListeners: [],  // functions called with the headers of each frame drawn
  startHooks: [],      // functions called once the first session exists
});

// Per input: ms from sending it to drawing the first frame of its generation (firstMs) and the
// first full-size one (fullMs); the server's X-Input-Ms of those frames; and firstArrivedMs, when
// the first frame's response came (before decoding and drawing).
window.rmLatency = [];   // [{generation, firstMs, fullMs, serverFirstMs, serverFullMs, firstArrivedMs}]
window.rmState = null;
window.rmFrames = 0;
window.rmLastFrame = null;

const $ = (id) => document.getElementById(id);
RM.$ = $;
RM.sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

// Makes an element: RM.el('button', {className: 'small', title: '...'}, 'text', child...).
RM.el = function (tag, props, ...children) {
  const element = document.createElement(tag);
  Object.assign(element, props || {});
  element.append(...children);
  return element;
};

// ---------------------------------------------------------------------------------------------
// Calling the API

class ApiError extends Error {
  constructor(status, body) {
    super((body && body.error) || `the server answered ${status}`);
    this.status = status;
    this.line = body && body.line;
    this.column = body && body.column;
    this.file = body && body.file;
  }
}
RM.ApiError = ApiError;

// fetch() with the token header; returns the parsed JSON (or null for an empty body) and throws an
// ApiError for 4xx/5xx answers (a TypeError for network failures).
RM.api = async function (method, path, body) {
  const options = { method, headers: { 'X-Raymarch-Token': RM.token } };
  if (body !== undefined) {
    options.headers['Content-Type'] = 'application/json';
    options.body = JSON.stringify(body);
  }
  const response = await fetch(path, options);
  const text = await response.text();
  let json = null;
  try {
    json = text ? JSON.parse(text) : null;
  } catch (e) {
    if (response.ok) throw new ApiError(response.status, { error: 'the server sent no JSON' });
  }
  if (!response.ok) throw new ApiError(response.status, json);
  return json;
};

// The URL of a call on the current session.
RM.sessionPath = (what) => `/api/sessions/${encodeURIComponent(RM.session)}/${what}`;

// Sends an input (a call that starts a new generation: camera, set, yaml, time, keyframes, open)
// and records its latency: the time it was sent, under the generation the server gives it.
RM.input = async function (what, body) {
  const sentAt = performance.now();
  const result = await RM.api('POST', RM.sessionPath(what), body);
  const generation = result && (result.generation ?? (result.state || result).generation);
  if (Number.isInteger(generation)) latency.noteInput(generation, sentAt);
  const state = result && (result.state || (result.fields ? result : null));
  if (state) RM.setState(state);
  // Calls that return no STATE (camera, time) still move its generation on: rmState.generation is
  // always the newest input's.
  else if (RM.state && generation > RM.state.generation) RM.state.generation = generation;
  return result;
};

// Wraps an async `send(value)` so that at most one call is in flight: values given while one is
// running wait, and only the newest of them (or their merge, with `merge(old, new)`) is sent next.
RM.coalesce = function (send, merge) {
  let busy = false;
  let waiting = false;
  let next;
  async function run(value) {
    busy = true;
    try {
      await send(value);
    } catch (error) {
      RM.showError(error);
    }
    busy = false;
    if (waiting) {
      waiting = false;
      const value2 = next;
      next = undefined;
      run(value2);
    }
  }
  const call = function (value) {
    if (!busy) return void run(value);
    next = waiting && merge ? merge(next, value) : value;
    waiting = true;
  };
  call.busy = () => busy || waiting;
  return call;
};

RM.setState = function (state) {
  const sizeChanged = !RM.state || RM.state.width !== state.width || RM.state.height !== state.height;
  RM.state = state;
  window.rmState = state;
  if (sizeChanged) view.fit();
  document.title = `${state.file || 'unsaved scene'} \u2013 raymarch explorer`;
  for (const listener of RM.stateListeners) {
    try {
      listener(state);
    } catch (error) {
      console.error(error);
      RM.showError(error);
    }
  }
};

// ---------------------------------------------------------------------------------------------
// Status line and errors

// Shows a message at the right of the status line for a while: an error (red) or, with
// RM.showInfo, a plain note such as "Saved".
function showMessage(text, isError) {
  const box = $('status-error');
  box.textContent = text;
  box.title = text;
  box.classList.toggle('info', !isError);
  box.hidden = false;
  clearTimeout(showMessage.timer);
  showMessage.timer = setTimeout(RM.clearError, isError ? 12000 : 4000);
}

RM.showError = function (error) {
  const message = typeof error === 'string' ? error : error.message || String(error);
  const where = error && error.line ? ` (at ${error.line}:${error.column})` : '';
  showMessage(message + where, true);
  if (error instanceof Error && !(error instanceof ApiError)) console.error(error);
};

RM.showInfo = (text) => showMessage(text, false);

RM.clearError = function () {
  $('status-error').hidden = true;
};

// Extra words the other parts of the page put into the status line (e.g. the fly speed).
RM.statusExtras = {};

function showFrameStatus(h) {
  const parts = [];
  parts.push(`${h.frameMs.toFixed(h.frameMs < 10 ? 1 : 0)} ms`);
  parts.push(`${h.width}\u00d7${h.height}` + (h.scale < 1 ? ` (scale ${+h.scale.toFixed(3)})` : ''));
  parts.push(`${h.samples}/${h.spp} spp` + (h.complete ? ' \u2713' : ''));
  if (h.backend) parts.push(h.backend);
  for (const extra of Object.values(RM.statusExtras)) if (extra) parts.push(extra);
  $('status-frame').textContent = parts.join('  \u00b7  ');
}
RM.refreshStatus = () => window.rmLastFrame && showFrameStatus(window.rmLastFrame);

// ---------------------------------------------------------------------------------------------
// Latency: from an input being sent to the first frame of its generation, and to its first
// full-size frame, as the browser sees them (performance marks) and as the server reports them.

const latency = {
  entries: new Map(),  // generation -> the entry in window.rmLatency
  seen: new Map(),     // generation -> {first, full, serverFirst, serverFull} (arrival times)

  noteInput(generation, sentAt) {
    performance.mark(`rm-input-${generation}`, { startTime: sentAt });
    const entry = {
      generation, firstMs: null, fullMs: null, serverFirstMs: null, serverFullMs: null, firstArrivedMs: null, sentAt,
    };
    window.rmLatency.push(entry);
    if (window.rmLatency.length > 2000) this.entries.delete(window.rmLatency.shift().generation);
    this.entries.set(generation, entry);
    this.fill(generation);
  },

  noteFrame(h, now, arrived) {
    let seen = this.seen.get(h.generation);
    if (!seen) {
      seen = { first: now, arrived, full: null, serverFirst: h.inputMs, serverFull: null };
      this.seen.set(h.generation, seen);
      performance.mark(`rm-first-${h.generation}`, { startTime: now });
      for (const old of this.seen.keys()) if (old < h.generation - 500) this.seen.delete(old);
    }
    if (h.scale >= 1 && seen.full === null) {
      seen.full = now;
      seen.serverFull = h.inputMs;
      performance.mark(`rm-full-${h.generation}`, { startTime: now });
    }
    this.fill(h.generation);
  },

  fill(generation) {
    const entry = this.entries.get(generation);
    const seen = this.seen.get(generation);
    if (!entry || !seen) return;
    entry.firstMs = seen.first - entry.sentAt;
    entry.firstArrivedMs = seen.arrived - entry.sentAt;
    entry.serverFirstMs = seen.serverFirst;
    if (seen.full !== null) {
      entry.fullMs = seen.full - entry.sentAt;
      entry.serverFullMs = seen.serverFull;
    }
  },
};
RM.latency = latency;

// ---------------------------------------------------------------------------------------------
// The view: the canvas keeps the scene's aspect ratio and fills the view area.

const view = {
  canvas: null,
  context: null,
  bitmap: null,  // the last frame, kept to redraw on resizes

  init() {
    this.canvas = $('canvas');
    this.context = this.canvas.getContext('2d', { alpha: false });
    new ResizeObserver(() => this.fit()).observe($('view'));
  },

  fit() {
    if (!this.canvas || !RM.state) return;
    const box = $('view').getBoundingClientRect();
    const aspect = RM.state.width / RM.state.height;
    const width = Math.max(1, Math.min(box.width, box.height * aspect));
    const height = width / aspect;
    this.canvas.style.width = `${width}px`;
    this.canvas.style.height = `${height}px`;
    const ratio = window.devicePixelRatio || 1;
    const pixelsW = Math.round(width * ratio);
    const pixelsH = Math.round(height * ratio);
    if (this.canvas.width !== pixelsW || this.canvas.height !== pixelsH) {
      this.canvas.width = pixelsW;
      this.canvas.height = pixelsH;
      this.draw();
    }
  },

  draw(bitmap) {
    if (bitmap) {
      if (this.bitmap) this.bitmap.close();
      this.bitmap = bitmap;
    }
    if (!this.bitmap) return;
    const c = this.context;
    // Smooth scaling: the reduced-scale frames look like a soft preview rather than blocks.
    c.imageSmoothingEnabled = true;
    c.imageSmoothingQuality = this.bitmap.width * 2 < this.canvas.width ? 'low' : 'high';
    c.drawImage(this.bitmap, 0, 0, this.canvas.width, this.canvas.height);
  },
};
RM.view = view;

// ---------------------------------------------------------------------------------------------
// The frame loop: long-polls for the newest frame and draws it.

function frameHeaders(response) {
  const h = (name) => response.headers.get(name);
  const num = (name, fallback = 0) => {
    const v = parseFloat(h(name));
    return Number.isFinite(v) ? v : fallback;
  };
  return {
    frame: num('X-Frame'), generation: num('X-Generation'), width: num('X-Width'),
    height: num('X-Height'), scale: num('X-Scale', 1), samples: num('X-Samples'),
    spp: num('X-Spp'), frameMs: num('X-Frame-Ms'), backend: h('X-Backend') || '',
    complete: h('X-Complete') === '1', inputMs: num('X-Input-Ms', null),
  };
}

async function frameLoop() {
  let after = 0;
  let backoff = 250;
  let session = RM.session;
  for (;;) {
    if (RM.session !== session) {  // a new session (after the old one was lost): start over
      session = RM.session;
      after = 0;
    }
    try {
      const response = await fetch(RM.sessionPath(`frame?after=${after}`), {
        headers: { 'X-Raymarch-Token': RM.token }, cache: 'no-store',
      });
      const arrived = performance.now();
      if (response.status === 204) continue;
      if (!response.ok) {
        let body = null;
        try { body = await response.json(); } catch (e) { /* no JSON */ }
        throw new ApiError(response.status, body);
      }
      const h = frameHeaders(response);
      const bitmap = await createImageBitmap(await response.blob());
      if (RM.session !== session) {
        bitmap.close();
        continue;
      }
      after = h.frame;
      view.draw(bitmap);
      latency.noteFrame(h, performance.now(), arrived);
      window.rmFrames += 1;
      window.rmLastFrame = h;
      showFrameStatus(h);
      if (backoff > 250) RM.clearError();
      backoff = 250;
      for (const listener of RM.frameListeners) listener(h);
    } catch (error) {
      if (error instanceof ApiError && error.status === 404) {
        RM.showError('The session ended on the server; starting a new one.');
        await reconnect();
      } else {
        RM.showError(`No frame: ${error.message}. Trying again.`);
      }
      await RM.sleep(backoff);
      backoff = Math.min(backoff * 2, 5000);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Sessions

async function openSession() {
  const result = await RM.api('POST', '/api/sessions', {});
  RM.session = result.session;
  RM.formulas = result.formulas || [];
  RM.backend = result.backend || '';
  RM.setState(result.state);
}

// Starts a new session after the old one was closed (e.g. the tab slept for more than 10
// minutes) and gives it the scene as the page last knew it.
async function reconnect() {
  const yaml = RM.state && RM.state.yaml;
  try {
    await openSession();
    if (yaml) await RM.input('yaml', { yaml });
  } catch (error) {
    RM.showError(`Could not start a new session: ${error.message}`);
  }
}

function closeSession() {
  if (!RM.session) return;
  navigator.sendBeacon(`${RM.sessionPath('close')}?token=${encodeURIComponent(RM.token)}`, '{}');
}

// ---------------------------------------------------------------------------------------------
// Tabs and keys

RM.showTab = function (name) {
  for (const tab of document.querySelectorAll('#tabs [role=tab]')) {
    const on = tab.dataset.tab === name;
    tab.setAttribute('aria-selected', String(on));
    $(`tab-${tab.dataset.tab}`).hidden = !on;
  }
};

function initTabs() {
  for (const tab of document.querySelectorAll('#tabs [role=tab]')) {
    tab.addEventListener('click', () => RM.showTab(tab.dataset.tab));
  }
}

// True when a key event belongs to a text field or other control: the page's shortcuts leave it.
RM.isTyping = function (event) {
  const t = event.target;
  if (!t || !t.tagName) return false;
  if (t.isContentEditable) return true;
  if (t.tagName === 'TEXTAREA' || t.tagName === 'SELECT') return true;
  if (t.tagName !== 'INPUT') return false;
  return !['checkbox', 'radio', 'button', 'range', 'color'].includes(t.type);
};

RM.start = async function () {
  view.init();
  initTabs();
  window.addEventListener('pagehide', closeSession);
  for (;;) {
    try {
      await openSession();
      break;
    } catch (error) {
      RM.showError(`Could not reach the explorer server: ${error.message}`);
      $('status-frame').textContent = 'not connected';
      await RM.sleep(2000);
    }
  }
  for (const hook of RM.startHooks) hook();
  frameLoop();
};

document.addEventListener('DOMContentLoaded', () => RM.start());
