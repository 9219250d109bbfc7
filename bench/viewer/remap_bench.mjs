// SPDX-License-Identifier: MIT
// The viewer page's re-map time in headless Chromium: loads PAGE, re-maps
// it RUNS times per method (the statistics over the fovea, every pixel
// through the display mapping, the canvas update) and prints the median and
// the slowest, with the page's picture size and the page's file size.
// Needs tests/viewer's npm packages (npm ci there) and Debian's chromium.
//
// usage: node bench/viewer/remap_bench.mjs PAGE [RUNS]
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { createRequire } from "node:module";

const require = createRequire(new URL("../../tests/viewer/package.json", import.meta.url));
const puppeteer = (await import(require.resolve("puppeteer-core"))).default;
const [file, runsText = "15"] = process.argv.slice(2);
if (!file) {
  console.error("usage: node bench/viewer/remap_bench.mjs PAGE [RUNS]");
  process.exit(2);
}
const page = path.resolve(file);
const runs = Number(runsText);
const profile = fs.mkdtempSync(path.join(os.tmpdir(), "wardtone-bench-chromium-"));
const browser = await puppeteer.launch({
  executablePath: process.env.WARDTONE_CHROMIUM ?? "/usr/bin/chromium",
  headless: true,
  userDataDir: profile,
  args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--no-first-run"],
});
try {
  const tab = await browser.newPage();
  await tab.setViewport({ width: 1280, height: 800 });
  const loadStart = Date.now();
  await tab.goto(`file://${page}`);
  await tab.waitForFunction(() => document.body.dataset.ready === "true", { timeout: 300000 });
  const loadSeconds = (Date.now() - loadStart) / 1000;
  const size = await tab.evaluate(() => [document.getElementById("picture").width, document.getElementById("picture").height]);
  console.log(`page ${file}: ${(fs.statSync(page).size / 1e6).toFixed(2)} MB, picture ${size[0]}x${size[1]}, ` +
              `loaded and first mapped in ${loadSeconds.toFixed(2)} s`);
  for (const method of ["ward", "mean", "ferwerda", "histogram"]) {
    const result = await tab.evaluate((method, runs) => {
      const viewer = window.wardtoneViewer;
      viewer.state.method = method;
      viewer.state.fixations = [{ x: 100, y: 100 }];
      viewer.state.region = null;
      // The first run builds the method's tables: the rods' luminances for
      // ferwerda, the foveal samples for histogram.
      viewer.remap();
      const times = [], parts = [];
      for (let i = 0; i < runs; ++i) {
        viewer.state.fixations = [{ x: 100 + 7 * i, y: 100 + 3 * i }];
        const start = performance.now();
        viewer.remap();
        times.push(performance.now() - start);
        parts.push(viewer.mapping().timing);
      }
      return { times, parts };
    }, method, runs);
    const median = (values) => [...values].sort((a, b) => a - b)[values.length >> 1];
    const { times, parts } = result;
    console.log(`${method}: median ${median(times).toFixed(1)} ms, fastest ${Math.min(...times).toFixed(1)} ms, ` +
                `slowest ${Math.max(...times).toFixed(1)} ms over ${runs} re-maps; medians of the parts: statistics ` +
                `${median(parts.map((p) => p.statistics)).toFixed(1)} ms, pixels ${median(parts.map((p) => p.pixels)).toFixed(1)} ms, ` +
                `canvas ${median(parts.map((p) => p.canvas)).toFixed(1)} ms`);
  }
} finally {
  await browser.close();
}
