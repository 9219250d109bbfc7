// SPDX-License-Identifier: MIT
// The page's math modules in Node alone (no browser): against the worked
// values of docs/METHOD.md and against independent brute-force versions
// written here.
import assert from "node:assert/strict";
import zlib from "node:zlib";
import { describe, test } from "node:test";

import * as math from "../../src/viewer/web/viewer_math.js";
import { commandLine, fullCoordinate, fullRegion, shellWord } from "../../src/viewer/web/viewer_command.js";
import { decodePicture, decodeRgbe } from "../../src/viewer/web/viewer_picture.js";

const close = (actual, expected, tolerance) =>
  assert.ok(Math.abs(actual - expected) <= tolerance * Math.abs(expected), `${actual} is not ${expected}`);

describe("viewer_math", () => {
  test("Ward's m at METHOD.md's worked values (Ldmax 100, Lda 50)", () => {
    const table = [[0.01, 39.6091], [0.1, 26.5258], [1, 12.026], [10, 3.28085], [50, 1], [100, 0.567198],
                   [1000, 0.0732932], [10000, 0.00818031]];
    for (const [lwa, m] of table) close(math.wardMultiplier(lwa, 50), m, 1e-5);
    const f = math.operatorFactors("ward", { lwa: 1000, ldmax: 100, lda: 50 });
    close(f.factors.n, 7.32932e-4, 1e-5);
  });

  test("Ward's m maps the world's threshold onto the display's", () => {
    const threshold = (la) => 0.0594 * Math.pow(1.219 + Math.pow(la, 0.4), 2.5);
    for (const lwa of [1e-3, 0.7, 42, 3e4]) close(math.wardMultiplier(lwa, 30) * threshold(lwa), threshold(30), 1e-12);
  });

  test("mean value mapping puts Lwa at half the display; Ferwerda's knots and mesopic weight", () => {
    close(math.operatorFactors("mean", { lwa: 250, ldmax: 100, lda: 50 }).factors.n * 250, 0.5, 1e-15);
    assert.throws(() => math.operatorFactors("mean", { lwa: 0, ldmax: 100, lda: 50 }));
    assert.equal(math.coneLogThreshold(-3), -0.72);
    close(math.coneLogThreshold(1.9), 0.645, 1e-12);
    assert.equal(math.rodLogThreshold(-4), -2.86);
    close(math.rodLogThreshold(-1.44), -1.835, 1e-12);
    assert.equal(math.mesopicWeight(0.005), 1);
    assert.equal(math.mesopicWeight(5), 0);
    close(math.mesopicWeight(Math.sqrt(0.025)), 0.5, 1e-12);  // the geometric middle of 0.005 and 5
    // Larson's scotopic luminance of D65 white (X 0.9505, Y 1, Z 1.089): about 2.57 (ferwerda.hpp).
    close(math.scotopicLuminance(0.9505, 1, 1.089), 2.57, 0.005);
  });

  test("the quantiser gives round(encode(v) * 255) for every encoding", () => {
    const curves = {
      srgb: (v) => (v <= 0.0031308 ? 12.92 * v : 1.055 * v ** (1 / 2.4) - 0.055),
      "gamma=2.2": (v) => v ** (1 / 2.2),
      linear: (v) => v,
    };
    let seed = 12345;
    const random = () => ((seed = (seed * 1103515245 + 12345) % 2 ** 31) / 2 ** 31);
    for (const [name, curve] of Object.entries(curves)) {
      const q = math.makeQuantiser(name);
      for (let i = 0; i < 20000; ++i) {
        const v = i < 10000 ? random() : random() * 0.01;
        assert.equal(q.code(v), Math.round(curve(v) * 255), `${name} at ${v}`);
      }
      assert.equal(q.code(0), 0);
      assert.equal(q.code(-1), 0);
      assert.equal(q.code(NaN), 0);
      assert.equal(q.code(1), 255);
      assert.equal(q.code(7), 255);
    }
  });

  test("mapPixels: the scaled matrix, clipping and the codes of the transfer function", () => {
    const stored = new Float32Array([100, 100, 100, 300, 50, 0, -1, NaN, 20]);
    const out = new Uint8ClampedArray(12);
    const identity = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
    math.mapPixels(stored, { toDisplay: identity, toXyz: identity, n: 0.005, rodScale: 0, clip: "channel" },
                   math.makeQuantiser("linear"), out);
    // 0.5 -> 127.5 -> 128; 1.5 clips to 255; 0.25 -> 64; negative and NaN -> 0; 0.1 -> 26.
    assert.deepEqual(Array.from(out), [128, 128, 128, 255, 255, 64, 0, 255, 0, 0, 26, 255]);
    math.mapPixels(stored.subarray(3, 6), { toDisplay: identity, toXyz: identity, n: 0.005, rodScale: 0, clip: "hue" },
                   math.makeQuantiser("linear"), out);
    assert.deepEqual(Array.from(out.subarray(0, 4)), [255, 43, 0, 255]);  // 1.5, 0.25 / 1.5 = 1/6, 0
  });

  test("desaturate: toward the grey of the pixel's own luminance, as the library's --clip desaturate", () => {
    const weights = [0.212639, 0.715169, 0.072192];  // sRGB's
    // docs/METHOD.md §2's worked value: Y = 0.561992 kept, red at 1.
    const [r, g, b] = math.desaturate(1.6, 0.3, 0.1, weights);
    assert.equal(r, 1);
    assert.ok(Math.abs(g - 0.451439) < 1e-6 && Math.abs(b - 0.367046) < 1e-6, `${g} ${b}`);
    assert.ok(Math.abs(weights[0] * r + weights[1] * g + weights[2] * b - 0.561992) < 1e-6);
    assert.deepEqual(math.desaturate(0.9, 0.2, 0, weights), [0.9, 0.2, 0]);
    assert.deepEqual(math.desaturate(3, 1.2, 0.5, weights), [1, 1, 1]);  // Y above the peak: white
    assert.deepEqual(math.desaturate(-0.5, 0.1, 0, weights), [0, 0, 0]);  // Y below 0: black
    const out = new Uint8ClampedArray(4);
    const identity = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
    math.mapPixels(new Float32Array([320, 60, 20]), { toDisplay: identity, toXyz: identity, n: 0.005, rodScale: 0,
                                                     clip: "desaturate", displayWeights: weights },
                   math.makeQuantiser("linear"), out);
    assert.deepEqual(Array.from(out), [255, 115, 94, 255]);  // 1, 0.451439, 0.367046
  });

  test("statistics: mean, log mean over positive pixels, median of float values, exclusion", () => {
    const luminance = new Float64Array([0, 1, 4, 16, 64, NaN, -3, 1e300]);
    const area = { region: { x: 0, y: 0, width: 8, height: 1 } };
    const s = math.summarise(luminance, 8, 1, area, { withMedian: true });
    assert.equal(s.pixels, 5);  // NaN, negative and beyond 1e288 are left out
    close(s.mean, 85 / 5, 1e-15);
    close(s.logmean, 8, 1e-12);  // exp(mean(ln 1, ln 4, ln 16, ln 64)) = 2^3
    assert.equal(s.median, 4);
    const excluded = math.summarise(luminance, 8, 1, area, { excludeAbove: 16, withMedian: true });
    assert.equal(excluded.pixels, 3);
    assert.equal(excluded.median, 1);
    const even = math.summarise(new Float64Array([1, 2, 3, 10]), 4, 1, { region: null }, { withMedian: true });
    assert.equal(even.median, 2.5);
  });

  test("the fovea holds exactly the pixels within half its angle, as a brute-force search finds them", () => {
    const view = { type: "v", horizontal_degrees: 40, vertical_degrees: 28, shift: 0, lift: 0 };
    const width = 120, height = 80, degrees = 5;
    const points = [{ x: 30, y: 20 }, { x: 33.4, y: 22.2 }, { x: 119, y: 79 }];
    const area = math.fovealArea(view, width, height, points, degrees);
    const cosHalf = Math.cos((degrees / 2) * Math.PI / 180);
    // Independent rays: the perspective image plane at distance 1.
    const ray = (x, y) => {
      const u = (x + 0.5) / width - 0.5, v = 0.5 - (y + 0.5) / height;
      const d = [u * 2 * Math.tan(20 * Math.PI / 180), v * 2 * Math.tan(14 * Math.PI / 180), 1];
      const l = Math.hypot(...d);
      return d.map((c) => c / l);
    };
    let expected = 0;
    for (let y = 0; y < height; ++y)
      for (let x = 0; x < width; ++x) {
        const inside = points.some((p) => {
          const a = ray(x, y), b = ray(p.x, p.y);
          return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] >= cosHalf;
        });
        const spans = area.spans.get(y) ?? [];
        const found = spans.some(([b, e]) => x >= b && x < e);
        assert.equal(found, inside, `pixel ${x},${y}`);
        expected += inside ? 1 : 0;
      }
    assert.equal(area.count, expected);
    assert.ok(expected > 100);
  });

  test("a fisheye's corners have no ray; a fovea narrower than a pixel keeps its pixel", () => {
    const fisheye = { type: "a", horizontal_degrees: 180, vertical_degrees: 180, shift: 0, lift: 0 };
    assert.equal(math.viewRay(fisheye, 100, 100, 0, 0), null);
    assert.deepEqual(math.viewRay(fisheye, 101, 101, 50, 50), [0, 0, 1]);
    const view = { type: "v", horizontal_degrees: 40, vertical_degrees: 30, shift: 0, lift: 0 };
    const tiny = math.fovealArea(view, 64, 48, [{ x: 10, y: 7 }], 0.01);
    assert.equal(tiny.count, 1);
    assert.deepEqual(tiny.spans.get(7), [[10, 11]]);
  });
});

