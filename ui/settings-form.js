// Controls generated from descriptions: the parameters of operations (`fathom ops --json`) and
// the coloring/render settings (`fathom settings --json`) share one shape ({name|key, type, help,
// unit, range, minimum, maximum, minimum_exclusive, odd, default, count, choices, words, fields}),
// so one builder makes every control: a slider plus a number field for numbers, a checkbox for
// booleans, a select for choices, a color input for colors, text fields for lists.
//
// Each control calls onInput(value) while it moves (a slider being dragged) and onCommit(value)
// when the edit is done (slider released, field changed). `undefined` means "remove the key"
// (an optional setting left empty).

const el = (tag, props = {}, ...children) => {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (v === undefined || v === null) continue;
    if (k === 'class') node.className = v;
    else if (k === 'dataset') Object.assign(node.dataset, v);
    else if (k === 'text') node.textContent = v;
    else if (k.startsWith('on')) node.addEventListener(k.slice(2), v);
    else if (k in node && typeof v !== 'string') node[k] = v;
    else node.setAttribute(k, v);
  }
  for (const c of children) if (c !== null && c !== undefined) node.append(c);
  return node;
};
export { el };

export const keyOf = (desc) => desc.key ?? desc.name;

/** A readable number: up to 4 significant digits, no exponent for ordinary magnitudes. */
export function formatNumber(x) {
  if (typeof x !== 'number' || !Number.isFinite(x)) return String(x);
  if (Number.isInteger(x)) return String(x);
  const a = Math.abs(x);
  if (a !== 0 && (a < 1e-3 || a >= 1e6)) return x.toExponential(3);
  return String(Number(x.toPrecision(5)));
}

/**
 * The slider's span for a number description: its bounds when finite; otherwise the data range
 * for intensities (hints.intensity = [low, high]), a logarithmic span around the default for
 * (0, inf), and 0..10x the default for [0, inf).
 */
export function sliderSpan(desc, hints = {}) {
  const hasMin = typeof desc.minimum === 'number' && Number.isFinite(desc.minimum);
  const hasMax = typeof desc.maximum === 'number' && Number.isFinite(desc.maximum);
  const def = typeof desc.default === 'number' ? desc.default : null;
  const integer = desc.type === 'integer';
  let min, max, log = false;
  if (hasMin && hasMax) {
    min = desc.minimum; max = desc.maximum;
    if (min > 0 && max / min >= 1000) log = true;
    // A wide span over a small default (gaussian's sigma: (0, 64], default 1): logarithmic from
    // a twentieth of the default, so the useful small values get most of the slider.
    else if (min >= 0 && def && def > min && max / def >= 30 && !integer) { log = true; min = Math.max(min, def / 20); }
  } else if (/intensity/.test(desc.unit || '') && hints.intensity && !/per/.test(desc.unit || '')) {
    [min, max] = hints.intensity;
    if (hasMin) min = Math.max(min, desc.minimum);
    if (hasMax) max = Math.min(max, desc.maximum);
    if (!(max > min)) max = min + 1;
  } else if (hasMin && desc.minimum_exclusive && def && def > desc.minimum) {
    min = Math.max(desc.minimum, def / 20); max = def * 20; log = desc.minimum >= 0;
  } else if (hasMin) {
    min = desc.minimum; max = def && def > min ? min + 10 * (def - min) : min + (integer ? 100 : 1);
  } else if (hasMax) {
    max = desc.maximum; min = def && def < max ? max - 10 * (max - def) : max - (integer ? 100 : 1);
  } else if (def !== null && def !== 0) {
    min = Math.min(0, -10 * Math.abs(def)); max = 10 * Math.abs(def);
    if (/degree/.test(desc.unit || '')) { min = -180; max = 180; }
  } else if (/degree/.test(desc.unit || '')) {
    min = -180; max = 180;
  } else {
    min = -1; max = 1;
  }
  if (desc.minimum_exclusive && !log) min = min + (max - min) / 1000;
  if (desc.maximum_exclusive) max = max - (max - min) / 1000;
  let step = integer ? (desc.odd ? 2 : 1) : 'any';
  if (integer && desc.odd && min % 2 === 0) min += 1;
  return { min, max, step, log };
}

const SLIDER_STEPS = 1000;

function sliderToValue(position, span, integer) {
  const t = position / SLIDER_STEPS;
  let v = span.log ? span.min * Math.pow(span.max / span.min, t) : span.min + t * (span.max - span.min);
  if (integer) {
    v = Math.round(v);
    if (span.step === 2 && Math.abs(v - span.min) % 2 === 1) v += v < span.max ? 1 : -1;
  }
  return v;
}

function valueToSlider(v, span) {
  if (typeof v !== 'number' || !Number.isFinite(v)) return 0;
  let t = span.log ? Math.log(v / span.min) / Math.log(span.max / span.min) : (v - span.min) / (span.max - span.min);
  if (!Number.isFinite(t)) t = 0;
  return Math.round(Math.min(1, Math.max(0, t)) * SLIDER_STEPS);
}

