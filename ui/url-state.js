// The document and the view kept in the URL's hash (#s=BASE64URL of compact JSON {d, v}), so a
// reload or a shared link restores them. The query (?token=...) is left as it is.

function toBase64Url(text) {
  const bytes = new TextEncoder().encode(text);
  let binary = '';
  for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(binary).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text) {
  const b64 = text.replace(/-/g, '+').replace(/_/g, '/') + '==='.slice((text.length + 3) % 4);
  const binary = atob(b64);
  const bytes = Uint8Array.from(binary, (c) => c.charCodeAt(0));
  return new TextDecoder().decode(bytes);
}

export function encodeState(state) {
  return toBase64Url(JSON.stringify(state));
}

export function decodeState(text) {
  return JSON.parse(fromBase64Url(text));
}

/** Reads {d: document, v: view} from location.hash; null when absent; throws on a corrupt hash. */
export function readUrlState() {
  const m = /(?:^#|&)s=([A-Za-z0-9_-]+)/.exec(location.hash);
  if (!m) return null;
  const state = decodeState(m[1]);
  if (!state || typeof state !== 'object') throw new Error('the link\'s state is not an object');
  return state;
}

let timer = null;
let pending = null;

/** Writes the state into the hash (replaceState: no history entry per change), debounced. */
export function writeUrlState(state, delay = 150) {
  pending = state;
  if (timer) return;
  timer = setTimeout(flushUrlState, delay);
}

export function flushUrlState() {
  if (timer) clearTimeout(timer);
  timer = null;
  if (!pending) return;
  const hash = '#s=' + encodeState(pending);
  pending = null;
  if (location.hash !== hash) history.replaceState(null, '', location.pathname + location.search + hash);
}