// The histogram operator's math against the values tests/core/histogram_test.cpp
// checks the library's with (worked by hand there).
describe("viewer_math: the histogram operator", () => {
  // Samples at chosen bins over [1, 1e4] cd/m², 100 bins, the extremes fixing the range.
  const samplesWithBins = (perBin) => {
    const step = Math.log(1e4) / 100;
    const samples = [];
    perBin.forEach((count, bin) => { for (let i = 0; i < count; ++i) samples.push(Math.exp((bin + 0.5) * step)); });
    samples[0] = 1;
    samples[samples.length - 1] = 1e4;
    return samples;
  };
  const handWorked = () => {
    const bins = new Array(100).fill(5);
    bins[0] = 505;
    return bins;
  };

  test("the linear ceiling's iteration as worked by hand: two passes, bin 0 trimmed to 10.3", () => {
    const curve = math.histogramToneCurve(samplesWithBins(handWorked()), null,
                                          { ldmin: 1, ldmax: 100, ceiling: "linear" });
    assert.equal(curve.compressed, true);
    assert.equal(curve.passes, 2);
    close(curve.adjusted[0], 10.3, 1e-10);
    assert.equal(curve.adjusted[1], 5);
    assert.equal(curve.counts[0], 505);
    assert.equal(curve.logDisplay.length, 101);
    const total = 505.3;
    close(Math.exp(curve.logDisplay[0]), 1, 1e-12);
    close(Math.exp(curve.logDisplay[1]), Math.pow(100, 10.3 / total), 1e-9);
    close(Math.exp(curve.logDisplay[50]), Math.pow(100, (10.3 + 49 * 5) / total), 1e-9);
    close(Math.exp(curve.logDisplay[100]), 100, 1e-12);
    close(math.worldLuminance(curve, 50), 100, 1e-12);
    const mid = Math.exp((Math.log(1e4) * 50.5) / 100);
    close(Math.log(math.toneCurveDisplay(curve, mid)), (curve.logDisplay[50] + curve.logDisplay[51]) / 2, 1e-12);
    close(math.toneCurveDisplay(curve, 0.5), 0.5, 1e-12);  // proportional below the samples
    close(math.toneCurveDisplay(curve, 2e4), 100, 1e-12);  // Ldmax above them
    assert.equal(math.toneCurveDisplay(curve, 0), 0);
  });

  test("the human ceiling: the linear one on the Weber line, another one in dim light", () => {
    const bright = samplesWithBins(handWorked()).map((l) => l * 100);
    const human = math.histogramToneCurve(bright, null, { ldmin: 100, ldmax: 10000, ceiling: "human" });
    assert.equal(human.passes, 2);
    close(human.adjusted[0], 10.3, 1e-6);
    close(Math.exp(human.logDisplay[1]), 100 * Math.pow(100, 10.3 / 505.3), 1e-6);
    const dim = samplesWithBins(handWorked()).map((l) => l * 1e-4);
    const dimHuman = math.histogramToneCurve(dim, null, { ldmin: 1, ldmax: 100, ceiling: "human" });
    const dimLinear = math.histogramToneCurve(dim, null, { ldmin: 1, ldmax: 100, ceiling: "linear" });
    assert.notDeepEqual(dimHuman.adjusted, dimLinear.adjusted);
    close(math.humanThreshold(1e-5), Math.pow(10, -2.86), 1e-12);
    close(math.humanThreshold(100), Math.pow(10, 0.745), 1e-9);
  });

  test("a range that fits the display takes Ward's factor; weights count as samples", () => {
    const fits = Array.from({ length: 400 }, (_, i) => 10 * Math.pow(10, i / 399));
    assert.equal(math.histogramToneCurve(fits, null, { ldmin: 1, ldmax: 100, ceiling: "human" }).compressed, false);
    const peaked = new Array(990).fill(1);
    for (let bin = 10; bin < 100; bin += 10) peaked.push(Math.exp(((bin + 0.5) * Math.log(200)) / 100));
    peaked.push(200);
    const fallback = math.histogramToneCurve(peaked, null, { ldmin: 1, ldmax: 100, ceiling: "linear" });
    assert.equal(fallback.compressed, false);
    assert.equal(fallback.passes, 1);
    close(fallback.adjusted[0], (1000 * Math.log(200)) / 100 / Math.log(100), 1e-9);
    const factors = math.operatorFactors("histogram", { lwa: 12, ldmax: 100, lda: 50, ldmin: 1, ceiling: "human",
                                                        foveal: Float64Array.from(fits) });
    assert.equal(factors.m, math.wardMultiplier(12, 50));
    assert.equal(factors.curve, null);
    assert.equal(factors.factors.compressed, 0);
    assert.equal(factors.factors.samples, 400);
    const bins = handWorked();
    bins[0] = 1;
    const samples = samplesWithBins(bins);
    const weights = samples.map((_, i) => (i === 0 ? 505 : 1));
    const weighted = math.histogramToneCurve(samples, weights, { ldmin: 1, ldmax: 100, ceiling: "linear" });
    close(weighted.adjusted[0], 10.3, 1e-10);
  });

  test("m is the curve's level at Lwa; the table's gain follows the curve, the pixels take it", () => {
    const bins = handWorked();
    bins[70] = 300;
    const foveal = Float64Array.from(samplesWithBins(bins));
    const factors = math.operatorFactors("histogram", { lwa: 37, ldmax: 100, lda: 50, ldmin: 1, ceiling: "human",
                                                        foveal });
    assert.equal(factors.factors.compressed, 1);
    close(factors.m, math.toneCurveDisplay(factors.curve, 37) / 37, 1e-15);
    const table = math.toneCurveTable(factors.curve);
    for (let lw = 0.3; lw < 3e4; lw *= 1.0137) {
      const expected = math.toneCurveDisplay(factors.curve, lw);
      close(table.gain(lw) * lw, expected, 2e-4);
    }
    close(table.gain(0), math.toneCurveDisplay(factors.curve, 0.5) / 0.5, 1e-9);
    assert.ok(Number.isFinite(table.gain(Infinity)));
    // One grey and one coloured pixel: scaled by gain / m, colour ratios kept, rounded to float.
    const stored = new Float32Array([40, 40, 40, 900, 300, 30]);
    const luminance = new Float64Array([40, 0.2 * 900 + 0.7 * 300 + 0.1 * 30]);
    const out = math.applyToneCurve(stored, luminance, table, factors.m, new Float32Array(6));
    for (let j = 0; j < 6; ++j) {
      const i = Math.floor(j / 3);
      assert.equal(out[j], Math.fround((stored[j] * table.gain(luminance[i])) / factors.m));
    }
    close(out[3] / out[4], 3, 1e-6);
  });

  test("foveal samples: one-degree cells, each the mean of its pixels that hold data", () => {
    const view = { type: "v", horizontal_degrees: 5, vertical_degrees: 2.5, shift: 0, lift: 0 };
    assert.deepEqual(math.fovealGrid(view, 20, 7), { columns: 5, rows: 3 });
    assert.deepEqual(math.fovealGrid({ ...view, horizontal_degrees: 40 }, 20, 7), { columns: 20, rows: 3 });
    assert.throws(() => math.fovealGrid({ ...view, type: "l" }, 20, 7), /parallel/);
    const width = 20, height = 7;
    const luminance = Float64Array.from({ length: width * height }, (_, i) => (i % 13 === 5 ? NaN : 1 + (i % 17)));
    const mask = Uint8Array.from({ length: width * height }, (_, i) => (i % 11 === 0 ? 0 : 1));
    const region = { x: 1, y: 0, width: 18, height: 7 };
    const image = math.fovealImage(luminance, width, height, view, { region, mask });
    for (let row = 0; row < 3; ++row)
      for (let column = 0; column < 5; ++column) {
        let sum = 0, count = 0;
        for (let y = 0; y < height; ++y)
          for (let x = 0; x < width; ++x) {
            const i = y * width + x;
            if (Math.floor((x * 5) / width) !== column || Math.floor((y * 3) / height) !== row) continue;
            if (x < 1 || x >= 19 || !mask[i] || !(luminance[i] >= 0)) continue;
            sum += luminance[i];
            ++count;
          }
        close(image.luminance[row * 5 + column], sum / count, 1e-15);
      }
    // The ceiling's pixels: every positive pixel that holds data, by cell and
    // a 32nd of an octave (the top 14 bits of its float).
    const cell = (x, y) => Math.floor((y * 3) / height) * 5 + Math.floor((x * 5) / width);
    const expected = Array.from({ length: 15 }, () => new Map());
    for (let y = 0; y < height; ++y)
      for (let x = 1; x < 19; ++x) {
        const l = luminance[y * width + x];
        if (!mask[y * width + x] || !(l > 0)) continue;
        const counts = expected[cell(x, y)], bin = math.samplePixelBin(l);
        counts.set(bin, (counts.get(bin) ?? 0) + 1);
      }
    const { first, bins, counts } = image.pixels;
    assert.equal(first.length, 16);
    for (let c = 0; c < 15; ++c) {
      const got = [];
      for (let k = first[c]; k < first[c + 1]; ++k) got.push([bins[k], counts[k]]);
      assert.deepEqual(got, [...expected[c]].sort((a, b) => a[0] - b[0]), `cell ${c}`);
    }
  });

  test("pixel bins: 32nds of an octave, as SamplePixels' (tests/core/histogram_test.cpp)", () => {
    for (let b = 0; b < math.SAMPLE_PIXEL_BINS; ++b) {
      assert.equal(math.samplePixelBin(math.samplePixelEdge(b)), b);
      if (b + 32 <= math.SAMPLE_PIXEL_BINS) assert.equal(math.samplePixelEdge(b + 32), 2 * math.samplePixelEdge(b));
    }
    assert.equal(math.samplePixelBin(1.03125), math.samplePixelBin(1) + 1);
    assert.equal(math.samplePixelBin(1e-30), 0);
    assert.equal(math.samplePixelBin(1e30), math.SAMPLE_PIXEL_BINS - 1);
  });
});

