// SPDX-License-Identifier: MIT
// The viewer page's interface: reads the page's data and picture, maps the
// picture with viewer_math.js whenever a setting or the fixation changes,
// and keeps the readouts, the overlay and the command line in step.
import * as math from "./viewer_math.js";
import { decodePicture } from "./viewer_picture.js";
import { commandLine, fullCoordinate } from "./viewer_command.js";
import { falseColourMap, paletteIndex, visibilityMap } from "./viewer_views.js";

const $ = (id) => document.getElementById(id);
const data = JSON.parse($("wardtone-data").textContent);
const width = data.page_width, height = data.page_height, factor = data.factor;
const view = data.view;
const settings = data.settings;

const stored = await decodePicture($("wardtone-picture").textContent, data.encoding);
const luminance = math.luminances(stored, data.luminance_weights);
let scotopic = null;  // computed the first time an operator needs the rods
const scotopicValues = () =>
  (scotopic ??= math.scotopicLuminances(stored, data.to_xyz, luminance, settings.exclude_above));

// A fisheye's image circle: pixels without a viewing ray take no part.
let circle = null;
if (view.type === "a" || view.type === "h") {
  circle = new Uint8Array(width * height);
  for (let y = 0; y < height; ++y)
    for (let x = 0; x < width; ++x) circle[y * width + x] = math.viewRay(view, width, height, x, y) ? 1 : 0;
}

const toPage = (coordinate) => (coordinate - (factor - 1) / 2) / factor;
const pageRegion = (r) =>
  r && { x: Math.floor(r.x / factor), y: Math.floor(r.y / factor),
         width: Math.ceil((r.x + r.width) / factor) - Math.floor(r.x / factor),
         height: Math.ceil((r.y + r.height) / factor) - Math.floor(r.y / factor) };
const dataWindow = pageRegion(data.data_window);
// The histogram's foveal samples: made the first time it is chosen; they
// depend on the picture and its view alone.
let foveal = null;
const fovealSamples = () =>
  (foveal ??= math.fovealImage(luminance, width, height, view, { region: dataWindow, mask: circle }));

const state = {
  method: settings.method,
  ldmax: settings.ldmax,
  lda: settings.lda,
  adapt: settings.adapt,
  fixed: settings.fixed_luminance,
  fovea: settings.fovea_degrees,
  encode: settings.encode,
  clip: settings.clip,
  ldmin: settings.ldmin,  // null: Ldmax / 100
  ceiling: settings.ceiling,
  fixations: settings.fixations.map(([x, y]) => ({ x: toPage(x), y: toPage(y) })),
  region: pageRegion(settings.region),
  cursor: null,
  show: "display",  // or "falsecolour", "visibility"
};

const intersect = (a, b) => {
  const x = Math.max(a.x, b.x), y = Math.max(a.y, b.y);
  const x1 = Math.min(a.x + a.width, b.x + b.width), y1 = Math.min(a.y + a.height, b.y + b.height);
  return { x, y, width: Math.max(0, x1 - x), height: Math.max(0, y1 - y) };
};
const whole = { x: 0, y: 0, width, height };

// The adaptation area as resolve_adaptation_area makes it.
function adaptationArea(fixations, region) {
  let rect = region ?? whole;
  if (dataWindow) rect = intersect(rect, dataWindow);
  const fovea = fixations.length > 0 ? math.fovealArea(view, width, height, fixations, state.fovea) : null;
  if (fovea) rect = intersect(rect, fovea.bounds);
  return { region: rect, fovea, mask: circle };
}

