// SPDX-License-Identifier: MIT
// The viewer page in a real browser (Debian's chromium, headless), checked
// against the command line: every figure the page shows for a fixation, an
// area or a setting is compared with `wardtone --report -` for the same
// settings, and its canvas with the CLI's display image.
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { after, before, describe, test } from "node:test";

import * as t from "./support.js";

// Relative error allowed between the full-resolution page and the library:
// both compute in double, only the order of the sums differs.
const exact = 1e-6;

let browser, fullPage;
before(async () => {
  browser = await t.launch();
  fullPage = t.makePage("full.html", ["--viewer-size", "full"]);
});
after(async () => browser?.close());

async function open(file = fullPage, options) {
  const viewer = await t.openViewer(browser, file, options);
  return viewer;
}

function assertClose(actual, expected, tolerance, what) {
  assert.ok(t.relativeError(actual, expected) < tolerance,
            `${what}: the page gives ${actual}, the library ${expected} (relative error ${t.relativeError(actual, expected)})`);
}

async function assertFigures(page, report, tolerance = exact) {
  assertClose(await t.figure(page, "lwa"), report.Lwa, tolerance, "Lwa");
  assertClose(await t.figure(page, "m"), report.m, tolerance, "m");
  assertClose(await t.figure(page, "n"), report.n, tolerance, "n");
}

// Runs a copied command line in a folder of its own, with the program under
// test first on the PATH; returns the folder.
function runCommand(command, prefix) {
  const folder = fs.mkdtempSync(path.join(t.outDir, prefix));
  const bin = path.dirname(t.wardtone);
  execFileSync("sh", ["-c", command], { cwd: folder, env: { ...process.env, PATH: `${bin}:${process.env.PATH}` } });
  return folder;
}

async function assertCanvasMatches(page, image) {
  const canvas = await t.canvasRgb(page);
  const { largest, at } = t.largestDifference(canvas, image.rgb);
  assert.ok(largest <= 1, `canvas and CLI image differ by ${largest} codes at sample ${at}`);
}

