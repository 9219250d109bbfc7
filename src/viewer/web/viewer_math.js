// SPDX-License-Identifier: MIT
// The viewer's mapping math: the same formulas as the library (docs/METHOD.md;
// src/core/ward.cpp, ferwerda.cpp, adaptation.cpp, view.cpp, fovea.cpp,
// display.cpp), in double precision, so that the page's Lwa, m and n agree
// with `wardtone --report` and its codes with the library's. No DOM, no I/O:
// Node's tests import this file as it is.

export const LOGMEAN_FLOOR = 1e-6;
export const MAX_STATISTIC_LUMINANCE = 1e288;
export const MESOPIC_LOWER = 0.005;
export const MESOPIC_UPPER = 5.0;

// METHOD.md section 1.
export function wardMultiplier(lwa, lda) {
  return Math.pow((1.219 + Math.pow(lda, 0.4)) / (1.219 + Math.pow(lwa, 0.4)), 2.5);
}

export function coneLogThreshold(logLa) {
  if (logLa <= -2.6) return -0.72;
  if (logLa >= 1.9) return logLa - 1.255;
  return Math.pow(0.249 * logLa + 0.65, 2.7) - 0.72;
}

export function rodLogThreshold(logLa) {
  if (logLa <= -3.94) return -2.86;
  if (logLa >= -1.44) return logLa - 0.395;
  return Math.pow(0.405 * logLa + 1.6, 2.18) - 2.86;
}

const logAdaptation = (la) => (la > 0 ? Math.log10(la) : -Infinity);
export const coneThreshold = (la) => Math.pow(10, coneLogThreshold(logAdaptation(la)));
export const rodThreshold = (la) => Math.pow(10, rodLogThreshold(logAdaptation(la)));

export function mesopicWeight(lwa) {
  if (!(lwa > MESOPIC_LOWER)) return 1;
  if (lwa >= MESOPIC_UPPER) return 0;
  const lower = Math.log10(MESOPIC_LOWER), upper = Math.log10(MESOPIC_UPPER);
  return (upper - Math.log10(lwa)) / (upper - lower);
}

// Larson's scotopic luminance from XYZ, clamped at 0 (src/core/ferwerda.hpp).
export function scotopicLuminance(x, y, z) {
  if (!(x > 0)) return 0;
  const value = y * (1.33 * (1 + (y + z) / x) - 1.68);
  return value > 0 ? value : 0;
}

// Every operator of the library's table: m (Ld = m Lw for colour), the
// rods' multiplier, and the factors the report lists.
// The histogram operator also takes ldmin, ceiling, the foveal samples'
// luminances (fovealImage(...).luminance) and, for the ceiling where their
// pixels lie, fovealImage(...).pixels; its result carries the curve.
export function operatorFactors(method, { lwa, lwaScotopic, ldmax, lda, ldmin, ceiling, foveal, fovealPixels }) {
  switch (method) {
    case "ward": {
      const m = wardMultiplier(lwa, lda);
      return { m, rodM: 0, factors: { m, n: m / ldmax } };
    }
    case "mean": {
      if (!(lwa > 0)) throw new Error(`mean-value mapping divides by Lwa, which is ${lwa}`);
      const m = ldmax * (1 / (2 * lwa));
      return { m, rodM: 0, factors: { Lav: lwa, n: m / ldmax } };
    }
    case "ferwerda": {
      const mp = coneThreshold(lda) / coneThreshold(lwa);
      const ms = coneThreshold(lda) / rodThreshold(lwaScotopic);
      const k = mesopicWeight(lwa);
      return {
        m: mp,
        rodM: k > 0 ? k * ms : 0,
        factors: { mp, ms, k, Lwa_scotopic: lwaScotopic, n_cones: mp / ldmax, n_rods: (k * ms) / ldmax },
      };
    }
    case "histogram":
      return histogramFactors({ lwa, ldmax, lda, ldmin, ceiling, foveal, fovealPixels });
    default:
      throw new Error(`unknown method ${method}`);
  }
}

export const needsScotopic = (method) => method === "ferwerda";
export const needsFovealSamples = (method) => method === "histogram";

// The histogram operator (src/operators/histogram_operator.cpp): Ward's
// factor where the samples' range fits the display, else the curve, m its
// level at Lwa.
function histogramFactors({ lwa, ldmax, lda, ldmin, ceiling, foveal, fovealPixels = null }) {
  const curve = histogramToneCurve(foveal, null, { ldmin, ldmax, ceiling }, fovealPixels);
  let samples = 0;
  for (const l of foveal) if (l > 0 && Number.isFinite(l)) ++samples;
  if (!curve.compressed) {
    const m = wardMultiplier(lwa, lda);
    return { m, rodM: 0, factors: { m, n: m / ldmax, Ldmin: ldmin, samples, compressed: 0 }, curve: null };
  }
  const at = lwa > 0 ? lwa : worldLuminance(curve, 0);
  const m = toneCurveDisplay(curve, at) / at;
  return { m, rodM: 0, curve,
           factors: { m, n: m / ldmax, Ldmin: ldmin, samples, compressed: 1, ceiling_passes: curve.passes,
                      ceiling_at_cells: curve.ceilingAtCells ? 1 : 0 } };
}

