// SPDX-License-Identifier: MIT
// The page's other views of the picture, as the library's extra outputs
// paint them: false colour (src/pipeline/false_color.cpp: log10 of the
// luminance across the range, to the nearest of the palette's 256 entries)
// and the visibility classes (src/pipeline/visibility.cpp: each pixel's
// largest step to its 4-neighbours in the world and on the display against
// Blackwell's thresholds at Lwa and Lda). The palette, the range, the
// classes' colours and the display's luminance weights come from the page's
// data, which the library writes.

// RGBA bytes of one colour as the 32-bit word a canvas holds in memory.
const littleEndian = new Uint8Array(new Uint32Array([1]).buffer)[0] === 1;
const word = (r, g, b) =>
  (littleEndian ? 0xff000000 | (b << 16) | (g << 8) | r : (r << 24) | (g << 16) | (b << 8) | 0xff) >>> 0;

// The palette entry of a luminance on the map's scale (FalseColorMap::
// position), to the nearest of 256.
export function paletteIndex(value, falseColour) {
  const linear = falseColour.scale === "linear";
  const from = linear ? falseColour.min : Math.log10(falseColour.min);
  const span = (linear ? falseColour.max : Math.log10(falseColour.max)) - from;
  const t = ((linear ? value : Math.log10(value)) - from) / span;
  return !(t > 0) ? 0 : t >= 1 ? 255 : Math.round(t * 255);
}

export function falseColourMap(luminance, falseColour, out) {
  const words = new Uint32Array(out.buffer, out.byteOffset, out.length >> 2);
  const palette = falseColour.palette.map(([r, g, b]) => word(r, g, b));
  const black = word(0, 0, 0);
  const noData = word(...falseColour.no_data);
  for (let i = 0; i < luminance.length; ++i) {
    const value = luminance[i];
    if (!(value >= 0)) {
      words[i] = black;
      continue;
    }
    // Exactly 0 carries no data, as --falsecolor paints it.
    words[i] = value === 0 ? noData : palette[paletteIndex(value, falseColour)];
  }
}

const blackwell = (la) => 0.0594 * Math.pow(1.219 + Math.pow(la, 0.4), 2.5);