// The operator's mapping for the current state (what analyse() returns).
function currentMapping() {
  const area = adaptationArea(state.fixations, state.region);
  const withMedian = state.adapt === "median";
  const summary = math.summarise(luminance, width, height, area, { excludeAbove: settings.exclude_above, withMedian });
  const lwa = math.worldAdaptation(state.adapt, state.fixed, summary);
  let lwaScotopic = null;
  if (math.needsScotopic(state.method)) {
    const rods = math.summarise(scotopicValues(), width, height, area, { withMedian });
    lwaScotopic = math.rodAdaptation(state.adapt, state.fixed, summary, rods);
  }
  const ldmax = state.ldmax, lda = state.lda ?? ldmax / 2;
  const histogram = math.needsFovealSamples(state.method)
    ? { ldmin: state.ldmin ?? ldmax / 100, ceiling: state.ceiling, foveal: fovealSamples().luminance,
        fovealPixels: fovealSamples().pixels } : {};
  if (histogram.ldmin !== undefined && !(histogram.ldmin < ldmax))
    throw new Error(`Ldmin must lie below Ldmax (${ldmax} cd/m\u00b2), not ${histogram.ldmin}`);
  const factors = math.operatorFactors(state.method, { lwa, lwaScotopic, ldmax, lda, ...histogram });
  return { area, summary, lwa, ldmax, lda, m: factors.m, n: factors.m / ldmax, rodScale: factors.rodM / ldmax,
           factors: factors.factors, curve: factors.curve ?? null };
}

const picture = $("picture"), overlay = $("overlay");
picture.width = overlay.width = width;
picture.height = overlay.height = height;
const context = picture.getContext("2d");
const overlayContext = overlay.getContext("2d");
const image = context.createImageData(width, height);
const quantisers = new Map();
const quantiser = (name) => {
  if (!quantisers.has(name)) quantisers.set(name, math.makeQuantiser(name));
  return quantisers.get(name);
};

const figure = (id, value) => {
  const element = $(id);
  element.dataset.value = String(value);
  element.textContent = Number.isFinite(value) ? Number(value.toPrecision(6)).toString() : String(value);
};

let current = null;
let linear = null, codes = null;  // the visibility view's display values and codes, made when first shown
let curved = null;  // the stored values through the histogram's curve, and the settings it was made for

const swatch = ([r, g, b]) => {
  const element = document.createElement("span");
  element.className = "swatch";
  element.style.background = `rgb(${r}, ${g}, ${b})`;
  return element;
};
function showLegend() {
  const legend = $("legend");
  const list = document.createElement("ul");
  if (state.show === "falsecolour") {
    $("legend-title").textContent = "False colour, cd/m\u00b2";
    const { palette } = data.false_colour;
    for (const { value, label } of [...data.false_colour.legend].reverse()) {
      const item = document.createElement("li");
      item.append(swatch(palette[paletteIndex(value, data.false_colour)]), label);
      list.append(item);
    }
  } else if (state.show === "visibility") {
    $("legend-title").textContent = "Visibility of detail";
    const { counts, pixels } = current.visibility;
    for (const { key, label, colour } of data.visibility.classes) {
      const item = document.createElement("li");
      item.dataset.key = key;
      item.dataset.fraction = String(pixels > 0 ? counts[key] / pixels : 0);
      item.append(swatch(colour ?? [40, 40, 40]), `${(100 * Number(item.dataset.fraction)).toFixed(1)} % ${label}`);
      list.append(item);
    }
  } else {
    $("legend-title").textContent = "Legend";
    const item = document.createElement("li");
    item.textContent = "The display image. Show false colour or visibility for theirs.";
    list.append(item);
  }
  legend.replaceChildren(list);
}