// METHOD.md section 10 (src/core/histogram.cpp): the constants and the
// thresholds the ceiling compares.
export const FOVEAL_SAMPLE_DEGREES = 1.0;
export const HISTOGRAM_BINS = 100;
export const CEILING_TOLERANCE = 0.025;
export const HISTOGRAM_MIN_LUMINANCE = 1e-7;
export const HISTOGRAM_MAX_LUMINANCE = 1e7;
const MAX_CEILING_PASSES = 1000;
// A float's bits and back, as std::bit_cast does (the value rounded to float first).
const floatScratch = new Float32Array(1);
const bitsScratch = new Uint32Array(floatScratch.buffer);
const floatBits = (value) => {
  floatScratch[0] = value;
  return bitsScratch[0];
};
const bitsFloat = (bits) => {
  bitsScratch[0] = bits >>> 0;
  return floatScratch[0];
};

// SamplePixels: each cell's pixels counted in bins a 32nd of an octave
// wide, the top 14 bits of a float, over the histogram's luminance range.
export const SAMPLE_PIXEL_BINS = 1490;
const FIRST_PIXEL_BITS = floatBits(HISTOGRAM_MIN_LUMINANCE) >>> 18;
export const samplePixelBin = (l) =>
  (floatBits(Math.min(HISTOGRAM_MAX_LUMINANCE, Math.max(HISTOGRAM_MIN_LUMINANCE, l))) >>> 18) - FIRST_PIXEL_BITS;
export const samplePixelEdge = (bin) => bitsFloat((FIRST_PIXEL_BITS + bin) << 18);
export const blackwellThreshold = (la) => 0.0594 * Math.pow(1.219 + Math.pow(la, 0.4), 2.5);
export const humanThreshold = (la) => Math.min(coneThreshold(la), rodThreshold(la));

// foveal_grid(): the view's angles over one degree, each 1 to the pixels.
export function fovealGrid(view, width, height) {
  if (view.type === "l")
    throw new Error("a parallel view (-vtl) has no visual angles to place foveal samples by; give --fov or --view");
  const cells = (degrees, pixels) =>
    Math.min(pixels, Math.max(1, Math.ceil(degrees / FOVEAL_SAMPLE_DEGREES - 1e-9)));
  return { columns: cells(view.horizontal_degrees, width), rows: cells(view.vertical_degrees, height) };
}

// The foveal image (src/pipeline/foveal_accumulator): the mean luminance of
// each cell's pixels that hold data (finite, non-negative, inside the data
// window `region` and the `mask`), NaN for a cell with none. Pixel x lies
// in column floor(x columns / width), row y in floor(y rows / height).
// `pixels` counts the positive ones by cell and SAMPLE_PIXEL_BINS bin, as
// SamplePixels does: cell i's are bins[first[i] .. first[i + 1]) and their
// counts, by bin.
export function fovealImage(luminance, width, height, view, { region = null, mask = null } = {}) {
  const { columns, rows } = fovealGrid(view, width, height);
  const sums = new Float64Array(columns * rows), counts = new Float64Array(columns * rows);
  const pixels = new PixelCounter(columns, rows);
  const r = region ?? { x: 0, y: 0, width, height };
  const x0 = Math.max(0, r.x), x1 = Math.min(width, r.x + r.width);
  const y0 = Math.max(0, r.y), y1 = Math.min(height, r.y + r.height);
  const columnOf = new Int32Array(width);
  for (let x = 0; x < width; ++x) columnOf[x] = Math.floor((x * columns) / width);
  for (let y = y0; y < y1; ++y) {
    const cellRow = Math.floor((y * rows) / height);
    pixels.startRow(cellRow);
    for (let x = x0, i = y * width + x0; x < x1; ++x, ++i) {
      const value = luminance[i];
      if (!(value >= 0 && value < Infinity) || (mask !== null && !mask[i])) continue;
      sums[cellRow * columns + columnOf[x]] += value;
      counts[cellRow * columns + columnOf[x]] += 1;
      if (value > 0) pixels.add(columnOf[x], samplePixelBin(value));
    }
  }
  const out = new Float64Array(columns * rows);
  for (let cell = 0; cell < out.length; ++cell) out[cell] = counts[cell] > 0 ? sums[cell] / counts[cell] : NaN;
  return { columns, rows, luminance: out, pixels: pixels.finish() };
}

