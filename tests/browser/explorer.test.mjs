#!/usr/bin/env node
// Browser tests of the explorer page against the real server:
//   node tests/browser/explorer.test.mjs PATH/TO/fathom PATH/TO/VOLUME [--chromium /usr/bin/chromium]
// Starts `fathom serve VOLUME --port 0 --no-browser`, drives headless Chromium through
// playwright-core (the only dependency: `npm install` in tests/browser) and checks the page's
// features, each as a named sub-test. Exit 0: all passed; 1: a failure; 77: skipped (no
// playwright-core or no Chromium).

import { spawn, execFile } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import assert from 'node:assert/strict';

const SKIP = 77;
const argv = process.argv.slice(2);
const positional = [];
let chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
for (let i = 0; i < argv.length; i++) {
  if (argv[i] === '--chromium') chromiumPath = argv[++i];
  else positional.push(argv[i]);
}
if (positional.length < 2) {
  console.error('usage: node explorer.test.mjs PATH/TO/fathom PATH/TO/VOLUME [--chromium PATH]');
  process.exit(2);
}
const [fathom, volume] = positional.map((p) => path.resolve(p));

let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch (e) {
  console.log(`SKIP: playwright-core is not installed (run \`npm ci\` in tests/browser): ${e.message}`);
  process.exit(SKIP);
}
if (!fs.existsSync(chromiumPath)) {
  console.log(`SKIP: no Chromium at ${chromiumPath} (give --chromium PATH)`);
  process.exit(SKIP);
}
for (const f of [fathom, volume]) {
  if (!fs.existsSync(f)) {
    console.error(`not found: ${f}`);
    process.exit(2);
  }
}

const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'fathom-browser-'));
const started = Date.now();
let server = null;
let browser = null;
let serverStderr = '';
let serverExit = null; // set when the server ends before the tests do

function stopServer() {
  if (server && server.exitCode === null && !server.killed) server.kill('SIGTERM');
}
process.on('exit', stopServer);
for (const signal of ['SIGINT', 'SIGTERM']) process.on(signal, () => { stopServer(); process.exit(130); });

/** Starts the server; resolves to the link it prints. */
function startServer() {
  return new Promise((resolve, reject) => {
    server = spawn(fathom, ['serve', volume, '--port', '0', '--no-browser', '--root', tmp], { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '', err = '';
    const timer = setTimeout(() => reject(new Error(`fathom serve printed no link within 20 s; stdout: ${out} stderr: ${err}`)), 20000);
    server.stdout.on('data', (d) => {
      out += d;
      const m = /fathom serve: open (http:\/\/\S+)/.exec(out);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    });
    server.stderr.on('data', (d) => { err += d; serverStderr = (serverStderr + d).slice(-4000); });
    server.on('exit', (code, signal) => {
      clearTimeout(timer);
      serverExit = `fathom serve exited (${signal || code}); its stderr ended with: ${serverStderr.slice(-1500) || '(nothing)'}`;
      reject(new Error(`fathom serve exited (${signal || code}) before printing a link: ${err}`));
    });
    server.on('error', (e) => { clearTimeout(timer); reject(e); });
  });
}

function run(file, args) {
  return new Promise((resolve, reject) => {
    execFile(file, args, { timeout: 60000 }, (e, stdout, stderr) => (e ? reject(new Error(`${path.basename(file)} ${args.join(' ')}: ${stderr || e.message}`)) : resolve(stdout)));
  });
}

// ---- a tiny runner ------------------------------------------------------------------------------

const results = [];
async function test(name, fn) {
  const t0 = Date.now();
  if (serverExit) {
    results.push({ name, ok: false, error: new Error(serverExit) });
    console.log(`not ok - ${name} (not run: ${serverExit.split(';')[0]})`);
    return;
  }
  try {
    await fn();
    results.push({ name, ok: true });
    console.log(`ok - ${name} (${Date.now() - t0} ms)`);
  } catch (e) {
    if (serverExit) e = new Error(`${e.message}\n  (${serverExit})`);
    results.push({ name, ok: false, error: e });
    console.log(`not ok - ${name} (${Date.now() - t0} ms)\n  ${String(e && e.stack ? e.stack : e).split('\n').slice(0, 6).join('\n  ')}`);
  }
}

// ---- page helpers -----------------------------------------------------------------------------

const VIEWPORT = '[data-testid="viewport"]';

async function frameNumber(page) {
  return Number(await page.getAttribute(VIEWPORT, 'data-frame')) || 0;
}

/** Waits for a full-quality image newer than frame `after`, with nothing more to render. */
async function waitFull(page, after, what = 'a full-quality image') {
  try {
    await page.waitForFunction((n) => {
      const img = document.querySelector('[data-testid="viewport"]');
      // A refined image (4 sets of ray offsets averaged, once the view is still) is full quality too.
      const full = img.dataset.quality === 'full' || img.dataset.quality === 'refined';
      return Number(img.dataset.frame) > n && full && img.dataset.busy === '0' && img.complete && img.naturalWidth > 0;
    }, after, { timeout: 30000, polling: 50 });
  } catch (e) {
    const state = await page.evaluate(() => ({ ...document.querySelector('[data-testid="viewport"]').dataset, error: document.querySelector('[data-testid="error"]').textContent }));
    throw new Error(`waiting for ${what} after frame ${after}: ${e.message.split('\n')[0]}; viewport state ${JSON.stringify(state)}`);
  }
  return frameNumber(page);
}

/** The viewport image's pixels: size, per-channel range and a 48x48 grey thumbnail. */
function viewportPixels(page) {
  return page.evaluate(async () => {
    const img = document.querySelector('[data-testid="viewport"]');
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const lo = [255, 255, 255], hi = [0, 0, 0];
    let cx = 0, cy = 0, lit = 0;
    for (let i = 0; i < d.length; i += 4) {
      for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], d[i + k]); hi[k] = Math.max(hi[k], d[i + k]); }
      if (d[i] + d[i + 1] + d[i + 2] > 60) { const p = i / 4; cx += p % c.width; cy += Math.floor(p / c.width); lit++; }
    }
    const centroid = lit ? [cx / lit / c.width, cy / lit / c.height] : null;
    const t = document.createElement('canvas');
    t.width = 48; t.height = 48;
    const tctx = t.getContext('2d');
    tctx.drawImage(img, 0, 0, 48, 48);
    const td = tctx.getImageData(0, 0, 48, 48).data;
    const thumb = [];
    for (let i = 0; i < td.length; i += 4) thumb.push((td[i] + td[i + 1] + td[i + 2]) / 3);
    return { width: c.width, height: c.height, lo, hi, thumb, centroid };
  });
}