// Classifies every pixel, paints the map into `out` (RGBA bytes) and returns
// the count of each class by key, with the pixels classified. `linear` and
// `codes` are what mapPixels made for the current mapping (unclipped display
// values, RGBA codes); `area` the data window (page pixels) or null; `mask`
// a fisheye's image circle (1 inside, per pixel) or null; `mapping.clip`
// "desaturate" takes viewer_math.js's desaturate as `mapping.desaturate`
// (a page's modules come from data: URLs, which cannot import each other);
// `thresholds` null (Blackwell's at Lwa and Lda everywhere) or each foveal
// cell's { columns, rows, world, display }, pixel x in column
// floor(x columns / width).
export function visibilityMap({ width, height, luminance, linear, codes, mapping, visibility, transfer, quantiser,
                                area, mask = null, out, thresholds = null }) {
  const [w0, w1, w2] = visibility.display_weights;
  const decoded = new Float64Array(256);
  for (let code = 0; code < 256; ++code) decoded[code] = transfer.decode(code / 255);
  const count = width * height;
  const shown = new Float64Array(count), clipped = new Float64Array(count);
  const over = new Uint8Array(count), under = new Uint8Array(count), black = new Uint8Array(count);
  const hue = mapping.clip === "hue", desaturating = mapping.clip === "desaturate";
  // clipped_high (src/core/display.hpp): under desaturate a pixel outside
  // 0..1 whose luminance (NaN as 0) is above the peak.
  const clippedHigh = (r, g, b) => {
    if (!desaturating) return r > 1 || g > 1 || b > 1;
    r = r === r ? r : 0;
    g = g === g ? g : 0;
    b = b === b ? b : 0;
    if (r >= 0 && r <= 1 && g >= 0 && g <= 1 && b >= 0 && b <= 1) return false;
    return w0 * r + w1 * g + w2 * b > 1;
  };
  for (let i = 0, j = 0, k = 0; i < count; ++i, j += 3, k += 4) {
    shown[i] = mapping.ldmax * (w0 * decoded[codes[k]] + w1 * decoded[codes[k + 1]] + w2 * decoded[codes[k + 2]]);
    let r = linear[j], g = linear[j + 1], b = linear[j + 2];
    over[i] = clippedHigh(r, g, b) ? 1 : 0;
    under[i] = !(r >= 0) || !(g >= 0) || !(b >= 0) ? 1 : 0;
    black[i] = codes[k] === 0 && codes[k + 1] === 0 && codes[k + 2] === 0 ? 1 : 0;
    // clip_to_display (src/core/display.hpp).
    if (hue) {
      r = r > 0 ? r : 0;
      g = g > 0 ? g : 0;
      b = b > 0 ? b : 0;
      const largest = Math.max(r, g, b);
      if (largest === Infinity) {
        r = r === largest ? 1 : 0;
        g = g === largest ? 1 : 0;
        b = b === largest ? 1 : 0;
      } else if (largest > 1) {
        r /= largest;
        g /= largest;
        b /= largest;
      }
    } else if (desaturating) {
      [r, g, b] = mapping.desaturate(r, g, b, visibility.display_weights);
    } else {
      r = r > 0 ? (r < 1 ? r : 1) : 0;
      g = g > 0 ? (g < 1 ? g : 1) : 0;
      b = b > 0 ? (b < 1 ? b : 1) : 0;
    }
    clipped[i] = mapping.ldmax * (w0 * r + w1 * g + w2 * b);
  }
  const region = area ?? { x: 0, y: 0, width, height };
  const inside = (x, y) => x >= region.x && x < region.x + region.width && y >= region.y &&
                           y < region.y + region.height && (!mask || mask[y * width + x] === 1);
  let worldThreshold = blackwell(mapping.lwa), displayThreshold = blackwell(mapping.lda);
  const keys = visibility.classes.map((c) => c.key);
  const colours = Object.fromEntries(visibility.classes.map((c) => [c.key, c.colour && word(...c.colour)]));
  const counts = Object.fromEntries(keys.map((key) => [key, 0]));
  const words = new Uint32Array(out.buffer, out.byteOffset, out.length >> 2);
  const lossReason = (p, q) => {
    const clippingLosesIt = !(Math.abs(clipped[p] - clipped[q]) >= displayThreshold);
    if (clippingLosesIt && (over[p] || over[q])) return "lost_clipped_high";
    if (clippingLosesIt && (under[p] || under[q])) return "lost_crushed_low";
    if (black[p] || black[q]) return "lost_crushed_low";
    return "lost_quantisation";
  };
  let pixels = 0;
  for (let y = 0; y < height; ++y) {
    const cellRow = thresholds ? Math.min(thresholds.rows - 1, Math.floor((y * thresholds.rows) / height)) : 0;
    for (let x = 0; x < width; ++x) {
      const p = y * width + x;
      if (thresholds) {
        const cell = cellRow * thresholds.columns +
                     Math.min(thresholds.columns - 1, Math.floor((x * thresholds.columns) / width));
        worldThreshold = thresholds.world[cell];
        displayThreshold = thresholds.display[cell];
      }
      let key = "invisible_both";
      const judged = inside(x, y);
      if (judged) {
        let largestWorld = 0, largestDisplay = 0, most = -1;
        for (const [qx, qy] of [[x - 1, y], [x + 1, y], [x, y - 1], [x, y + 1]]) {
          if (!inside(qx, qy)) continue;
          const q = qy * width + qx;
          const worldStep = Math.abs(luminance[p] - luminance[q]);
          const displayStep = Math.abs(shown[p] - shown[q]);
          if (worldStep > largestWorld) {
            largestWorld = worldStep;
            most = q;
          }
          if (displayStep > largestDisplay) largestDisplay = displayStep;
        }
        const inWorld = most >= 0 && largestWorld >= worldThreshold;
        const onDisplay = largestDisplay >= displayThreshold;
        key = inWorld && onDisplay ? "visible_both" : inWorld ? lossReason(p, most)
            : onDisplay ? "shown_not_in_world" : "invisible_both";
        ++counts[key];
        ++pixels;
      }
      const colour = colours[key];
      if (!judged) {
        // Nothing is judged there, so nothing is shown, as in the library's
        // map (src/pipeline/visibility.cpp).
        words[p] = word(0, 0, 0);
      } else if (colour) {
        words[p] = colour;
      } else {
        const grey = quantiser.code((visibility.dimming * shown[p]) / mapping.ldmax);
        words[p] = word(grey, grey, grey);
      }
    }
  }
  return { counts, pixels };
}