// The counts of one cell row at a time in a dense table (a Map keyed by
// cell and bin took 250 ms on a noisy 2048 x 1024 page), each cell row's
// kept as (bin, count) pairs once its rows are in, as FovealAccumulator does.
class PixelCounter {
  constructor(columns, rows) {
    this.columns = columns;
    this.rows = rows;
    this.table = new Uint32Array(columns * SAMPLE_PIXEL_BINS);
    // Per column, the lowest and highest bin counted: the cell's end reads
    // only those (sorting the bins touched took longer than the counting).
    this.lowest = new Int32Array(columns).fill(SAMPLE_PIXEL_BINS);
    this.highest = new Int32Array(columns).fill(-1);
    this.done = 0;
    this.first = new Int32Array(columns * rows + 1);
    this.bins = [];
    this.counts = [];
  }
  startRow(cellRow) {
    while (this.done < cellRow) this.finishCellRow();
  }
  add(column, bin) {
    ++this.table[column * SAMPLE_PIXEL_BINS + bin];
    if (bin < this.lowest[column]) this.lowest[column] = bin;
    if (bin > this.highest[column]) this.highest[column] = bin;
  }
  finishCellRow() {
    for (let column = 0; column < this.columns; ++column) {
      this.first[this.done * this.columns + column] = this.bins.length;
      const base = column * SAMPLE_PIXEL_BINS;
      for (let bin = this.lowest[column]; bin <= this.highest[column]; ++bin) {
        const n = this.table[base + bin];
        if (n === 0) continue;
        this.bins.push(bin);
        this.counts.push(n);
        this.table[base + bin] = 0;
      }
      this.lowest[column] = SAMPLE_PIXEL_BINS;
      this.highest[column] = -1;
    }
    ++this.done;
  }
  finish() {
    while (this.done < this.rows) this.finishCellRow();
    this.first[this.columns * this.rows] = this.bins.length;
    return { first: this.first, bins: Uint16Array.from(this.bins), counts: Uint32Array.from(this.counts) };
  }
}

export const worldLuminance = (curve, knot) => Math.exp(curve.logWorldMin + curve.logWorldStep * knot);

// ToneCurve::display_luminance.
export function toneCurveDisplay(curve, lw) {
  if (lw !== lw) return lw;
  if (!(lw > 0)) return 0;
  const logDisplay = curve.logDisplay;
  if (logDisplay.length < 2 || !(curve.logWorldStep > 0)) return NaN;
  const last = logDisplay.length - 1;
  const t = (Math.log(lw) - curve.logWorldMin) / curve.logWorldStep;
  if (!(t > 0)) return Math.exp(logDisplay[0]) * (lw / worldLuminance(curve, 0));
  if (t >= last) return Math.exp(logDisplay[last]);
  const k = Math.trunc(t);
  const f = t - k;
  return Math.exp(logDisplay[k] + f * (logDisplay[k + 1] - logDisplay[k]));
}

const sum = (values) => {
  let total = 0;
  for (const v of values) total += v;
  return total;
};

// pixels_by_bins(): how many pixels of bin k lie in samples of bin j, at
// k * HISTOGRAM_BINS + j, each sample's counted with its weight; a pixel's
// bin is shared among the histogram bins it overlaps, in proportion, and
// none below the darkest sample or above the brightest.
function pixelsByBins(brightness, weights, pixels, bmin, step) {
  const byBins = new Float64Array(HISTOGRAM_BINS * HISTOGRAM_BINS);
  const top = bmin + step * HISTOGRAM_BINS;
  for (let sample = 0; sample < brightness.length; ++sample) {
    if (brightness[sample] !== brightness[sample]) continue;
    const weight = weights === null ? 1 : weights[sample];
    if (!(weight > 0)) continue;
    const own = Math.min(HISTOGRAM_BINS - 1, Math.trunc((brightness[sample] - bmin) / step));
    for (let c = pixels.first[sample]; c < pixels.first[sample + 1]; ++c) {
      const bin = pixels.bins[c];
      const low = Math.log(samplePixelEdge(bin)), high = Math.log(samplePixelEdge(bin + 1));
      const from = Math.max(low, bmin), to = Math.min(high, top);
      if (!(to > from)) continue;
      const perLog = (weight * pixels.counts[c]) / (high - low);
      for (let k = Math.trunc((from - bmin) / step); k < HISTOGRAM_BINS; ++k) {
        const edge = bmin + step * k;
        const part = Math.min(to, edge + step) - Math.max(from, edge);
        if (part > 0) byBins[k * HISTOGRAM_BINS + own] += perLog * part;
        if (edge + step >= to) break;
      }
    }
  }
  return byBins;
}

// adapted_ratio(): bin k's own threshold ratio, or the strictest of the
// samples holding its pixels once the strictest for CEILING_TOLERANCE of
// them are set aside.
function adaptedRatio(k, ratio, byBins) {
  const partners = [];
  let pixels = 0;
  for (let j = 0; j < ratio.length; ++j) {
    const n = byBins[k * HISTOGRAM_BINS + j];
    if (n > 0) partners.push([ratio[j], n]);
    pixels += n;
  }
  partners.sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  let setAside = 0;
  for (const [r, n] of partners) {
    setAside += n;
    if (setAside > CEILING_TOLERANCE * pixels) return Math.min(ratio[k], r);
  }
  return ratio[k];
}

