// Benchmark (not a test): time from opening a large cloud in the dashboard
// to the first frame with points on screen, in Debian's headless Chromium
// against a real asbuiltd on loopback. The cloud is uploaded with the
// `asbuilt` CLI (gRPC) first; the first open builds the view (cold), later
// page loads read it from the derived-data cache (warm).
//
//   node e2e/bench_first_points.mjs --asbuiltd BIN --asbuilt BIN --cloud FILE --static DIR --work DIR [--runs 5] [--shots DIR]
import { mkdirSync, statSync } from "node:fs";
import { join } from "node:path";
import { log, openBrowser, parseArgs, runCommand, startServer } from "./harness.mjs";

const args = parseArgs(process.argv.slice(2), ["asbuiltd", "asbuilt", "cloud", "static", "work"]);
const runs = Number(args.runs ?? 5);

async function open(browser, url, datasetId, shot) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  try {
    const t0 = Date.now();
    await page.goto(`${url}/?dataset=${datasetId}`);
    await page.waitForFunction(() => window.__asbuilt?.status()?.firstPointsMs != null, null, { timeout: 600_000, polling: 20 });
    const wall = Date.now() - t0;
    const s = await page.evaluate(() => ({ ...window.__asbuilt.status(), sinceNavigation: performance.now() }));
    // performance.now() counts from navigation start; openedAt is when the viewer asked for the view.
    const fromNavigation = s.openedAt + s.firstPointsMs;
    if (shot) {
      await page.waitForTimeout(3000);
      await page.screenshot({ path: shot, timeout: 120_000 });
    }
    return { fromNavigation, fromOpen: s.firstPointsMs, index: s.indexMs, builtNow: s.builtNow, wall, tiles: s.tiles, total: s.totalPoints };
  } finally {
    await page.close();
  }
}

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

async function main() {
  mkdirSync(args.work, { recursive: true });
  const server = await startServer({ asbuiltd: args.asbuiltd, dataDir: join(args.work, `data-${Date.now()}`), staticDir: args.static });
  const browser = await openBrowser();
  try {
    const size = statSync(args.cloud).size;
    let t = Date.now();
    const id = (await runCommand(args.asbuilt, ["--server", server.grpc, "--no-progress", "upload", args.cloud, "--kind", "point_cloud"])).trim().split(/\s+/).pop();
    log(`uploaded ${(size / 2 ** 20).toFixed(0)} MiB as ${id} in ${((Date.now() - t) / 1000).toFixed(1)} s`);
    const cold = await open(browser, server.url, id, args.shots && join(args.shots, "bench-cold.png"));
    log(`cold (first open: the view is built by the root tile's or the index's request): first points ${cold.fromNavigation.toFixed(0)} ms after navigation, ${cold.fromOpen.toFixed(0)} ms after open; ${cold.total} points, ${cold.tiles} tiles`);
    const warm = [];
    for (let i = 0; i < runs; i++) {
      const r = await open(browser, server.url, id, i === 0 && args.shots && join(args.shots, "bench-warm.png"));
      warm.push(r);
      log(`warm run ${i + 1}: first points ${r.fromNavigation.toFixed(0)} ms after navigation (index ${r.index.toFixed(0)} ms, open -> points ${r.fromOpen.toFixed(0)} ms)`);
    }
    const m = median(warm.map((r) => r.fromNavigation));
    console.log(JSON.stringify({ points: cold.total, tiles: cold.tiles, cold_ms: Math.round(cold.fromNavigation), warm_median_ms: Math.round(m), warm_ms: warm.map((r) => Math.round(r.fromNavigation)) }));
  } finally {
    await browser.close();
    await server.stop();
  }
}

main().catch((e) => {
  console.error(e.stack ?? e);
  process.exit(1);
});
