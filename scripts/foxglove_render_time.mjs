// Time to full render of a corral log in the Foxglove web app, as a first-time user meets it (#51's measure).
//
//     node scripts/foxglove_render_time.mjs URL SECONDS OUT.json
//
// URL is the app with the log and layout and a deep-link seek, e.g.
// http://127.0.0.1:8765/index.html?layoutId=sim&ds=remote-file&ds.url=http://127.0.0.1:8765/run.mcap&layoutFile=corral.json&time=1970-01-01T00%3A00%3A20.000000000Z
// Run it from a folder whose node_modules holds puppeteer-core, with CHROME set to a Chromium (headless shell) binary;
// scripts/render_pairs.py drives it for back-to-back pairs.
//
// The rule: a fresh browser context (no stored layout or settings) loads URL at 1600x1000; every second, each panel
// (below its 30 px toolbar) is photographed and its pixels digested, for SECONDS seconds. A panel's render time is the
// first moment it shows the pixels it shows at the end; the full render time is the later of the 3D panel's and the
// plots'. (Foxglove's plots blank out and redraw while the rest of the file preloads, so "first reaching the final
// pixels" is counted, not "last change".) OUT.json gets the per-panel times and the whole digest series; OUT.png the
// last view.
import crypto from "crypto";
import fs from "fs";
import puppeteer from "puppeteer-core";

const [url, secondsArg, out] = process.argv.slice(2);
if (!url || !out) {
  console.error("usage: node foxglove_render_time.mjs URL SECONDS OUT.json");
  process.exit(2);
}
const windowS = Number(secondsArg ?? 100);
const browser = await puppeteer.launch({
  executablePath: process.env.CHROME,
  headless: "shell",
  protocolTimeout: 900000,
  args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist",
    "--window-size=1600,1000"],
});
const page = await (await browser.createBrowserContext()).newPage();
await page.setViewport({ width: 1600, height: 1000 });
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const started = Date.now();
const elapsedS = () => (Date.now() - started) / 1000;
await page.goto(url, { waitUntil: "load", timeout: 120000 });

// The panels, once the layout has put them all up: id (its Foxglove panel id), kind and box.
const findPanels = () => page.evaluate(() => [...document.querySelectorAll(".mosaic-window")].map((w) => {
  const r = w.getBoundingClientRect();
  const id = w.querySelector("[data-testid^='panel-mouseenter-container']")?.dataset.testid
    ?.replace("panel-mouseenter-container ", "") ?? "";
  const kind = id.startsWith("3D!") ? "3d" : id.startsWith("Plot!") ? "plot" : "other";
  return { id, kind, x: r.x, y: r.y, w: r.width, h: r.height };
}).filter((p) => p.w > 0 && p.id));
let panels = [];
while (elapsedS() < windowS) {
  panels = await findPanels();
  if (panels.some((p) => p.kind === "3d") && panels.some((p) => p.kind === "plot")) break;
  await sleep(200);
}
const series = [];
while (elapsedS() < windowS) {
  const t = elapsedS();
  const digests = {};
  for (const p of panels) {
    const png = await page.screenshot({
      clip: { x: p.x, y: p.y + 30, width: p.w, height: Math.max(1, p.h - 30) }, timeout: 900000,
    });
    digests[p.id] = crypto.createHash("sha1").update(png).digest("hex");
  }
  series.push({ t, digests });
  await sleep(Math.max(0, 1000 - (elapsedS() - t) * 1000));
}
await page.screenshot({ path: out.replace(/\.json$/, "") + ".png", timeout: 900000 });
await browser.close();

const last = series.at(-1)?.digests ?? {};
const renderS = {};
for (const p of panels) renderS[p.id] = series.find((s) => s.digests[p.id] === last[p.id])?.t ?? null;
const kindTimes = (kind) => panels.filter((p) => p.kind === kind).map((p) => renderS[p.id]);
const latest = (times) => (times.length && times.every((t) => t !== null) ? Math.max(...times) : null);
const result = {
  url,
  window_s: windowS,
  three_d_s: latest(kindTimes("3d")),
  plots_s: latest(kindTimes("plot")),
  panels: panels.map((p) => ({ ...p, render_s: renderS[p.id] })),
  series,
};
result.full_render_s = result.three_d_s === null || result.plots_s === null
  ? null : Math.max(result.three_d_s, result.plots_s);
fs.writeFileSync(out, JSON.stringify(result, null, 1));
console.log(JSON.stringify({ full_render_s: result.full_render_s, three_d_s: result.three_d_s, plots_s: result.plots_s }));