// trim_to_ceiling(): the iteration on curve.counts and the curve of what is
// left; `byBins` (null: none) also bounds each bin where its pixels lie.
function trimToCeiling(curve, { ldmin, ldmax, ceiling }, byBins) {
  const tolerance = CEILING_TOLERANCE * sum(curve.counts);
  const logLdmin = Math.log(ldmin);
  const displayRange = Math.log(ldmax) - logLdmin;
  const threshold = ceiling === "blackwell" ? blackwellThreshold : humanThreshold;
  const hist = [...curve.counts];
  const world = new Array(hist.length), display = new Array(hist.length), ratio = new Array(hist.length);
  for (curve.passes = 0; curve.passes < MAX_CEILING_PASSES;) {
    const t = sum(hist);
    if (t < tolerance) {
      curve.adjusted = hist;
      return;
    }
    const linearCeiling = (t * curve.logWorldStep) / displayRange;
    if (ceiling !== "linear") {
      let below = 0;
      for (let k = 0; k < hist.length; ++k) {
        world[k] = Math.exp(curve.logWorldMin + (k + 0.5) * curve.logWorldStep);
        display[k] = Math.exp(logLdmin + (displayRange * (below + hist[k] / 2)) / t);
        ratio[k] = threshold(display[k]) / threshold(world[k]);
        below += hist[k];
      }
    }
    let trimmed = 0;
    for (let k = 0; k < hist.length; ++k) {
      let top = linearCeiling;
      if (ceiling !== "linear") {
        const bound = byBins === null ? ratio[k] : adaptedRatio(k, ratio, byBins);
        top *= (bound * world[k]) / display[k];
      }
      if (hist[k] > top) {
        trimmed += hist[k] - top;
        hist[k] = top;
      }
    }
    ++curve.passes;
    if (trimmed < tolerance) break;
  }
  curve.adjusted = hist;
  const t = sum(hist);
  if (t < tolerance) return;
  curve.logDisplay = new Array(HISTOGRAM_BINS + 1);
  let below = 0;
  for (let k = 0; k <= hist.length; ++k) {
    curve.logDisplay[k] = logLdmin + displayRange * Math.min(1, below / t);
    if (k < hist.length) below += hist[k];
  }
  curve.logDisplay[HISTOGRAM_BINS] = Math.log(ldmax);
  curve.compressed = true;
  curve.ceilingAtCells = byBins !== null;
}

// histogram_tone_curve(): the samples' log-luminance histogram, each bin
// trimmed to the ceiling until a pass trims under the tolerance, then the
// cumulative shares as ln Ld. `weights` null: 1 each; `pixels`
// (fovealImage's, or null) bound the human and Blackwell ceilings where the
// samples' pixels lie too, unless no curve but the linear one keeps that.
export function histogramToneCurve(luminance, weights, { ldmin, ldmax, ceiling = "human" }, pixels = null) {
  if (weights !== null && weights.length !== luminance.length) throw new Error("one weight per sample");
  if (!(ldmin > 0 && ldmin < ldmax && Number.isFinite(ldmax))) throw new Error("need 0 < Ldmin < Ldmax");
  if (pixels !== null && pixels.first.length !== luminance.length + 1) throw new Error("pixels for every sample");
  const curve = { logWorldMin: 0, logWorldStep: 0, logDisplay: [], counts: [], adjusted: [], passes: 0,
                  compressed: false, ceilingAtCells: false };
  let bmin = Infinity, bmax = -Infinity;
  const brightness = new Float64Array(luminance.length).fill(NaN);
  for (let i = 0; i < luminance.length; ++i) {
    const l = luminance[i];
    if (!(l > 0 && Number.isFinite(l))) continue;
    const b = Math.log(Math.min(HISTOGRAM_MAX_LUMINANCE, Math.max(HISTOGRAM_MIN_LUMINANCE, l)));
    brightness[i] = b;
    bmin = Math.min(bmin, b);
    bmax = Math.max(bmax, b);
  }
  const logDisplayRange = Math.log(ldmax) - Math.log(ldmin);
  if (!(bmax - bmin > logDisplayRange)) return curve;
  curve.logWorldMin = bmin;
  curve.logWorldStep = (bmax - bmin) / HISTOGRAM_BINS;
  curve.counts = new Array(HISTOGRAM_BINS).fill(0);
  for (let i = 0; i < brightness.length; ++i) {
    if (brightness[i] !== brightness[i]) continue;
    const bin = Math.min(HISTOGRAM_BINS - 1, Math.trunc((brightness[i] - bmin) / curve.logWorldStep));
    curve.counts[bin] += weights === null ? 1 : weights[i];
  }
  if (!(sum(curve.counts) > 0)) return curve;
  const settings = { ldmin, ldmax, ceiling };
  if (ceiling !== "linear" && pixels !== null) {
    const atCells = { ...curve };
    trimToCeiling(atCells, settings, pixelsByBins(brightness, weights, pixels, bmin, curve.logWorldStep));
    if (atCells.compressed) return atCells;
  }
  trimToCeiling(curve, settings, null);
  return curve;
}

