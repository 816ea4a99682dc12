// The processing chain: the list of steps of the document (doc.steps) with, for each step, an
// enable checkbox, up/down/remove buttons, drag-to-reorder, and a parameter form generated from
// the operation's parameter descriptions in the schema. Adding a step offers every operation of
// the schema. The module never changes the document itself: it calls
//   onInput(steps)          while a slider moves (preview renders),
//   onCommit(steps, label)  when an edit is done (a document change, undoable).

import { el, makeField, formatNumber } from './settings-form.js';

const clone = (v) => JSON.parse(JSON.stringify(v));

/**
 * Values for the parameters an operation requires but has no default for, from the volume's
 * statistics: 'low'/'high' intensities at the 5th/95th percentile, other intensities at a tenth of
 * the range, points the identity mapping over the range.
 */
export function initialStep(op, volume) {
  const step = { op: op.name };
  const lo = volume?.min ?? 0, hi = volume?.max ?? 1;
  const q = volume?.quantiles || {};
  for (const p of op.params) {
    if (!p.required || p.default !== undefined) continue;
    if (p.type === 'points') step[p.name] = [[lo, lo], [hi, hi]];
    else if (p.type === 'number' || p.type === 'integer') {
      let v;
      if (/low|min/.test(p.name)) v = q.p5 ?? lo;
      else if (/high|max/.test(p.name)) v = q.p95 ?? hi;
      else v = (hi - lo) / 10 || 1;
      if (v === (q.p5 ?? lo) && /high|max/.test(p.name)) v = hi;
      if (p.type === 'integer') v = Math.round(v);
      if (typeof p.minimum === 'number' && (v < p.minimum || (p.minimum_exclusive && v <= p.minimum))) v = p.minimum + (p.minimum_exclusive ? 1 : 0);
      step[p.name] = v;
    } else if (p.type === 'boolean') step[p.name] = false;
    else if (p.type === 'choice') step[p.name] = p.choices[0];
  }
  // low/high pairs must be ordered.
  if (typeof step.low === 'number' && typeof step.high === 'number' && step.high <= step.low) step.high = Math.max(hi, step.low + 1);
  return step;
}

export class ChainEditor {
  constructor({ list, addSelect, operations, onInput, onCommit, getVolume, getHints, getSteps }) {
    this.getSteps = getSteps;
    this.list = list;
    this.addSelect = addSelect;
    this.operations = new Map(operations.map((o) => [o.name, o]));
    this.onInput = onInput;
    this.onCommit = onCommit;
    this.getVolume = getVolume;
    this.getHints = getHints;
    this.steps = [];
    this.dragFrom = null;
    this.fillAddSelect(operations);
    addSelect.addEventListener('change', () => {
      const op = this.operations.get(addSelect.value);
      addSelect.value = '';
      if (!op) return;
      const steps = clone(this.getSteps());
      steps.push(initialStep(op, this.getVolume()));
      this.onCommit(steps, `add ${op.name}`, { structural: true });
    });
  }

  fillAddSelect(operations) {
    this.addSelect.replaceChildren(el('option', { value: '', text: '+ add step…' }));
    const kinds = new Map();
    for (const op of operations) {
      if (!kinds.has(op.kind)) kinds.set(op.kind, el('optgroup', { label: op.kind || 'other' }));
      kinds.get(op.kind).append(el('option', { value: op.name, text: op.name.replace(/_/g, ' '), title: op.help }));
    }
    for (const group of kinds.values()) this.addSelect.append(group);
  }

  /** Rebuilds the list for `steps` (the document's; edits start from getSteps()). */
  show(steps) {
    this.steps = clone(steps || []);
    this.list.replaceChildren();
    if (!this.steps.length) {
      this.list.append(el('div', { class: 'empty', text: 'No steps: the volume is shown as it is. Add a step below.' }));
      return;
    }
    this.steps.forEach((step, i) => this.list.append(this.stepElement(step, i)));
  }