function remap() {
  const start = performance.now();
  try {
    current = currentMapping();
  } catch (error) {
    $("factors").textContent = String(error.message ?? error);
    return;
  }
  const analysed = performance.now();
  // A curve scales each pixel by curve(Lw) / (m Lw) before the display
  // mapping, as the library's PixelAdjustment does; a single factor maps the
  // stored values as they are. The curve depends on the display's range and
  // the ceiling alone, so the scaled values are kept for them and the m that
  // a fixation changes goes into n: a click re-maps as fast as under a
  // single factor (the rounding to float differs by a part in 10^7).
  let pixels = stored, n = current.n;
  if (current.curve && current.m > 0) {
    const key = `${current.factors.Ldmin} ${current.ldmax} ${state.ceiling}`;
    if (curved?.key !== key) {
      curved ??= { values: new Float32Array(stored.length) };
      math.applyToneCurve(stored, luminance, math.toneCurveTable(current.curve), 1, curved.values);
      curved.key = key;
    }
    pixels = curved.values;
    n = current.n / current.m;
  }
  // "method" (no --clip): the histogram's compressing curve desaturates,
  // every other mapping clips per channel (OperatorFactors::clip).
  const clip = state.clip === "method" ? (current.curve ? "desaturate" : "channel") : state.clip;
  const displayMapping = { toDisplay: data.to_display, toXyz: data.to_xyz, n, rodScale: current.rodScale,
                           clip, displayWeights: data.visibility.display_weights };
  if (state.show === "falsecolour") {
    falseColourMap(luminance, data.false_colour, image.data);
  } else if (state.show === "visibility") {
    linear ??= new Float32Array(width * height * 3);
    codes ??= new Uint8ClampedArray(width * height * 4);
    math.mapPixels(pixels, displayMapping, quantiser(state.encode), codes, linear);
    current.visibility = visibilityMap({ width, height, luminance, linear, codes,
                                         mapping: { ldmax: current.ldmax, lda: current.lda, lwa: current.lwa,
                                                    clip, desaturate: math.desaturate },
                                         visibility: data.visibility, transfer: math.transferFunction(state.encode),
                                         quantiser: quantiser("srgb"), area: dataWindow, mask: circle, out: image.data,
                                         thresholds: current.curve ? cellThresholds() : null });
  } else {
    math.mapPixels(pixels, displayMapping, quantiser(state.encode), image.data);
  }
  const mapped = performance.now();
  context.putImageData(image, 0, 0);
  const elapsed = performance.now() - start;
  // Where the time goes, for bench/viewer/remap_bench.mjs.
  current.timing = { statistics: analysed - start, pixels: mapped - analysed, canvas: start + elapsed - mapped };
  showLegend();
  figure("lwa", current.lwa);
  figure("m", current.m);
  figure("n", current.n);
  figure("remap-ms", Math.round(elapsed * 10) / 10);
  $("factors").textContent = Object.entries(current.factors)
    .map(([name, value]) => `${name} = ${Number(value.toPrecision(6))}`).join(", ");
  $("area").textContent = $("area").title = describeArea();
  drawOverlay();
  updateCommand();
  document.body.dataset.remaps = String(Number(document.body.dataset.remaps ?? 0) + 1);
}

// Under a curve the eye adapts where it looks (the library's
// VisibilityAnalyser): each foveal cell's thresholds at its luminance and at
// what the curve shows of it, by the threshold the ceiling was built with.
function cellThresholds() {
  const { columns, rows, luminance: cells } = fovealSamples();
  const threshold = state.ceiling === "human" ? math.humanThreshold : math.blackwellThreshold;
  const worldDefault = math.blackwellThreshold(current.lwa), displayDefault = math.blackwellThreshold(current.lda);
  const world = new Float64Array(cells.length), display = new Float64Array(cells.length);
  cells.forEach((la, cell) => {
    const usable = la >= 0 && Number.isFinite(la);
    world[cell] = usable ? threshold(la) : worldDefault;
    display[cell] = usable ? threshold(math.toneCurveDisplay(current.curve, la)) : displayDefault;
  });
  return { columns, rows, world, display };
}

function describeArea() {
  const full = (p) => `${fullCoordinate(p.x, factor)},${fullCoordinate(p.y, factor)}`;
  if (state.fixations.length > 0)
    return `fovea of ${state.fovea}\u00b0 at ${state.fixations.map(full).join("; ")} (${current.area.fovea.count} px)`;
  if (state.region) return `area ${state.region.x * factor},${state.region.y * factor}, ` +
    `${state.region.width * factor}\u00d7${state.region.height * factor}`;
  return "whole picture";
}

