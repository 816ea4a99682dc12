// Overlays on the viewport: the scale bar (physical units), the axes triad, the stats line (fps,
// frame times from X-Fathom-Timings, quality), the busy indicator and the help overlay (?).

import { formatNumber } from './settings-form.js';

/** The camera's screen axes for a view, as in src/fathom/render/Camera.cpp. */
export function cameraBasis(view) {
  const a = view.azimuth * Math.PI / 180, e = view.elevation * Math.PI / 180;
  const towardsEye = [Math.sin(a) * Math.cos(e), -Math.cos(a) * Math.cos(e), Math.sin(e)];
  const forward = towardsEye.map((v) => -v);
  const right = [Math.cos(a), Math.sin(a), 0];
  const up = [
    right[1] * forward[2] - right[2] * forward[1],
    right[2] * forward[0] - right[0] * forward[2],
    right[0] * forward[1] - right[1] * forward[0],
  ];
  const n = Math.hypot(...up) || 1;
  return { right, up: up.map((v) => v / n), forward };
}

const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/** The radius of the bounding sphere in physical units (half the diagonal of dims x spacing). */
export function boundingRadius(volume) {
  if (!volume || !volume.dims) return 1;
  const s = volume.spacing || [1, 1, 1];
  return 0.5 * Math.hypot(...volume.dims.map((d, i) => d * s[i]));
}

function niceLength(target) {
  const p = Math.pow(10, Math.floor(Math.log10(target)));
  for (const m of [5, 2, 1]) if (m * p <= target) return m * p;
  return p;
}

export class Overlays {
  constructor({ scaleBar, triad, stats, busy, help }) {
    Object.assign(this, { scaleBar, triad, stats, busy, help });
  }

  /** pixelsPerRadius: CSS pixels per bounding radius at the view's focal plane. */
  update({ view, volume, pixelsPerRadius }) {
    // Scale bar: a round length of about 100 px.
    const radius = boundingRadius(volume);
    const pxPerUnit = pixelsPerRadius / radius;
    if (Number.isFinite(pxPerUnit) && pxPerUnit > 0) {
      const length = niceLength(110 / pxPerUnit);
      const unit = volume && volume.unit ? volume.unit : 'units';
      this.scaleBar.querySelector('.bar').style.width = `${Math.round(length * pxPerUnit)}px`;
      this.scaleBar.querySelector('.label').textContent = `${formatNumber(length)} ${unit}${view.perspective ? ' (at the center)' : ''}`;
      this.scaleBar.dataset.length = String(length);
      this.scaleBar.dataset.pixels = String(length * pxPerUnit);
    }
    this.drawTriad(view);
  }

  drawTriad(view) {
    const c = this.triad;
    const dpr = window.devicePixelRatio || 1;
    const size = c.clientWidth || 72;
    c.width = size * dpr; c.height = size * dpr;
    const ctx = c.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, size, size);
    const { right, up, forward } = cameraBasis(view);
    const cx = size / 2, cy = size / 2, L = size * 0.36;
    const axes = [
      { v: [1, 0, 0], color: '#ff5a5a', name: 'x' },
      { v: [0, 1, 0], color: '#5ad25a', name: 'y' },
      { v: [0, 0, 1], color: '#5a8cff', name: 'z' },
    ].map((a) => ({ ...a, sx: dot(a.v, right), sy: dot(a.v, up), depth: dot(a.v, forward) }));
    axes.sort((p, q) => q.depth - p.depth); // far ones first
    ctx.font = 'bold 11px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    for (const a of axes) {
      const x = cx + a.sx * L, y = cy - a.sy * L;
      ctx.strokeStyle = a.color;
      ctx.globalAlpha = a.depth > 0.3 ? 0.55 : 1;
      ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(cx, cy); ctx.lineTo(x, y); ctx.stroke();
      ctx.fillStyle = a.color;
      ctx.fillText(a.name, cx + a.sx * (L + 8), cy - a.sy * (L + 8));
    }
    ctx.globalAlpha = 1;
  }

  frame({ timings, quality, ms, fps, width, height }) {
    const parts = [];
    parts.push(`${fps ? fps.toFixed(1) : '–'} fps`);
    if (timings && typeof timings.total_ms === 'number') {
      parts.push(`${formatNumber(Math.round(timings.total_ms * 10) / 10)} ms server`);
      if (typeof timings.prepare_ms === 'number' && typeof timings.trace_ms === 'number') parts.push(`prepare ${Math.round(timings.prepare_ms)} · trace ${Math.round(timings.trace_ms)}`);
    }
    parts.push(`${Math.round(ms)} ms round trip`);
    if (timings && typeof timings.bricks_computed === 'number')
      parts.push(`${timings.bricks_computed} bricks computed · cache ${formatNumber(Math.round(timings.cache_bytes / 1e5) / 10)} MB`);
    parts.push(`${quality}${timings && timings.level ? ` (level ${timings.level})` : ''} ${width}×${height}`);
    this.stats.textContent = parts.join(' · ');
    this.stats.dataset.quality = quality;
  }

  setBusy(busy) { this.busy.classList.toggle('on', !!busy); }

  toggleHelp(show) {
    this.help.hidden = show === undefined ? !this.help.hidden : !show;
  }
}