// The ceiling where the pixels lie, as tests/core/histogram_test.cpp checks
// the library's: 5 samples a bin over 1 .. 1e4 cd/m², 100 at bin 20, each
// sample's 100 pixels at its own luminance.
describe("viewer_math: the ceiling at the cells", () => {
  const step = Math.log(1e4) / 100;
  const centre = (bin) => Math.exp((bin + 0.5) * step);
  const samples = [];
  for (let bin = 0; bin < 100; ++bin) for (let i = 0; i < (bin === 20 ? 100 : 5); ++i) samples.push(centre(bin));
  samples[0] = 1;
  samples[samples.length - 1] = 1e4;
  // fovealImage's form: sample i's bins[first[i] .. first[i + 1]), by bin.
  const pixelsOf = (extra = []) => {
    const first = new Int32Array(samples.length + 1), bins = [], counts = [];
    samples.forEach((l, i) => {
      const own = new Map([[math.samplePixelBin(l), 100]]);
      for (const [sample, e, n] of extra)
        if (sample === i) own.set(math.samplePixelBin(e), (own.get(math.samplePixelBin(e)) ?? 0) + n);
      for (const [bin, n] of [...own].sort((a, b) => a[0] - b[0])) {
        bins.push(bin);
        counts.push(n);
      }
      first[i + 1] = bins.length;
    });
    return { first, bins, counts };
  };
  const settings = { ldmin: 1, ldmax: 100, ceiling: "human" };
  const bright = 5 * 90 + 95;  // the first sample of bin 90
  const slope = (curve, k) => (Math.exp(curve.logDisplay[k + 1]) - Math.exp(curve.logDisplay[k])) /
    (math.worldLuminance(curve, k + 1) - math.worldLuminance(curve, k));

  test("pixels at their own sample's luminance keep pcond's curve", () => {
    const pcond = math.histogramToneCurve(samples, null, settings);
    const own = math.histogramToneCurve(samples, null, settings, pixelsOf());
    assert.deepEqual(own.logDisplay, pcond.logDisplay);
    assert.equal(own.ceilingAtCells, true);
    assert.equal(pcond.ceilingAtCells, false);
  });

  test("a bright cell's dark pixels take its threshold ratio; under 2.5 % of a bin's are set aside", () => {
    const pcond = math.histogramToneCurve(samples, null, settings);
    const cells = math.histogramToneCurve(samples, null, settings, pixelsOf([[bright, centre(20), 3000]]));
    const ratio90 = math.humanThreshold(math.toneCurveDisplay(cells, centre(90))) / math.humanThreshold(centre(90));
    assert.ok(slope(cells, 20) < 1.05 * ratio90 && slope(cells, 20) > 0.5 * ratio90, `${slope(cells, 20)}`);
    assert.ok(cells.adjusted[20] < pcond.adjusted[20]);
    const few = math.histogramToneCurve(samples, null, settings, pixelsOf([[bright, centre(20), 250]]));
    assert.deepEqual(few.logDisplay, pcond.logDisplay);
    const factors = math.operatorFactors("histogram", { lwa: 37, ldmax: 100, lda: 50, ldmin: 1, ceiling: "human",
                                                        foveal: Float64Array.from(samples),
                                                        fovealPixels: pixelsOf([[bright, centre(20), 3000]]) });
    assert.equal(factors.factors.ceiling_at_cells, 1);
    assert.deepEqual(factors.curve.logDisplay, cells.logDisplay);
  });
});

