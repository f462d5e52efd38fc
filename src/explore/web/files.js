// raymarch explorer: the Keyframes tab (keys, scrubbing and playing the animation) and the
// Render & files tab (save, open, render jobs with progress and downloads).
'use strict';

(function () {
  const $ = RM.$;
  const el = RM.el;
  const seconds = (t) => `${Number(t.toFixed(3))} s`;

  // --- keyframes -----------------------------------------------------------------------------
  const keys = {
    time: null,            // the time being previewed, or null for the scene itself
    playing: false,
    playStart: 0,          // performance.now() at animation time 0 of the current play
    playTimer: 0,
    waitGeneration: null,  // the generation of the last time sent, until its first frame comes

    animation: () => RM.state && RM.state.animation,

    // Previews a time (null: the scene itself). Coalesced: one request in flight.
    preview: RM.coalesce(async (time) => {
      const result = await RM.input('time', { time });
      const generation = result && result.generation;
      // Wait for its first frame, unless that came before this answer did.
      keys.waitGeneration = Number.isInteger(generation) && !RM.latency.seen.has(generation) ? generation : null;
    }),

    showTime(time) {
      this.time = time;
      const a = this.animation();
      const label = $('key-scrub-label');
      RM.statusExtras.time = time === null ? '' : `previewing ${seconds(time)}`;
      RM.refreshStatus();
      for (const button of $('key-list').querySelectorAll('button[data-time]')) {
        button.classList.toggle('current', time !== null && Math.abs(Number(button.dataset.time) - time) < 1e-6);
      }
      if (time === null || !a) {
        label.textContent = '\u2013';
        return;
      }
      $('key-scrub').value = time;
      if (document.activeElement !== $('key-time')) $('key-time').value = Number(time.toFixed(4));
      label.textContent = `${seconds(time)} (frame ${Math.round(time * a.fps)})`;
    },

    goTo(time) {
      this.showTime(time);
      this.preview(time);
    },

    async add() {
      const time = parseFloat($('key-time').value);
      if (!(time >= 0)) return RM.showError('The time of a key is a number of seconds, 0 or more.');
      try {
        await RM.input('keyframes', { time });
        RM.showInfo(`Key added at ${seconds(time)}.`);
      } catch (error) {
        RM.showError(error);
      }
    },

    async remove(time) {
      try {
        await RM.input('keyframes/delete', { time });
      } catch (error) {
        RM.showError(error);
      }
    },

    back() {
      this.stop();
      this.showTime(null);
      this.preview(null);
    },

    togglePlay() {
      this.playing ? this.stop() : this.play();
    },

    play() {
      const a = this.animation();
      if (!a || !(a.duration > 0)) return;
      this.playing = true;
      $('key-play').textContent = 'Pause';
      const from = this.time !== null && this.time < a.duration ? this.time : 0;
      this.playStart = performance.now() - from * 1000;
      this.waitGeneration = null;
      clearTimeout(this.playTimer);
      this.step();
    },

    stop() {
      this.playing = false;
      clearTimeout(this.playTimer);
      $('key-play').textContent = 'Play';
    },

    // Plays in real time at the scene's fps, but sends the next time only once the first (low
    // resolution) frame of the last one came, so a slow render skips frames instead of lagging.
    step() {
      if (!this.playing) return;
      const a = this.animation();
      if (!a || !(a.duration > 0)) return this.stop();
      if (this.waitGeneration === null && !this.preview.busy()) {
        const elapsed = (performance.now() - this.playStart) / 1000;
        const frame = Math.floor((elapsed % a.duration) * a.fps);
        const time = frame / a.fps;
        if (time !== this.time) {
          this.showTime(time);
          this.preview(time);
        }
      }
      this.playTimer = setTimeout(() => this.step(), 1000 / (a.fps || 24));
    },

    onFrame(h) {
      if (this.waitGeneration !== null && h.generation >= this.waitGeneration) this.waitGeneration = null;
    },

    show(state) {
      const a = state.animation;
      const list = $('key-list');
      list.replaceChildren();
      for (const time of (a && a.keys) || []) {
        const go = el('button', { className: 'link', title: 'Preview the animation at this key' }, seconds(time));
        go.dataset.time = time;
        go.addEventListener('click', () => {
          this.stop();
          this.goTo(time);
        });
        const remove = el('button', { className: 'small danger', title: 'Delete this key' }, '\u00d7');
        remove.addEventListener('click', () => this.remove(time));
        list.append(el('li', {}, go, remove));
      }
      if (!list.children.length) list.append(el('li', { className: 'hint' }, 'No keys yet.'));
      const scrub = $('key-scrub');
      const has = !!(a && a.duration > 0);
      scrub.disabled = !has;
      $('key-play').disabled = !has;
      $('key-render').disabled = !a;
      if (has) {
        scrub.max = a.duration;
        scrub.step = a.fps > 0 ? 1 / a.fps : 'any';
      }
      $('key-info').textContent = a
        ? `${a.frames} frames at ${a.fps} fps: ${seconds(a.duration)}.`
        : 'The scene has no animation yet: add a key to start one.';
      if (!this.playing) this.showTime(this.time);
    },
  };
  RM.keys = keys;

  // --- render jobs ---------------------------------------------------------------------------
  const jobs = new Map();  // id -> the job as GET jobs/J gives it

  const downloadUrl = (path) =>
    `/api/download?path=${encodeURIComponent(path)}&token=${encodeURIComponent(RM.token)}`;

  async function startRender(kind) {
    const output = $('render-output').value.trim();
    const body = { kind };
    if (output) body.output = output;
    try {
      const result = await RM.api('POST', RM.sessionPath('render'), body);
      jobs.set(result.job, { id: result.job, kind, state: 'running', progress: 0, message: 'starting', outputs: [] });
      showJobs();
      pollJob(result.job);
      RM.showInfo(kind === 'still' ? 'Rendering the still.' : 'Rendering the sequence.');
    } catch (error) {
      RM.showError(error);
    }
  }

  // Asks for a running job's progress every 500 ms until it ends.
  async function pollJob(id) {
    for (;;) {
      await RM.sleep(500);
      try {
        const job = await RM.api('GET', `/api/jobs/${encodeURIComponent(id)}`);
        jobs.set(id, { ...jobs.get(id), ...job, id });
        showJobs();
        if (job.state !== 'running') {
          if (job.state === 'failed') RM.showError(`The render failed: ${job.message}`);
          if (job.state === 'done') {
            const outputs = job.outputs || [];
            RM.showInfo(`The render is done: ${outputs.length === 1 ? outputs[0] : `${outputs.length} files`}.`);
            listFiles();
          }
          return;
        }
      } catch (error) {
        RM.showError(error);
        if (error instanceof RM.ApiError && error.status === 404) return;
        await RM.sleep(2000);
      }
    }
  }

  async function cancelJob(id) {
    try {
      const result = await RM.api('POST', `/api/jobs/${encodeURIComponent(id)}/cancel`, {});
      jobs.set(id, { ...jobs.get(id), state: result.state });
      showJobs();
    } catch (error) {
      RM.showError(error);
    }
  }

  function jobRow(job) {
    const percent = job.state === 'running' ? ` ${Math.floor((job.progress || 0) * 100)} %` : '';
    const title = `${job.kind === 'sequence' ? 'Sequence' : 'Still'}: ${job.state}${percent}`;
    const bar = el('progress', { max: 1, value: job.progress || 0 });
    const row = el('li', { className: `job job-${job.state}` },
      el('div', { className: 'job-head' }, el('strong', {}, title),
        el('span', { className: 'hint' }, job.message && job.message !== job.state ? job.message : '')),
      bar);
    row.dataset.job = job.id;
    if (job.state === 'running') {
      const cancel = el('button', { className: 'small' }, 'Cancel');
      cancel.addEventListener('click', () => cancelJob(job.id));
      row.querySelector('.job-head').append(cancel);
    }
    const outputs = job.outputs || [];
    if (job.state === 'done' && outputs.length) {
      const links = el('div', { className: 'job-links' });
      for (const path of outputs.slice(0, 4)) {
        links.append(el('a', { href: downloadUrl(path), download: path.split('/').pop(), className: 'download' }, path));
      }
      if (outputs.length > 4) links.append(el('span', { className: 'hint' }, `and ${outputs.length - 4} more in the list below`));
      row.append(links);
    }
    return row;
  }

  function showJobs() {
    const list = $('job-list');
    const all = [...jobs.values()].reverse();
    list.replaceChildren(...all.map(jobRow));
  }

  async function loadJobs() {
    try {
      const result = await RM.api('GET', '/api/jobs');
      for (const job of result.jobs || []) {
        jobs.set(job.id, job);
        if (job.state === 'running') pollJob(job.id);
      }
      showJobs();
    } catch (error) {
      RM.showError(error);
    }
  }

  // --- files ---------------------------------------------------------------------------------
  let savePathTouched = false;

  async function save() {
    const path = $('save-path').value.trim() || (RM.state && RM.state.file) || 'scene.yaml';
    try {
      const result = await RM.api('POST', RM.sessionPath('save'), { path });
      if (result.state) RM.setState(result.state);
      savePathTouched = false;
      $('save-path').value = result.path;
      RM.showInfo(RM.scene.dirty
        ? `Saved as ${result.path}, without the Scene tab's edits that are not applied.`
        : `Saved as ${result.path}.`);
      listFiles();
    } catch (error) {
      RM.showError(error);
    }
  }

  async function openFile(path) {
    try {
      await RM.input('open', { path });
      RM.scene.revert();  // show the file opened, not the edits of the scene before
      keys.showTime(null);
      RM.showInfo(`Opened ${path}.`);
    } catch (error) {
      RM.showError(error);
    }
  }

  async function listFiles() {
    try {
      const result = await RM.api('GET', '/api/files');
      $('files-root').textContent = result.root || '';
      const list = $('file-list');
      list.replaceChildren();
      for (const path of result.files || []) {
        const isScene = /\.ya?ml$/i.test(path);
        const item = el('li', {});
        if (isScene) {
          const open = el('button', { className: 'link', title: `Open ${path} (its unsaved changes here are lost)` }, path);
          open.addEventListener('click', () => openFile(path));
          item.append(open);
        } else {
          item.append(el('a', { href: downloadUrl(path), download: path.split('/').pop(), className: 'download' }, path));
        }
        list.append(item);
      }
      if (!list.children.length) list.append(el('li', { className: 'hint' }, 'No scene or image files here yet.'));
    } catch (error) {
      RM.showError(error);
    }
  }

  RM.stateListeners.push((state) => {
    keys.show(state);
    if (!savePathTouched) $('save-path').value = state.file || '';
  });
  RM.frameListeners.push((h) => keys.onFrame(h));

  RM.startHooks.push(() => {
    $('key-add').addEventListener('click', () => keys.add());
    $('key-scrub').addEventListener('input', () => {
      keys.stop();
      keys.goTo(parseFloat($('key-scrub').value));
    });
    $('key-play').addEventListener('click', () => keys.togglePlay());
    $('key-back').addEventListener('click', () => keys.back());
    $('key-render').addEventListener('click', () => {
      startRender('sequence');
      RM.showTab('files');
    });
    $('save-path').addEventListener('input', () => (savePathTouched = true));
    $('save-path').addEventListener('keydown', (event) => event.key === 'Enter' && save());
    $('save-btn').addEventListener('click', save);
    $('render-still').addEventListener('click', () => startRender('still'));
    $('render-seq').addEventListener('click', () => startRender('sequence'));
    $('files-refresh').addEventListener('click', listFiles);
    listFiles();
    loadJobs();
  });
})();
