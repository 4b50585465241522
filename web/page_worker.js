// The page's worker (lightbench's src/page_worker.rs): the page's own WebAssembly, started on
// a thread of the browser's, where it sees it is a worker and does the jobs the page hands it
// (a mesh file read, a picture decoded), so the page goes on drawing meanwhile. Where it cannot
// start, it says so and the page does them itself.
import start from "./lightbench.js";

start().catch((e) => self.postMessage({ failed: String(e) }));
