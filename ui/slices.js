// Three orthogonal slices (GET /api/slice, axes x, y, z), the original (processed=0) and the
// processed values (processed=1) side by side, with a crosshair at the other two slices'
// positions. Clicking a slice moves the other two slices there. Orientation as the server draws
// them (src/fathom/render/SliceRenderer.h): axis z shows x to the right and y downwards; axes x
// and y show z upwards (x: y to the right, y: x to the right).

import { api } from './api.js';
import { el } from './settings-form.js';

const AXES = ['x', 'y', 'z'];
const LAYOUT = { x: { h: 1, v: 2, up: true }, y: { h: 0, v: 2, up: true }, z: { h: 0, v: 1, up: false } };

export class SlicePanel {
  constructor({ root, onError, onIndices }) {
    this.root = root;
    this.onError = onError;
    this.onIndices = onIndices || (() => {});
    this.dims = [1, 1, 1];
    this.index = [0, 0, 0];
    this.channel = 0;
    this.rows = {};
    this.requests = new Map();
    this.enabled = true;
    for (const axis of AXES) this.rows[axis] = this.makeRow(axis);
  }

  makeRow(axis) {
    const a = AXES.indexOf(axis);
    const slider = el('input', { type: 'range', min: 0, max: 0, step: 1, value: 0, dataset: { testid: `slice-index-${axis}` }, 'aria-label': `${axis} slice index` });
    const label = el('span', { class: 'slice-label', text: `${axis} = 0` });
    slider.addEventListener('input', () => { this.index[a] = Number(slider.value); this.changed(); });
    const views = {};
    const pair = el('div', { class: 'slice-pair' });
    for (const processed of [false, true]) {
      const img = el('img', { alt: `${axis} slice, ${processed ? 'processed' : 'original'}`, dataset: { testid: `slice-${axis}-${processed ? 'processed' : 'original'}` } });
      const overlay = el('canvas', { class: 'crosshair' });
      const frame = el('div', { class: 'slice-frame', title: `${processed ? 'processed' : 'original'} values; click: move the other slices here` }, img, overlay,
        el('span', { class: 'slice-tag', text: processed ? 'processed' : 'original' }));
      frame.addEventListener('click', (e) => this.clicked(axis, frame, e));
      img.addEventListener('load', () => this.drawCrosshair(axis));
      views[processed ? 'processed' : 'original'] = { img, overlay, frame };
      pair.append(frame);
    }
    const row = el('div', { class: 'slice-row', dataset: { axis } }, el('div', { class: 'slice-controls' }, label, slider), pair);
    this.root.append(row);
    return { slider, label, views, row };
  }

  setVolume(volume) {
    this.dims = volume.dims || [1, 1, 1];
    this.index = this.dims.map((d) => Math.floor(d / 2));
    this.spacing = volume.spacing || [1, 1, 1];
    AXES.forEach((axis, a) => {
      const r = this.rows[axis];
      r.slider.max = String(this.dims[a] - 1);
      r.slider.value = String(this.index[a]);
      // The frame keeps the slice image's physical aspect ratio.
      const { h, v } = LAYOUT[axis];
      const ratio = (this.dims[h] * this.spacing[h]) / (this.dims[v] * this.spacing[v]);
      for (const view of Object.values(r.views)) { view.frame.style.aspectRatio = String(ratio); view.frame.style.setProperty('--ratio', String(ratio)); }
    });
    this.refresh();
  }

  setIndices(index) {
    this.index = index.map((v, a) => Math.max(0, Math.min(this.dims[a] - 1, Math.round(v))));
    AXES.forEach((axis, a) => { this.rows[axis].slider.value = String(this.index[a]); });
    this.refresh();
  }

  changed() {
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.refresh(), 60);
    AXES.forEach((axis) => this.drawCrosshair(axis));
    this.onIndices(this.index.slice());
  }

  clicked(axis, frame, e) {
    const box = frame.getBoundingClientRect();
    const fx = (e.clientX - box.left) / box.width, fy = (e.clientY - box.top) / box.height;
    const { h, v, up } = LAYOUT[axis];
    const next = this.index.slice();
    next[h] = Math.max(0, Math.min(this.dims[h] - 1, Math.floor(fx * this.dims[h])));
    next[v] = Math.max(0, Math.min(this.dims[v] - 1, Math.floor((up ? 1 - fy : fy) * this.dims[v])));
    this.index = next;
    AXES.forEach((ax, a) => { this.rows[ax].slider.value = String(this.index[a]); });
    this.changed();
  }

  drawCrosshair(axis) {
    const { h, v, up } = LAYOUT[axis];
    for (const view of Object.values(this.rows[axis].views)) {
      const c = view.overlay;
      const w = c.clientWidth, hh = c.clientHeight;
      if (!w || !hh) continue;
      c.width = w; c.height = hh;
      const ctx = c.getContext('2d');
      ctx.clearRect(0, 0, w, hh);
      const x = (this.index[h] + 0.5) / this.dims[h] * w;
      const fy = (this.index[v] + 0.5) / this.dims[v];
      const y = (up ? 1 - fy : fy) * hh;
      ctx.strokeStyle = 'rgba(255, 200, 60, 0.7)';
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.moveTo(Math.round(x) + 0.5, 0); ctx.lineTo(Math.round(x) + 0.5, hh);
      ctx.moveTo(0, Math.round(y) + 0.5); ctx.lineTo(w, Math.round(y) + 0.5);
      ctx.stroke();
    }
    const a = AXES.indexOf(axis);
    this.rows[axis].label.textContent = `${axis} = ${this.index[a]}`;
  }

  /** Reloads every slice image (after a document change or a move). */
  refresh() {
    if (!this.enabled) return;
    AXES.forEach((axis, a) => {
      for (const processed of [0, 1]) this.load(axis, a, processed);
      this.drawCrosshair(axis);
    });
  }

  async load(axis, a, processed) {
    const key = axis + processed;
    const previous = this.requests.get(key);
    if (previous) previous.abort();
    const controller = new AbortController();
    this.requests.set(key, controller);
    const view = this.rows[axis].views[processed ? 'processed' : 'original'];
    try {
      const blob = await api.getBlob('/api/slice', { axis, index: this.index[a], channel: this.channel, processed, format: 'png' }, { signal: controller.signal });
      const url = URL.createObjectURL(blob);
      const old = view.img.dataset.url;
      view.img.src = url;
      view.img.dataset.url = url;
      view.img.dataset.index = String(this.index[a]);
      if (old) URL.revokeObjectURL(old);
    } catch (e) {
      if (e.name !== 'AbortError') this.onError(e);
    } finally {
      if (this.requests.get(key) === controller) this.requests.delete(key);
    }
  }
}