// ToneCurveTable: the gain Ld / Lw at the value of every high half of a
// float's bits, linear in between, so that the page's pixels take the gain
// the library's rendering pass takes (it differs from the exact curve by a
// few parts in a million).
export function toneCurveTable(curve) {
  if (!curve.compressed) throw new Error("the curve is linear");
  const last = curve.logDisplay.length - 1;
  const low = Math.fround(worldLuminance(curve, 0)), high = Math.fround(worldLuminance(curve, last));
  const lowGain = Math.exp(curve.logDisplay[0]) / worldLuminance(curve, 0);
  const highGain = Math.exp(curve.logDisplay[last]) / worldLuminance(curve, last);
  const base = floatBits(low) >>> 16;
  const top = (floatBits(high) >>> 16) + 1;
  const display = new Float64Array(top - base + 2);
  for (let i = base; i <= top; ++i) display[i - base] = toneCurveDisplay(curve, bitsFloat(i << 16));
  display[display.length - 1] = Math.exp(curve.logDisplay[last]);
  const gains = new Float64Array(display.length);
  for (let i = 0; i + 1 < display.length; ++i) gains[i] = display[i] / bitsFloat((base + i) << 16);
  gains[gains.length - 1] = display[display.length - 1] / bitsFloat((base + display.length - 1) << 16);
  const brightest = display[display.length - 1];
  const gain = (lw) => {
    if (!(lw > low)) return lowGain;
    if (lw === Infinity) return highGain;
    if (!(lw < high)) return brightest / lw;
    const bits = floatBits(lw);
    const i = (bits >>> 16) - base;
    const f = (bits & 0xffff) * (1 / 65536);
    return gains[i] + f * (gains[i + 1] - gains[i]);
  };
  return { gain, low, high, lowGain, highGain, base, gains, brightest };
}

// PixelAdjustment's curve alone: each pixel's stored values scaled by
// curve(Lw) / (m Lw) and rounded to float, as the rendering pass hands them
// to the display mapping (which then applies n = m / Ldmax).
export function applyToneCurve(stored, luminance, table, m, out) {
  const inverseM = 1 / m;
  const { low, high, lowGain, highGain, base, gains, brightest } = table;
  const count = luminance.length;
  for (let i = 0, j = 0; i < count; ++i, j += 3) {
    const lw = luminance[i];
    let g;
    if (!(lw > low)) g = lowGain;
    else if (lw === Infinity) g = highGain;
    else if (!(lw < high)) g = brightest / lw;
    else {
      floatScratch[0] = lw;
      const bits = bitsScratch[0];
      const k = (bits >>> 16) - base;
      g = gains[k] + (bits & 0xffff) * (1 / 65536) * (gains[k + 1] - gains[k]);
    }
    g *= inverseM;
    out[j] = stored[j] * g;
    out[j + 1] = stored[j + 1] * g;
    out[j + 2] = stored[j + 2] * g;
  }
  return out;
}

// Radiance's viewray() in the canonical frame (src/core/view.cpp): the unit
// ray through pixel (x, y), pixel centres at whole numbers, or null outside
// a fisheye's image circle. view.type is Radiance's -vt letter.
export function viewRay(view, width, height, x, y) {
  const u = (x + 0.5) / width + view.shift - 0.5;
  const v = 1 - (y + 0.5) / height + view.lift - 0.5;
  const h = (view.horizontal_degrees * Math.PI) / 180;
  const w = (view.vertical_degrees * Math.PI) / 180;
  const fisheye = view.type === "a" || view.type === "h";
  if (fisheye && u * u + v * v > 0.25) return null;
  const normalised = (a, b, c) => {
    const length = Math.sqrt(a * a + b * b + c * c);
    return [a / length, b / length, c / length];
  };
  switch (view.type) {
    case "v":
      return normalised(u * 2 * Math.tan(h / 2), v * 2 * Math.tan(w / 2), 1);
    case "l":
      return [0, 0, 1];
    case "a": {
      const px = (u * h) / Math.PI, py = (v * w) / Math.PI;
      const r = Math.hypot(px, py);
      if (r > 1) return null;
      if (r === 0) return [0, 0, 1];
      const z = Math.cos(Math.PI * r);
      const s = Math.sqrt(Math.max(0, 1 - z * z)) / r;
      return [px * s, py * s, z];
    }
    case "h": {
      const px = u * 2 * Math.sin(h / 2), py = v * 2 * Math.sin(w / 2);
      const r2 = px * px + py * py;
      if (r2 > 1) return null;
      return [px, py, Math.sqrt(1 - r2)];
    }
    case "s": {
      const px = (u * 2 * Math.sin(h / 2)) / (1 + Math.cos(h / 2));
      const py = (v * 2 * Math.sin(w / 2)) / (1 + Math.cos(w / 2));
      const r2 = px * px + py * py;
      const z = (1 - r2) / (1 + r2);
      return normalised(px * (1 + z), py * (1 + z), z);
    }
    case "c": {
      const azimuth = u * h;
      const up = v * 2 * Math.tan(w / 2);
      return normalised(Math.sin(azimuth), up, Math.cos(azimuth));
    }
    default:
      return null;
  }
}

export const fixationPixel = (coordinate) => Math.floor(coordinate + 0.5);

export function fixationInside(point, width, height) {
  return point.x >= -0.5 && point.x < width - 0.5 && point.y >= -0.5 && point.y < height - 0.5;
}

