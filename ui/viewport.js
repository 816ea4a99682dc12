// The 3D view: an <img> showing POST /api/render answers, camera interaction (orbit, pan, zoom,
// axis views, projection) and adaptive quality.
//
// Scheduling: at most one render request is in flight. While the camera or a slider moves, the
// newest wish is kept and sent when the previous answer arrives ("preview" quality, JPEG, at a
// scale that adapts to the frame-rate target); `fullDelay` ms after the last movement the
// full-quality image (PNG) is requested. Each tab has its own `client` id, so the server drops
// renders this tab no longer wants (a 409 answer, ignored).

import { api } from './api.js';

// The page's own view keys; field_of_view is sent only when a loaded document or link set it.
export const DEFAULT_VIEW = Object.freeze({ azimuth: 30, elevation: 20, zoom: 1, pan: [0, 0], perspective: true });

// Axis views: towards the eye is (sin a cos e, -cos a cos e, sin e) (src/fathom/render/Camera.cpp).
export const AXIS_VIEWS = {
  '+x': { azimuth: 90, elevation: 0 }, '-x': { azimuth: -90, elevation: 0 },
  '+y': { azimuth: 180, elevation: 0 }, '-y': { azimuth: 0, elevation: 0 },
  '+z': { azimuth: 0, elevation: 90 }, '-z': { azimuth: 0, elevation: -90 },
};

const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));
const wrapAngle = (a) => ((((a + 180) % 360) + 360) % 360) - 180;

export function normalizeView(view) {
  const v = { ...DEFAULT_VIEW, ...(view || {}) };
  v.pan = Array.isArray(v.pan) && v.pan.length === 2 ? v.pan.map(Number) : [0, 0];
  v.azimuth = wrapAngle(Number(v.azimuth) || 0);
  v.elevation = clamp(Number(v.elevation) || 0, -90, 90);
  v.zoom = clamp(Number(v.zoom) || 1, 0.05, 100);
  v.perspective = v.perspective !== false;
  const out = { azimuth: v.azimuth, elevation: v.elevation, zoom: v.zoom, pan: v.pan, perspective: v.perspective };
  if (v.field_of_view !== undefined) out.field_of_view = Number(v.field_of_view);
  return out;
}

export class Viewport {
  /**
   * options: container (element receiving the pointer events), image (<img>), client (id),
   * getDocument() (the document to render), onFrame({timings, quality, ms, view, width, height}),
   * onError(error), onViewChange(view), onBusy(busy).
   */
  constructor(options) {
    Object.assign(this, {
      fpsTarget: 20, fullDelay: 120, previewScale: 1, maxSize: 4096,
      onFrame: () => {}, onError: () => {}, onViewChange: () => {}, onBusy: () => {},
    }, options);
    this.view = normalizeView(options.view);
    this.inFlight = null;       // the request being rendered
    this.wanted = null;         // the newest wish not yet sent: {quality}
    this.refineTimer = null;
    this.refine = true;        // refine a still view (scheduleRefine)
    this.refineDelay = 1500;   // ms of stillness first
    this.fullTimer = null;
    this.lastSend = 0;
    this.frameTimes = [];
    this.displayedUrl = null;
    this.frames = 0;
    this.generation = 0;        // bumps on every wish, so a stale answer is not shown over a newer one
    this.shownGeneration = -1;
    this.installInteraction();
    new ResizeObserver(() => this.requestRender()).observe(this.container);
  }

  /** The image size in device pixels for the element's current size. */
  size(scale = 1) {
    const rect = this.container.getBoundingClientRect();
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    const w = Math.max(16, Math.round(rect.width * dpr * scale));
    const h = Math.max(16, Math.round(rect.height * dpr * scale));
    const over = Math.max(w, h) / this.maxSize;
    return over > 1 ? [Math.round(w / over), Math.round(h / over)] : [w, h];
  }

  setView(view, { interactive = false, notify = true } = {}) {
    this.view = normalizeView({ ...this.view, ...view });
    if (notify) this.onViewChange(this.view);
    this.requestRender({ interactive });
  }

  /** Asks for a new image: a preview now and the full image after the movement ends, or the full one now. */
  requestRender({ interactive = false } = {}) {
    this.generation++;
    clearTimeout(this.fullTimer);
    clearTimeout(this.refineTimer);
    if (interactive) {
      this.wanted = { quality: 'preview' };
      this.fullTimer = setTimeout(() => { this.fullTimer = null; this.wanted = { quality: 'full' }; this.generation++; this.pump(); }, this.fullDelay);
    } else {
      this.wanted = { quality: 'full' };
    }
    this.pump();
  }

  get busy() { return !!((this.inFlight && !(this.inFlight.samples > 1)) || this.wanted || this.fullTimer); }

  updateBusy() {
    const busy = this.busy;
    this.image.dataset.busy = busy ? '1' : '0';
    this.onBusy(busy);
  }

  pump() {
    this.updateBusy();
    // A refinement in flight does not hold a new request back: the server cancels it (same client).
    if ((this.inFlight && !(this.inFlight.samples > 1)) || !this.wanted) return;
    const wish = this.wanted;
    if (wish.quality === 'preview') {
      // Keep to the frame-rate target: no more than one preview per frame period.
      const wait = this.lastSend + 1000 / this.fpsTarget - performance.now();
      if (wait > 1) {
        if (!this.pumpTimer) this.pumpTimer = setTimeout(() => { this.pumpTimer = null; this.pump(); }, wait);
        return;
      }
    }
    this.wanted = null;
    if (wish.quality === 'full') { clearTimeout(this.fullTimer); this.fullTimer = null; }
    this.send(wish);
  }