function drawOverlay(dragRect = null) {
  overlayContext.clearRect(0, 0, width, height);
  if (current?.area.fovea) {
    overlayContext.fillStyle = "rgba(0, 160, 255, 0.35)";
    for (const [y, spans] of current.area.fovea.spans)
      for (const [begin, end] of spans) overlayContext.fillRect(begin, y, end - begin, 1);
    overlayContext.fillStyle = "rgba(255, 60, 0, 0.9)";
    for (const point of state.fixations) overlayContext.fillRect(Math.round(point.x), Math.round(point.y), 1, 1);
  }
  if (keyboardCursor && state.cursor) {
    overlayContext.strokeStyle = "rgba(255, 255, 0, 0.95)";
    overlayContext.lineWidth = 0.25;
    overlayContext.strokeRect(state.cursor.x - 0.5, state.cursor.y - 0.5, 2, 2);
  }
  const rect = dragRect ?? (state.fixations.length === 0 ? state.region : null);
  if (rect) {
    overlayContext.strokeStyle = "rgba(0, 160, 255, 0.9)";
    overlayContext.lineWidth = Math.max(1, Math.ceil(1 / zoom.scale));
    overlayContext.strokeRect(rect.x + 0.5, rect.y + 0.5, rect.width - 1, rect.height - 1);
  }
}

function commandState() {
  return { input: data.input, factor, width: data.width, height: data.height, kept: data.kept_arguments,
           method: state.method, ldmax: state.ldmax, lda: state.lda, adapt: state.adapt,
           fixedLuminance: state.fixed, fixations: state.fixations, region: state.region,
           foveaDegrees: state.fovea, encode: state.encode, clip: state.clip, show: state.show,
           ldmin: state.ldmin, ceiling: state.ceiling };
}
const updateCommand = () => { $("command").textContent = commandLine(commandState()); };

// The probe: the pixel under the cursor and the foveal mean around it.
function probe() {
  const cursor = state.cursor;
  if (!cursor) return;
  const i = cursor.y * width + cursor.x;
  $("probe-pixel").textContent = `${fullCoordinate(cursor.x, factor)}, ${fullCoordinate(cursor.y, factor)}`;
  figure("probe-l", luminance[i]);
  try {
    const area = adaptationArea([cursor], null);
    figure("probe-fovea", math.summarise(luminance, width, height, area,
                                         { excludeAbove: settings.exclude_above }).mean);
  } catch {
    $("probe-fovea").textContent = "\u2013";
  }
}

function addReading() {
  const cursor = state.cursor;
  if (!cursor) return;
  const item = document.createElement("li");
  const value = luminance[cursor.y * width + cursor.x];
  item.dataset.value = String(value);
  item.textContent = `${fullCoordinate(cursor.x, factor)}, ${fullCoordinate(cursor.y, factor)}: ` +
    `${Number(value.toPrecision(6))} cd/m\u00b2`;
  $("readings").append(item);
  item.scrollIntoView({ block: "nearest" });
}

// Zoom and pan: a CSS transform of the stage, so the layout never changes.
const viewport = $("viewport"), stage = $("stage");
const zoom = { scale: 1, x: 0, y: 0 };
const applyZoom = () => { stage.style.transform = `translate(${zoom.x}px, ${zoom.y}px) scale(${zoom.scale})`; };
function fit() {
  const box = viewport.getBoundingClientRect();
  zoom.scale = Math.min(box.width / width, box.height / height);
  zoom.x = (box.width - width * zoom.scale) / 2;
  zoom.y = (box.height - height * zoom.scale) / 2;
  applyZoom();
}
function zoomAt(scale, clientX, clientY) {
  const box = viewport.getBoundingClientRect();
  const px = clientX - box.left, py = clientY - box.top;
  const next = Math.min(64, Math.max(1 / 64, scale));
  zoom.x = px - ((px - zoom.x) * next) / zoom.scale;
  zoom.y = py - ((py - zoom.y) * next) / zoom.scale;
  zoom.scale = next;
  applyZoom();
}
function actualSize() {
  const box = viewport.getBoundingClientRect();
  zoomAt(1 / window.devicePixelRatio, box.left + box.width / 2, box.top + box.height / 2);
}