// The pixels within foveaDegrees / 2 of the ray through any point, found as
// the library's FovealArea finds them (src/core/fovea.cpp): row by row from
// the point's row, one span per disc and row. Returns the merged spans per
// row (a Map of [begin, end) pairs), their pixel count and bounds.
export function fovealArea(view, width, height, points, foveaDegrees) {
  if (!(foveaDegrees > 0 && foveaDegrees <= 180)) throw new Error("the fovea's diameter must lie in (0, 180] degrees");
  const cosHalf = Math.cos(((foveaDegrees / 2) * Math.PI) / 180);
  const spans = new Map();
  const add = (y, begin, end) => {
    if (!spans.has(y)) spans.set(y, []);
    spans.get(y).push([begin, end]);
  };
  for (const point of points) {
    if (!fixationInside(point, width, height)) throw new Error("fixation point outside the picture");
    const centre = viewRay(view, width, height, point.x, point.y);
    if (!centre) throw new Error("fixation point outside the fisheye's image circle");
    const inside = (x, y) => {
      if (x < 0 || x >= width) return false;
      const ray = viewRay(view, width, height, x, y);
      return ray !== null && ray[0] * centre[0] + ray[1] * centre[1] + ray[2] * centre[2] >= cosHalf;
    };
    const startRow = fixationPixel(point.y), startColumn = fixationPixel(point.x);
    let startRowFound = false;
    for (const direction of [-1, 1]) {
      let seed = startColumn, previousBegin = startColumn, previousEnd = startColumn + 1;
      for (let y = direction < 0 ? startRow : startRow + 1; y >= 0 && y < height; y += direction) {
        let found = -1;
        if (inside(seed, y)) found = seed;
        else for (let x = previousBegin; x < previousEnd && found < 0; ++x) if (inside(x, y)) found = x;
        if (found < 0) break;
        let begin = found, end = found + 1;
        while (inside(begin - 1, y)) --begin;
        while (inside(end, y)) ++end;
        add(y, begin, end);
        if (y === startRow) startRowFound = true;
        previousBegin = begin;
        previousEnd = end;
        seed = Math.trunc((begin + end) / 2);
      }
    }
    if (!startRowFound && !spans.has(startRow)) add(startRow, startColumn, startColumn + 1);
  }
  let count = 0, x0 = width, y0 = height, x1 = 0, y1 = 0;
  for (const [y, list] of spans) {
    list.sort((a, b) => a[0] - b[0] || a[1] - b[1]);
    const merged = [];
    for (const span of list) {
      if (merged.length > 0 && span[0] <= merged[merged.length - 1][1])
        merged[merged.length - 1][1] = Math.max(merged[merged.length - 1][1], span[1]);
      else merged.push([span[0], span[1]]);
    }
    spans.set(y, merged);
    for (const [begin, end] of merged) {
      count += end - begin;
      x0 = Math.min(x0, begin);
      x1 = Math.max(x1, end);
    }
    y0 = Math.min(y0, y);
    y1 = Math.max(y1, y + 1);
  }
  const bounds = x1 > x0 ? { x: x0, y: y0, width: x1 - x0, height: y1 - y0 } : { x: 0, y: 0, width: 0, height: 0 };
  return { spans, count, bounds };
}

// Luminance in cd/m2 of every pixel of `stored` (rgb triples), in double as
// the library computes it (src/pipeline/tone_map.cpp, row_luminance).
export function luminances(stored, weights) {
  const count = stored.length / 3;
  const out = new Float64Array(count);
  const [w0, w1, w2] = weights;
  for (let i = 0, j = 0; i < count; ++i, j += 3) out[i] = w0 * stored[j] + w1 * stored[j + 1] + w2 * stored[j + 2];
  return out;
}

// Scotopic luminance of every pixel; NaN where the photopic statistic leaves
// the pixel out (invalid, or at or above excludeAbove), as the library hands
// it to the rods' statistic.
export function scotopicLuminances(stored, toXyz, photopic, excludeAbove) {
  const count = stored.length / 3;
  const out = new Float64Array(count);
  const [a, b, c] = toXyz;
  const threshold = excludeAbove ?? Infinity;
  for (let i = 0, j = 0; i < count; ++i, j += 3) {
    const value = photopic[i];
    if (!(value >= 0) || value === Infinity || value >= threshold) {
      out[i] = NaN;
      continue;
    }
    const r = stored[j], g = stored[j + 1], bl = stored[j + 2];
    out[i] = scotopicLuminance(a[0] * r + a[1] * g + a[2] * bl, b[0] * r + b[1] * g + b[2] * bl,
                               c[0] * r + c[1] * g + c[2] * bl);
  }
  return out;
}

// The area a statistic covers: a rectangle (clipped to the picture), and
// within it optionally the fovea's spans and a per-pixel mask (a fisheye's
// image circle, 1 inside).
export function forEachAreaPixel(width, height, area, visit) {
  const region = area.region ?? { x: 0, y: 0, width, height };
  const x0 = Math.max(0, region.x), y0 = Math.max(0, region.y);
  const x1 = Math.min(width, region.x + region.width), y1 = Math.min(height, region.y + region.height);
  const mask = area.mask ?? null;
  const visitSpan = (y, begin, end) => {
    const b = Math.max(begin, x0), e = Math.min(end, x1);
    for (let x = b, i = y * width + b; x < e; ++x, ++i) if (mask === null || mask[i]) visit(i);
  };
  if (area.fovea) {
    for (const [y, list] of area.fovea.spans) if (y >= y0 && y < y1) for (const [b, e] of list) visitSpan(y, b, e);
  } else {
    for (let y = y0; y < y1; ++y) visitSpan(y, x0, x1);
  }
}