function tooltip(desc) {
  const parts = [desc.help];
  if (desc.range) parts.push('allowed: ' + desc.range);
  if (desc.unit) parts.push('unit: ' + desc.unit);
  if (desc.default !== undefined) parts.push('default: ' + JSON.stringify(desc.default));
  if (desc.required) parts.push('required');
  return parts.filter(Boolean).join('\n');
}

// Colors: documents hold [r, g, b(, a)] in 0..1, '#rrggbb' or a name.
const NAMED = { black: [0, 0, 0], white: [1, 1, 1], red: [1, 0, 0], green: [0, 1, 0], blue: [0, 0, 1],
  yellow: [1, 1, 0], cyan: [0, 1, 1], magenta: [1, 0, 1], grey: [0.5, 0.5, 0.5], gray: [0.5, 0.5, 0.5] };
export function colorToArray(value, fallback = [1, 1, 1]) {
  if (Array.isArray(value)) return value.map(Number);
  if (typeof value === 'string') {
    const m = /^#?([0-9a-f]{6})$/i.exec(value.trim());
    if (m) return [0, 2, 4].map((i) => parseInt(m[1].slice(i, i + 2), 16) / 255);
    if (NAMED[value.trim().toLowerCase()]) return NAMED[value.trim().toLowerCase()];
  }
  return fallback.slice();
}
export function arrayToHex(rgb) {
  return '#' + rgb.slice(0, 3).map((c) => Math.round(Math.min(1, Math.max(0, c)) * 255).toString(16).padStart(2, '0')).join('');
}
const hexToArray = (hex) => [0, 2, 4].map((i) => Math.round(parseInt(hex.slice(1 + i, 3 + i), 16) / 255 * 1000) / 1000);

function parseNumberList(text) {
  const t = text.trim();
  if (!t) return undefined;
  const values = t.split(/[\s,;]+/).filter(Boolean).map(Number);
  if (values.some((v) => !Number.isFinite(v))) throw new Error('numbers separated by commas');
  return values;
}

/**
 * One control for one description. options: {value, path, testid, hints, onInput, onCommit}.
 * Returns the field's element (class "field", data-path for errors in place).
 */
export function makeField(desc, options = {}) {
  const key = keyOf(desc);
  const { path = '', testid, hints = {} } = options;
  const onInput = options.onInput || (() => {});
  const onCommit = options.onCommit || (() => {});
  const has = options.value !== undefined;
  const value = has ? options.value : desc.default;
  const title = tooltip(desc);
  const label = el('label', { class: 'field-label', title, text: key.replace(/_/g, ' ') + (desc.required ? ' *' : '') });
  const unit = desc.unit ? el('span', { class: 'unit', title: desc.unit, text: shortUnit(desc.unit) }) : null;
  const field = el('div', { class: 'field field-' + desc.type, title, dataset: { path, key } });
  if (testid) field.dataset.testid = testid;
  const inputError = (message) => showInlineError(field, message);

  switch (desc.type) {
    case 'number':
    case 'integer': {
      const integer = desc.type === 'integer';
      const span = sliderSpan(desc, hints);
      const slider = el('input', { type: 'range', min: 0, max: SLIDER_STEPS, step: 1, value: valueToSlider(value, span), 'aria-label': key });
      const number = el('input', { type: 'number', step: integer ? (desc.odd ? 2 : 1) : 'any', value: value ?? '', placeholder: desc.default === undefined ? 'unset' : String(desc.default), 'aria-label': key + ' value' });
      if (typeof desc.minimum === 'number') number.min = desc.minimum;
      if (typeof desc.maximum === 'number') number.max = desc.maximum;
      let dragging = false;
      slider.addEventListener('input', () => {
        const v = sliderToValue(Number(slider.value), span, integer);
        number.value = formatNumber(v);
        dragging = true;
        onInput(v);
      });
      slider.addEventListener('change', () => {
        const v = sliderToValue(Number(slider.value), span, integer);
        number.value = formatNumber(v);
        dragging = false;
        onCommit(v);
      });
      number.addEventListener('change', () => {
        if (number.value.trim() === '') { onCommit(undefined); return; }
        const v = Number(number.value);
        if (!Number.isFinite(v)) { inputError('not a number'); return; }
        slider.value = valueToSlider(v, span);
        onCommit(v);
      });
      void dragging;
      field.append(label, el('div', { class: 'field-row' }, slider, number, unit));
      break;
    }
    case 'boolean': {
      const box = el('input', { type: 'checkbox', checked: !!value, 'aria-label': key });
      const words = desc.words || ['off', 'on'];
      const text = el('span', { class: 'bool-word', text: words[value ? 1 : 0] });
      box.addEventListener('change', () => { text.textContent = words[box.checked ? 1 : 0]; onCommit(box.checked); });
      field.append(el('label', { class: 'field-label bool', title }, box, ' ' + key.replace(/_/g, ' '), ' ', text));
      break;
    }
    case 'choice': {
      const select = el('select', { 'aria-label': key });
      for (const c of desc.choices || []) select.append(el('option', { value: c, text: c, selected: c === value }));
      select.addEventListener('change', () => onCommit(select.value));
      field.append(label, el('div', { class: 'field-row' }, select, unit));
      break;
    }
    case 'color': {
      const rgba = colorToArray(value, desc.default || [1, 1, 1]);
      const input = el('input', { type: 'color', value: arrayToHex(rgba), 'aria-label': key });
      const parts = [input];
      let alpha = null;
      if (desc.count === 4) {
        alpha = el('input', { type: 'number', min: 0, max: 1, step: 0.05, value: rgba[3] ?? 1, title: 'alpha', 'aria-label': key + ' alpha' });
        parts.push(el('span', { class: 'unit', text: 'α' }), alpha);
      }
      const current = () => {
        const c = hexToArray(input.value);
        if (alpha) c.push(Math.min(1, Math.max(0, Number(alpha.value) || 0)));
        return c;
      };
      input.addEventListener('input', () => onInput(current()));
      input.addEventListener('change', () => onCommit(current()));
      if (alpha) alpha.addEventListener('change', () => onCommit(current()));
      field.append(label, el('div', { class: 'field-row' }, ...parts));
      break;
    }
    case 'numbers': {
      if (desc.count) {
        const arr = Array.isArray(value) ? value : [];
        const inputs = Array.from({ length: desc.count }, (_, i) => el('input', { type: 'number', step: 'any', value: arr[i] ?? '', placeholder: desc.default ? String(desc.default[i]) : '', 'aria-label': `${key} ${i}`, class: 'n' + desc.count }));
        const commit = () => {
          const texts = inputs.map((x) => x.value.trim());
          if (texts.every((t) => t === '')) { onCommit(undefined); return; }
          if (texts.some((t) => t === '')) return; // wait until every number is given
          onCommit(texts.map(Number));
        };
        for (const x of inputs) x.addEventListener('change', commit);
        field.append(label, el('div', { class: 'field-row numbers' }, ...inputs, unit));
      } else {
        const input = el('input', { type: 'text', value: Array.isArray(value) ? value.join(', ') : '', placeholder: 'e.g. 40, 90', 'aria-label': key });
        input.addEventListener('change', () => {
          try { onCommit(parseNumberList(input.value)); } catch (e) { inputError(e.message); }
        });
        field.append(label, el('div', { class: 'field-row' }, input, unit));
      }
      break;
    }
    case 'points':
    case 'number lists':
    default: {
      const input = el('input', { type: 'text', class: 'json', value: value === undefined ? '' : JSON.stringify(value), placeholder: desc.type === 'points' ? '[[in, out], ...]' : 'JSON', 'aria-label': key, spellcheck: false });
      input.addEventListener('change', () => {
        const t = input.value.trim();
        if (!t) { onCommit(undefined); return; }
        let parsed;
        try { parsed = JSON.parse(t); } catch { inputError('not valid JSON (e.g. [[0, 0], [255, 1]])'); return; }
        onCommit(parsed);
      });
      field.append(label, el('div', { class: 'field-row' }, input, unit));
    }
  }
  return field;
}