const thumbDiff = (a, b) => a.thumb.reduce((s, v, i) => s + Math.abs(v - b.thumb[i]), 0) / a.thumb.length;

/** Mean absolute difference per channel between the viewport image and a PNG file. */
function compareWithPng(page, file) {
  const dataUrl = 'data:image/png;base64,' + fs.readFileSync(file).toString('base64');
  return page.evaluate(async (src) => {
    const view = document.querySelector('[data-testid="viewport"]');
    const ref = new Image();
    ref.src = src;
    await Promise.all([ref.decode(), view.decode()]);
    const pixels = (img) => {
      const c = document.createElement('canvas');
      c.width = img.naturalWidth; c.height = img.naturalHeight;
      const ctx = c.getContext('2d');
      ctx.drawImage(img, 0, 0);
      return ctx.getImageData(0, 0, c.width, c.height).data;
    };
    if (ref.naturalWidth !== view.naturalWidth || ref.naturalHeight !== view.naturalHeight) {
      return { sizeMismatch: [view.naturalWidth, view.naturalHeight, ref.naturalWidth, ref.naturalHeight] };
    }
    const a = pixels(view), b = pixels(ref);
    const sum = [0, 0, 0];
    let lit = 0;
    for (let i = 0; i < a.length; i += 4) {
      for (let k = 0; k < 3; k++) sum[k] += Math.abs(a[i + k] - b[i + k]);
      if (b[i] + b[i + 1] + b[i + 2] > 30) lit++;
    }
    const n = a.length / 4;
    return { mad: sum.map((s) => s / n), litFraction: lit / n };
  }, dataUrl);
}

function pngSize(file) {
  const b = fs.readFileSync(file);
  assert.ok(b.length > 24 && b.toString('latin1', 1, 4) === 'PNG', `${file} is not a PNG (starts with ${b.subarray(0, 8).toString('hex')})`);
  assert.equal(b.toString('latin1', 12, 16), 'IHDR', 'the PNG has no IHDR first');
  return [b.readUInt32BE(16), b.readUInt32BE(20)];
}

// ---- the tests --------------------------------------------------------------------------------

