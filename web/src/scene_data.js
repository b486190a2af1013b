// Decoding of the scene JSON that report.html carries: little-endian typed arrays as base64, and
// the colours the legend uses.

function bytes(base64) {
  const text = atob(base64 || '');
  const out = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) out[i] = text.charCodeAt(i);
  return out;
}

export function decodeFloat32(base64) {
  const b = bytes(base64);
  return new Float32Array(b.buffer, 0, Math.floor(b.length / 4));
}

export function decodeUint32(base64) {
  const b = bytes(base64);
  return new Uint32Array(b.buffer, 0, Math.floor(b.length / 4));
}

// '#rrggbb' -> {r, g, b} in [0, 1] (sRGB values, as three.js takes vertex colours).
export function hexColour(text) {
  const v = parseInt(String(text || '#999999').replace('#', ''), 16);
  return { r: ((v >> 16) & 255) / 255, g: ((v >> 8) & 255) / 255, b: (v & 255) / 255 };
}

// Blue (0) -> cyan -> green -> yellow -> red (1).
export function heightColour(t) {
  const x = Math.min(1, Math.max(0, t)) * 4;
  const k = Math.floor(Math.min(x, 3.999));
  const f = x - k;
  const stops = [[0, 0, 1], [0, 1, 1], [0, 1, 0], [1, 1, 0], [1, 0, 0]];
  const a = stops[k]; const b = stops[k + 1];
  return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])];
}