describe("viewer_command", () => {
  test("quotes words for the shell and scales page pixels to the full picture", () => {
    assert.equal(shellWord("a/b.hdr"), "a/b.hdr");
    assert.equal(shellWord("it's here.hdr"), "'it'\\''s here.hdr'");
    assert.equal(shellWord("1,2;3,4"), "'1,2;3,4'");
    assert.equal(fullCoordinate(10, 1), 10);
    assert.equal(fullCoordinate(10, 2), 20.5);
    assert.equal(fullCoordinate(0, 3), 1);
    assert.deepEqual(fullRegion({ x: 3, y: 1, width: 2, height: 2 }, 4, 18, 10), { x: 12, y: 4, width: 6, height: 6 });
    const text = commandLine({ input: "my room.hdr", factor: 2, width: 100, height: 50, kept: ["--scale", "2"],
                               method: "ward", ldmax: 100, lda: null, adapt: "fixed", fixedLuminance: 30,
                               fixations: [{ x: 1, y: 2 }], region: null, foveaDegrees: 1, encode: "srgb",
                               clip: "channel" });
    assert.equal(text, "wardtone 'my room.hdr' -o 'my room.png' --scale 2 --method ward --ldmax 100 --adapt 30 " +
                       "--fixation 2.5,4.5 --fovea 1 --encode srgb --clip channel");
    const shown = commandLine({ input: "a.hdr", factor: 1, width: 8, height: 8, kept: [], method: "mean", ldmax: 80,
                                lda: 20, adapt: "median", fixedLuminance: 0, fixations: [],
                                region: { x: 1, y: 2, width: 3, height: 4 }, foveaDegrees: 1, encode: "gamma=2.2",
                                clip: "hue", show: "visibility" });
    assert.equal(shown, "wardtone a.hdr -o a.png --method mean --ldmax 80 --lda 20 --adapt median --region 1,2,3,4 " +
                        "--encode gamma=2.2 --clip hue --visibility a-visibility.png");
    const histogram = { input: "a.hdr", factor: 1, width: 8, height: 8, kept: [], method: "histogram", ldmax: 100,
                        lda: null, adapt: "mean", fixedLuminance: 0, fixations: [], region: null, foveaDegrees: 1,
                        encode: "srgb", clip: "channel", ldmin: null, ceiling: "human" };
    assert.equal(commandLine(histogram), "wardtone a.hdr -o a.png --method histogram --ldmax 100 --adapt mean " +
                                         "--encode srgb --clip channel");
    assert.equal(commandLine({ ...histogram, ldmin: 0.5, ceiling: "linear" }),
                 "wardtone a.hdr -o a.png --method histogram --ldmax 100 --adapt mean --ldmin 0.5 --ceiling linear " +
                 "--encode srgb --clip channel");
    // The operator's own clipping is no --clip at all.
    assert.equal(commandLine({ ...histogram, clip: "method" }),
                 "wardtone a.hdr -o a.png --method histogram --ldmax 100 --adapt mean --encode srgb");
    // Another method leaves them out: they change nothing there.
    assert.equal(commandLine({ ...histogram, method: "ward", ldmin: 0.5, ceiling: "linear" }),
                 "wardtone a.hdr -o a.png --method ward --ldmax 100 --adapt mean --encode srgb --clip channel");
  });
});

describe("viewer_picture", () => {
  test("decodes Radiance's RGBE: (m + 0.5) 2^(e - 136), zero exponent black", () => {
    assert.deepEqual(Array.from(decodeRgbe(new Uint8Array([128, 64, 32, 129, 200, 200, 200, 0]))),
                     [128.5 / 128, 64.5 / 128, 32.5 / 128, 0, 0, 0]);
  });

  test("reads the page's byte planes of little-endian floats back", async () => {
    const values = new Float32Array([1.5, -2, 3e-20, 65504, 0, 7]);
    const bytes = new Uint8Array(values.buffer);  // little-endian on every machine Node runs the tests on
    const planes = new Uint8Array(bytes.length);
    const samples = values.length;
    for (let i = 0; i < samples; ++i) for (let p = 0; p < 4; ++p) planes[p * samples + i] = bytes[4 * i + p];
    const base64 = zlib.deflateSync(planes).toString("base64");
    assert.deepEqual(Array.from(await decodePicture(base64, "float32")), Array.from(values));
  });
});
