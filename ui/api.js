// The fetch wrapper: every call of the HTTP API (docs/api.md) goes through here. A failed
// request throws an ApiError carrying the server's {"error", "path"} and the HTTP status.

const token = new URLSearchParams(location.search).get('token');

export class ApiError extends Error {
  constructor(message, status = 0, path = null) {
    super(message);
    this.name = 'ApiError';
    this.status = status;
    this.path = path;
  }
}

/** Adds the token (when the page was opened with one) to a URL of the API. */
export function withToken(url) {
  if (!token) return url;
  return url + (url.includes('?') ? '&' : '?') + 'token=' + encodeURIComponent(token);
}

function headers(extra = {}) {
  const h = { ...extra };
  if (token) h['X-Fathom-Token'] = token;
  return h;
}

async function failure(response) {
  let message = `${response.status} ${response.statusText}`;
  let path = null;
  try {
    const text = await response.text();
    try {
      const body = JSON.parse(text);
      if (body && typeof body.error === 'string') message = body.error;
      if (body && typeof body.path === 'string') path = body.path;
    } catch {
      if (text) message += ': ' + text.slice(0, 200);
    }
  } catch { /* no body */ }
  return new ApiError(message, response.status, path);
}

async function send(method, url, body, { signal } = {}) {
  let response;
  try {
    response = await fetch(url, {
      method,
      headers: headers(body === undefined ? {} : { 'Content-Type': 'application/json' }),
      body: body === undefined ? undefined : JSON.stringify(body),
      signal,
      credentials: 'same-origin',
    });
  } catch (e) {
    if (e && e.name === 'AbortError') throw e;
    throw new ApiError(`${method} ${url}: the server cannot be reached (${e.message || e})`, 0);
  }
  if (!response.ok) throw await failure(response);
  return response;
}

function query(params) {
  const entries = Object.entries(params || {}).filter(([, v]) => v !== undefined && v !== null);
  if (!entries.length) return '';
  return '?' + entries.map(([k, v]) => `${encodeURIComponent(k)}=${encodeURIComponent(v)}`).join('&');
}

async function json(response) {
  try {
    return await response.json();
  } catch (e) {
    throw new ApiError(`${response.url}: the answer is not JSON (${e.message})`, response.status);
  }
}

export const api = {
  async get(path, params, options) {
    return json(await send('GET', path + query(params), undefined, options));
  },
  async put(path, body, options) {
    return json(await send('PUT', path, body, options));
  },
  async post(path, body, options) {
    return json(await send('POST', path, body, options));
  },
  /** GET returning a Blob (slices). */
  async getBlob(path, params, options) {
    const r = await send('GET', path + query(params), undefined, options);
    return r.blob();
  },
  /** POST /api/render: resolves to {blob, timings} (timings from X-Fathom-Timings, or null). */
  async render(body, options) {
    const r = await send('POST', '/api/render', body, options);
    let timings = null;
    const header = r.headers.get('X-Fathom-Timings');
    if (header) {
      try { timings = JSON.parse(header); } catch { timings = null; }
    }
    return { blob: await r.blob(), timings };
  },
};