// The summary of LuminanceStatistics (src/core/adaptation.cpp): pixels that
// are finite, non-negative, at most MAX_STATISTIC_LUMINANCE and below
// excludeAbove; the mean, the log mean over the positive ones, and with
// withMedian the median of the values rounded to float (the library's is
// exact for those), the mean of the two middle ranks.
export function summarise(luminance, width, height, area, { excludeAbove = null, withMedian = false } = {}) {
  const threshold = excludeAbove ?? Infinity;
  let pixels = 0, positive = 0, sum = 0, logSum = 0, min = Infinity, max = -Infinity;
  const values = withMedian ? [] : null;
  forEachAreaPixel(width, height, area, (i) => {
    const value = luminance[i];
    if (!(value >= 0 && value <= MAX_STATISTIC_LUMINANCE)) return;
    if (value >= threshold) return;
    ++pixels;
    sum += value;
    if (value > 0) {
      ++positive;
      logSum += Math.log(Math.max(value, LOGMEAN_FLOOR));
    }
    if (value < min) min = value;
    if (value > max) max = value;
    if (values) values.push(value);
  });
  const summary = { pixels, positive, min: 0, max: 0, mean: 0, logmean: 0, median: null };
  if (pixels === 0) return summary;
  summary.min = min;
  summary.max = max;
  summary.mean = sum / pixels;
  summary.logmean = positive > 0 ? Math.exp(logSum / positive) : 0;
  if (values) {
    const rounded = Float32Array.from(values).sort();
    summary.median = 0.5 * (rounded[(pixels - 1) >> 1] + rounded[pixels >> 1]);
  }
  return summary;
}

// world_adaptation(): the statistic --adapt names.
export function worldAdaptation(kind, fixedLuminance, summary) {
  switch (kind) {
    case "mean": return summary.mean;
    case "logmean": return summary.logmean;
    case "median": return summary.median;
    case "fixed": return fixedLuminance;
    default: throw new Error(`unknown adaptation ${kind}`);
  }
}

// The rods' adaptation (RodAdaptation::lwa): the same statistic of the
// scotopic values; a fixed Lwa times the area's ratio of scotopic to
// photopic means.
export function rodAdaptation(kind, fixedLuminance, photopic, scotopic) {
  if (kind === "fixed") {
    const ratio = scotopic.mean / photopic.mean;
    return fixedLuminance * (photopic.mean > 0 && Number.isFinite(ratio) ? ratio : 1);
  }
  return scotopic.pixels > 0 ? worldAdaptation(kind, fixedLuminance, scotopic) : 0;
}

// The display's transfer functions (src/core/display.cpp), by the names
// --encode takes: "srgb", "gamma=G", "linear".
export function transferFunction(name) {
  if (name === "srgb")
    return {
      encode: (v) => (v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055),
      decode: (e) => (e <= 0.04045 ? e / 12.92 : Math.pow((e + 0.055) / 1.055, 2.4)),
    };
  if (name === "linear") return { encode: (v) => v, decode: (e) => e };
  const match = /^gamma=(.+)$/.exec(name);
  const gamma = match ? Number(match[1]) : NaN;
  if (!(gamma > 0 && Number.isFinite(gamma))) throw new Error(`unknown encoding ${name}`);
  return { encode: (v) => Math.pow(v, 1 / gamma), decode: (e) => Math.pow(e, gamma) };
}

const scratch = new DataView(new ArrayBuffer(8));
function nextDouble(value, upward) {
  if (value === 0) return upward ? Number.MIN_VALUE : -Number.MIN_VALUE;
  scratch.setFloat64(0, value);
  let bits = scratch.getBigUint64(0);
  bits += (value > 0) === upward ? 1n : -1n;
  scratch.setBigUint64(0, bits);
  return scratch.getFloat64(0);
}

// Linear display value in 0..1 to an 8-bit code, exactly
// round(encode(v) * 255) as the library's DisplayQuantiser gives it, from
// the linear value at which each code starts (refined to the exact double)
// and a table of 4096 buckets that narrows the search to a step or two.
export function makeQuantiser(encodeName, bits = 8) {
  const transfer = transferFunction(encodeName);
  const maxCode = 2 ** bits - 1;
  const reaches = (v, code) => Math.round(transfer.encode(v) * maxCode) >= code;
  const starts = new Float64Array(maxCode + 1);
  for (let q = 0; q < maxCode; ++q) {
    let start = Math.min(1, Math.max(0, transfer.decode((q + 0.5) / maxCode)));
    for (let steps = 0; !reaches(start, q + 1) && steps < 64; ++steps) start = nextDouble(start, true);
    for (let steps = 0; start > 0 && reaches(nextDouble(start, false), q + 1) && steps < 128; ++steps)
      start = nextDouble(start, false);
    starts[q] = start;
  }
  starts[maxCode] = Infinity;
  const buckets = 4096;
  const first = new Uint16Array(buckets + 1);
  for (let b = 0, code = 0; b <= buckets; ++b) {
    while (code < maxCode && starts[code] <= b / buckets) ++code;
    first[b] = code;
  }
  const code = (v) => {
    if (!(v > 0)) return 0;
    if (v >= 1) return maxCode;
    let c = first[Math.floor(v * buckets)];
    while (starts[c] <= v) ++c;
    return c;
  };
  return { code, starts, first, buckets, maxCode };
}

