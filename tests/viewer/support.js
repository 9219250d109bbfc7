// SPDX-License-Identifier: MIT
// What the viewer's browser tests share: the program, the page, a headless
// Chromium with no network services, and decoders for the CLI's outputs
// written here (PPM and PNG through node:zlib) so that the page's pixels are
// compared with files the library wrote, not with the page's own code.
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import zlib from "node:zlib";
import puppeteer from "puppeteer-core";

export const wardtone = process.env.WARDTONE_BIN;
export const sample = process.env.WARDTONE_SAMPLE;
export const chromium = process.env.WARDTONE_CHROMIUM ?? "/usr/bin/chromium";
export const outDir = process.env.WARDTONE_TEST_OUT ?? fs.mkdtempSync(path.join(os.tmpdir(), "wardtone-viewer-"));
fs.mkdirSync(outDir, { recursive: true });

export function run(args, options = {}) {
  const result = spawnSync(wardtone, args, { encoding: "utf8", ...options });
  if (result.status !== 0) throw new Error(`wardtone ${args.join(" ")}: ${result.status}: ${result.stderr}`);
  return result;
}

// The CLI's report for `args` on the sample, its display image as PPM.
export function cliReport(args, ppm = path.join(outDir, "cli.ppm")) {
  const report = JSON.parse(run([sample, "-o", ppm, ...args, "--report", "-"]).stdout);
  return { report, image: readPpm(ppm) };
}

export function makePage(name, args = []) {
  const page = path.join(outDir, name);
  run(["view", sample, "-o", page, ...args]);
  return page;
}

export function readPpm(file) {
  const bytes = fs.readFileSync(file);
  // Netpbm: four fields apart by white space, comments from # to the end of a line.
  const space = (byte) => byte === 0x20 || (byte >= 0x09 && byte <= 0x0d);
  const fields = [];
  let at = 0;
  while (fields.length < 4) {
    while (space(bytes[at])) ++at;
    if (bytes[at] === 0x23) {
      while (bytes[at] !== 0x0a) ++at;
      continue;
    }
    let end = at;
    while (!space(bytes[end])) ++end;
    fields.push(bytes.toString("latin1", at, end));
    at = end;
  }
  if (fields[0] !== "P6" || fields[3] !== "255") throw new Error(`${file}: not an 8-bit P6 PPM`);
  const width = Number(fields[1]), height = Number(fields[2]);
  return { width, height, rgb: bytes.subarray(at + 1, at + 1 + width * height * 3) };
}

// 8-bit RGB PNGs, every filter type (ISO/IEC 15948 section 9).
export function readPng(file) {
  const bytes = fs.readFileSync(file);
  let offset = 8, width = 0, height = 0;
  const idat = [];
  while (offset < bytes.length) {
    const length = bytes.readUInt32BE(offset);
    const type = bytes.toString("latin1", offset + 4, offset + 8);
    const body = bytes.subarray(offset + 8, offset + 8 + length);
    if (type === "IHDR") {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      if (body[8] !== 8 || body[9] !== 2 || body[12] !== 0) throw new Error(`${file}: not 8-bit RGB, not interlaced`);
    } else if (type === "IDAT") idat.push(body);
    offset += 12 + length;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * 3;
  const rgb = new Uint8Array(stride * height);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; ++x) {
      const a = x >= 3 ? rgb[y * stride + x - 3] : 0;
      const b = y > 0 ? rgb[(y - 1) * stride + x] : 0;
      const c = x >= 3 && y > 0 ? rgb[(y - 1) * stride + x - 3] : 0;
      let predictor = 0;
      if (filter === 1) predictor = a;
      else if (filter === 2) predictor = b;
      else if (filter === 3) predictor = (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        predictor = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      rgb[y * stride + x] = (line[x] + predictor) & 0xff;
    }
  }
  return { width, height, rgb };
}

export async function launch() {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "wardtone-chromium-"));
  return puppeteer.launch({
    executablePath: chromium,
    headless: true,
    userDataDir: profile,
    args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
           "--disable-sync", "--no-first-run", "--disable-default-apps", `--user-data-dir=${profile}`],
  });
}

// The page loaded from its file URL, every request the page makes recorded
// (and any that is not the page itself or a data: URL refused), waiting
// until the first mapping is on the canvas.
export async function openViewer(browser, file, { width = 1280, height = 800, scale = 1 } = {}) {
  const page = await browser.newPage();
  const requests = [];
  const errors = [];
  page.on("pageerror", (error) => errors.push(error.message));
  await page.setRequestInterception(true);
  page.on("request", (request) => {
    requests.push(request.url());
    const url = request.url();
    if (url.startsWith("data:") || url === `file://${file}`) request.continue();
    else request.abort();
  });
  await page.setViewport({ width, height, deviceScaleFactor: scale });
  await page.goto(`file://${file}`);
  await page.waitForFunction(() => document.body.dataset.ready === "true", { timeout: 60000 });
  return { page, requests, errors };
}

// Client coordinates of the centre of page pixel (x, y) on the canvas.
export async function pixelPoint(page, x, y) {
  return page.evaluate((x, y) => {
    const canvas = document.getElementById("picture");
    const box = canvas.getBoundingClientRect();
    return { x: box.left + ((x + 0.5) * box.width) / canvas.width, y: box.top + ((y + 0.5) * box.height) / canvas.height };
  }, x, y);
}

export async function remaps(page) {
  return page.evaluate(() => Number(document.body.dataset.remaps ?? 0));
}

// Waits for the re-map that `action` starts.
export async function afterRemap(page, action) {
  const before = await remaps(page);
  await action();
  await page.waitForFunction((n) => Number(document.body.dataset.remaps ?? 0) > n, { timeout: 30000 }, before);
}

export async function clickPixel(page, x, y, { shift = false } = {}) {
  const point = await pixelPoint(page, x, y);
  await afterRemap(page, async () => {
    if (shift) await page.keyboard.down("Shift");
    await page.mouse.click(point.x, point.y);
    if (shift) await page.keyboard.up("Shift");
  });
}

export async function hoverPixel(page, x, y) {
  const point = await pixelPoint(page, x, y);
  await page.mouse.move(point.x, point.y);
}

export async function choose(page, id, value) {
  await afterRemap(page, () => page.select(`#${id}`, value));
}

export const figure = (page, id) => page.evaluate((id) => Number(document.getElementById(id).dataset.value), id);

export async function canvasRgb(page) {
  const pixels = await page.evaluate(() => {
    const canvas = document.getElementById("picture");
    const data = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
    return Array.from(data);
  });
  const rgb = new Uint8Array((pixels.length / 4) * 3);
  for (let i = 0, j = 0; i < pixels.length; i += 4, j += 3) {
    rgb[j] = pixels[i];
    rgb[j + 1] = pixels[i + 1];
    rgb[j + 2] = pixels[i + 2];
  }
  return rgb;
}

// The largest difference between two code arrays, and where it is.
export function largestDifference(a, b) {
  if (a.length !== b.length) throw new Error(`sizes differ: ${a.length} and ${b.length}`);
  let largest = 0, at = -1;
  for (let i = 0; i < a.length; ++i) {
    const d = Math.abs(a[i] - b[i]);
    if (d > largest) {
      largest = d;
      at = i;
    }
  }
  return { largest, at };
}

export const relativeError = (a, b) => Math.abs(a - b) / Math.max(Math.abs(b), Number.MIN_VALUE);
