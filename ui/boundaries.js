// The boundary histogram (GET /api/boundaries; the paper's Fig. 3): counts of boundary voxels by
// value, the smoothed curve and the detected peaks. Each peak is a button (boundary-peak-RANK,
// most prominent first); clicking it calls onPeak(peak, rank), which adds a surface layer at that
// iso-value. The "auto" button (autotf) calls onAuto() (POST /api/autotf).

import { el, formatNumber } from './settings-form.js';
import { fitCanvas, drawHistogram } from './histogram.js';

export class BoundaryPanel {
  constructor({ root, onPeak, onAuto }) {
    this.root = root;
    this.onPeak = onPeak;
    this.data = null;
    this.canvas = root.querySelector('canvas');
    this.markers = root.querySelector('.peak-markers');
    this.info = root.querySelector('.boundary-info');
    new ResizeObserver(() => this.draw()).observe(this.canvas);
    root.querySelector('[data-testid="autotf"]').addEventListener('click', () => onAuto());
  }

  set(data) {
    this.data = data;
    this.draw();
  }

  draw() {
    const { ctx, w, h } = fitCanvas(this.canvas);
    this.markers.replaceChildren();
    const d = this.data;
    if (!d) return;
    const rect = { x: 4, y: 14, w: w - 8, h: h - 28 };
    const domain = [d.low, d.high];
    const span = d.high - d.low || 1;
    const xOf = (v) => rect.x + (v - d.low) / span * rect.w;
    // Peak intervals behind the curve.
    (d.peaks || []).forEach((p) => {
      ctx.fillStyle = 'rgba(90,160,255,0.14)';
      ctx.fillRect(xOf(p.low), rect.y, Math.max(1, xOf(p.high) - xOf(p.low)), rect.h);
    });
    drawHistogram(ctx, rect, d, { log: true, fill: 'rgba(140,150,170,0.3)', stroke: 'rgba(160,170,190,0.7)', domain });
    if (Array.isArray(d.smoothed) && d.smoothed.length) {
      drawHistogram(ctx, rect, { low: d.low, high: d.high, counts: d.smoothed }, { log: true, fill: 'rgba(0,0,0,0)', stroke: '#5aa0ff', domain, peak: Math.max(...d.counts.map((c) => Math.log1p(Math.max(0, c)))) });
    }
    ctx.fillStyle = '#8b93a3';
    ctx.font = '10px system-ui, sans-serif';
    ctx.textBaseline = 'bottom';
    ctx.textAlign = 'left';
    ctx.fillText(formatNumber(d.low), 4, h - 1);
    ctx.textAlign = 'right';
    ctx.fillText(formatNumber(d.high), w - 4, h - 1);
    (d.peaks || []).forEach((p, rank) => {
      const x = xOf(p.value);
      ctx.strokeStyle = '#ffb347';
      ctx.setLineDash([3, 2]);
      ctx.beginPath(); ctx.moveTo(x, rect.y); ctx.lineTo(x, rect.y + rect.h); ctx.stroke();
      ctx.setLineDash([]);
      const marker = el('button', {
        class: 'peak-marker', text: String(rank + 1),
        title: `peak ${rank + 1}: iso-value ${formatNumber(p.value)}, interval [${formatNumber(p.low)}, ${formatNumber(p.high)}], prominence ${formatNumber(p.prominence)}, ${p.count} voxels\nclick: add a surface layer here`,
        dataset: { testid: `boundary-peak-${rank}`, value: String(p.value) },
        onclick: () => this.onPeak(p, rank),
      });
      marker.style.left = `${x}px`;
      this.markers.append(marker);
    });
    this.info.textContent = `${(d.peaks || []).length} peaks · ${d.boundary_voxels ?? '?'} boundary voxels · threshold ${formatNumber(d.threshold)}${d.threshold_rule ? ` (${d.threshold_rule})` : ''}`;
  }
}