function pixelAt(event) {
  const box = picture.getBoundingClientRect();
  const x = Math.floor(((event.clientX - box.left) / box.width) * width);
  const y = Math.floor(((event.clientY - box.top) / box.height) * height);
  return x >= 0 && x < width && y >= 0 && y < height ? { x, y } : null;
}

function fixate(point, add) {
  if (!point) return;
  state.region = null;
  state.fixations = add ? [...state.fixations, point] : [point];
  remap();
}

let press = null;
let keyboardCursor = false;  // the cursor is drawn only when the keys move it
viewport.addEventListener("pointerdown", (event) => {
  viewport.focus({ preventScroll: true });
  const pan = event.button === 1 || (event.button === 0 && event.altKey);
  press = { pan, x: event.clientX, y: event.clientY, pixel: pixelAt(event), moved: false, zoomX: zoom.x, zoomY: zoom.y };
  viewport.setPointerCapture(event.pointerId);
  event.preventDefault();
});
viewport.addEventListener("pointermove", (event) => {
  const pixel = pixelAt(event);
  if (pixel) {
    state.cursor = pixel;
    keyboardCursor = false;
    probe();
  }
  if (!press) return;
  if (Math.hypot(event.clientX - press.x, event.clientY - press.y) > 3) press.moved = true;
  if (press.pan) {
    zoom.x = press.zoomX + event.clientX - press.x;
    zoom.y = press.zoomY + event.clientY - press.y;
    applyZoom();
  } else if (press.moved && press.pixel && pixel) {
    drawOverlay(dragRectangle(press.pixel, pixel));
  }
});
const dragRectangle = (a, b) => ({ x: Math.min(a.x, b.x), y: Math.min(a.y, b.y),
                                   width: Math.abs(a.x - b.x) + 1, height: Math.abs(a.y - b.y) + 1 });
viewport.addEventListener("pointerup", (event) => {
  const done = press;
  press = null;
  if (!done || done.pan) return;
  const pixel = pixelAt(event);
  if (done.moved && done.pixel && pixel) {
    state.fixations = [];
    state.region = dragRectangle(done.pixel, pixel);
    remap();
  } else if (!done.moved) {
    fixate(done.pixel, event.shiftKey);
  }
});
viewport.addEventListener("wheel", (event) => {
  event.preventDefault();
  zoomAt(zoom.scale * Math.pow(2, -event.deltaY / 240), event.clientX, event.clientY);
}, { passive: false });

// ximage's keys where they make sense: @ exposes for visibility at the
// cursor (Ward's factor), = gives a plain exposure there (mean value), l
// reads the luminance.
document.addEventListener("keydown", (event) => {
  if (event.target instanceof HTMLInputElement || event.target instanceof HTMLSelectElement) return;
  // Ctrl and Cmd keys are the browser's (Ctrl + and Ctrl 0 zoom the page).
  if (event.ctrlKey || event.metaKey || event.altKey) return;
  const cursor = state.cursor ?? state.fixations[0] ?? null;
  const move = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1] }[event.key];
  if (move) {
    const step = event.shiftKey ? 10 : 1;
    const from = state.cursor ?? { x: width >> 1, y: height >> 1 };
    state.cursor = { x: Math.min(width - 1, Math.max(0, from.x + move[0] * step)),
                     y: Math.min(height - 1, Math.max(0, from.y + move[1] * step)) };
    probe();
    keyboardCursor = true;
    drawOverlay();
    event.preventDefault();
    return;
  }
  switch (event.key) {
    case "@": if (cursor) { setControl("method", "ward"); fixate({ x: Math.round(cursor.x), y: Math.round(cursor.y) }, false); } break;
    case "=": if (cursor) { setControl("method", "mean"); fixate({ x: Math.round(cursor.x), y: Math.round(cursor.y) }, false); } break;
    case "l": addReading(); break;
    case "Enter": case " ":
      // Elsewhere these keys press buttons and open the help.
      if (event.target !== viewport || !state.cursor) return;
      fixate(state.cursor, event.shiftKey);
      break;
    case "0": fit(); break;
    case "1": actualSize(); break;
    case "+": zoomAt(zoom.scale * 2, ...viewportCentre()); break;
    case "-": zoomAt(zoom.scale / 2, ...viewportCentre()); break;
    default: return;
  }
  event.preventDefault();
});
const viewportCentre = () => {
  const box = viewport.getBoundingClientRect();
  return [box.left + box.width / 2, box.top + box.height / 2];
};

