// The page's mesh worker (lightbench's src/mesh/worker.rs): the page's own WebAssembly,
// started on a thread of the browser's, where it sees it is a worker and reads the mesh files
// the page hands it, so the page goes on drawing meanwhile. Where it cannot start, it says so
// and the page reads its files itself.
import start from "./lightbench.js";

start().catch((e) => self.postMessage({ failed: String(e) }));