  stepElement(step, i) {
    const op = this.operations.get(step.op);
    const enabled = step.enabled !== false;
    const root = el('div', { class: 'step' + (enabled ? '' : ' disabled'), dataset: { testid: `step-${i}`, path: `/steps/${i}`, op: step.op } });
    const commit = (steps, label, extra) => this.onCommit(steps, label, extra);
    const box = el('input', { type: 'checkbox', checked: enabled, title: 'enabled: a disabled step stays in the document but changes nothing', dataset: { testid: `step-${i}-enabled` } });
    box.addEventListener('change', () => {
      const steps = clone(this.getSteps());
      if (box.checked) delete steps[i].enabled; else steps[i].enabled = false;
      commit(steps, `${box.checked ? 'enable' : 'disable'} ${step.op}`);
    });
    const move = (delta) => {
      const j = i + delta;
      if (j < 0 || j >= this.steps.length) return;
      const steps = clone(this.getSteps());
      [steps[i], steps[j]] = [steps[j], steps[i]];
      commit(steps, `move ${step.op}`, { structural: true });
    };
    const handle = el('span', { class: 'drag-handle', title: 'drag to reorder', text: '⋮⋮' });
    const header = el('div', { class: 'step-header', draggable: 'true' },
      handle, box,
      el('span', { class: 'step-name', title: op ? op.help : 'unknown operation', text: `${i + 1}. ${step.op.replace(/_/g, ' ')}` }),
      el('span', { class: 'spacer' }),
      el('button', { class: 'icon', title: 'move up', text: '↑', disabled: i === 0, dataset: { testid: `step-${i}-up` }, onclick: () => move(-1) }),
      el('button', { class: 'icon', title: 'move down', text: '↓', disabled: i === this.steps.length - 1, dataset: { testid: `step-${i}-down` }, onclick: () => move(1) }),
      el('button', { class: 'icon danger', title: 'remove this step', text: '✕', dataset: { testid: `step-${i}-remove` }, onclick: () => {
        const steps = clone(this.getSteps());
        steps.splice(i, 1);
        commit(steps, `remove ${step.op}`, { structural: true, removed: i });
      } }));
    header.addEventListener('dragstart', (e) => { this.dragFrom = i; e.dataTransfer.effectAllowed = 'move'; e.dataTransfer.setData('text/plain', String(i)); root.classList.add('dragging'); });
    header.addEventListener('dragend', () => root.classList.remove('dragging'));
    root.addEventListener('dragover', (e) => { if (this.dragFrom !== null) { e.preventDefault(); root.classList.add('drop-target'); } });
    root.addEventListener('dragleave', () => root.classList.remove('drop-target'));
    root.addEventListener('drop', (e) => {
      e.preventDefault();
      root.classList.remove('drop-target');
      const from = this.dragFrom;
      this.dragFrom = null;
      if (from === null || from === i) return;
      const steps = clone(this.getSteps());
      const [moved] = steps.splice(from, 1);
      steps.splice(i, 0, moved);
      commit(steps, `move ${moved.op}`, { structural: true });
    });
    root.append(header);
    const params = el('div', { class: 'params' });
    if (!op) {
      params.append(el('div', { class: 'field-error', text: `unknown operation '${step.op}'` }));
    } else if (!op.params.length) {
      params.append(el('div', { class: 'muted', text: 'no parameters' }));
    }
    for (const p of op ? op.params : []) {
      params.append(makeField(p, {
        value: step[p.name],
        path: `/steps/${i}/${p.name}`,
        testid: `param-${step.op}-${p.name}`,
        hints: this.getHints(),
        onInput: (v) => {
          const steps = clone(this.getSteps());
          if (v === undefined) delete steps[i][p.name]; else steps[i][p.name] = v;
          this.onInput(steps);
        },
        onCommit: (v) => {
          const steps = clone(this.getSteps());
          if (v === undefined) delete steps[i][p.name]; else steps[i][p.name] = v;
          this.onCommit(steps, `${step.op} ${p.name} = ${typeof v === 'number' ? formatNumber(v) : JSON.stringify(v)}`, { param: true });
        },
      }));
    }
    root.append(params);
    return root;
  }
}
