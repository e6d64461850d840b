// The browser console in a real browser: Debian's chromium, headless, driven by
// playwright-core, against a lockstep sim stack (harness.mjs). It opens the console with the
// control token, sees the depth plot advance with live data, previews a goal (the preview's
// arrival equals `uuv_design plan`'s from the same state), sends it and sees it REACHED in
// the goals table. A screenshot is kept in --work (console.png).
//
//   node console_test.mjs --bin BUILD/bin --repo REPO --domain N --work DIR [--chromium PATH]
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";

import { chromium } from "playwright-core";

import { BIN, CONTROL_TOKEN, PORT, REPO, WORK, arg, check, result, sleep, stopStack, until } from "./harness.mjs";

const CHROMIUM = arg("chromium", "/usr/bin/chromium");

async function main() {
  if (!fs.existsSync(CHROMIUM)) {
    console.log(`${CHROMIUM} not found (Debian: apt-get install chromium): skipped`);
    await stopStack();
    process.exit(77);
  }
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ["--no-sandbox"] });
  try {
    const page = await browser.newPage({ viewport: { width: 1500, height: 900 } });
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    await until(async () => {
      try {
        await page.goto(`http://127.0.0.1:${PORT}/?token=${CONTROL_TOKEN}`);
        return true;
      } catch {
        return undefined;
      }
    }, "the console page", 60000);
    await page.waitForFunction(() => document.getElementById("conn").textContent === "connected", null, { timeout: 60000 });
    check(true, "console connected (WebSocket, foxglove.sdk.v1)");
    const states = () => page.evaluate(() => Number([...document.querySelectorAll("#counters td")].find((td, i, all) =>
      all[i - 1]?.textContent === "states")?.textContent ?? "0"));
    const clock = () => page.evaluate(() => document.getElementById("clock").textContent);
    const n0 = await until(async () => ((await states()) > 5 ? states() : undefined), "live states in the console");
    await until(async () => ((await states()) > n0 + 20 ? true : undefined), "the console's states to advance");
    check(true, "live vehicle states keep arriving in the console");
    // (In lockstep the stack clock stands still until the loop has something to fly.)
    const c0 = await clock();
    const points = await page.evaluate(() => document.querySelectorAll("#plot-depth canvas").length);
    check(points > 0, "the depth plot is drawn (uPlot canvas)");

    await page.fill("#g-depth", "6");
    await page.selectOption("#g-mode", "time-optimal");
    await page.click("#b-preview");
    await page.waitForFunction(() => document.getElementById("preview").dataset.arrival !== undefined &&
      document.getElementById("preview").dataset.arrival !== "", null, { timeout: 30000 });
    const arrival = Number(await page.$eval("#preview", (el) => el.dataset.arrival));
    const from = await page.evaluate(async (token) => {
      const v = document.getElementById("vehicle").value;
      const r = await fetch(`api/preview?token=${token}&vehicle_id=${v}&depth_m=6&mode=time-optimal`);
      return (await r.json()).from;
    }, CONTROL_TOKEN);
    // The vehicle rests at the surface before its first goal: the same start as the preview's.
    const r = spawnSync(path.join(BIN, "uuv_design"), ["plan", "--vehicle", `${REPO}/configs/vehicles/seamor.yaml`,
      "--mode", "time-optimal", "--depth", "6", "--json", "--from-depth", String(from.depth_m),
      "--from-velocity", String(from.velocity_mps)], { encoding: "utf8" });
    if (r.status === 0) {
      const te = JSON.parse(r.stdout).te;
      check(Math.abs(te - arrival) < 1e-6 * Math.max(1, te), `preview arrival ${arrival} s = uuv_design plan's ${te} s`);
    } else {
      check(false, "uuv_design plan ran", r.stderr || "uuv_design not built");
    }
    check(await page.isEnabled("#b-send"), "Send enabled after a feasible preview (control token)");
    await page.click("#b-send");
    await page.waitForFunction(() => [...document.querySelectorAll("#goals tbody tr")].some((tr) =>
      tr.children[1].textContent === "6.0 m" && tr.children[3].textContent === "REACHED"), null, { timeout: 120000 });
    check(true, "the goal sent from the console is REACHED (goals table)");
    const c1 = await clock();
    check(c1 !== c0, `the stack clock advanced in the console (${c0} -> ${c1})`);
    const drawn = await page.evaluate(() => {
      const canvas = document.querySelector("#plot-depth canvas");
      const data = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
      let blue = 0;
      for (let k = 0; k < data.length; k += 4) if (data[k] < 60 && data[k + 1] > 100 && data[k + 2] > 160) blue += 1;
      return blue;
    });
    const planned = await page.evaluate("JSON.stringify(plan).slice(0, 300)");
    check(/"ok":true/.test(planned), "the console holds the plan ahead (api/plan)", planned);
    check(drawn > 200, `the live depth is drawn (${drawn} live-coloured pixels)`);
    await sleep(500);
    await page.screenshot({ path: path.join(WORK, "console.png") });
    check(fs.statSync(path.join(WORK, "console.png")).size > 10000, `screenshot kept: ${path.join(WORK, "console.png")}`);
    check(errors.length === 0, "no error in the page", errors.join(" | "));
  } finally {
    await browser.close();
  }
}

const watchdog = setTimeout(async () => {
  console.log("FAIL the whole test took more than 300 s");
  await stopStack();
  process.exit(1);
}, 300000);
try {
  await main();
} catch (e) {
  check(false, "test run", e.stack || String(e));
  console.log(`stack log: ${path.join(WORK, "stack.log")}`);
}
clearTimeout(watchdog);
await stopStack();
console.log(result.failures === 0 ? "all checks passed" : `${result.failures} check(s) failed`);
process.exit(result.failures === 0 ? 0 : 1);
