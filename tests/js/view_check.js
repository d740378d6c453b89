#!/usr/bin/env node
// Opens levyswarm's live view in headless Chromium (Debian's, driven by playwright-core), waits
// until robots are drawn, reads their drawn positions twice a while apart, and saves a
// screenshot. Prints one JSON object: the two readings, the frame counters, the HUD's text.
//   node view_check.js URL SCREENSHOT.png [--gap-ms 1500] [--timeout-ms 60000] [--late-ms 0]
//                      [--until-phase PHASE]
// --late-ms: open the page only this long after starting (a page that comes late);
// --until-phase: after the readings, wait for the frame's phase (e.g. finished), then read the HUD
// again --gap-ms later ("end_hud").
"use strict";
const { chromium } = require("playwright-core");

async function main() {
  const [url, shot] = process.argv.slice(2, 4);
  const arg = (name, def) => {
    const i = process.argv.indexOf(name);
    return i > 0 ? Number(process.argv[i + 1]) : def;
  };
  const gap = arg("--gap-ms", 1500), timeout = arg("--timeout-ms", 60000), late = arg("--late-ms", 0);
  const phaseAt = process.argv.indexOf("--until-phase");
  const untilPhase = phaseAt > 0 ? process.argv[phaseAt + 1] : null;
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1000, height: 830 } });
    const console_errors = [];
    page.on("pageerror", e => console_errors.push(String(e)));
    if (late > 0) await new Promise(r => setTimeout(r, late));
    await page.goto(url, { timeout });
    // Robots and targets drawn on a known arena.
    await page.waitForFunction(
      () => window.levyswarmView && window.levyswarmView.robots.length > 0 &&
            window.levyswarmView.frame.targets.length > 0 &&
            window.levyswarmView.scene && window.levyswarmView.scene.known, null, { timeout });
    const read = () => page.evaluate(() => ({
      frames: window.levyswarmView.frames,
      robots: window.levyswarmView.robots,
      step: window.levyswarmView.frame.step,
      t: window.levyswarmView.frame.t,
      targets: window.levyswarmView.frame.targets.length,
      // Trail points sent by the server on connecting, and the longest trail drawn now.
      history: window.levyswarmView.history,
      longest_trail: Math.max(0, ...Array.from(window.levyswarmView.trails.values(), p => p.length)),
      data_robots: JSON.parse(document.getElementById("top").dataset.robots),
    }));
    const first = await read();
    await page.waitForTimeout(gap);
    const second = await read();
    const hud = await page.evaluate(() => document.querySelector("header").innerText);
    await page.screenshot({ path: shot });
    let end_hud = null;
    if (untilPhase) {
      await page.waitForFunction(p => window.levyswarmView.frame.phase === p, untilPhase, { timeout });
      await page.waitForTimeout(gap);
      end_hud = await page.evaluate(() => document.querySelector("header").innerText);
    }
    process.stdout.write(JSON.stringify({ first, second, hud, end_hud, console_errors }) + "\n");
  } finally {
    await browser.close();
  }
}

main().catch(e => { console.error(`view_check: ${e.stack || e}`); process.exit(1); });