let failedToStart = null;
try {
  const link = await startServer();
  const url = new URL(link);
  const origin = url.origin;
  const token = url.searchParams.get('token');
  const apiGet = async (p) => {
    const r = await fetch(origin + p, { headers: { 'X-Fathom-Token': token } });
    assert.equal(r.status, 200, `GET ${p}: ${r.status} ${await r.clone().text()}`);
    return r.json();
  };
  const apiPut = async (p, body) => {
    const r = await fetch(origin + p, { method: 'PUT', headers: { 'X-Fathom-Token': token, 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
    assert.equal(r.status, 200, `PUT ${p}: ${r.status} ${await r.clone().text()}`);
    return r.json();
  };

  await test('without the token the server refuses (403)', async () => {
    for (const p of ['/', '/api/volume', '/api/document', '/ui/app.js']) {
      const r = await fetch(origin + p);
      assert.equal(r.status, 403, `GET ${p} without a token answered ${r.status}`);
    }
    const r = await fetch(origin + '/api/volume?token=' + '0'.repeat(32));
    assert.equal(r.status, 403, `a wrong token answered ${r.status}`);
  });

  browser = await chromium.launch({ executablePath: chromiumPath, args: ['--no-sandbox'] });
  const context = await browser.newContext({ viewport: { width: 1180, height: 760 }, acceptDownloads: true, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  // Dialogs (save's prompt and overwrite question): answered from this queue, else dismissed.
  const dialogAnswers = [];
  const dialogsSeen = [];
  page.on('dialog', (d) => {
    dialogsSeen.push(`${d.type()}: ${d.message()}`);
    const answer = dialogAnswers.shift();
    if (answer === undefined || answer === false) d.dismiss(); else d.accept(answer === true ? undefined : answer);
  });
  const docNow = () => apiGet('/api/document');
  const waitDoc = async (predicate, what) => {
    const t0 = Date.now();
    let doc;
    while (Date.now() - t0 < 10000) {
      doc = await docNow();
      if (predicate(doc)) return doc;
      await new Promise((r) => setTimeout(r, 100));
    }
    throw new Error(`the server's document never showed ${what}: ${JSON.stringify(doc).slice(0, 400)}`);
  };

  let frame = 0;
  await test('the page opens with the token and shows a non-empty image', async () => {
    await page.goto(link);
    await page.waitForSelector('body[data-ready="1"]', { timeout: 30000 });
    frame = await waitFull(page, 0, 'the first image');
    const px = await viewportPixels(page);
    assert.ok(px.width > 100 && px.height > 100, `the image is ${px.width}x${px.height}`);
    const spread = Math.max(...px.hi.map((h, k) => h - px.lo[k]));
    assert.ok(spread > 40, `the image is (nearly) one color: channel ranges ${JSON.stringify([px.lo, px.hi])}`);
    const ops = await page.$$eval('[data-testid="add-step"] option[value]:not([value=""])', (o) => o.map((x) => x.value));
    const schema = await apiGet('/api/schema');
    assert.deepEqual(ops.sort(), schema.operations.map((o) => o.name).sort(), 'add-step does not list every operation of the schema');
    assert.equal(await page.textContent('[data-testid="error"]'), '', 'the error bar shows something');
  });

  await test('dragging the viewport changes the view and the image', async () => {
    const before = await viewportPixels(page);
    const viewBefore = JSON.parse(await page.getAttribute(VIEWPORT, 'data-view'));
    const box = await page.locator('[data-testid="viewport-area"]').boundingBox();
    const x = box.x + box.width / 2, y = box.y + box.height / 2;
    await page.mouse.move(x, y);
    await page.mouse.down();
    for (let i = 1; i <= 8; i++) { await page.mouse.move(x + i * 14, y + i * 4); await page.waitForTimeout(25); }
    await page.mouse.up();
    frame = await waitFull(page, frame, 'the image after the drag');
    const viewAfter = JSON.parse(await page.getAttribute(VIEWPORT, 'data-view'));
    assert.notEqual(viewAfter.azimuth, viewBefore.azimuth, 'the azimuth did not change');
    const after = await viewportPixels(page);
    const d = thumbDiff(before, after);
    assert.ok(d > 2, `the image hardly changed (mean difference ${d.toFixed(2)} levels)`);
  });

  await test('shift-drag pans the image with the pointer, the wheel zooms', async () => {
    const before = await viewportPixels(page);
    const box = await page.locator('[data-testid="viewport-area"]').boundingBox();
    const x = box.x + box.width / 2, y = box.y + box.height / 2;
    await page.keyboard.down('Shift');
    await page.mouse.move(x, y);
    await page.mouse.down();
    for (let i = 1; i <= 6; i++) { await page.mouse.move(x + i * 10, y + i * 5); await page.waitForTimeout(20); }
    await page.mouse.up();
    await page.keyboard.up('Shift');
    frame = await waitFull(page, frame, 'the panned image');
    const panned = await viewportPixels(page);
    const dx = (panned.centroid[0] - before.centroid[0]) * box.width, dy = (panned.centroid[1] - before.centroid[1]) * box.height;
    assert.ok(Math.abs(dx - 60) < 15 && Math.abs(dy - 30) < 15, `the content moved by (${dx.toFixed(1)}, ${dy.toFixed(1)}) px for a drag of (60, 30)`);
    const zoomBefore = JSON.parse(await page.getAttribute(VIEWPORT, 'data-view')).zoom;
    await page.mouse.move(x, y);
    await page.mouse.wheel(0, -240);
    frame = await waitFull(page, frame, 'the zoomed image');
    const view = JSON.parse(await page.getAttribute(VIEWPORT, 'data-view'));
    assert.ok(view.zoom > zoomBefore * 1.2, `the wheel changed the zoom from ${zoomBefore} to ${view.zoom}`);
    await page.click('[data-testid="view-reset"]');
    frame = await waitFull(page, frame, 'the image in the reset view');
    const reset = JSON.parse(await page.getAttribute(VIEWPORT, 'data-view'));
    // The server's first view of the volume: the bundled CT is in RAS patient coordinates, so its
    // face (azimuth 150), not the usual corner.
    const first = (await apiGet('/api/volume')).default_view;
    assert.deepEqual([first.azimuth, first.elevation], [150, 20], 'the CT\'s default view');
    assert.deepEqual([reset.azimuth, reset.elevation, reset.zoom, reset.pan], [150, 20, 1, [0, 0]], 'the reset view');
    await page.click('[data-testid="view-+x"]');
    frame = await waitFull(page, frame, 'the image along +x');
    const side = JSON.parse(await page.getAttribute(VIEWPORT, 'data-view'));
    assert.deepEqual([side.azimuth, side.elevation], [90, 0], 'the +x view');
  });

  await test('a render setting generated from the schema (mode) changes the document and the image; Ctrl+Z undoes it', async () => {
    const before = await viewportPixels(page);
    const select = page.locator('[data-testid="render-settings"] [data-key="mode"] select');
    const modes = await select.locator('option').evaluateAll((o) => o.map((x) => x.value));
    const schema = await apiGet('/api/schema');
    assert.deepEqual(modes, schema.settings.render.find((s) => s.key === 'mode').choices, 'the mode choices are not the schema\'s');
    await select.selectOption('mip');
    await waitDoc((d) => d.render && d.render.mode === 'mip', 'render.mode = mip');
    frame = await waitFull(page, frame, 'the MIP image');
    const after = await viewportPixels(page);
    assert.ok(thumbDiff(before, after) > 1, `the MIP image looks like the DVR one (difference ${thumbDiff(before, after).toFixed(2)})`);
    await page.locator('[data-testid="viewport-area"]').focus();
    await page.keyboard.press('Control+z');
    await waitDoc((d) => !d.render || d.render.mode !== 'mip', 'the mode undone');
    frame = await waitFull(page, frame, 'the image after undoing the mode');
    assert.equal(await select.inputValue(), 'dvr', 'the mode select after undo');
  });

  await test('the colormap picker shows every colormap of the schema and sets one', async () => {
    await page.click('[data-testid="colormap"]');
    const names = await page.$$eval('[data-testid^="colormap-option-"]', (o) => o.map((x) => x.dataset.value));
    const schema = await apiGet('/api/schema');
    assert.deepEqual(names, schema.settings.coloring.find((s) => s.key === 'colormap').choices, 'the picker\'s colormaps');
    await page.click('[data-testid="colormap-option-viridis"]');
    await waitDoc((d) => d.coloring && d.coloring.colormap === 'viridis', 'coloring.colormap = viridis');
    frame = await waitFull(page, frame, 'the viridis image');
    const px = await viewportPixels(page);
    assert.ok(px.hi[1] - px.lo[1] > 40 && Math.abs(px.hi[0] - px.hi[2]) + Math.abs(px.hi[1] - px.hi[0]) > 0, 'the viridis image is grey');
    assert.equal(await page.getAttribute('[data-testid="colormap"]', 'data-value'), 'viridis');
  });

  await test('the opacity editor adds a point (click), moves it (drag) and deletes it (double-click)', async () => {
    const canvas = page.locator('[data-testid="opacity-editor"]');
    const box = await canvas.boundingBox();
    // Left of the default ramp's top (the server's, from the data: opaque near the middle of the
    // CT's range), so the new point is the middle one of three.
    const x = box.x + box.width * 0.3, y = box.y + box.height * 0.3;
    await page.mouse.click(x, y);
    let doc = await waitDoc((d) => d.coloring && Array.isArray(d.coloring.opacity_points) && d.coloring.opacity_points.length === 3, 'three opacity points');
    const added = doc.coloring.opacity_points[1];
    assert.ok(added[1] > 0.5 && added[1] < 0.95, `the added point's opacity ${added[1]} (clicked at 30% from the top)`);
    frame = await waitFull(page, frame, 'the image with the new opacity');
    await page.mouse.move(x, y);
    await page.mouse.down();
    for (let i = 1; i <= 5; i++) { await page.mouse.move(x + i * 4, y + i * 8); await page.waitForTimeout(20); }
    await page.mouse.up();
    doc = await waitDoc((d) => d.coloring.opacity_points.length === 3 && d.coloring.opacity_points[1][1] < added[1] - 0.1, 'the point moved down');
    const moved = doc.coloring.opacity_points[1];
    assert.ok(moved[0] > added[0], 'the point did not move right');
    frame = await waitFull(page, frame, 'the image after the drag');
    await page.mouse.dblclick(x + 20, y + 40);
    await waitDoc((d) => d.coloring.opacity_points.length === 2, 'the point deleted');
    frame = await waitFull(page, frame, 'the image after the deletion');
  });

  let docBeforeSlider = null;
  await test('adding a step from the schema (gaussian) adds it to the list and the document', async () => {
    await page.selectOption('[data-testid="add-step"]', 'gaussian');
    await page.waitForSelector('[data-testid="step-0"][data-op="gaussian"]', { timeout: 10000 });
    frame = await waitFull(page, frame, 'the image with the gaussian');
    const doc = await apiGet('/api/document');
    assert.ok(Array.isArray(doc.steps) && doc.steps.length === 1 && doc.steps[0].op === 'gaussian', `GET /api/document steps: ${JSON.stringify(doc.steps)}`);
    assert.ok(await page.isVisible('[data-testid="step-0"] [data-testid="param-gaussian-sigma"] input[type="range"]'), 'no sigma slider');
    docBeforeSlider = doc;
  });

  await test('moving a parameter slider changes the document and the image', async () => {
    const before = await viewportPixels(page);
    const slider = page.locator('[data-testid="step-0"] [data-testid="param-gaussian-sigma"] input[type="range"]');
    const box = await slider.boundingBox();
    // Press on the thumb's side of the track and drag right: input events (previews), then change.
    await page.mouse.move(box.x + box.width * 0.45, box.y + box.height / 2);
    await page.mouse.down();
    for (let i = 1; i <= 6; i++) { await page.mouse.move(box.x + box.width * (0.45 + i * 0.05), box.y + box.height / 2); await page.waitForTimeout(30); }
    await page.mouse.up();
    frame = await waitFull(page, frame, 'the image after the slider');
    const doc = await apiGet('/api/document');
    const sigma = doc.steps[0].sigma;
    assert.ok(typeof sigma === 'number' && sigma > 1.5, `the document's sigma is ${sigma} after moving the slider right`);
    const shown = Number(await slider.locator('xpath=..').locator('input[type="number"]').inputValue());
    assert.ok(Math.abs(shown - sigma) < 1e-3 * Math.max(1, sigma), `the number field shows ${shown}, the document ${sigma}`);
    const after = await viewportPixels(page);
    const d = thumbDiff(before, after);
    assert.ok(d > 0.5, `the image hardly changed with sigma ${sigma} (mean difference ${d.toFixed(2)})`);
  });

  await test('undo restores the previous document', async () => {
    await page.click('[data-testid="undo"]');
    await page.waitForFunction(() => !document.querySelector('[data-testid="step-0"] [data-testid="param-gaussian-sigma"] input[type="number"]') ||
      document.querySelector('[data-testid="step-0"] [data-testid="param-gaussian-sigma"] input[type="number"]').value === '1', null, { timeout: 10000 });
    frame = await waitFull(page, frame, 'the image after undo');
    const doc = await apiGet('/api/document');
    assert.deepEqual(doc.steps, docBeforeSlider.steps, 'the steps after undo are not those before the slider moved');
    // Ctrl+Z once more removes the step, Ctrl+Shift+Z brings it back.
    await page.locator('[data-testid="viewport-area"]').focus();
    await page.keyboard.press('Control+z');
    await page.waitForFunction(() => !document.querySelector('[data-testid="step-0"]'), null, { timeout: 10000 });
    await page.keyboard.press('Control+Shift+z');
    await page.waitForSelector('[data-testid="step-0"][data-op="gaussian"]', { timeout: 10000 });
    frame = await waitFull(page, frame, 'the image after redo');
    const redone = await apiGet('/api/document');
    assert.deepEqual(redone.steps, docBeforeSlider.steps, 'redo did not bring the step back');
  });

  await test('a bad parameter value is shown next to that parameter', async () => {
    await page.selectOption('[data-testid="add-step"]', 'median');
    await page.waitForSelector('[data-testid="step-1"][data-op="median"]', { timeout: 10000 });
    frame = await waitFull(page, frame, 'the image with the median');
    const field = page.locator('[data-testid="step-1"] [data-testid="param-median-size"] input[type="number"]');
    await field.fill('4');
    await field.press('Enter');
    await field.blur();
    const message = page.locator('[data-testid="step-1"] [data-testid="field-error"]');
    await message.waitFor({ timeout: 10000 });
    const text = await message.textContent();
    assert.match(text, /odd|size/i, `the message in place says: ${text}`);
    const doc = await apiGet('/api/document');
    assert.ok(!doc.steps[1].size || doc.steps[1].size === 3, `the server took the bad size: ${JSON.stringify(doc.steps[1])}`);
    assert.notEqual(await page.textContent('[data-testid="error"]'), '', 'the error bar is empty');
    await page.click('[data-testid="step-1-remove"]');
    await page.waitForFunction(() => !document.querySelector('[data-testid="step-1"]'), null, { timeout: 10000 });
    frame = await waitFull(page, frame, 'the image without the median');
  });

  await test('steps reorder (up) and switch off (checkbox), each an undo step', async () => {
    const start = await docNow();
    await page.selectOption('[data-testid="add-step"]', 'mean');
    await page.waitForSelector('[data-testid="step-1"][data-op="mean"]', { timeout: 10000 });
    await page.click('[data-testid="step-1-up"]');
    await page.waitForSelector('[data-testid="step-0"][data-op="mean"]', { timeout: 10000 });
    await waitDoc((d) => d.steps.map((x) => x.op).join() === 'mean,gaussian', 'the steps mean, gaussian');
    await page.uncheck('[data-testid="step-0-enabled"]');
    await waitDoc((d) => d.steps[0].enabled === false, 'the first step disabled');
    assert.ok(await page.locator('[data-testid="step-0"]').evaluate((e) => e.classList.contains('disabled')), 'the disabled step is not shown as such');
    frame = await waitFull(page, frame, 'the image with the disabled step');
    for (let i = 0; i < 3; i++) await page.click('[data-testid="undo"]');
    await waitDoc((d) => JSON.stringify(d.steps) === JSON.stringify(start.steps), 'the steps before the mean');
    frame = await waitFull(page, frame, 'the image after three undos');
  });

  await test('presets: a built-in one sets the coloring and mode, an own one is kept in localStorage', async () => {
    await page.selectOption('[data-testid="preset"]', 'b:MIP');
    await waitDoc((d) => d.render && d.render.mode === 'mip' && !(d.coloring && d.coloring.layers), 'the MIP preset');
    frame = await waitFull(page, frame, 'the MIP preset image');
    dialogAnswers.push('my preset');
    await page.click('[data-testid="preset-save"]');
    const stored = await page.evaluate(() => JSON.parse(localStorage.getItem('fathom.presets') || '{}'));
    assert.equal(stored['my preset'] && stored['my preset'].mode, 'mip', `localStorage: ${JSON.stringify(stored)}`);
    assert.ok(await page.locator('[data-testid="preset"] option[value="u:my preset"]').count() === 1, 'the own preset is not listed');
    await page.click('[data-testid="undo"]');
    await waitDoc((d) => !d.render || d.render.mode !== 'mip', 'the preset undone');
    frame = await waitFull(page, frame, 'the image after undoing the preset');
  });

  await test('clicking a boundary peak adds a surface layer', async () => {
    const peak = page.locator('[data-testid="boundary-peak-0"]');
    await peak.waitFor({ timeout: 15000 });
    const value = Number(await peak.getAttribute('data-value'));
    await peak.click();
    await page.waitForSelector('[data-testid="layer-0"]', { timeout: 10000 });
    frame = await waitFull(page, frame, 'the image with the layer');
    const doc = await apiGet('/api/document');
    const layers = doc.coloring && doc.coloring.layers;
    assert.ok(Array.isArray(layers) && layers.length === 1, `coloring.layers: ${JSON.stringify(layers)}`);
    assert.ok(Math.abs(layers[0].center - value) < 1e-6 * Math.max(1, Math.abs(value)), `the layer's center ${layers[0].center} is not the peak's value ${value}`);
    assert.ok(layers[0].low <= layers[0].center && layers[0].center <= layers[0].high && layers[0].surface === true, `layer ${JSON.stringify(layers[0])}`);
  });

  await test('a snapshot downloads a PNG of the requested size', async () => {
    const [w, h] = (await page.getAttribute(VIEWPORT, 'data-size')).split('x').map(Number);
    await page.selectOption('[data-testid="snapshot-scale"]', '2');
    const [download] = await Promise.all([page.waitForEvent('download', { timeout: 30000 }), page.click('[data-testid="snapshot"]')]);
    const file = path.join(tmp, 'snapshot.png');
    await download.saveAs(file);
    assert.deepEqual(pngSize(file), [2 * w, 2 * h], `the snapshot of a ${w}x${h} view at 2x`);
    await page.selectOption('[data-testid="snapshot-scale"]', '1');
  });

  await test('a turntable downloads a WebM video of one turn', async () => {
    await page.selectOption('[data-testid="turntable-frames"]', '12');
    const [download] = await Promise.all([page.waitForEvent('download', { timeout: 60000 }), page.click('[data-testid="turntable"]')]);
    const file = path.join(tmp, 'turntable.webm');
    await download.saveAs(file);
    const bytes = fs.readFileSync(file);
    // A Matroska/WebM file starts with the EBML magic and names its doc type.
    assert.ok(bytes.length > 2000, `the video has ${bytes.length} bytes`);
    assert.deepEqual([...bytes.subarray(0, 4)], [0x1a, 0x45, 0xdf, 0xa3], 'the EBML magic');
    assert.ok(bytes.subarray(0, 64).includes(Buffer.from('webm')), 'the doc type webm');
    await page.waitForFunction(() => document.querySelector('[data-testid="turntable"]').textContent === 'Turntable');
  });

  await test('clicking a slice moves the other two slices there', async () => {
    const img = page.locator('[data-testid="slice-z-original"]');
    await img.scrollIntoViewIfNeeded();
    const box = await img.boundingBox();
    const vol = await apiGet('/api/volume');
    await page.mouse.click(box.x + box.width * 0.25, box.y + box.height * 0.75);
    const expectX = Math.floor(0.25 * vol.dims[0]), expectY = Math.floor(0.75 * vol.dims[1]);
    // Within two screen pixels of the click (a pixel of this small image spans more than one voxel).
    const tol = Math.max(1, Math.ceil(2 * Math.max(vol.dims[0] / box.width, vol.dims[1] / box.height)));
    const near = (a, b) => Math.abs(Number(a) - b) <= tol;
    try {
      await page.waitForFunction(([x, y, t]) => {
        const ix = Number(document.querySelector('[data-testid="slice-x-original"]').dataset.index);
        const iy = Number(document.querySelector('[data-testid="slice-y-processed"]').dataset.index);
        return Math.abs(ix - x) <= t && Math.abs(iy - y) <= t;
      }, [expectX, expectY, tol], { timeout: 10000 });
    } catch (e) {
      const shown = await page.evaluate(() => ['x', 'y', 'z'].map((a) => [document.querySelector(`[data-testid="slice-index-${a}"]`).value, document.querySelector(`[data-testid="slice-${a}-original"]`).dataset.index]));
      throw new Error(`clicked at x ${expectX}, y ${expectY} (±${tol}); sliders and images show ${JSON.stringify(shown)}`);
    }
    assert.ok(near(await page.inputValue('[data-testid="slice-index-x"]'), expectX), 'the x slider');
    assert.ok(near(await page.inputValue('[data-testid="slice-index-y"]'), expectY), 'the y slider');
    const z = await page.evaluate(() => { const i = document.querySelector('[data-testid="slice-x-processed"]'); return [i.naturalWidth, i.naturalHeight]; });
    assert.ok(z[0] > 10 && z[1] > 10, `the x slice image is ${z}`);
  });

  await test('? shows the help overlay, Escape hides it', async () => {
    await page.locator('[data-testid="viewport-area"]').focus();
    await page.keyboard.press('?');
    assert.ok(await page.isVisible('[data-testid="help"]'), 'no help after ?');
    await page.keyboard.press('Escape');
    assert.ok(!(await page.isVisible('[data-testid="help"]')), 'the help stays after Escape');
  });

  await test('the document downloads as JSON and uploads back (undoable)', async () => {
    const [download] = await Promise.all([page.waitForEvent('download', { timeout: 10000 }), page.click('[data-testid="doc-download"]')]);
    const file = path.join(tmp, 'downloaded.json');
    await download.saveAs(file);
    const downloaded = JSON.parse(fs.readFileSync(file, 'utf8'));
    const current = await docNow();
    assert.deepEqual(downloaded.steps, current.steps, 'the downloaded steps');
    assert.deepEqual(downloaded.coloring, current.coloring, 'the downloaded coloring');
    assert.equal(typeof downloaded.render.view.azimuth, 'number', 'the downloaded document has no view');
    const other = { fathom: 1, steps: [{ op: 'median', size: 5 }], coloring: { colormap: 'magma' } };
    const upload = path.join(tmp, 'upload.json');
    fs.writeFileSync(upload, JSON.stringify(other));
    await page.setInputFiles('[data-testid="doc-upload"]', upload);
    await waitDoc((d) => d.steps.length === 1 && d.steps[0].op === 'median' && d.coloring.colormap === 'magma', 'the uploaded document');
    await page.waitForSelector('[data-testid="step-0"][data-op="median"]', { timeout: 10000 });
    frame = await waitFull(page, frame, 'the image of the uploaded document');
    await page.click('[data-testid="undo"]');
    await waitDoc((d) => JSON.stringify(d.steps) === JSON.stringify(current.steps), 'the document before the upload');
    frame = await waitFull(page, frame, 'the image after undoing the upload');
  });

  await test('saving on the server writes the file and asks before overwriting', async () => {
    const target = path.join(tmp, 'saved.json');
    dialogAnswers.push(target);
    dialogsSeen.length = 0;
    await page.click('[data-testid="doc-save"]');
    await page.waitForFunction(() => /^saved /.test(document.querySelector('[data-testid="status"]').textContent), null, { timeout: 10000 });
    const saved = JSON.parse(fs.readFileSync(target, 'utf8'));
    assert.deepEqual(saved.steps, (await docNow()).steps, 'the saved steps');
    fs.writeFileSync(target, '{}');
    dialogAnswers.push(target, true); // the path, then yes to "overwrite?"
    await page.evaluate(() => { document.querySelector('[data-testid="status"]').textContent = ''; });
    await page.click('[data-testid="doc-save"]');
    await page.waitForFunction(() => /^saved /.test(document.querySelector('[data-testid="status"]').textContent), null, { timeout: 10000 });
    assert.ok(dialogsSeen.some((d) => /^confirm: .*exists/i.test(d)), `no question before overwriting: ${JSON.stringify(dialogsSeen)}`);
    assert.ok(Array.isArray(JSON.parse(fs.readFileSync(target, 'utf8')).steps), 'the file was not overwritten');
    assert.equal(await page.textContent('[data-testid="error"]'), '', 'an error after saving');
  });

  await test('a reload restores the document and the view from the URL', async () => {
    // A distinct view: orthographic, another angle, zoomed (keyboard shortcuts).
    await page.locator('[data-testid="viewport-area"]').focus();
    await page.keyboard.press('p');
    await page.keyboard.press('ArrowUp');
    await page.keyboard.press('+');
    frame = await waitFull(page, frame, 'the image in the new view');
    const view = JSON.parse(await page.getAttribute(VIEWPORT, 'data-view'));
    assert.equal(view.perspective, false, 'P did not switch to orthographic');
    const doc = await apiGet('/api/document');
    await page.waitForFunction(() => location.hash.startsWith('#s='), null, { timeout: 5000 });
    await page.waitForTimeout(400); // the hash is written after a short debounce
    // The server forgets the document; the page must bring it back from its URL.
    await apiPut('/api/document', { fathom: 1, steps: [] });
    await page.reload();
    await page.waitForSelector('body[data-ready="1"]', { timeout: 30000 });
    frame = await waitFull(page, 0, 'the image after the reload');
    const restoredView = JSON.parse(await page.getAttribute(VIEWPORT, 'data-view'));
    for (const k of ['azimuth', 'elevation', 'zoom', 'perspective']) assert.deepEqual(restoredView[k], view[k], `view.${k} after the reload`);
    assert.deepEqual(restoredView.pan, view.pan, 'view.pan after the reload');
    const restored = await apiGet('/api/document');
    assert.deepEqual(restored.steps, doc.steps, 'the steps after the reload');
    assert.deepEqual(restored.coloring && restored.coloring.layers, doc.coloring && doc.coloring.layers, 'the layers after the reload');
    assert.ok(await page.isVisible('[data-testid="step-0"][data-op="gaussian"]'), 'the step list after the reload');
    assert.ok(await page.isVisible('[data-testid="layer-0"]'), 'the layer list after the reload');
  });

  await test('a still view is refined: 4 sets of ray offsets averaged, close to the full image', async () => {
    // A new view (the arrow key turns it by 5 degrees): its single-offset full image first.
    const before = await frameNumber(page);
    await page.keyboard.press('ArrowLeft');
    await page.waitForFunction((n) => {
      const img = document.querySelector('[data-testid="viewport"]');
      return Number(img.dataset.frame) > n && img.dataset.quality === 'full' && img.complete;
    }, before, { timeout: 30000, polling: 20 });
    const full = await viewportPixels(page);
    await page.waitForFunction(() => document.querySelector('[data-testid="viewport"]').dataset.quality === 'refined',
      null, { timeout: 20000, polling: 100 });
    const refined = await viewportPixels(page);
    assert.deepEqual([refined.width, refined.height], [full.width, full.height], 'the refined image\'s size');
    const difference = thumbDiff(full, refined);
    assert.ok(difference < 4, `the refined image differs from the full one by ${difference.toFixed(2)} levels on average`);
    frame = await frameNumber(page);
  });

  await test('the full-quality viewport image matches `fathom render` of the same document and view', async () => {
    frame = await waitFull(page, frame - 1, 'a still image');
    const view = JSON.parse(await page.getAttribute(VIEWPORT, 'data-view'));
    const [w, h] = (await page.getAttribute(VIEWPORT, 'data-size')).split('x').map(Number);
    const doc = await apiGet('/api/document');
    const docFile = path.join(tmp, 'page-document.json');
    fs.writeFileSync(docFile, JSON.stringify(doc, null, 1));
    const ref = path.join(tmp, 'ref.png');
    // A refined viewport image is the average of 4 sets of ray offsets: so is the reference then.
    const samples = (await page.getAttribute(VIEWPORT, 'data-quality')) === 'refined' ? ['--samples', '4'] : [];
    await run(fathom, ['render', volume, ...samples, '--tf', docFile, '--size', `${w}x${h}`, '--azimuth', String(view.azimuth), '--elevation', String(view.elevation),
      '--zoom', String(view.zoom), '--pan', view.pan.join(','), '--projection', view.perspective ? 'perspective' : 'orthographic', '-o', ref, '--force']);
    const cmp = await compareWithPng(page, ref);
    assert.ok(!cmp.sizeMismatch, `sizes differ (viewport ${cmp.sizeMismatch && cmp.sizeMismatch.slice(0, 2)}, reference ${cmp.sizeMismatch && cmp.sizeMismatch.slice(2)})`);
    assert.ok(cmp.litFraction > 0.02, `the reference is nearly empty (${(cmp.litFraction * 100).toFixed(1)}% lit): nothing to compare`);
    const worst = Math.max(...cmp.mad);
    console.log(`  # mean absolute difference per channel: ${cmp.mad.map((x) => x.toFixed(3)).join(', ')} (${w}x${h}, ${(cmp.litFraction * 100).toFixed(0)}% lit)`);
    assert.ok(worst < 3, `the viewport differs from fathom render by ${cmp.mad.map((x) => x.toFixed(2)).join(', ')} levels per channel`);
  });

  await test('the automatic transfer function is applied as one undoable change', async () => {
    const before = await docNow();
    await page.click('[data-testid="autotf"]');
    const doc = await waitDoc((d) => d.coloring && Array.isArray(d.coloring.layers) && d.coloring.layers.length >= 2 && d.steps.some((st) => st.op === 'intensity_map'), 'the automatic transfer function');
    frame = await waitFull(page, frame, 'the image of the automatic transfer function');
    assert.ok(doc.coloring.layers.every((l) => l.surface === true), 'the layers are not surfaces');
    await page.click('[data-testid="undo"]');
    await waitDoc((d) => JSON.stringify(d.steps) === JSON.stringify(before.steps) && JSON.stringify(d.coloring) === JSON.stringify(before.coloring), 'the document before autotf');
    frame = await waitFull(page, frame, 'the image after undoing autotf');
  });

  await test('a two-channel volume opened from the root: each channel has its toggle and colormap', async () => {
    // Channel 0 a ball, channel 1 a bar along y, on a dark background; NRRD with the channels first.
    const n = 24;
    const header = `NRRD0004\ntype: uint8\ndimension: 4\nsizes: 2 ${n} ${n} ${n}\nkinds: vector domain domain domain\nencoding: raw\n\n`;
    const data = Buffer.alloc(2 * n * n * n);
    for (let z = 0; z < n; z++)
      for (let y = 0; y < n; y++)
        for (let x = 0; x < n; x++) {
          const i = 2 * ((z * n + y) * n + x);
          data[i] = Math.hypot(x - 12, y - 12, z - 12) < 7 ? 200 : 10;
          data[i + 1] = Math.abs(x - 12) < 3 && Math.abs(z - 12) < 3 ? 180 : 10;
        }
    fs.writeFileSync(path.join(tmp, 'two-channels.nrrd'), Buffer.concat([Buffer.from(header), data]));
    await page.focus('[data-testid="file-select"]');
    await page.waitForSelector('[data-testid="file-select"] option:text("two-channels.nrrd")', { state: 'attached', timeout: 10000 });
    const before = await frameNumber(page);
    await page.selectOption('[data-testid="file-select"]', { label: 'two-channels.nrrd' });
    await page.waitForSelector('[data-testid="channel-1-enabled"]', { timeout: 20000 });
    const volume2 = await apiGet('/api/volume');
    assert.equal(volume2.channels, 2, 'the opened volume\'s channels');
    frame = await waitFull(page, before, 'the two-channel image');
    const both = await viewportPixels(page);
    await page.uncheck('[data-testid="channel-1-enabled"]');
    let doc = await waitDoc((d) => Array.isArray(d.channels) && d.channels.some((c) => c.channel === 1 && c.enabled === false), 'channel 1 off');
    frame = await waitFull(page, frame, 'the image without channel 1');
    const one = await viewportPixels(page);
    assert.ok(thumbDiff(both, one) > 1, 'switching channel 1 off did not change the image');
    await page.selectOption('[data-testid="channel-0-colormap"]', 'magma');
    doc = await waitDoc((d) => (d.channels || []).some((c) => c.channel === 0 && c.coloring && c.coloring.colormap === 'magma'), 'channel 0 in magma');
    frame = await waitFull(page, frame, 'the image with channel 0 in magma');
    await page.click('[data-testid="undo"]');
    await waitDoc((d) => !(d.channels || []).some((c) => c.channel === 0 && c.coloring), 'undo of the colormap');
  });

  await test('no uncaught errors in the page', async () => {
    assert.deepEqual(pageErrors, [], 'page errors');
  });
} catch (e) {
  failedToStart = e;
  console.log(`not ok - setup\n  ${e.stack || e}`);
} finally {
  if (browser) await browser.close().catch(() => {});
  stopServer();
  fs.rmSync(tmp, { recursive: true, force: true });
}

const failed = results.filter((r) => !r.ok);
console.log(`# ${results.length - failed.length}/${results.length} passed in ${((Date.now() - started) / 1000).toFixed(1)} s${failedToStart ? ' (setup failed)' : ''}`);
process.exit(failed.length || failedToStart ? 1 : 0);