function shortUnit(unit) {
  if (unit.length <= 12) return unit;
  return unit.split(/[ (]/)[0];
}

function showInlineError(field, message) {
  let box = field.querySelector(':scope > .field-error');
  if (!box) {
    box = el('div', { class: 'field-error', dataset: { testid: 'field-error' } });
    field.append(box);
  }
  box.textContent = message;
  field.classList.add('has-error');
}

/** Shows `message` next to the control whose data-path is the longest prefix of `path`. */
export function showFieldError(root, path, message) {
  if (!path) return false;
  let best = null, bestLength = -1;
  for (const node of root.querySelectorAll('[data-path]')) {
    const p = node.dataset.path;
    if (!p) continue;
    if ((path === p || path.startsWith(p + '/') || path.startsWith(p + ' ')) && p.length > bestLength) {
      best = node; bestLength = p.length;
    }
  }
  if (!best) return false;
  showInlineError(best, message);
  best.scrollIntoView({ block: 'nearest' });
  return true;
}

export function clearFieldErrors(root) {
  for (const node of root.querySelectorAll('.field-error')) node.remove();
  for (const node of root.querySelectorAll('.has-error')) node.classList.remove('has-error');
}

/**
 * A form for a list of setting descriptions over `values` (an object, e.g. doc.coloring).
 * options: {pathPrefix, exclude: Set, hints, onInput(key, value), onCommit(key, value), testidPrefix}.
 */
export function buildSettingsForm(container, descs, values, options = {}) {
  container.replaceChildren();
  const exclude = options.exclude || new Set();
  for (const desc of descs) {
    const key = keyOf(desc);
    if (exclude.has(key) || desc.type === 'object' || desc.type === 'objects') continue;
    container.append(makeField(desc, {
      value: values ? values[key] : undefined,
      path: `${options.pathPrefix || ''}/${key}`,
      testid: options.testidPrefix ? `${options.testidPrefix}-${key}` : undefined,
      hints: options.hints,
      onInput: (v) => options.onInput && options.onInput(key, v),
      onCommit: (v) => options.onCommit && options.onCommit(key, v),
    }));
  }
}
