// How long the web page holds still while it reads a large mesh dropped on it: a grid OBJ of
// QUADS² quads (two triangles each; 400 makes 320,000 triangles, 17.9 MB) is written to a
// temporary folder, served beside web/dist and dropped on the page in headless Chromium; the
// page's animation frames are timed from the drop until the status line says the mesh is
// added. Prints the time to "Added", the longest gap between two frames and the gaps over
// 100 ms. ROUNDS rounds (a fresh browser each).
//
//   web/build && (cd web/check && npm install)    # the page, and puppeteer-core
//   node bench/web_mesh.mjs [QUADS] [ROUNDS]        # 400, 3
//   WEBGPU=1: the browser is given WebGPU (SwiftShader's, here). CONSOLE=1: the page's console.
//   SHOT=FILE: a picture of the page a second or so after the drop, while the mesh is read.

import fs from "node:fs";
import { createRequire } from "node:module";
import os from "node:os";
import path from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
// web/check's puppeteer-core (its npm install), not a copy of it here.
const require = createRequire(path.join(root, "web/check/package.json"));
const { default: puppeteer } = await import(pathToFileURL(require.resolve("puppeteer-core")));
const { serve } = await import(pathToFileURL(path.join(root, "web/check/serve.mjs")));
const dist = path.join(root, "web/dist");
const quads = Number(process.argv[2] || 400);
const rounds = Number(process.argv[3] || 3);
const work = fs.mkdtempSync(path.join(os.tmpdir(), "lightbench-mesh-"));

// A grid of quads on z = 0 with texture coordinates and normals: every corner shared.
function grid(n) {
  const lines = [];
  for (let j = 0; j <= n; j++) {
    for (let i = 0; i <= n; i++) lines.push(`v ${(i / n - 0.5).toFixed(6)} ${(j / n - 0.5).toFixed(6)} 0`);
  }
  for (let j = 0; j <= n; j++) {
    for (let i = 0; i <= n; i++) lines.push(`vt ${(i / n).toFixed(6)} ${(j / n).toFixed(6)}`);
  }
  lines.push("vn 0 0 1");
  const at = (i, j) => j * (n + 1) + i + 1;
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const c = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)].map((k) => `${k}/${k}/1`);
      lines.push(`f ${c.join(" ")}`);
    }
  }
  return lines.join("\n") + "\n";
}
const mesh = path.join(work, "grid.obj");
fs.writeFileSync(mesh, grid(quads));
const megabytes = fs.statSync(mesh).size / 1e6;

const { server, url } = await serve(dist, { "/grid.obj": mesh });
const launch = () => puppeteer.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--use-angle=gl-egl", "--ignore-gpu-blocklist", "--enable-webgl", "--window-size=1400,900",
    ...(process.env.WEBGPU ? ["--enable-unsafe-webgpu"] : [])],
});
const sleep = (ms) => new Promise((done) => setTimeout(done, ms));

console.log(`a grid of ${2 * quads * quads} triangles, ${megabytes.toFixed(1)} MB of OBJ`);
let browser;
try {
  for (let round = 1; round <= rounds; round++) {
    browser = await launch();
    const page = await browser.newPage();
    await page.setViewport({ width: 1400, height: 900 });
    page.on("pageerror", (e) => console.log(`the page raised: ${e.message.split("\n")[0]}`));
    if (process.env.CONSOLE) page.on("console", (m) => console.log(`console ${m.type()}: ${m.text().slice(0, 300)}`));
    await page.goto(url);
    await page.waitForFunction(() => window.lightbench && window.lightbench.renders >= 1, { timeout: 120000, polling: 100 });
    await sleep(1000);
    // SHOT=FILE: a picture of the page a second after the drop (the mesh being read).
    if (process.env.SHOT) setTimeout(() => page.screenshot({ path: process.env.SHOT }).catch(() => {}), 1300);
    const seen = await page.evaluate(async () => {
      const bytes = await (await fetch("/grid.obj")).arrayBuffer();
      const transfer = new DataTransfer();
      transfer.items.add(new File([bytes], "grid.obj"));
      const gaps = [];
      let last = performance.now();
      let done = false;
      // When the callback runs, not the frame's time the browser hands it (which may be the
      // time the frame was due).
      const frame = () => {
        const now = performance.now();
        gaps.push(now - last);
        last = now;
        if (!done) requestAnimationFrame(frame);
      };
      requestAnimationFrame(frame);
      const dropped = performance.now();
      const canvas = document.getElementById("lightbench");
      for (const type of ["dragenter", "dragover", "drop"]) {
        canvas.dispatchEvent(new DragEvent(type, { dataTransfer: transfer, bubbles: true, cancelable: true }));
      }
      for (;;) {
        await new Promise((r) => setTimeout(r, 20));
        const s = window.lightbench;
        if (s.status.startsWith("Added") || s.error) {
          done = true;
          return { added: performance.now() - dropped, status: s.status, gaps };
        }
        if (performance.now() - dropped > 300000) return { added: NaN, status: s.status, gaps };
      }
    });
    const long = seen.gaps.filter((g) => g > 100).map((g) => (g / 1000).toFixed(2));
    console.log(
      `round ${round}: "${seen.status}" after ${(seen.added / 1000).toFixed(2)} s; longest frame gap ` +
        `${(Math.max(...seen.gaps) / 1000).toFixed(2)} s; gaps over 0.1 s: ${long.join(", ") || "none"}`,
    );
    await browser.close();
    browser = null;
  }
} finally {
  await browser?.close();
  server.close();
  fs.rmSync(work, { recursive: true, force: true });
}
