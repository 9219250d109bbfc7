// SPDX-License-Identifier: MIT
// The `wardtone` command line that reproduces the page's current view at
// the picture's full resolution: the page's coordinates scaled back, its
// settings under the command line's names, and the options the page cannot
// change (the scale, the field of view...) as the library passed them.

// POSIX shell quoting: a word of safe characters as it is, else in single
// quotes with each ' written as '\''.
export function shellWord(word) {
  const text = String(word);
  if (/^[A-Za-z0-9_@%+=:,./-]+$/.test(text)) return text;
  return "'" + text.replace(/'/g, "'\\''") + "'";
}

// Shortest text that reads back as the same double.
export const numberText = (value) => String(value);

// A page pixel's centre in full-resolution pixel coordinates: page pixel i
// covers full pixels [i f, (i + 1) f), whose centre is i f + (f - 1) / 2.
export const fullCoordinate = (pagePixel, factor) => pagePixel * factor + (factor - 1) / 2;

// The page's rectangle [x, x + w) in full-resolution pixels, clipped.
export function fullRegion(region, factor, width, height) {
  const x = region.x * factor, y = region.y * factor;
  return {
    x,
    y,
    width: Math.min(width, (region.x + region.width) * factor) - x,
    height: Math.min(height, (region.y + region.height) * factor) - y,
  };
}

export function outputName(input, suffix = "") {
  const base = input.split("/").pop() || "picture";
  const dot = base.lastIndexOf(".");
  return (dot > 0 ? base.slice(0, dot) : base) + suffix + ".png";
}

// view: { input, factor, width, height, kept: [...], method, ldmax, lda
// (null: Ldmax / 2), adapt, fixedLuminance, fixations (page pixels),
// region (page pixels) or null, foveaDegrees, encode, clip, show: "display",
// "falsecolour" or "visibility", ldmin (null: Ldmax / 100) and ceiling, the
// histogram's }.
export function commandLine(view) {
  const words = ["wardtone", view.input, "-o", outputName(view.input), ...view.kept];
  words.push("--method", view.method, "--ldmax", numberText(view.ldmax));
  if (view.lda !== null) words.push("--lda", numberText(view.lda));
  words.push("--adapt", view.adapt === "fixed" ? numberText(view.fixedLuminance) : view.adapt);
  if (view.fixations.length > 0) {
    const points = view.fixations.map(
      (p) => `${numberText(fullCoordinate(p.x, view.factor))},${numberText(fullCoordinate(p.y, view.factor))}`);
    words.push("--fixation", points.join(";"), "--fovea", numberText(view.foveaDegrees));
  } else if (view.region) {
    const r = fullRegion(view.region, view.factor, view.width, view.height);
    words.push("--region", `${r.x},${r.y},${r.width},${r.height}`);
  }
  // The histogram's own settings, only where they are not its defaults.
  if (view.method === "histogram") {
    if (view.ldmin !== null && view.ldmin !== undefined) words.push("--ldmin", numberText(view.ldmin));
    if (view.ceiling && view.ceiling !== "human") words.push("--ceiling", view.ceiling);
  }
  words.push("--encode", view.encode);
  // "method": the operator's own clipping, which no --clip is.
  if (view.clip !== "method") words.push("--clip", view.clip);
  // The view on show, as the extra output that paints it.
  if (view.show === "falsecolour") words.push("--falsecolor", outputName(view.input, "-falsecolor"));
  if (view.show === "visibility") words.push("--visibility", outputName(view.input, "-visibility"));
  return words.map(shellWord).join(" ");
}
