// raymarch explorer: the Parameters tab (controls made from STATE.fields, the formula picker) and
// the Scene tab (the YAML text with Apply). The page knows no parameter names of its own: every
// control comes from a field the server describes.
'use strict';

(function () {
  const $ = RM.$;
  const el = RM.el;

  // --- YAML text of values -------------------------------------------------------------------
  // Numbers with up to 9 significant digits, written so that any YAML reader takes them as
  // numbers (an exponent always comes after a decimal point: 1.0e-10).
  function yamlNumber(x) {
    let text = String(Number(Number(x).toPrecision(9)));
    if (/e/.test(text) && !/\./.test(text)) text = text.replace('e', '.0e');
    return text;
  }

  function yamlValue(field, value) {
    switch (field.kind) {
      case 'float': return yamlNumber(value);
      case 'int': return String(Math.round(value));
      case 'vec3':
      case 'color': return `[${value.map(yamlNumber).join(', ')}]`;
      case 'bool': return value ? 'true' : 'false';
      case 'choice': return String(value);
      default: return JSON.stringify(String(value));  // a double-quoted YAML string
    }
  }
  RM.yamlValue = yamlValue;

  const shortNumber = (x) => String(Number(Number(x).toPrecision(6)));
  const showValue = (field, v) =>
    Array.isArray(v) ? `[${v.map(shortNumber).join(', ')}]` : typeof v === 'number' ? shortNumber(v) : String(v);
  const sameValue = (a, b) => JSON.stringify(a) === JSON.stringify(b);

  // --- colours: the scene's are linear, the colour picker's are sRGB ---------------------------
  const toSrgb = (c) => (c <= 0.0031308 ? 12.92 * c : 1.055 * Math.pow(c, 1 / 2.4) - 0.055);
  const toLinear = (c) => (c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4));

  function linearToHex(rgb) {
    const byte = (c) => Math.round(Math.min(1, Math.max(0, toSrgb(c))) * 255);
    return '#' + rgb.map((c) => byte(c).toString(16).padStart(2, '0')).join('');
  }

  function hexToLinear(hex) {
    return [1, 3, 5].map((i) => Number(Number(toLinear(parseInt(hex.substr(i, 2), 16) / 255)).toPrecision(4)));
  }

  // --- sending edits -------------------------------------------------------------------------
  // Edits wait while one `set` is in flight; then all that came are sent together (a slider's
  // newest value replacing its older ones).
  const sendEdits = RM.coalesce(async (edits) => {
    const keys = [...edits.keys()];
    try {
      await RM.input('set', { edits: [...edits].map(([key, value]) => ({ key, value })) });
      for (const key of keys) markError(key, null);
    } catch (error) {
      if (keys.length === 1) markError(keys[0], error.message);
      if (RM.state) updateControls(RM.state.fields, true);  // show the values as they stand
      throw error;
    }
  }, (older, newer) => {
    for (const [key, value] of newer) older.set(key, value);
    return older;
  });

  RM.setValue = (key, yamlText) => sendEdits(new Map([[key, yamlText]]));

  // --- the controls --------------------------------------------------------------------------
  const controls = new Map();  // field key -> {row, field, set(value), editing()}
  let signature = '';          // of the fields the controls were made for

  function numberBox(value, field, step) {
    const box = el('input', { type: 'number', className: 'num', step: step || 'any' });
    if (field && Number.isFinite(field.min)) box.min = field.min;
    if (field && Number.isFinite(field.max)) box.max = field.max;
    box.value = shortNumber(value);
    return box;
  }

  const typing = (element) => document.activeElement === element;

  // A step for number boxes without a slider: a tenth of the value's order of magnitude.
  function stepFor(value) {
    const magnitude = Math.abs(value) > 1e-12 ? Math.floor(Math.log10(Math.abs(value))) : -1;
    return Math.pow(10, magnitude - 1);
  }

  function floatControl(field) {
    const hasRange = Number.isFinite(field.min) && Number.isFinite(field.max) && field.max - field.min <= 1000;
    const box = numberBox(field.value, field, hasRange ? 'any' : stepFor(field.value));
    const send = () => {
      const v = parseFloat(box.value);
      if (Number.isFinite(v)) RM.setValue(field.key, yamlNumber(v));
    };
    box.addEventListener('change', send);
    if (!hasRange) {
      return { nodes: [box], set: (v, force) => (!force && typing(box)) || (box.value = shortNumber(v)), editing: () => typing(box) };
    }
    const slider = el('input', { type: 'range', min: field.min, max: field.max, step: 'any', className: 'slider' });
    slider.value = field.value;
    slider.setAttribute('aria-label', field.label);
    let dragging = false;
    slider.addEventListener('pointerdown', () => (dragging = true));
    slider.addEventListener('pointerup', () => (dragging = false));
    slider.addEventListener('input', () => {
      box.value = shortNumber(parseFloat(slider.value));
      RM.setValue(field.key, yamlNumber(parseFloat(slider.value)));
    });
    slider.addEventListener('change', () => (dragging = false));
    box.addEventListener('change', () => (slider.value = box.value));
    return {
      nodes: [slider, box],
      set(v, force) {
        if (force || !dragging) slider.value = v;
        if (force || (!dragging && !typing(box))) box.value = shortNumber(v);
      },
      editing: () => dragging || typing(box),
    };
  }

  function intControl(field) {
    const box = numberBox(field.value, field, 1);
    box.addEventListener('change', () => {
      const v = parseFloat(box.value);
      if (Number.isFinite(v)) RM.setValue(field.key, String(Math.round(v)));
    });
    return { nodes: [box], set: (v, force) => (!force && typing(box)) || (box.value = v), editing: () => typing(box) };
  }

  // Three number boxes; for a colour also the colour picker (sRGB) in front of them.
  // The boxes show the values shortened; a box the user did not change stands for its full value.
  function vectorControl(field) {
    let full = field.value.slice();
    const boxes = [0, 1, 2].map((i) => numberBox(field.value[i], null, field.kind === 'color' ? 0.01 : stepFor(field.value[i])));
    const show = (v) => boxes.forEach((b, i) => {
      b.value = String(Number(Number(v[i]).toPrecision(5)));
      b.dataset.shown = b.value;
    });
    show(full);
    const nodes = [...boxes];
    let picker = null;
    const values = () => boxes.map((b, i) => (b.value === b.dataset.shown ? full[i] : parseFloat(b.value)));
    const send = (v) => v.every(Number.isFinite) && RM.setValue(field.key, yamlValue(field, v));
    for (const box of boxes) box.addEventListener('change', () => {
      if (picker) picker.value = linearToHex(values());
      send(values());
    });
    if (field.kind === 'color') {
      picker = el('input', { type: 'color', className: 'color', value: linearToHex(field.value) });
      picker.setAttribute('aria-label', field.label);
      picker.addEventListener('input', () => {
        full = hexToLinear(picker.value);
        show(full);
        send(full);
      });
      nodes.unshift(picker);
    }
    const editing = () => boxes.some(typing);
    return {
      nodes,
      set(v, force) {
        if (editing() && !force) return;
        full = v.slice();
        show(full);
        if (picker && document.activeElement !== picker) picker.value = linearToHex(v);
      },
      editing,
    };
  }

  function boolControl(field) {
    const box = el('input', { type: 'checkbox', checked: !!field.value });
    box.setAttribute('aria-label', field.label);
    box.addEventListener('change', () => RM.setValue(field.key, box.checked ? 'true' : 'false'));
    return { nodes: [box], set: (v) => (box.checked = !!v), editing: () => false };
  }

  function choiceControl(field) {
    const select = el('select', {}, ...(field.choices || []).map((c) => el('option', { value: c }, c)));
    select.value = field.value;
    select.addEventListener('change', () => RM.setValue(field.key, select.value));
    return { nodes: [select], set: (v) => (select.value = v), editing: () => false };
  }

  function textControl(field) {
    const box = el('input', { type: 'text', className: 'text', value: String(field.value ?? '') });
    box.addEventListener('change', () => RM.setValue(field.key, yamlValue(field, box.value)));
    return { nodes: [box], set: (v, force) => (!force && typing(box)) || (box.value = String(v ?? '')), editing: () => typing(box) };
  }

  // A value the scene leaves to the parser's default: empty boxes (or a "(default)" choice) until
  // one is given; then the field comes back set and gets its usual control.
  function unsetControl(field) {
    if (field.kind === 'choice' || field.kind === 'bool') {
      const options = field.kind === 'bool' ? ['true', 'false'] : (field.choices || []);
      const select = el('select', {}, el('option', { value: '' }, '(default)'),
        ...options.map((c) => el('option', { value: c }, c)));
      select.addEventListener('change', () => select.value && RM.setValue(field.key, select.value));
      return { nodes: [select], set: () => {}, editing: () => false };
    }
    const count = field.kind === 'vec3' || field.kind === 'color' ? 3 : 1;
    const boxes = Array.from({ length: count }, () => {
      const box = numberBox(0, count === 1 ? field : null, field.kind === 'int' ? 1 : 'any');
      box.value = '';
      box.placeholder = 'default';
      return box;
    });
    const send = () => {
      const v = boxes.map((b) => parseFloat(b.value));
      if (v.every(Number.isFinite)) RM.setValue(field.key, yamlValue(field, count === 1 ? v[0] : v));
    };
    boxes.forEach((b) => b.addEventListener('change', send));
    return { nodes: boxes, set: () => {}, editing: () => boxes.some(typing) };
  }

  const MAKERS = {
    float: floatControl, int: intControl, vec3: vectorControl, color: vectorControl,
    bool: boolControl, choice: choiceControl, text: textControl,
  };

  // Where a field sits within its group, from its key: "lights[0].color" is under "lights[0]",
  // "materials.bulb.color" under "bulb", "camera.fov" directly in the group. The label loses a
  // repeated heading ("mandelbulb power" under "mandelbulb" shows as "power").
  function partOf(field) {
    const prefix = field.key.replace(/\.[^.]*$/, '');
    if (prefix === field.key || prefix === field.group) return { heading: '', prefix, label: field.label };
    const heading = prefix.startsWith(`${field.group}.`) ? prefix.slice(field.group.length + 1) : prefix;
    const last = heading.split('.').pop();
    const label = field.label.startsWith(`${last} `) ? field.label.slice(last.length + 1) : field.label;
    return { heading, prefix, label };
  }

  function fieldRow(field, labelText = field.label) {
    const unset = field.value === null || field.value === undefined;
    const maker = unset ? unsetControl : MAKERS[field.kind] || textControl;
    const control = maker(field);
    const hasDefault = field.default !== undefined && field.default !== null;
    const unsetNote = field.value === null ? 'not set: the default applies until a value is given' : '';
    const tip = [field.doc, unsetNote, hasDefault ? `default: ${showValue(field, field.default)}` : '', field.key]
      .filter(Boolean).join('\n');
    const label = el('label', { className: 'label', title: tip }, labelText);
    const reset = el('button', { className: 'reset small', textContent: '\u21ba' });
    if (hasDefault) {
      reset.title = `Reset to the default, ${showValue(field, field.default)}`;
      reset.addEventListener('click', () => RM.setValue(field.key, yamlValue(field, field.default)));
    } else {
      reset.disabled = true;
      reset.title = 'No default';
      reset.classList.add('invisible');
    }
    const row = el('div', { className: `field kind-${field.kind}${unset ? ' unset' : ''}` }, label,
      el('div', { className: 'control' }, ...control.nodes), reset);
    row.dataset.key = field.key;
    row.title = '';
    const entry = { row, field, reset, hasDefault, ...control };
    showDefault(entry, field.value);
    return entry;
  }

  function showDefault(entry, value) {
    const changed = entry.hasDefault && !sameValue(value, entry.field.default);
    entry.row.classList.toggle('changed', changed);
    entry.reset.disabled = !changed;
  }

  function markError(key, message) {
    const entry = controls.get(key);
    if (!entry) return;
    entry.row.classList.toggle('has-error', !!message);
    entry.row.querySelector('.label').dataset.error = message || '';
    if (message) entry.row.title = message;
    else entry.row.title = '';
  }

  const GROUP_TITLES = {
    object: 'Object', camera: 'Camera', lights: 'Lights', materials: 'Materials',
    environment: 'Environment', render: 'Render',
  };
  const closedGroups = new Set(JSON.parse(localStorage.getItem('raymarch-explorer-closed-groups') || '[]'));

  // Makes the controls anew, grouped by field.group in the order the groups first come.
  function buildControls(fields) {
    const box = $('params');
    const scroll = $('tab-params').scrollTop;
    controls.clear();
    const groups = new Map();
    for (const field of fields) {
      if (!groups.has(field.group)) groups.set(field.group, []);
      groups.get(field.group).push(field);
    }
    const sections = [];
    for (const [group, list] of groups) {
      const title = GROUP_TITLES[group] || group;
      const details = el('details', { className: 'group', open: !closedGroups.has(group) },
        el('summary', {}, title));
      details.addEventListener('toggle', () => {
        details.open ? closedGroups.delete(group) : closedGroups.add(group);
        localStorage.setItem('raymarch-explorer-closed-groups', JSON.stringify([...closedGroups]));
      });
      let heading = null;
      for (const field of list) {
        const part = partOf(field);
        if (part.heading !== heading) {
          heading = part.heading;
          if (heading) details.append(el('div', { className: 'subgroup', title: part.prefix }, heading));
        }
        const entry = fieldRow(field, part.label);
        controls.set(field.key, entry);
        details.append(entry.row);
      }
      sections.push(details);
    }
    if (!fields.length) sections.push(el('p', { className: 'hint' }, 'This scene has no values to adjust here.'));
    box.replaceChildren(...sections);
    $('tab-params').scrollTop = scroll;
  }

  // Shows the fields' values in the controls already there, leaving alone the one being edited
  // (a slider being dragged, a box being typed into) unless `all`.
  function updateControls(fields, all) {
    for (const field of fields) {
      const entry = controls.get(field.key);
      if (!entry) continue;
      entry.field = field;
      if (all || !entry.editing()) entry.set(field.value, all);
      showDefault(entry, field.value);
    }
  }

  function showFields(state) {
    const fields = state.fields || [];
    const shape = JSON.stringify(fields.map((f) => [f.key, f.kind, f.group, f.label, f.min, f.max, f.choices, f.default, f.value === null]));
    if (shape !== signature) {
      signature = shape;
      buildControls(fields);
    } else {
      updateControls(fields, false);
    }
  }

  // --- the formula picker --------------------------------------------------------------------
  // The lines of a top-level section of the YAML text (e.g. "object"), or null.
  function yamlSection(yaml, name) {
    const lines = yaml.split('\n');
    const start = lines.findIndex((line) => line.startsWith(`${name}:`));
    if (start < 0) return null;
    const section = [lines[start].slice(name.length + 1)];
    for (let i = start + 1; i < lines.length && !/^[^\s#]/.test(lines[i]); i++) section.push(lines[i]);
    return section.join('\n');
  }

  // The formula the scene's single object uses: its `formula:` or, for a built-in fractal
  // written as `object: {NAME: {...}}`, the NAME when it is also a formula's name.
  function currentFormula(objectText) {
    const named = /\bformula:\s*["']?([\w-]+)/.exec(objectText);
    if (named) return named[1];
    const first = /^[\s{]*([\w-]+)\s*:/.exec(objectText.replace(/#.*$/gm, ''));
    return first ? first[1] : '';
  }

  function showFormula(state) {
    const objectText = yamlSection(state.yaml || '', 'object');
    $('formula-row').hidden = objectText === null || !RM.formulas.length;
    if (objectText === null) return;
    const select = $('formula-select');
    if (select.options.length !== RM.formulas.length + 1) {
      select.replaceChildren(el('option', { value: '', disabled: true }, '(another object)'),
        ...RM.formulas.map((f) => el('option', { value: f.name, title: f.description || '' }, f.name)));
    }
    const name = currentFormula(objectText);
    select.value = RM.formulas.some((f) => f.name === name) ? name : '';
    const chosen = RM.formulas.find((f) => f.name === name);
    select.title = chosen ? chosen.description || '' : 'Pick a formula to replace the object';
  }

  // Replaces the object by the formula's fractal, keeping the object's material.
  function chooseFormula() {
    const name = $('formula-select').value;
    if (!name) return;
    const objectText = yamlSection(RM.state.yaml || '', 'object') || '';
    const material = /\bmaterial:\s*([^\s,}#]+)/.exec(objectText);
    const value = material ? `{fractal: {formula: ${name}}, material: ${material[1]}}` : `{fractal: {formula: ${name}}}`;
    RM.setValue('object', value);
  }

  // --- the Scene tab -------------------------------------------------------------------------
  const scene = {
    dirty: false,  // the text has edits not applied yet

    show(state) {
      if (this.dirty) return;
      const text = $('yaml-text');
      if (text.value !== state.yaml) {
        const { scrollTop, selectionStart } = text;
        text.value = state.yaml;
        text.scrollTop = scrollTop;
        if (document.activeElement === text) text.setSelectionRange(selectionStart, selectionStart);
      }
    },

    setDirty(dirty) {
      this.dirty = dirty;
      $('yaml-dirty').hidden = !dirty;
    },

    async apply() {
      const text = $('yaml-text');
      const sent = text.value;
      $('yaml-apply').disabled = true;
      try {
        await RM.input('yaml', { yaml: sent });
        $('yaml-error').hidden = true;
        if (text.value === sent) {
          this.setDirty(false);
          this.show(RM.state);
        }
      } catch (error) {
        this.showError(error);
      }
      $('yaml-apply').disabled = false;
    },

    showError(error) {
      const box = $('yaml-error');
      box.replaceChildren(el('div', { className: 'message' }, error.message));
      if (error.line) {
        const where = el('button', { className: 'link where', title: 'Put the cursor there' },
          `${error.line}:${error.column || 1}`);
        where.addEventListener('click', () => this.moveCaret(error.line, error.column || 1));
        box.append(el('div', {}, 'at line:column ', where));
        this.moveCaret(error.line, error.column || 1);
      }
      box.hidden = false;
      RM.showError(error);
    },

    // Puts the caret at a 1-based line and column and scrolls the line into view.
    moveCaret(line, column) {
      const text = $('yaml-text');
      const lines = text.value.split('\n');
      const row = Math.min(Math.max(line, 1), lines.length) - 1;
      let offset = 0;
      for (let i = 0; i < row; i++) offset += lines[i].length + 1;
      offset += Math.min(Math.max(column - 1, 0), lines[row].length);
      text.focus();
      text.setSelectionRange(offset, offset);
      const lineHeight = parseFloat(getComputedStyle(text).lineHeight) || 16;
      text.scrollTop = Math.max(0, row * lineHeight - text.clientHeight / 3);
    },

    revert() {
      this.setDirty(false);
      $('yaml-error').hidden = true;
      this.show(RM.state);
    },
  };
  RM.scene = scene;

  // --- keeping the page's STATE in step with camera moves ------------------------------------
  // A camera call returns the camera and the scene's YAML as the server now holds it; the page
  // puts both into its STATE, so that the Scene tab shows the view as it is (and applying the
  // text does not undo a move).
  RM.cameraChanged = function (camera, yaml) {
    const state = RM.state;
    if (!state) return;
    state.camera = Object.assign(state.camera || {}, camera);
    for (const [name, value] of Object.entries(camera)) {
      const field = (state.fields || []).find((f) => f.key === `camera.${name}`);
      if (field) field.value = value;
    }
    updateControls(state.fields || [], false);
    if (typeof yaml === 'string') state.yaml = yaml;
    scene.show(state);
  };

  RM.stateListeners.push((state) => {
    showFields(state);
    showFormula(state);
    scene.show(state);
  });

  RM.startHooks.push(() => {
    $('formula-select').addEventListener('change', chooseFormula);
    const text = $('yaml-text');
    text.addEventListener('input', () => scene.setDirty(text.value !== RM.state.yaml));
    text.addEventListener('keydown', (event) => {
      if (event.key === 'Enter' && (event.ctrlKey || event.metaKey)) {
        event.preventDefault();
        scene.apply();
      }
    });
    $('yaml-apply').addEventListener('click', () => scene.apply());
    $('yaml-revert').addEventListener('click', () => scene.revert());
  });
})();