// The controls, from the library's table of operators and the settings.
for (const { name, title } of data.methods) {
  const option = document.createElement("option");
  option.value = name;
  option.textContent = name;
  option.title = title;
  $("method").append(option);
}
if (![...$("encode").options].some((o) => o.value === state.encode)) {
  const option = document.createElement("option");
  option.value = option.textContent = state.encode;
  $("encode").append(option);
}
function setControl(id, value) {
  $(id).value = value;
  state[id] = value;
}
function showControls() {
  $("method").value = state.method;
  $("adapt").value = state.adapt;
  $("fixed").value = state.fixed;
  $("fixed").disabled = state.adapt !== "fixed";
  $("ldmax").value = state.ldmax;
  $("lda").value = state.lda ?? "";
  $("fovea").value = state.fovea;
  $("encode").value = state.encode;
  $("clip").value = state.clip;
  $("show").value = state.show;
}
$("controls").addEventListener("change", (event) => {
  const target = event.target;
  const positive = (text) => { const v = Number(text); return v > 0 && Number.isFinite(v) ? v : null; };
  switch (target.id) {
    case "method": case "adapt": case "encode": case "clip": case "show": state[target.id] = target.value; break;
    case "fixed": state.fixed = Number(target.value) >= 0 ? Number(target.value) : state.fixed; break;
    case "ldmax": state.ldmax = positive(target.value) ?? state.ldmax; break;
    case "lda": state.lda = target.value === "" ? null : positive(target.value) ?? state.lda; break;
    case "fovea": state.fovea = positive(target.value) !== null && Number(target.value) <= 180 ? Number(target.value) : state.fovea; break;
    default: return;
  }
  showControls();
  remap();
});
$("controls").addEventListener("submit", (event) => event.preventDefault());
$("whole").addEventListener("click", () => { state.fixations = []; state.region = null; remap(); });
$("fit").addEventListener("click", fit);
$("actual").addEventListener("click", actualSize);
$("copy").addEventListener("click", async () => {
  const text = $("command").textContent;
  try {
    await navigator.clipboard.writeText(text);
    $("copied").textContent = "copied";
  } catch {
    // file: pages may not reach the clipboard: select the text for the user.
    const range = document.createRange();
    range.selectNodeContents($("command"));
    getSelection().removeAllRanges();
    getSelection().addRange(range);
    $("copied").textContent = "selected";
  }
});
new ResizeObserver(() => fit()).observe(viewport);

// The library's warnings about the picture (relative units, a few light
// sources setting the mean...), as the command line prints them.
for (const warning of data.warnings) {
  const item = document.createElement("li");
  item.textContent = warning;
  $("warnings").append(item);
}
$("warnings").hidden = data.warnings.length === 0;

showControls();
fit();
remap();
// For tests and scripts: the state and a re-map on demand.
window.wardtoneViewer = { state, remap, mapping: () => current };
document.body.dataset.ready = "true";
