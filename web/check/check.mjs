// The web page, checked as a user would use it, in Debian's headless Chromium (WebGL 2 on
// Mesa's llvmpipe): it serves web/dist, waits for the first frame and then
//  - compares the viewport with `lightbench render` of the same scene at the same size,
//  - drags the exponent slider and sees the highlight change (and counts the frames drawn),
//  - takes a picture, saves it (a download) and has `lightbench render --from` draw it again,
//  - opens a scene by the file picker, drops an OBJ with its MTL, and drops a damaged scene,
//    whose one-line error the status line must show.
// Prints one line a check and the numbers; exits 1 when a check fails.
//
//   web/build && (cd web/check && npm install) && node web/check/check.mjs
//   LIGHTBENCH=path/to/lightbench (default target/release/lightbench, else target/debug/...)

import { execFileSync } from "node:child_process";
import fs from "node:fs";
import http from "node:http";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { PNG } from "pngjs";
import puppeteer from "puppeteer-core";

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "../..");
const dist = path.join(root, "web/dist");
const lightbench = process.env.LIGHTBENCH ||
  ["target/release/lightbench", "target/debug/lightbench"].map((p) => path.join(root, p)).find(fs.existsSync);
const [WIDTH, HEIGHT] = [1400, 900];
const work = fs.mkdtempSync(path.join(os.tmpdir(), "lightbench-web-"));
const failures = [];

function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures.push(what);
}

// web/dist, served as the page would be anywhere (WebAssembly with its own type).
const types = { ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm" };
const server = http.createServer((request, response) => {
  const name = decodeURIComponent(new URL(request.url, "http://x").pathname).replace(/^\/$/, "/index.html");
  const file = path.join(dist, path.normalize(name));
  if (!file.startsWith(dist) || !fs.existsSync(file)) {
    response.writeHead(404).end();
    return;
  }
  response.writeHead(200, { "Content-Type": types[path.extname(file)] || "application/octet-stream" });
  fs.createReadStream(file).pipe(response);
});
await new Promise((done) => server.listen(0, "127.0.0.1", done));
const url = `http://127.0.0.1:${server.address().port}/`;

const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--use-angle=gl-egl", "--ignore-gpu-blocklist", "--enable-webgl", `--window-size=${WIDTH},${HEIGHT}`],
});
const sleep = (ms) => new Promise((done) => setTimeout(done, ms));
try {
  const page = await browser.newPage();
  page.on("pageerror", (e) => check(false, `the page raised no error (${e.message.split("\n")[0]})`));
  await page.setViewport({ width: WIDTH, height: HEIGHT });
  const downloads = path.join(work, "downloads");
  const cdp = await page.createCDPSession();
  await cdp.send("Browser.setDownloadBehavior", { behavior: "allow", downloadPath: downloads });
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
  await page.mouse.click(49, 108);
  const picture = path.join(downloads, "capture-001.png");
  for (let i = 0; i < 100 && !fs.existsSync(picture); i++) await sleep(100);
  check(fs.existsSync(picture), "Save… in the picture's window downloads capture-001.png");
  if (fs.existsSync(picture)) {
    const again = path.join(work, "again.png");
    execFileSync(lightbench, ["render", "--from", picture, "--out", again]);
    const same = compare(PNG.sync.read(fs.readFileSync(picture)), PNG.sync.read(fs.readFileSync(again)));
    check(same.mean <= 2, `lightbench render --from the downloaded picture draws it again: ${same.mean.toFixed(4)}/255 mean, ${same.max}/255 at most`);
  }

  // 4. A scene opened by the browser's file picker.
  await page.mouse.click(1048, 34); // the picture's window closed
  await settled();
  const [chooser] = await Promise.all([page.waitForFileChooser(), page.mouse.click(56, 12)]);
  await chooser.accept([path.join(root, "docs/teapot.json")]);
  const opened = await until("the scene opened", (s) => s.status.startsWith("Opened") || s.error, 60);
  check(!opened.error && opened.status.includes("teapot.json"), `Open scene… opens a scene picked in the browser: "${opened.status}"`);

  // 5. An OBJ dropped with its MTL: the mesh is added.
  const mesh = path.join(root, "tests/fixtures/meshes");
  await drop(page, [path.join(mesh, "cube.obj"), path.join(mesh, "cube.mtl")]);
  const added = await until("the mesh added", (s) => /cube/.test(s.status) || s.error, 60);
  check(!added.error, `an OBJ dropped with its MTL is added: "${added.status}"`);

  // 6. A damaged scene dropped: one line in the status line, and the scene stays.
  const damaged = path.join(work, "damaged.json");
  fs.writeFileSync(damaged, '{"camera": {"eye": [0, 1');
  await drop(page, [damaged]);
  const refused = await until("the error", (s) => s.error, 30);
  check(!refused.status.includes("\n") && refused.status.includes("damaged.json"), `a damaged scene dropped is one line in the status line: "${refused.status}"`);
} catch (e) {
  check(false, e.message);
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
