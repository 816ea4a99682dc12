// Turntable export: the view orbited once about the vertical axis, each frame rendered at full
// quality by the server (POST /api/render), recorded in the browser as a WebM video
// (MediaRecorder on a canvas), downloaded. Nothing is written on the server, so it works without
// a --root. Cancellable: cancel() stops after the frame in flight.

import { api } from './api.js';

export class TurntableExport {
  constructor({ viewport, getDocument, onProgress }) {
    this.viewport = viewport;
    this.getDocument = getDocument;
    this.onProgress = onProgress;
    this.cancelled = false;
    this.running = false;
  }

  cancel() { this.cancelled = true; }

  /** Resolves to {blob, frames, width, height}; rejects when cancelled or a frame fails. */
  async record({ frames = 72, fps = 24 } = {}) {
    if (this.running) throw new Error('a turntable is being recorded already');
    this.running = true;
    this.cancelled = false;
    try {
      const [width, height] = this.viewport.size(1).map((v) => Math.max(2, Math.round(v / 2) * 2));
      const canvas = document.createElement('canvas');
      canvas.width = width;
      canvas.height = height;
      const context = canvas.getContext('2d');
      const stream = canvas.captureStream(0);
      const track = stream.getVideoTracks()[0];
      const type = ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm'].find((t) => MediaRecorder.isTypeSupported(t));
      if (!type) throw new Error('this browser cannot record WebM video');
      const recorder = new MediaRecorder(stream, { mimeType: type, videoBitsPerSecond: 8e6 });
      const chunks = [];
      recorder.ondataavailable = (e) => { if (e.data && e.data.size) chunks.push(e.data); };
      const stopped = new Promise((resolve) => { recorder.onstop = resolve; });
      recorder.start();
      const start = { ...this.viewport.view };
      const document_ = this.getDocument();
      for (let frame = 0; frame < frames; frame++) {
        if (this.cancelled) { recorder.stop(); await stopped; throw new Error('turntable cancelled'); }
        const view = { ...start, azimuth: start.azimuth + (360 * frame) / frames };
        const body = { view, width, height, quality: 'full', format: 'jpeg', client: `${this.viewport.client}-turntable` };
        if (document_) body.document = document_;
        const { blob } = await api.render(body);
        const image = await createImageBitmap(blob);
        context.drawImage(image, 0, 0, width, height);
        image.close();
        track.requestFrame();
        // Each frame stays on the canvas for one frame time, so the video plays at `fps`.
        await new Promise((resolve) => setTimeout(resolve, 1000 / fps));
        this.onProgress?.((frame + 1) / frames);
      }
      recorder.stop();
      await stopped;
      return { blob: new Blob(chunks, { type: 'video/webm' }), frames, width, height };
    } finally {
      this.running = false;
    }
  }
}
