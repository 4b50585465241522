// Opens page.html in Debian's headless Chromium (WebGL 2 on Mesa's llvmpipe through ANGLE's
// GL backend, the same rasterizer lavapipe is) and prints the page's timings as one JSON line,
// with the whole process's time (start to the browser closed).
//
//   node bench/threejs/run.mjs [WIDTH HEIGHT]     (after `npm install` in bench/threejs)
//   SHOT=three.png node bench/threejs/run.mjs     (and a screenshot of the page)

import { fileURLToPath } from "node:url";
import path from "node:path";
import puppeteer from "puppeteer-core";

const started = performance.now();
const [width = "1920", height = "1080"] = process.argv.slice(2);
const here = path.dirname(fileURLToPath(import.meta.url));
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: [
    "--no-sandbox",
    "--use-angle=gl-egl",
    "--ignore-gpu-blocklist",
    "--enable-webgl",
    "--allow-file-access-from-files",
    `--window-size=${width},${height}`,
  ],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: Number(width), height: Number(height) });
  const url = `file://${path.join(here, "page.html")}?width=${width}&height=${height}`;
  await page.goto(url);
  await page.waitForFunction(() => window.results !== undefined, { timeout: 120_000 });
  const results = await page.evaluate(() => window.results);
  if (results.error) {
    throw new Error(results.error);
  }
  // SHOT=FILE.png: what the page drew, to look at beside lightbench's render.
  if (process.env.SHOT) {
    await page.screenshot({ path: process.env.SHOT });
  }
  await browser.close();
  results.process_ms = performance.now() - started;
  console.log(JSON.stringify(results));
} catch (e) {
  await browser.close();
  console.error(`three.js page: ${e.message}`);
  process.exit(1);
}