describe("the viewer page", () => {
  test("holds a policy that allows only inline code and data: URLs, and the browser enforces it", async () => {
    const html = fs.readFileSync(fullPage, "utf8");
    const match = /<meta http-equiv="Content-Security-Policy" content="([^"]*)">/.exec(html);
    assert.ok(match, "no Content-Security-Policy meta element");
    const directives = Object.fromEntries(match[1].split(";").map((d) => d.trim().split(/\s+/)).map(([k, ...v]) => [k, v]));
    assert.deepEqual(directives["default-src"], ["'none'"]);
    assert.deepEqual(directives["script-src"].sort(), ["'unsafe-inline'", "data:"].sort());
    for (const [name, sources] of Object.entries(directives))
      for (const source of sources)
        assert.ok(["'none'", "'unsafe-inline'", "data:", "blob:"].includes(source), `${name} allows ${source}`);
    const { page } = await open();
    const blocked = await page.evaluate(async () => {
      const violations = [];
      document.addEventListener("securitypolicyviolation", (event) => violations.push(event.violatedDirective));
      const outcome = await fetch("http://127.0.0.1:9/").then(() => "fetched", () => "refused");
      await new Promise((resolve) => setTimeout(resolve, 100));
      return { outcome, violations };
    });
    assert.equal(blocked.outcome, "refused");
    assert.ok(blocked.violations.some((d) => d.startsWith("connect-src")), JSON.stringify(blocked.violations));
    await page.close();
  });

  test("shows the library's warnings about the picture", async () => {
    // A PFM holds relative values: the library warns that Ward's method needs absolute ones.
    const pfm = path.join(t.outDir, "relative.pfm");
    const values = new Float32Array(24).map((_, i) => 0.1 * (i + 1));
    fs.writeFileSync(pfm, Buffer.concat([Buffer.from("PF\n4 2\n-1.0\n", "latin1"), Buffer.from(values.buffer)]));
    const relative = path.join(t.outDir, "relative.html");
    t.run(["view", pfm, "-o", relative]);
    const { page } = await open(relative);
    const { warnings } = JSON.parse(t.run([pfm, "-o", path.join(t.outDir, "relative.ppm"), "--report", "-"]).stdout);
    assert.equal(warnings.length, 1);
    const shown = await page.evaluate(() => [...document.querySelectorAll("#warnings li")].map((li) => li.textContent));
    assert.deepEqual(shown, warnings);
    await page.close();
    const plain = await open();
    assert.equal(await plain.page.evaluate(() => document.getElementById("warnings").hidden), true);
    await plain.page.close();
  });

  test("makes no network request while loading, fixating and probing", async () => {
    const { page, requests, errors } = await open();
    await t.clickPixel(page, 100, 120);
    await t.hoverPixel(page, 200, 50);
    await page.keyboard.press("l");
    const foreign = requests.filter((url) => !url.startsWith("data:") && url !== `file://${fullPage}`);
    assert.deepEqual(foreign, []);
    assert.deepEqual(errors, []);
    await page.close();
  });

  test("click: Lwa, m and n for the fovea there equal the CLI's --fixation report, its disc drawn", async () => {
    const { page } = await open();
    for (const [x, y] of [[100, 120], [300, 40], [0, 0], [383, 255]]) {
      await t.clickPixel(page, x, y);
      const { report } = t.cliReport(["--fixation", `${x},${y}`]);
      await assertFigures(page, report);
      // The overlay paints the disc's pixels and nothing else: as many as the library's fovea holds.
      const painted = await page.evaluate(() => {
        const overlay = document.getElementById("overlay");
        const alpha = overlay.getContext("2d").getImageData(0, 0, overlay.width, overlay.height).data;
        let count = 0, sumX = 0, sumY = 0;
        for (let i = 3; i < alpha.length; i += 4)
          if (alpha[i] > 0) {
            ++count;
            sumX += ((i - 3) / 4) % overlay.width;
            sumY += Math.floor((i - 3) / 4 / overlay.width);
          }
        return { count, x: sumX / count, y: sumY / count };
      });
      assert.equal(painted.count, report.fovea_pixels, `disc at ${x},${y}`);
      // Centred on the point, but for a disc cut by the picture's edge.
      if (x > 10 && x < 374 && y > 10 && y < 246)
        assert.ok(Math.hypot(painted.x - x, painted.y - y) < 0.5, `disc centre ${painted.x},${painted.y}`);
    }
    await page.close();
  });

  test("every method and adaptation statistic equals the CLI's, figures and pixels", async () => {
    const { page } = await open();
    await t.clickPixel(page, 150, 100);
    // The library's table of operators, as the page lists it: each must be one the page maps.
    const methods = await page.evaluate(() => [...document.getElementById("method").options].map((o) => o.value));
    assert.deepEqual(methods, ["ward", "mean", "ferwerda", "histogram"]);
    for (const method of methods) {
      await t.choose(page, "method", method);
      for (const adapt of ["mean", "logmean", "median"]) {
        await t.choose(page, "adapt", adapt);
        const { report, image } = t.cliReport(["--fixation", "150,100", "--method", method, "--adapt", adapt]);
        await assertFigures(page, report);
        await assertCanvasMatches(page, image);
      }
    }
    await page.close();
  });

  test("shift-click adds a point and a drag adapts to the rectangle, as --fixation x,y;x,y and --region", async () => {
    const { page } = await open();
    await t.clickPixel(page, 60, 200);
    await t.clickPixel(page, 250, 90, { shift: true });
    await assertFigures(page, t.cliReport(["--fixation", "60,200;250,90"]).report);
    const from = await t.pixelPoint(page, 40, 30), to = await t.pixelPoint(page, 139, 89);
    await t.afterRemap(page, async () => {
      await page.mouse.move(from.x, from.y);
      await page.mouse.down();
      await page.mouse.move((from.x + to.x) / 2, (from.y + to.y) / 2, { steps: 4 });
      await page.mouse.move(to.x, to.y, { steps: 4 });
      await page.mouse.up();
    });
    const { report, image } = t.cliReport(["--region", "40,30,100,60"]);
    await assertFigures(page, report);
    await assertCanvasMatches(page, image);
    await page.close();
  });

  test("settings: Ldmax, Lda, encoding and clipping map the canvas as the CLI does", async () => {
    const { page } = await open();
    await t.clickPixel(page, 220, 150);
    const set = async (id, value) =>
      t.afterRemap(page, () => page.evaluate((id, value) => {
        const input = document.getElementById(id);
        input.value = value;
        input.dispatchEvent(new Event("change", { bubbles: true }));
      }, id, value));
    await set("ldmax", "250");
    await set("lda", "40");
    await t.choose(page, "encode", "gamma=2.2");
    await t.choose(page, "clip", "hue");
    const { report, image } = t.cliReport(["--fixation", "220,150", "--ldmax", "250", "--lda", "40",
                                           "--encode", "gamma=2.2", "--clip", "hue"]);
    await assertFigures(page, report);
    await assertCanvasMatches(page, image);
    // A fixed adaptation luminance, as --adapt L gives it.
    await t.choose(page, "adapt", "fixed");
    await set("fixed", "30");
    const fixed = t.cliReport(["--fixation", "220,150", "--ldmax", "250", "--lda", "40", "--encode", "gamma=2.2",
                               "--clip", "hue", "--adapt", "30"]);
    assert.equal(fixed.report.Lwa, 30);
    await assertFigures(page, fixed.report);
    await assertCanvasMatches(page, fixed.image);
    await page.close();
  });

  test("false colour: the canvas is the CLI's --falsecolor picture, the legend its values", async () => {
    const { page } = await open();
    await t.choose(page, "show", "falsecolour");
    const png = path.join(t.outDir, "falsecolor.png");
    t.run([t.sample, "-o", path.join(t.outDir, "fc.ppm"), "--falsecolor", png]);
    const image = t.readPng(png);  // the picture, then the legend band below it
    const canvas = await t.canvasRgb(page);
    const { largest, at } = t.largestDifference(canvas, image.rgb.subarray(0, canvas.length));
    assert.ok(largest <= 1, `false colour differs by ${largest} codes at sample ${at}`);
    const legend = await page.evaluate(() => [...document.querySelectorAll("#legend li")].map((li) => li.textContent));
    // The legend of --falsecolor: round values on the 1-2-5 series (its
    // automatic range ends on them too), at most 8 intervals, highest first.
    assert.ok(legend.length >= 2 && legend.length <= 9, `${legend.length} legend entries`);
    const values = legend.map(Number);
    for (const value of values) {
      const mantissa = value / Math.pow(10, Math.floor(Math.log10(value) + 1e-9));
      assert.ok([1, 2, 5].some((m) => Math.abs(mantissa - m) < 1e-6), `legend value ${value} is not round`);
    }
    for (let i = 1; i < values.length; ++i) assert.ok(values[i] < values[i - 1], "the legend runs from the top");
    await page.close();
  });

  for (const method of ["ward", "histogram"])
  test(`visibility under ${method}: the classes and their fractions are the CLI's --visibility map and report`,
       async () => {
    const { page } = await open();
    await t.clickPixel(page, 200, 140);
    await t.choose(page, "method", method);
    await t.choose(page, "show", "visibility");
    const png = path.join(t.outDir, "visibility.png");
    const { report } = t.cliReport(["--fixation", "200,140", "--method", method, "--visibility", png]);
    const image = t.readPng(png);
    const canvas = await t.canvasRgb(page);
    let differing = 0;
    for (let i = 0; i < canvas.length; i += 3)
      if (canvas[i] !== image.rgb[i] || canvas[i + 1] !== image.rgb[i + 1] || canvas[i + 2] !== image.rgb[i + 2])
        ++differing;
    // The page rounds nothing the library does not, but a step exactly at a
    // threshold may fall either way: at most one pixel in a thousand.
    assert.ok(differing <= canvas.length / 3 / 1000, `${differing} pixels of another class`);
    const fractions = await page.evaluate(() =>
      Object.fromEntries([...document.querySelectorAll("#legend li")].map((li) => [li.dataset.key, Number(li.dataset.fraction)])));
    for (const [key, fraction] of Object.entries(fractions))
      assert.ok(Math.abs(fraction - report[`visib_${key}`]) <= 1e-3, `${key}: ${fraction} against ${report[`visib_${key}`]}`);
    assert.ok(fractions.visible_both > 0.01);
    await page.close();
  });

  test("visibility of a fisheye: outside the image circle nothing is judged and all is black, as in the CLI's map",
       async () => {
    const view = ["--view", "-vta -vh 180 -vv 180"];
    const { page } = await open(t.makePage("fisheye.html", ["--viewer-size", "full", ...view]));
    await t.choose(page, "show", "visibility");
    const png = path.join(t.outDir, "fisheye_visibility.png");
    t.cliReport([...view, "--visibility", png]);
    const image = t.readPng(png);
    const canvas = await t.canvasRgb(page);
    let differing = 0, black = 0;
    for (let i = 0; i < canvas.length; i += 3) {
      if (canvas[i] !== image.rgb[i] || canvas[i + 1] !== image.rgb[i + 1] || canvas[i + 2] !== image.rgb[i + 2])
        ++differing;
      if (canvas[i] === 0 && canvas[i + 1] === 0 && canvas[i + 2] === 0) ++black;
    }
    assert.ok(differing <= canvas.length / 3 / 1000, `${differing} pixels of another class`);
    // The 384 x 256 sample under a 180 degree view: its corners lie outside.
    assert.deepEqual([...canvas.subarray(0, 3)], [0, 0, 0]);
    assert.ok(black > canvas.length / 3 / 20, `only ${black} black pixels`);
    await page.close();
  });

  test("probe: the pixel's luminance and the foveal mean there, as the CLI measures them", async () => {
    const { page } = await open();
    for (const [x, y] of [[10, 10], [200, 170], [330, 60]]) {
      await t.hoverPixel(page, x, y);
      const pixel = t.cliReport(["--region", `${x},${y},1,1`]).report;
      assertClose(await t.figure(page, "probe-l"), pixel.lum_mean, exact, `L at ${x},${y}`);
      const fovea = t.cliReport(["--fixation", `${x},${y}`]).report;
      assertClose(await t.figure(page, "probe-fovea"), fovea.lum_mean, exact, `foveal mean at ${x},${y}`);
    }
    await page.close();
  });

  test("keys as in ximage: @ and = re-expose at the cursor, l reads the luminance there", async () => {
    const { page } = await open();
    await t.hoverPixel(page, 120, 60);
    await t.afterRemap(page, () => page.keyboard.press("@"));
    await assertFigures(page, t.cliReport(["--fixation", "120,60", "--method", "ward"]).report);
    await t.hoverPixel(page, 90, 200);
    await t.afterRemap(page, () => page.keyboard.press("="));
    const plain = t.cliReport(["--fixation", "90,200", "--method", "mean"]);
    await assertFigures(page, plain.report);
    await assertCanvasMatches(page, plain.image);
    await page.keyboard.press("l");
    const reading = await page.evaluate(() => {
      const items = document.querySelectorAll("#readings li");
      return { count: items.length, value: Number(items[items.length - 1].dataset.value) };
    });
    assert.equal(reading.count, 1);
    assertClose(reading.value, t.cliReport(["--region", "90,200,1,1"]).report.lum_mean, exact, "l reading");
    await page.close();
  });

  test("zoom, 1:1 and pan move the picture, and a click still lands on the pixel under it", async () => {
    const { page } = await open();
    const box = () => page.evaluate(() => {
      const b = document.getElementById("picture").getBoundingClientRect();
      return { left: b.left, top: b.top, width: b.width };
    });
    await page.keyboard.press("1");
    assert.equal((await box()).width, 384);  // one picture pixel per screen pixel at device scale 1
    const centre = await t.pixelPoint(page, 192, 128);
    await page.mouse.move(centre.x, centre.y);
    await page.mouse.wheel({ deltaY: -480 });  // two doublings about the cursor
    const zoomed = await box();
    assert.ok(Math.abs(zoomed.width - 4 * 384) < 1e-6, `width ${zoomed.width}`);
    const after = await t.pixelPoint(page, 192, 128);
    assert.ok(Math.hypot(after.x - centre.x, after.y - centre.y) < 4, "the pixel under the cursor stayed there");
    await page.keyboard.down("Alt");
    await page.mouse.move(centre.x, centre.y);
    await page.mouse.down();
    await page.mouse.move(centre.x - 100, centre.y - 60, { steps: 5 });
    await page.mouse.up();
    await page.keyboard.up("Alt");
    const panned = await box();
    assert.ok(Math.abs(panned.left - (zoomed.left - 100)) < 1e-6 && Math.abs(panned.top - (zoomed.top - 60)) < 1e-6);
    assert.equal(await t.remaps(page), 1, "panning does not re-map");
    await t.clickPixel(page, 200, 130);
    await assertFigures(page, t.cliReport(["--fixation", "200,130"]).report);
    await page.close();
  });

  test("the keyboard alone: arrows move the cursor, Enter fixates there", async () => {
    const { page } = await open();
    await t.hoverPixel(page, 50, 60);
    await page.focus("#viewport");
    for (const key of ["ArrowRight", "ArrowRight", "ArrowDown"]) await page.keyboard.press(key);
    await page.keyboard.down("Shift");
    await page.keyboard.press("ArrowRight");  // ten pixels
    await page.keyboard.up("Shift");
    await t.afterRemap(page, () => page.keyboard.press("Enter"));
    await assertFigures(page, t.cliReport(["--fixation", "62,61"]).report);
    // On a button Enter is the button's: the command is copied (or selected), nothing re-mapped.
    const before = await t.remaps(page);
    await page.focus("#copy");
    await page.keyboard.press("Enter");
    await page.waitForFunction(() => document.getElementById("copied").textContent !== "", { timeout: 10000 });
    assert.equal(await t.remaps(page), before);
    await page.close();
  });

  test("the copy command reproduces the canvas when run", async () => {
    const { page } = await open();
    await t.clickPixel(page, 170, 80);
    await t.clickPixel(page, 30, 230, { shift: true });
    await t.choose(page, "method", "ferwerda");
    await t.choose(page, "adapt", "logmean");
    const command = await page.evaluate(() => document.getElementById("command").textContent);
    assert.match(command, /^wardtone /);
    assert.match(command, /--fixation '170,80;30,230'/);
    const folder = runCommand(command, "command-");
    const written = fs.readdirSync(folder);
    assert.deepEqual(written, ["daylit_room.png"]);
    const image = t.readPng(path.join(folder, "daylit_room.png"));
    await assertCanvasMatches(page, image);
    await page.close();
  });

  test("histogram: the page's curve with its --ldmin and --ceiling maps as the CLI does, and so does its command",
       async () => {
    const file = t.makePage("histogram.html", ["--method", "histogram", "--ldmin", "0.5", "--ceiling", "blackwell",
                                               "--viewer-size", "full"]);
    const { page, errors } = await open(file);
    assert.equal(await page.evaluate(() => document.getElementById("method").value), "histogram");
    await t.clickPixel(page, 140, 90);
    const args = ["--fixation", "140,90", "--method", "histogram", "--ldmin", "0.5", "--ceiling", "blackwell"];
    const { report, image } = t.cliReport(args);
    assert.equal(report.method_factors.compressed, 1, "the sample's range needs the curve");
    await assertFigures(page, report);
    await assertCanvasMatches(page, image);
    const factors = await page.evaluate(() => window.wardtoneViewer.mapping().factors);
    assert.equal(factors.samples, report.method_factors.samples);
    assert.equal(factors.ceiling_passes, report.method_factors.ceiling_passes);
    const command = await page.evaluate(() => document.getElementById("command").textContent);
    const expected = " --method histogram --ldmax 100 --adapt mean --fixation 140,90 --fovea 1 " +
                     "--ldmin 0.5 --ceiling blackwell ";
    assert.ok(command.includes(expected), command);
    const folder = runCommand(command, "histogram-");
    await assertCanvasMatches(page, t.readPng(path.join(folder, "daylit_room.png")));
    // Ward's method leaves the histogram's options out of the command (the CLI refuses them there).
    await t.choose(page, "method", "ward");
    const wardCommand = await page.evaluate(() => document.getElementById("command").textContent);
    assert.doesNotMatch(wardCommand, /--ldmin|--ceiling/);
    assert.deepEqual(errors, []);
    await page.close();
  });

  test("a reduced page: figures within the box filter's error, the command in full-resolution pixels", async () => {
    const reduced = t.makePage("reduced.html", ["--viewer-size", "192"]);
    const { page } = await open(reduced);
    const size = await page.evaluate(() => [document.getElementById("picture").width, document.getElementById("picture").height]);
    assert.deepEqual(size, [192, 128]);
    // The whole picture's mean: the box mean keeps it, RGBE's 8-bit mantissas
    // move each value by under 2^-8 of itself.
    await assertFigures(page, t.cliReport([]).report, 1 / 256);
    // Page pixel (100, 70) covers full pixels 200..201 x 140..141: its centre is 200.5, 140.5.
    await t.clickPixel(page, 100, 70);
    const command = await page.evaluate(() => document.getElementById("command").textContent);
    assert.match(command, /--fixation 200\.5,140\.5/);
    // A one-degree fovea is about nine full pixels across here, four and a
    // half page pixels: its edge pixels differ, so on a smooth wall the
    // foveal mean moves by a few tenths of a per cent (on an edge between
    // patches a decade apart, by up to about 5 %).
    await assertFigures(page, t.cliReport(["--fixation", "200.5,140.5"]).report, 0.01);
    // The histogram's curve from the page's foveal samples and their pixels:
    // the ceiling where the pixels lie counts the page's pixels, box means
    // that hold less of the fine dark detail than the full picture's, so the
    // curve is the one the library makes of the picture reduced as the page
    // is (--downsample 2; the full picture's lies 0.38 away in ln Ld, and
    // was 0.076 away with pcond's ceiling alone). The page's RGBE mantissas
    // move it a little (m, its level at the fovea's Lwa, takes the fovea's
    // error too).
    await t.choose(page, "method", "histogram");
    const { report } = t.cliReport(["--fixation", "200.5,140.5", "--method", "histogram"]);
    assertClose(await t.figure(page, "lwa"), report.Lwa, 0.01, "Lwa");
    const halved = t.cliReport(["--downsample", "2", "--method", "histogram"]).report;
    const curve = await page.evaluate(async (knots) => {
      const math = await import("./viewer_math.js");
      return knots.map(([lw]) => math.toneCurveDisplay(window.wardtoneViewer.mapping().curve, lw));
    }, halved.tone_curve);
    // Measured: 0.010 in ln Ld, under a two-hundredth of the display's ln(Ldmax / Ldmin).
    const worst = Math.max(...halved.tone_curve.map(([, ld], k) => Math.abs(Math.log(curve[k] / ld))));
    assert.ok(worst < Math.log(100) / 200, `the page's curve is ${worst} from the library's in ln Ld`);
    await page.close();
  });

  // 200 % zoom is half the CSS pixels at twice the device pixels.
  const screens = [[100, { width: 1280, height: 800, scale: 1 }], [200, { width: 640, height: 400, scale: 2 }]];
  for (const [zoom, screen] of screens)
  test(`readable at ${zoom} % zoom, and nothing moves while re-mapping`, async () => {
    const { page } = await open(fullPage, screen);
    const layout = () => page.evaluate(() => {
      const boxes = {};
      for (const id of ["controls", "viewport", "lwa", "m", "n", "probe-l", "command", "copy"]) {
        const box = document.getElementById(id).getBoundingClientRect();
        boxes[id] = [box.left + scrollX, box.top + scrollY, box.width, box.height];
      }
      return { boxes, overflow: document.documentElement.scrollWidth - document.documentElement.clientWidth };
    });
    const first = await layout();
    assert.equal(first.overflow, 0, `the page scrolls sideways at ${zoom} %`);
    const font = await page.evaluate(() => parseFloat(getComputedStyle(document.getElementById("lwa")).fontSize));
    assert.ok(font >= 12, `figures in ${font}px type`);
    await t.hoverPixel(page, 100, 100);
    await t.clickPixel(page, 100, 100);
    await t.choose(page, "method", "ferwerda");
    const second = await layout();
    for (const id of ["controls", "viewport", "lwa", "m", "n", "copy"])
      assert.deepEqual(second.boxes[id], first.boxes[id], `${id} moved while re-mapping`);
    await page.close();
  });

  test("screenshot of a fixation, for the README", async () => {
    const { page } = await open(fullPage, { width: 1440, height: 800 });
    await t.afterRemap(page, () => page.evaluate(() => {
      const input = document.getElementById("fovea");
      input.value = "4";
      input.dispatchEvent(new Event("change", { bubbles: true }));
    }));
    await t.clickPixel(page, 250, 150);
    await t.hoverPixel(page, 290, 50);
    await page.keyboard.press("l");
    await t.hoverPixel(page, 130, 80);
    const file = path.join(t.outDir, "viewer.png");
    await page.screenshot({ path: file });
    assert.ok(fs.statSync(file).size > 10000);
    await page.close();
  });
});
