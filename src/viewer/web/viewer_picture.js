// SPDX-License-Identifier: MIT
// The page's picture as the library embeds it (src/viewer/picture_encoding.cpp):
// base64 of a zlib stream of four byte planes, each sample's bytes split
// over them. Inflated by the browser's own DecompressionStream, so nothing
// is decoded by hand but the planes and RGBE.

export function base64Bytes(text) {
  const clean = text.replace(/\s+/g, "");
  if (typeof Uint8Array.fromBase64 === "function") return Uint8Array.fromBase64(clean);
  const binary = atob(clean);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

export async function inflate(bytes) {
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

// Planes back to samples of four bytes each.
export function joinPlanes(planes) {
  const samples = planes.length / 4;
  const bytes = new Uint8Array(planes.length);
  for (let plane = 0; plane < 4; ++plane) {
    const offset = plane * samples;
    for (let i = 0, j = plane; i < samples; ++i, j += 4) bytes[j] = planes[offset + i];
  }
  return bytes;
}

// Radiance's RGBE decoding: (mantissa + 0.5) * 2^(exponent - 136), 0 when
// the exponent byte is 0 (METHOD.md section 3).
export function decodeRgbe(bytes) {
  const pixels = bytes.length / 4;
  const out = new Float32Array(pixels * 3);
  for (let i = 0; i < pixels; ++i) {
    const e = bytes[4 * i + 3];
    if (e === 0) continue;
    const scale = Math.pow(2, e - 136);
    out[3 * i] = (bytes[4 * i] + 0.5) * scale;
    out[3 * i + 1] = (bytes[4 * i + 1] + 0.5) * scale;
    out[3 * i + 2] = (bytes[4 * i + 2] + 0.5) * scale;
  }
  return out;
}

// The stored values, rgb triples (file primaries, file units).
export async function decodePicture(base64, encoding) {
  const bytes = joinPlanes(await inflate(base64Bytes(base64)));
  if (encoding === "rgbe") return decodeRgbe(bytes);
  if (encoding !== "float32") throw new Error(`unknown picture encoding ${encoding}`);
  // Little-endian floats: copied, so that the array is aligned.
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const out = new Float32Array(bytes.length / 4);
  for (let i = 0; i < out.length; ++i) out[i] = view.getFloat32(4 * i, true);
  return out;
}