  async send(wish) {
    const preview = wish.quality === 'preview';
    const [width, height] = this.size(preview ? this.previewScale : 1);
    const generation = this.generation;
    const view = { ...this.view };
    const body = {
      view, width, height,
      quality: preview ? 'preview' : 'full',
      format: preview ? 'jpeg' : 'png',
      client: this.client,
    };
    if (wish.samples > 1) body.samples = wish.samples;
    const doc = this.getDocument();
    if (doc) body.document = doc;
    const started = performance.now();
    this.lastSend = started;
    this.inFlight = body;
    this.updateBusy();
    try {
      const { blob, timings } = await api.render(body);
      const ms = performance.now() - started;
      if (preview) this.adapt(ms);
      // A newer wish already answered (or a full image shown after this preview was sent): drop it.
      if (generation >= this.shownGeneration) {
        this.shownGeneration = generation;
        this.show(blob, { timings, quality: wish.samples > 1 ? 'refined' : body.quality, ms, view, width, height });
        if (!preview && !(wish.samples > 1)) this.scheduleRefine(generation);
      }
    } catch (e) {
      if (e.status !== 409) this.onError(e);
    } finally {
      if (this.inFlight === body) this.inFlight = null;
      this.pump();
      this.updateBusy();
    }
  }

  /**
   * Once the view has been still for a while after a full image, the same view averaged over 4
   * sets of ray offsets (the server's `samples`): the grain of jittered sampling goes away. Not
   * counted as busy; any new request cancels it (same client: the server supersedes it).
   */
  scheduleRefine(generation) {
    clearTimeout(this.refineTimer);
    if (!this.refine) return;
    this.refineTimer = setTimeout(() => {
      if (generation !== this.generation || this.inFlight || this.wanted) return;
      this.send({ quality: 'full', samples: 4 });
    }, this.refineDelay);
  }

  /** Adapts the preview's scale so that a preview round trip fits the frame period. */
  adapt(ms) {
    const target = 1000 / this.fpsTarget;
    if (ms > target * 1.15) this.previewScale = Math.max(0.3, this.previewScale * Math.max(0.6, Math.sqrt(target / ms)));
    else if (ms < target * 0.6) this.previewScale = Math.min(1, this.previewScale * 1.1);
  }

  show(blob, frame) {
    const url = URL.createObjectURL(blob);
    const old = this.displayedUrl;
    this.displayedUrl = url;
    this.image.onload = () => { if (old) URL.revokeObjectURL(old); };
    this.image.src = url;
    this.frames++;
    const now = performance.now();
    this.frameTimes.push(now);
    while (this.frameTimes.length > 1 && now - this.frameTimes[0] > 2000) this.frameTimes.shift();
    frame.fps = this.frameTimes.length > 1 ? (this.frameTimes.length - 1) * 1000 / (now - this.frameTimes[0]) : 0;
    this.image.dataset.quality = frame.quality;
    this.image.dataset.frame = String(this.frames);
    this.image.dataset.view = JSON.stringify(frame.view);
    this.image.dataset.size = `${frame.width}x${frame.height}`;
    this.lastFrame = frame;
    this.onFrame(frame);
  }

  /** Renders the current view at `factor` times the viewport's size as PNG (a snapshot). */
  async snapshot(factor) {
    const [w, h] = this.size(1);
    let width = Math.round(w * factor), height = Math.round(h * factor);
    const over = Math.max(width, height) / 8192;
    if (over > 1) { width = Math.floor(width / over); height = Math.floor(height / over); }
    const body = { view: { ...this.view }, width, height, quality: 'full', format: 'png', client: this.client + '-snapshot' };
    const doc = this.getDocument();
    if (doc) body.document = doc;
    const { blob } = await api.render(body);
    return { blob, width, height };
  }

  /** Pixels of the image per radius of the bounding sphere (for pan and the scale bar). */
  pixelsPerRadius() {
    const rect = this.container.getBoundingClientRect();
    const shorter = Math.min(rect.width, rect.height);
    let half = 1 / this.view.zoom;
    if (this.view.perspective) half /= Math.cos((this.view.field_of_view ?? (this.getFieldOfView && this.getFieldOfView()) ?? 30) * Math.PI / 360);
    return shorter / 2 / half;
  }

  installInteraction() {
    const c = this.container;
    let drag = null;
    c.addEventListener('contextmenu', (e) => e.preventDefault());
    c.addEventListener('pointerdown', (e) => {
      if (e.target.closest('button, input, select, .overlay-interactive')) return;
      const pan = e.button === 1 || e.button === 2 || e.shiftKey;
      drag = { x: e.clientX, y: e.clientY, pan, id: e.pointerId };
      c.setPointerCapture(e.pointerId);
      c.classList.add(pan ? 'panning' : 'orbiting');
      e.preventDefault();
    });
    c.addEventListener('pointermove', (e) => {
      if (!drag || e.pointerId !== drag.id) return;
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX; drag.y = e.clientY;
      if (!dx && !dy) return;
      if (drag.pan) {
        const k = 1 / this.pixelsPerRadius();
        this.setView({ pan: [this.view.pan[0] - dx * k, this.view.pan[1] + dy * k] }, { interactive: true });
      } else {
        this.setView({ azimuth: this.view.azimuth - dx * 0.4, elevation: clamp(this.view.elevation + dy * 0.4, -90, 90) }, { interactive: true });
      }
    });
    const end = (e) => {
      if (!drag || e.pointerId !== drag.id) return;
      drag = null;
      c.classList.remove('panning', 'orbiting');
    };
    c.addEventListener('pointerup', end);
    c.addEventListener('pointercancel', end);
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      const delta = e.deltaMode === 1 ? e.deltaY * 33 : e.deltaY;
      this.setView({ zoom: this.view.zoom * Math.exp(-delta * 0.0015) }, { interactive: true });
    }, { passive: false });
  }
}
