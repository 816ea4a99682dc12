// Histograms drawn into canvases: log counts (log(1 + count)) as filled areas. The panel shows
// the original and the processed values' histograms (GET /api/histogram, processed=0/1) over one
// common value axis.

import { formatNumber } from './settings-form.js';

/** Prepares a canvas for its CSS size at the device pixel ratio; returns {ctx, w, h} in CSS pixels. */
export function fitCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, canvas.clientWidth), h = Math.max(1, canvas.clientHeight);
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, w, h);
  return { ctx, w, h };
}

/**
 * Draws `hist` ({low, high, counts}) into rect {x, y, w, h} of ctx over the value axis
 * [domain[0], domain[1]] (default the histogram's own).
 */
export function drawHistogram(ctx, rect, hist, { log = true, fill = 'rgba(160,170,190,0.35)', stroke = 'rgba(190,200,220,0.8)', domain, peak } = {}) {
  if (!hist || !Array.isArray(hist.counts) || !hist.counts.length) return;
  const counts = hist.counts;
  const f = log ? (c) => Math.log1p(Math.max(0, c)) : (c) => Math.max(0, c);
  const top = peak ?? Math.max(1e-9, ...counts.map(f));
  const [d0, d1] = domain || [hist.low, hist.high];
  const span = d1 - d0 || 1;
  const binWidth = (hist.high - hist.low) / counts.length;
  const xOf = (value) => rect.x + (value - d0) / span * rect.w;
  ctx.beginPath();
  ctx.moveTo(xOf(hist.low), rect.y + rect.h);
  counts.forEach((c, i) => {
    const y = rect.y + rect.h - f(c) / top * rect.h;
    ctx.lineTo(xOf(hist.low + i * binWidth), y);
    ctx.lineTo(xOf(hist.low + (i + 1) * binWidth), y);
  });
  ctx.lineTo(xOf(hist.high), rect.y + rect.h);
  ctx.closePath();
  ctx.fillStyle = fill;
  ctx.fill();
  ctx.strokeStyle = stroke;
  ctx.lineWidth = 1;
  ctx.stroke();
}

export function logPeak(...hists) {
  let top = 1e-9;
  for (const h of hists) if (h && h.counts) for (const c of h.counts) top = Math.max(top, Math.log1p(Math.max(0, c)));
  return top;
}

export class HistogramPanel {
  constructor(canvas, legend) {
    this.canvas = canvas;
    this.legend = legend;
    this.original = null;
    this.processed = null;
    new ResizeObserver(() => this.draw()).observe(canvas);
  }

  set(original, processed) {
    if (original !== undefined) this.original = original;
    if (processed !== undefined) this.processed = processed;
    this.draw();
  }

  draw() {
    const { ctx, w, h } = fitCanvas(this.canvas);
    const hists = [this.original, this.processed].filter(Boolean);
    if (!hists.length) return;
    const lo = Math.min(...hists.map((x) => x.low)), hi = Math.max(...hists.map((x) => x.high));
    const rect = { x: 4, y: 4, w: w - 8, h: h - 18 };
    const peak = logPeak(...hists);
    drawHistogram(ctx, rect, this.original, { domain: [lo, hi], peak, fill: 'rgba(120,140,170,0.35)', stroke: 'rgba(150,170,200,0.9)' });
    drawHistogram(ctx, rect, this.processed, { domain: [lo, hi], peak, fill: 'rgba(240,160,60,0.25)', stroke: 'rgba(250,180,80,0.9)' });
    ctx.fillStyle = '#8b93a3';
    ctx.font = '10px system-ui, sans-serif';
    ctx.textBaseline = 'bottom';
    ctx.textAlign = 'left';
    ctx.fillText(formatNumber(lo), 4, h - 1);
    ctx.textAlign = 'right';
    ctx.fillText(formatNumber(hi), w - 4, h - 1);
    this.canvas.dataset.bins = String((this.processed || this.original).counts.length);
  }
}
