// The web page, checked as a user would use it, in Debian's headless Chromium (WebGL 2 on
// Mesa's llvmpipe): it serves web/dist, waits for the first frame and then
//  - compares the viewport with `lightbench render` of the same scene at the same size,
//  - drags the exponent slider and sees the highlight change (and counts the frames drawn),
//  - takes a picture, saves it (a download) and has `lightbench render --from` draw it again,
//    then saves it as a JPEG and an EXR by the name typed,
//  - takes a long picture (15 tiles), counting the frames the page draws meanwhile, and one
//    larger than the page allows,
//  - types a mistake in the shader lab's editor and applies it, then the fix, then pastes a
//    shader the GPU refuses (its refusal must be said in the lab),
//  - opens a scene by the file picker, drops an OBJ with its MTL (read by the page's
//    worker), and drops a damaged scene, whose one-line error the status line must show,
//  - pins a pixel in the inspector and waits for its GPU column,
//  - drops a scene with a texture of more than a megapixel (decoded by the page's worker), and
//    one whose texture panics its decoder (the worker ends, the page goes on).
// Prints one line a check and the numbers; exits 1 when a check fails.
//
//   web/build && (cd web/check && npm install) && node web/check/check.mjs
//   LIGHTBENCH=path/to/lightbench (default target/release/lightbench, else target/debug/...)
//   WEBGPU=1: the browser is given WebGPU (SwiftShader's, here), and the page must draw with it;
//   without, the browser has none and the page must draw with WebGL 2.
//   CONSOLE=1: the page's console too.

import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { PNG } from "pngjs";
import puppeteer from "puppeteer-core";
import { serve } from "./serve.mjs";

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "../..");
const dist = path.join(root, "web/dist");
const lightbench = process.env.LIGHTBENCH ||
  ["target/release/lightbench", "target/debug/lightbench"].map((p) => path.join(root, p)).find(fs.existsSync);
const [WIDTH, HEIGHT] = [1400, 900];
const work = fs.mkdtempSync(path.join(os.tmpdir(), "lightbench-web-"));
const failures = [];
const backend = process.env.WEBGPU ? "WebGPU" : "WebGL 2";

function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures.push(what);
}

const { server, url } = await serve(dist);