/**
 * Projects voxel index coordinates to CSS pixels of a w x h viewport for `view`, as the renderer
 * places the volume (src/fathom/render/FrameSetup.cpp: world = direction · ((index - center) ·
 * spacing), the box centered on the origin) and the camera (Camera.cpp). Null behind the eye.
 */
export function projector(view, volume, w, h) {
  const dims = volume.dims, spacing = volume.spacing || [1, 1, 1];
  const d = Array.isArray(volume.direction) && volume.direction.length === 9 && view.orientation !== false ? volume.direction : [1, 0, 0, 0, 1, 0, 0, 0, 1];
  const radius = boundingRadius(volume);
  const { right, up, forward } = cameraBasis(view);
  const pan = view.pan || [0, 0];
  const target = [0, 1, 2].map((k) => right[k] * pan[0] * radius + up[k] * pan[1] * radius);
  const half = ((view.field_of_view ?? 30) * Math.PI / 180) / 2;
  const distance = radius / Math.sin(half);
  const halfShorter = view.perspective === false ? radius / view.zoom : distance * Math.tan(half) / view.zoom;
  const scale = Math.min(w, h) / 2 / halfShorter;
  return (index) => {
    const p = [0, 1, 2].map((a) => (index[a] - 0.5 * (dims[a] - 1)) * spacing[a]);
    const world = [0, 1, 2].map((r) => d[3 * r] * p[0] + d[3 * r + 1] * p[1] + d[3 * r + 2] * p[2]);
    const rel = world.map((v, k) => v - target[k]);
    let sx = dot(rel, right), sy = dot(rel, up);
    if (view.perspective !== false) {
      const depth = dot(rel, forward) + distance;
      if (depth <= 1e-6) return null;
      sx *= distance / depth; sy *= distance / depth;
    }
    return [w / 2 + sx * scale, h / 2 - sy * scale];
  };
}

/** Draws the slices' crosshair in 3D: the three lines through `index` along the index axes. */
export function drawCrosshair3D(canvas, view, volume, index) {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  canvas.width = Math.round(w * dpr); canvas.height = Math.round(h * dpr);
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, w, h);
  if (!volume || !volume.dims || !index) return;
  const project = projector(view, volume, w, h);
  const colors = ['#ff5a5a', '#5ad25a', '#5a8cff'];
  for (let a = 0; a < 3; a++) {
    const from = index.slice(), to = index.slice();
    from[a] = -0.5; to[a] = volume.dims[a] - 0.5;
    const p = project(from), q = project(to);
    if (!p || !q) continue;
    ctx.strokeStyle = colors[a];
    ctx.globalAlpha = 0.75;
    ctx.lineWidth = 1;
    ctx.setLineDash([4, 3]);
    ctx.beginPath(); ctx.moveTo(p[0], p[1]); ctx.lineTo(q[0], q[1]); ctx.stroke();
  }
  ctx.setLineDash([]);
  ctx.globalAlpha = 1;
  const c = project(index);
  if (c) {
    ctx.strokeStyle = '#ffc83c';
    ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.arc(c[0], c[1], 4, 0, 2 * Math.PI); ctx.stroke();
    canvas.dataset.point = JSON.stringify(c.map((v) => Math.round(v * 10) / 10));
  }
}
