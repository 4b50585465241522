// lightbench against three.js on the same scene and the same rasterizer, in one run: ROUNDS
// rounds, each `lightbench render --stats` of tests/fixtures/course-before-planks.json at
// 1920x1080 MSAA 4 and then the three.js page (bench/threejs) in headless Chromium; the
// medians of each stage and the ratios the render-speed issue sets as goals.
//
//   (cd bench/threejs && npm install)      # three 0.187 and puppeteer-core, once
//   node bench/compare.mjs [ROUNDS] [LIGHTBENCH]    # 5, target/release/lightbench

import { execFileSync } from "node:child_process";
import { fileURLToPath } from "node:url";
import os from "node:os";
import path from "node:path";

const root = path.join(path.dirname(fileURLToPath(import.meta.url)), "..");
const rounds = Number(process.argv[2] || 5);
const lightbench = process.argv[3] || path.join(root, "target/release/lightbench");
const [width, height] = [1920, 1080];
const out = path.join(os.tmpdir(), "lightbench-bench.png");

function ms(since) {
  return performance.now() - since;
}

// `--stats` prints a stage a line: "render        734.3 ms".
function lightbenchRound() {
  const started = performance.now();
  const text = execFileSync(
    lightbench,
    [
      "render",
      "--scene",
      path.join(root, "tests/fixtures/course-before-planks.json"),
      "--size",
      `${width}x${height}`,
      "--msaa",
      "4",
      "--stats",
      "--out",
      out,
    ],
    { encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] },
  );
  const process_ms = ms(started);
  const stages = {};
  for (const line of text.split("\n")) {
    const m = line.match(/^(\w+)\s+([\d.]+) ms$/);
    if (m) stages[m[1]] = Number(m[2]);
  }
  return {
    render_ms: stages.render,
    readback_ms: stages.readback,
    encode_ms: stages.encode,
    ready_to_png_ms: stages.render + stages.readback + stages.encode,
    process_ms,
  };
}

function threeRound() {
  const text = execFileSync(
    "node",
    [path.join(root, "bench/threejs/run.mjs"), String(width), String(height)],
    { encoding: "utf8" },
  );
  return JSON.parse(text.trim().split("\n").pop());
}

const median = (values) => {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.floor(sorted.length / 2)];
};

const ours = [];
const theirs = [];
for (let round = 0; round < rounds; round++) {
  ours.push(lightbenchRound());
  theirs.push(threeRound());
  process.stderr.write(`round ${round + 1} of ${rounds}\n`);
}
const m = (list, key) => median(list.map((r) => r[key]));
const rows = [
  ["first frame rendered, to the GPU done", m(ours, "render_ms"), m(theirs, "first_frame_ms")],
  ["second frame (three.js; lightbench: examples/frame_breakdown)", null, m(theirs, "second_frame_ms")],
  ["readback", m(ours, "readback_ms"), m(theirs, "readback_ms")],
  ["PNG encode (three.js: readback + encode through canvas.toBlob)", m(ours, "encode_ms"), m(theirs, "to_blob_ms")],
  ["ready → PNG bytes", m(ours, "ready_to_png_ms"), m(theirs, "ready_to_png_ms")],
  ["whole process", m(ours, "process_ms"), m(theirs, "process_ms")],
];
const f = (v) => (v == null ? "—" : `${Math.round(v)} ms`);
console.log(`${width}x${height} MSAA 4, ${rounds} rounds alternating, medians; three.js on ${theirs[0].renderer}, ${theirs[0].samples} samples\n`);
console.log("| stage | lightbench | three.js | lightbench / three.js |");
console.log("| --- | --- | --- | --- |");
for (const [name, a, b] of rows) {
  const ratio = a == null || b == null ? "—" : (a / b).toFixed(2);
  console.log(`| ${name} | ${f(a)} | ${f(b)} | ${ratio} |`);
}
const render = m(ours, "render_ms") / m(theirs, "first_frame_ms");
const png = m(ours, "ready_to_png_ms") / m(theirs, "ready_to_png_ms");
console.log(`\ngoals: render ≤ three.js's first frame: ${render.toFixed(2)} (≤ 1.00 ${render <= 1 ? "met" : "not met"}); ready → PNG ≤ 0.7 of three.js's: ${png.toFixed(2)} (${png <= 0.7 ? "met" : "not met"})`);