const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--use-angle=gl-egl", "--ignore-gpu-blocklist", "--enable-webgl", `--window-size=${WIDTH},${HEIGHT}`,
    ...(process.env.WEBGPU ? ["--enable-unsafe-webgpu"] : [])],
});
const sleep = (ms) => new Promise((done) => setTimeout(done, ms));
// Ctrl with `key` (select all, the text's end, the shader lab's Apply); set once the page is open.
let chord;
let page;
try {
  page = await browser.newPage();
  page.on("pageerror", (e) => check(false, `the page raised no error (${e.message.split("\n")[0]})`));
  if (process.env.CONSOLE) page.on("console", (m) => console.log(`console ${m.type()}: ${m.text().slice(0, 300)}`));
  await page.setViewport({ width: WIDTH, height: HEIGHT });
  const downloads = path.join(work, "downloads");
  const cdp = await page.createCDPSession();
  await cdp.send("Browser.setDownloadBehavior", { behavior: "allow", downloadPath: downloads });
  chord = async (key) => {
    await page.keyboard.down("Control");
    await page.keyboard.press(key);
    await page.keyboard.up("Control");
  };
  const state = () => page.evaluate(() => window.lightbench);
  const until = async (what, test, seconds = 120) => {
    const started = Date.now();
    while (Date.now() - started < seconds * 1000) {
      const now = await state();
      if (now && test(now)) return now;
      await sleep(100);
    }
    throw new Error(`timed out after ${seconds} s waiting for ${what}; the page says ${JSON.stringify(await state())}`);
  };
  // Does `action` (an input) and waits until the page has drawn a frame after it: a slow page
  // (WebGPU on SwiftShader draws about 3 frames a second here) has then taken it in.
  const act = async (what, action) => {
    const before = (await state()).frames;
    await action();
    await until(`a frame after ${what}`, (s) => s.frames > before, 30);
  };
  // A click where the pointer was moved first and a frame drawn: it comes to what that frame
  // laid out (not to a dialog the frame before closed, nor before a window is drawn whole);
  // done when a frame after it is drawn.
  const click = async (x, y, what) => {
    await act(`the pointer moved onto ${what}`, () => page.mouse.move(x + 2, y));
    await act(`a click on ${what}`, () => page.mouse.click(x, y));
  };
  const settled = async () => {
    // Still frames are drawn in full once the view stops changing: wait until none comes.
    let last = -1;
    for (;;) {
      const now = (await state()).renders;
      if (now === last) return;
      last = now;
      await sleep(1500);
    }
  };

  const loaded = Date.now();
  await page.goto(url);
  await until("the first frame", (s) => s.renders >= 1);
  console.log(`first frame ${Date.now() - loaded} ms after the page was asked for`);
  const drawnWith = (await state()).backend;
  check(drawnWith === backend, `the page draws with ${backend}: ${drawnWith}`);
  // Markers off: the viewport shows the scene alone, as `lightbench render` draws it.
  await page.mouse.click(718, 12);
  await settled();

  // 1. The viewport against `lightbench render` of the course scene at its size.
  const { viewport } = await state();
  const [x, y, w, h] = viewport.map(Math.round);
  const shot = PNG.sync.read(await page.screenshot({ clip: { x, y, width: w, height: h } }));
  const reference = path.join(work, "reference.png");
  execFileSync(lightbench, ["render", "--size", `${shot.width}x${shot.height}`, "--out", reference]);
  const drawn = PNG.sync.read(fs.readFileSync(reference));
  const lit = compare(shot, drawn);
  check(lit.mean <= 2, `the viewport (${shot.width}x${shot.height}) is lightbench render's within 2/255 mean on the lit objects: ${lit.mean.toFixed(3)}/255 over ${lit.pixels} pixels`);

  // 2. The exponent slider dragged: the highlight changes, and frames are drawn as it moves.
  const before = PNG.sync.read(await page.screenshot({ clip: { x, y, width: w, height: h } }));
  const rendersBefore = (await state()).renders;
  const dragStarted = Date.now();
  await page.mouse.move(1217, 355);
  await page.mouse.down();
  for (let i = 1; i <= 20; i++) {
    await page.mouse.move(1217 + i * 4, 355);
    await sleep(100);
  }
  await page.mouse.up();
  const dragSeconds = (Date.now() - dragStarted) / 1000;
  const dragRenders = (await state()).renders - rendersBefore;
  await settled();
  const after = PNG.sync.read(await page.screenshot({ clip: { x, y, width: w, height: h } }));
  const changed = compare(before, after).changed;
  check(changed > 200, `dragging the exponent changes the highlights: ${changed} pixels changed; ${(dragRenders / dragSeconds).toFixed(1)} renders/s while dragging`);

  // 3. A picture taken, saved as a download, drawn again by the command line from its metadata.
  await page.mouse.click(398, 12);
  await until("the picture", (s) => s.status.startsWith("Captured"));
  await sleep(500);
  // Save… asks for the download's name, the one suggested typed in: Enter takes it.
  const saveAs = async (x, y) => {
    await click(x, y, "Save…");
    await until("the download's name asked", (s) => s.dialog === "Save capture", 30);
  };
  await saveAs(49, 108);
  await page.keyboard.press("Enter");
  const picture = path.join(downloads, "capture-001.png");
  const downloaded = async (file) => {
    for (let i = 0; i < 300 && !fs.existsSync(file); i++) await sleep(100);
    await sleep(300);
    return fs.existsSync(file) ? fs.readFileSync(file) : null;
  };
  check((await downloaded(picture)) !== null, "Save… in the picture's window downloads capture-001.png");
  // Another name, another format: its ending chooses it.
  for (const [name, magic] of [["shot.jpg", "ffd8ff"], ["shot.exr", "762f3101"]]) {
    await saveAs(49, 108);
    await chord("a");
    await page.keyboard.type(name);
    await page.keyboard.press("Enter");
    const bytes = await downloaded(path.join(downloads, name));
    const head = bytes ? bytes.subarray(0, magic.length / 2).toString("hex") : "nothing";
    check(head === magic, `the picture saved as ${name} downloads that format (it starts ${head}, ${bytes ? bytes.length : 0} bytes)`);
  }
  // A format the page does not write: the dialog stays, saying which endings it takes.
  await saveAs(49, 108);
  await chord("a");
  await page.keyboard.type("shot.gif");
  await page.keyboard.press("Enter");
  await sleep(1000);
  const asked = (await state()).dialog;
  await page.keyboard.press("Escape");
  await until("the dialog closed", (s) => !s.dialog, 30);
  check(asked === "Save capture" && !fs.existsSync(path.join(downloads, "shot.gif")), "a name ending .gif downloads nothing and the dialog stays until Esc");
  if (fs.existsSync(picture)) {
    const again = path.join(work, "again.png");
    execFileSync(lightbench, ["render", "--from", picture, "--out", again]);
    const same = compare(PNG.sync.read(fs.readFileSync(picture)), PNG.sync.read(fs.readFileSync(again)));
    check(same.mean <= 2, `lightbench render --from the downloaded picture draws it again: ${same.mean.toFixed(4)}/255 mean, ${same.max}/255 at most`);
  }

  await page.mouse.click(1048, 34); // the picture's window closed
  // 4. A long capture (the viewport's size supersampled 4 × 4: several tiles) is made in steps:
  // the page keeps drawing, its progress bar moving, instead of freezing until it is done.
  await settled();
  // The side panel scrolled to its end: the Capture panel above the gallery's strip.
  for (let i = 0; i < 6; i++) {
    await page.mouse.move(1200, 600);
    await page.mouse.wheel({ deltaY: 400 });
    await sleep(300);
  }
  await page.mouse.click(1265, 601); // Supersample 4 × 4, in the Capture panel
  await sleep(500);
  await page.evaluate(() => {
    // The gaps between the frames the browser shows, from the page's own clock when each
    // frame's callback runs (the time the browser hands it is when the frame was due, which
    // hides a frame held up).
    const frames = (window.framesSeen = { count: 0, longest: 0, last: performance.now() });
    const tick = () => {
      const now = performance.now();
      frames.longest = Math.max(frames.longest, now - frames.last);
      frames.last = now;
      frames.count++;
      if (!frames.stop) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  const captureStarted = Date.now();
  await page.mouse.click(398, 12);
  await until("the long picture", (s) => s.status.startsWith("Captured") || s.error, 300);
  const captureSeconds = (Date.now() - captureStarted) / 1000;
  const frames = await page.evaluate(() => {
    window.framesSeen.stop = true;
    return window.framesSeen;
  });
  check(
    frames.count >= 4 && frames.longest < (captureSeconds * 1000) / 2,
    `a ${captureSeconds.toFixed(1)} s capture (4 × 4 supersampled) lets the page draw: ${frames.count} frames, the longest gap ${(frames.longest / 1000).toFixed(2)} s`,
  );
  await page.screenshot({ path: path.join(os.tmpdir(), "lightbench-web-long.png") });
  await page.mouse.click(1048, 34); // its window closed

  // A picture larger than the page makes: one line that says its limit, and the page goes on.
  for (const x of [1151, 1214]) {
    await page.mouse.click(x, 545); // Typed: W, then H
    await sleep(300);
    await chord("a");
    await page.keyboard.type("9000");
    await page.keyboard.press("Enter");
    await sleep(300);
  }
  await page.mouse.click(398, 12);
  const tooLarge = await until("the picture refused", (s) => s.error, 30);
  check(/9000x9000 .*64 megapixels/.test(tooLarge.status) && !tooLarge.status.includes("\n"), `a 9000x9000 picture is refused in one line: "${tooLarge.status}"`);

  // 5. The shader lab's editor: a line that naga refuses, typed at the end and applied with
  // Ctrl+Enter, is said with its line; the fix (the line taken away again) draws.
  await click(592, 12, "Shaders…");
  await click(55, 117, "Edit here");
  await until("the shader lab's editor", (s) => s.editing, 30);
  // The lab's window grows to hold the editor over a frame or two: a click before lands on the
  // scene behind it. Three frames drawn first (the pointer moved for each).
  for (let i = 0; i < 3; i++) await act("the pointer moved", () => page.mouse.move(300 + 10 * i, 450));
  // (A second click where the first did not give the text the keyboard, saying so.)
  let textClicks = 0;
  while (textClicks < 2 && !(await state()).typing) {
    textClicks++;
    await click(400, 400, "the editor's text");
    await until("the text to have the keyboard", (s) => s.typing, 5).catch(() => null);
  }
  check((await state()).typing, `a click in the editor's text gives it the keyboard${textClicks > 1 ? " at the second click" : ""}`);
  await act("Ctrl+End", () => chord("End"));
  await act("the mistake typed", () => page.keyboard.type("\nfn broken( {"));
  await chord("Enter");
  const refusedShader = await until("the shader's error", (s) => s.shaderError, 60);
  check(/^scene\.wgsl:\d+:12: expected/.test(refusedShader.shaderError), `the shader lab's editor says a mistake with its line and column: "${refusedShader.shaderError}"`);
  for (let i = 0; i < 13; i++) await page.keyboard.press("Backspace");
  await chord("Enter");
  const fixed = await until("the shader fixed", (s) => !s.shaderError, 60);
  check(!fixed.shaderError, "the fix, applied, draws with no error");
  // A shader naga takes whose pipelines the GPU refuses (its vertex stage hands on 34 values
  // more than any GPU passes between stages), pasted over the text: the GPU's words in the lab
  // (with WebGPU, as soon as it says them).
  const vsMain = "@vertex\nfn vs_main(in: VertexIn) -> VertexOut {\n    return placed(in);\n}";
  const extra = Array.from({ length: 34 }, (_, k) => `    @location(${k + 6}) extra${k + 6}: vec4<f32>,\n`).join("");
  const wideMain = "struct WideOut {\n    @builtin(position) clip_position: vec4<f32>,\n    @location(0) world_position: vec3<f32>,\n" +
    "    @location(1) normal: vec3<f32>,\n    @location(2) uv: vec2<f32>,\n    @location(3) vertex_diffuse: vec3<f32>,\n" +
    `    @location(4) vertex_specular: vec3<f32>,\n    @location(5) tangent: vec4<f32>,\n${extra}}\n` +
    "@vertex\nfn vs_main(in: VertexIn) -> WideOut {\n    var wide: WideOut;\n    wide.clip_position = placed(in).clip_position;\n    return wide;\n}";
  const builtin = fs.readFileSync(path.join(root, "shaders/scene.wgsl"), "utf8");
  if (!builtin.includes(vsMain)) throw new Error("shaders/scene.wgsl's vs_main is not the one this check widens");
  await act("all the text selected", () => chord("a"));
  await act("the wide shader pasted", () => page.evaluate((text) => {
    const data = new DataTransfer();
    data.setData("text", text);
    document.dispatchEvent(new ClipboardEvent("paste", { clipboardData: data, bubbles: true }));
  }, builtin.replace(vsMain, wideMain)));
  await chord("Enter");
  const refusedByGpu = await until("the GPU's refusal", (s) => s.shaderError && s.shaderError.includes("GPU refuses"), 60);
  check(/GPU refuses it/.test(refusedByGpu.shaderError), `a shader the GPU refuses is said in the lab: "${refusedByGpu.shaderError.slice(0, 100)}…"`);
  await page.mouse.click(592, 12); // the lab closed
  await until("the shader lab closed", (s) => !s.editing, 30);

  // 6. A scene opened by the browser's file picker.
  await settled();
  // (A second click where the first one's picker was not seen, saying so: the picker is the
  // browser's, and a picker it cancels by itself has been seen in CI.)
  let [chooser, clicks, first] = [null, 0, ""];
  while (!chooser && clicks < 2) {
    clicks++;
    // The browser is told to hand its picker over before the click is made.
    const asked = page.waitForFileChooser({ timeout: 20000 }).catch(() => null);
    await sleep(500);
    await click(56, 12, "Open scene…");
    chooser = await asked;
    if (!chooser) first = (await state()).status;
  }
  check(chooser !== null, `Open scene… shows the browser's file picker${clicks > 1 ? ` at the second click (after the first: "${first}")` : ""}`);
  if (chooser) {
    await chooser.accept([path.join(root, "docs/teapot.json")]);
    const opened = await until("the scene opened", (s) => s.status.startsWith("Opened") || s.error, 60);
    check(!opened.error && opened.status.includes("teapot.json"), `Open scene… opens a scene picked in the browser: "${opened.status}"`);
  }

  // 7. An OBJ dropped with its MTL: the mesh is added, read by the page's worker (the
  // page draws meanwhile), which was handed the MTL (the file's material is used).
  const mesh = path.join(root, "tests/fixtures/meshes");
  await drop(page, [path.join(mesh, "cube.obj"), path.join(mesh, "cube.mtl")]);
  const added = await until("the mesh added", (s) => s.status.startsWith("Added cube.obj") || s.error, 60);
  check(!added.error && /its file's material|materials from its file/.test(added.status), `an OBJ dropped with its MTL is added with its file's material: "${added.status}"`);
  check(added.workerAnswers >= 1, `the page's worker read it (its answers: ${added.workerAnswers})`);

  // 8. A damaged scene dropped: one line in the status line, and the scene stays.
  const damaged = path.join(work, "damaged.json");
  fs.writeFileSync(damaged, '{"camera": {"eye": [0, 1');
  await drop(page, [damaged]);
  const refused = await until("the error", (s) => s.error, 30);
  check(!refused.status.includes("\n") && refused.status.includes("damaged.json"), `a damaged scene dropped is one line in the status line: "${refused.status}"`);

  // 9. The inspector: a pixel pinned on the teapot has its GPU column (the GPU's own pixel,
  // read back: with WebGPU, in a frame after the one that asked).
  await settled();
  await click(666, 12, "Inspect");
  await click(525, 400, "the teapot");
  const pinned = await until("the pin's GPU column", (s) => s.pinsRead >= 1, 60);
  check(pinned.pinsRead === 1, `a pin on the teapot has the GPU's pixel in the inspector (${pinned.pinsRead} pin read)`);
  await page.screenshot({ path: path.join(os.tmpdir(), "lightbench-web-inspector.png") });

  // 10. A scene with a picture of more than a megapixel dropped with it: the page's worker
  // decodes the picture, and the scene opens.
  const large = new PNG({ width: 1200, height: 1000 });
  for (let i = 0; i < large.data.length; i += 4) large.data.set([(i >> 4) & 255, (i >> 10) & 255, 90, 255], i);
  fs.writeFileSync(path.join(work, "large.png"), PNG.sync.write(large));
  fs.writeFileSync(path.join(work, "textured.json"), JSON.stringify({ objects: [{ kind: "sphere", material: { texture: "large.png" } }] }));
  const answersBefore = (await state()).workerAnswers;
  await drop(page, [path.join(work, "textured.json"), path.join(work, "large.png")]);
  const textured = await until("the textured scene", (s) => s.status.includes("textured.json") && !s.status.startsWith("Opening"), 60);
  check(!textured.error && textured.workerAnswers > answersBefore, `a scene with a 1200x1000 texture opens, its picture decoded by the page's worker: "${textured.status}" (its answers: ${answersBefore} before, ${textured.workerAnswers} after)`);

  // 11. A scene whose texture panics its decoder (a PNG the fuzz target found): in the page's
  // worker, which it ends; the page says the picture is damaged and goes on drawing.
  fs.copyFileSync(path.join(root, "tests/fixtures/fuzz/texture-two-image-data-runs.png"), path.join(work, "bad.png"));
  fs.writeFileSync(path.join(work, "badtexture.json"), JSON.stringify({ objects: [{ kind: "sphere", material: { texture: "bad.png" } }] }));
  await drop(page, [path.join(work, "badtexture.json"), path.join(work, "bad.png")]);
  const gaveUp = await until("the damaged texture's error", (s) => s.status.includes("badtexture.json") && !s.status.startsWith("Opening"), 60);
  const framesThen = gaveUp.frames;
  await act("a click after it", () => page.mouse.click(700, 600));
  check(gaveUp.error && gaveUp.status.includes("bad.png") && gaveUp.status.includes("damaged") && (await state()).frames > framesThen,
    `a texture that panics its decoder is refused as damaged, and the page goes on: "${gaveUp.status}"`);
} catch (e) {
  check(false, e.message);
  const seen = path.join(os.tmpdir(), "lightbench-web-failed.png");
  if (page && (await page.screenshot({ path: seen }).then(() => true, () => false))) console.log(`the page as it was: ${seen}`);
} finally {
  await browser.close();
  server.close();
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(failures.length ? `${failures.length} web checks failed` : "every web check passed");
process.exit(failures.length ? 1 : 0);

// How two pictures of the same size differ: the mean difference in 1/255 over the pixels
// that are not background in `b` (the lit objects), the largest, and how many pixels differ
// by more than 10/255.
function compare(a, b) {
  if (a.width !== b.width || a.height !== b.height) {
    throw new Error(`sizes differ: ${a.width}x${a.height} against ${b.width}x${b.height}`);
  }
  let [sum, pixels, max, changed] = [0, 0, 0, 0];
  for (let i = 0; i < a.data.length; i += 4) {
    let most = 0;
    for (let c = 0; c < 3; c++) most = Math.max(most, Math.abs(a.data[i + c] - b.data[i + c]));
    if (most > 10) changed++;
    max = Math.max(max, most);
    if (b.data[i] + b.data[i + 1] + b.data[i + 2] > 0) {
      for (let c = 0; c < 3; c++) sum += Math.abs(a.data[i + c] - b.data[i + c]);
      pixels++;
    }
  }
  return { mean: sum / Math.max(pixels * 3, 1), pixels, max, changed };
}

// Drops `files` on the page's canvas, as a file manager would.
async function drop(page, files) {
  const given = files.map((f) => ({ name: path.basename(f), bytes: [...fs.readFileSync(f)] }));
  await page.evaluate((given) => {
    const transfer = new DataTransfer();
    for (const { name, bytes } of given) transfer.items.add(new File([new Uint8Array(bytes)], name));
    const canvas = document.getElementById("lightbench");
    for (const type of ["dragenter", "dragover", "drop"]) {
      canvas.dispatchEvent(new DragEvent(type, { dataTransfer: transfer, bubbles: true, cancelable: true }));
    }
  }, given);
}