// display_channel's second try (src/core/display.hpp): 0 x Inf is NaN, but a
// zero weight means the channel takes no part, so an infinite or NaN stored
// channel must not blank the others.
function channelWithoutZeroWeights(row, r, g, b) {
  return (row[0] !== 0 ? row[0] * r : 0) + (row[1] !== 0 ? row[1] * g : 0) + (row[2] !== 0 ? row[2] * b : 0);
}

// desaturate_to_display (src/core/display.hpp): a colour outside 0..1 moves
// toward the grey of its own luminance (weights . rgb) until it fits;
// luminance above 1 is white, at or below 0 black. Returns [r, g, b].
export function desaturate(red, green, blue, [w0, w1, w2]) {
  let d = [red === red ? red : 0, green === green ? green : 0, blue === blue ? blue : 0];
  if (!d.every((v) => v >= 0 && v <= 1)) {
    const y = w0 * d[0] + w1 * d[1] + w2 * d[2];
    if (!(y < 1)) return [1, 1, 1];
    if (!(y > 0)) return [0, 0, 0];
    let t = 1;
    for (const v of d) {
      if (v > 1) t = Math.min(t, (1 - y) / (v - y));
      if (v < 0) t = Math.min(t, y / (y - v));
    }
    d = d.map((v) => y + t * (v - y));
  }
  return d.map((v) => (v > 0 ? (v < 1 ? v : 1) : 0));
}

// Every pixel of `stored` to RGBA codes (alpha 255) in `out`, as
// DisplayMapper maps them: the display matrix scaled by n, the rods' term
// added to each channel, clipping per channel, by the largest channel
// ("hue") or toward the pixel's luminance ("desaturate", with
// mapping.displayWeights), then the transfer function. NaN and negative channels give 0.
// The quantiser's lookup is written out in the loop and each pixel stored
// as one 32-bit word: together a third of the time of calling code().
// With `linear` (a Float32Array of 3 per pixel) the unclipped display values
// go there too, rounded to float as the library hands them to its row
// observers (RenderedRow::display_linear).
export function mapPixels(stored, mapping, quantiser, out, linear = null) {
  const m = mapping.toDisplay.map((row) => row.map((value) => value * mapping.n));
  const [m00, m01, m02] = m[0], [m10, m11, m12] = m[1], [m20, m21, m22] = m[2];
  const rods = mapping.rodScale > 0 ? mapping.toXyz : null;
  const rodScale = mapping.rodScale;
  const hue = mapping.clip === "hue", desaturated = mapping.clip === "desaturate";
  const { starts, first, buckets, maxCode } = quantiser;
  const code = (v) => {
    if (!(v > 0)) return 0;
    if (v >= 1) return maxCode;
    let c = first[(v * buckets) | 0];
    while (starts[c] <= v) ++c;
    return c;
  };
  const words = new Uint32Array(out.buffer, out.byteOffset, out.length >> 2);
  // Canvas pixels are bytes R, G, B, A in memory: the word's byte order.
  const littleEndian = new Uint8Array(new Uint32Array([1]).buffer)[0] === 1;
  const count = stored.length / 3;
  for (let i = 0, j = 0; i < count; ++i, j += 3) {
    const r = stored[j], g = stored[j + 1], b = stored[j + 2];
    let red = m00 * r + m01 * g + m02 * b;
    let green = m10 * r + m11 * g + m12 * b;
    let blue = m20 * r + m21 * g + m22 * b;
    if (red !== red || green !== green || blue !== blue) {
      red = channelWithoutZeroWeights(m[0], r, g, b);
      green = channelWithoutZeroWeights(m[1], r, g, b);
      blue = channelWithoutZeroWeights(m[2], r, g, b);
    }
    if (rods !== null) {
      const s = rodScale * scotopicLuminance(rods[0][0] * r + rods[0][1] * g + rods[0][2] * b,
                                             rods[1][0] * r + rods[1][1] * g + rods[1][2] * b,
                                             rods[2][0] * r + rods[2][1] * g + rods[2][2] * b);
      red += s;
      green += s;
      blue += s;
    }
    if (linear !== null) {
      linear[j] = red;
      linear[j + 1] = green;
      linear[j + 2] = blue;
    }
    if (hue) {
      const largest = Math.max(red, green, blue);
      if (largest > 1 && largest < Infinity) {
        red /= largest;
        green /= largest;
        blue /= largest;
      }
    } else if (desaturated) {
      [red, green, blue] = desaturate(red, green, blue, mapping.displayWeights);
    }
    const cr = code(red), cg = code(green), cb = code(blue);
    words[i] = littleEndian ? (0xff000000 | (cb << 16) | (cg << 8) | cr) >>> 0
                            : ((cr << 24) | (cg << 16) | (cb << 8) | 0xff) >>> 0;
  }
}
