// Renders urdfcal HTML reports in headless chromium and fails loudly unless
//  * the page loads from file:// and makes no other request (no network, no files),
//  * no console error or uncaught exception occurs,
//  * the verdict line is there and says something,
//  * every chart (<figure class="chart"> holding an inline <svg>) is laid out with a
//    non-empty box, its drawing's getBBox is non-empty, and each of its data layers
//    (urdfcal-plot's g.series-group of lines, g.boxes of boxes and bars) holds marks
//    that drew (non-empty getBBox); "no data" fails.
// Usage: node check.mjs [--screenshot OUT.png [--shot-height PX]] REPORT.html ...
// The first report's page is saved as the screenshot (its top PX pixels, else all).
import { chromium } from "playwright-core";
import { pathToFileURL } from "node:url";
import path from "node:path";

const args = process.argv.slice(2);
let shot = null;
let shotHeight = 0;
const files = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === "--screenshot") shot = args[++i];
  else if (args[i] === "--shot-height") shotHeight = Number(args[++i]);
  else files.push(args[i]);
}
if (files.length === 0) {
  console.error("usage: node check.mjs [--screenshot OUT.png] REPORT.html ...");
  process.exit(2);
}
const executablePath = process.env.CHROMIUM || "/usr/bin/chromium";
const browser = await chromium.launch({
  executablePath,
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--font-render-hinting=none"],
});
let failures = 0;
const fail = (file, msg) => {
  failures++;
  console.error(`FAIL ${file}: ${msg}`);
};
try {
  for (const [k, file] of files.entries()) {
    const url = pathToFileURL(path.resolve(file)).href;
    const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
    const problems = [];
    page.on("console", (m) => {
      if (m.type() === "error") problems.push(`console error: ${m.text()}`);
    });
    page.on("pageerror", (e) => problems.push(`uncaught exception: ${e.message}`));
    page.on("requestfailed", (r) => problems.push(`failed request: ${r.url()}`));
    page.on("request", (r) => {
      if (r.url() !== url) problems.push(`request beyond the file: ${r.url()}`);
    });
    const resp = await page.goto(url, { waitUntil: "load" });
    if (!resp || !resp.ok()) problems.push(`could not load ${url}`);
    const report = await page.evaluate(() => {
      const charts = [...document.querySelectorAll("figure.chart")].map((f, i) => {
        const svg = f.querySelector(":scope > svg");
        if (!svg) return { i, error: "no inline <svg>" };
        const r = svg.getBoundingClientRect();
        let bbox = { width: 0, height: 0 };
        try {
          bbox = svg.getBBox();
        } catch (e) {
          return { i, error: `getBBox failed: ${e}` };
        }
        // The data layers of urdfcal-plot: line series and box/bar cells.
        const layers = [...svg.querySelectorAll("g.series-group, g.boxes")];
        const marks = layers.reduce((n, g) => n + g.querySelectorAll("*").length, 0);
        const emptyLayers = layers.filter((g) => {
          const b = g.getBBox();
          return !(b.width > 0 || b.height > 0);
        }).length;
        const noData = [...svg.querySelectorAll("text")].some((t) => t.textContent === "no data");
        const title = (svg.querySelector("text") || {}).textContent || "";
        return {
          i,
          title,
          width: r.width,
          height: r.height,
          bboxW: bbox.width,
          bboxH: bbox.height,
          marks,
          layers: layers.length,
          emptyLayers,
          noData,
          ns: svg.namespaceURI,
        };
      });
      const v = document.getElementById("verdict");
      return {
        title: document.title,
        verdict: v ? v.textContent.trim() : "",
        charts,
        scripts: document.scripts.length,
        links: document.querySelectorAll("link[href], img, iframe, object, embed").length,
      };
    });
    for (const p of problems) fail(file, p);
    if (!report.verdict) fail(file, "no verdict line (#verdict)");
    if (report.scripts > 0) fail(file, `${report.scripts} <script> element(s)`);
    if (report.links > 0) fail(file, `${report.links} link/img/iframe/object/embed element(s)`);
    if (report.charts.length === 0) fail(file, "no chart");
    for (const c of report.charts) {
      const name = `chart ${c.i + 1} (${c.title || "untitled"})`;
      if (c.error) fail(file, `${name}: ${c.error}`);
      else if (c.ns !== "http://www.w3.org/2000/svg") fail(file, `${name}: not in the SVG namespace`);
      else if (!(c.width > 50 && c.height > 50)) fail(file, `${name}: laid out ${c.width}x${c.height}`);
      else if (!(c.bboxW > 0 && c.bboxH > 0)) fail(file, `${name}: empty drawing (getBBox ${c.bboxW}x${c.bboxH})`);
      else if (c.layers === 0 || c.marks === 0 || c.noData) fail(file, `${name}: draws no data`);
      else if (c.emptyLayers > 0) fail(file, `${name}: ${c.emptyLayers} of ${c.layers} data layers drew nothing`);
    }
    console.log(
      `${file}: "${report.title}": ${report.charts.length} charts (${report.charts
        .map((c) => `${Math.round(c.width)}x${Math.round(c.height)}`)
        .join(", ")}); verdict: ${report.verdict.slice(0, 120)}${report.verdict.length > 120 ? "..." : ""}`
    );
    if (k === 0 && shot) {
      const full = await page.evaluate(() => document.documentElement.scrollHeight);
      const height = shotHeight > 0 ? Math.min(shotHeight, full) : full;
      await page.screenshot({
        path: shot,
        fullPage: true,
        clip: { x: 0, y: 0, width: 1280, height },
      });
      console.log(`screenshot: ${shot}`);
    }
    await page.close();
  }
} finally {
  await browser.close();
}
if (failures > 0) {
  console.error(`browser check: ${failures} problem(s)`);
  process.exit(1);
}
console.log(`browser check: ${files.length} report(s) ok`);
