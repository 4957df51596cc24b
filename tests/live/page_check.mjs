// The live page in headless Chromium (Debian's /usr/bin/chromium, driven by puppeteer-core) during a run:
// the page loads from the ground station, its plots fill and keep filling, its side view draws the scenario's
// desired path (paper.yaml: from (5, 0) to (7, 2)), its disturbance toggle starts from the scenario's disturbance
// and says when it switches that off, a waypoint sent from its form is acknowledged in its log and
// then ends the drawn path, a screenshot is written, and its stop button stops the run.
//
// usage: node page_check.mjs WEB_DIR URL SCREENSHOT.png
// Exits 0 when all of that holds, 1 naming what did not (within its time-outs), 2 on a usage error.
import { createRequire } from "node:module";

const [webDir, url, shot] = process.argv.slice(2);
if (!webDir || !url || !shot) {
  console.error("usage: node page_check.mjs WEB_DIR URL SCREENSHOT.png");
  process.exit(2);
}
const require = createRequire(`${webDir}/package.json`);
const puppeteer = require("puppeteer-core");

const say = (s) => console.log(`page_check: ${s}`);
let browser, page;
const problems = [];
/// waitForFunction that names what it waited for.
async function until(what, fn, timeout, arg) {
  try {
    await page.waitForFunction(fn, { timeout }, arg);
  } catch (e) {
    throw new Error(`${what}: ${e.message}`);
  }
}
try {
  browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    // Root in a container: no sandbox; no GPU.
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
  });
  page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 980 });
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("console", (m) => { if (m.type() === "error") problems.push(`console: ${m.text()}`); });
  const res = await page.goto(url, { waitUntil: "load", timeout: 30000 });
  if (!res || res.status() !== 200) throw new Error(`GET ${url}: ${res ? res.status() : "no response"}`);
  if (!(await page.evaluate(() => typeof uPlot === "function"))) throw new Error("uPlot did not load from the ground station");
  // The plots fill: some points, then more a moment later (the run streams).
  await until("the plots fill", () => window.tandemLive && window.tandemLive.plotPoints() >= 20, 30000);
  const first = await page.evaluate(() => window.tandemLive.plotPoints());
  await until("the plots keep filling", (n) => window.tandemLive.plotPoints() >= n + 20, 20000, first);
  const second = await page.evaluate(() => window.tandemLive.plotPoints());
  say(`plot points ${first} then ${second}`);
  // The disturbance toggle starts from the scenario's (paper.yaml: 0.1 sin t on x): checked, and saying so.
  const toggle = await page.evaluate(() => ({ on: document.getElementById("dist-on").checked,
    text: document.getElementById("dist-state").textContent, amp: document.getElementById("dist-amp").value }));
  if (!toggle.on || !/x: 0\.1 m sinusoid at 1 rad\/s \(the scenario's\)/.test(toggle.text) || toggle.amp !== "0.1")
    throw new Error(`the disturbance toggle does not show the scenario's disturbance: ${JSON.stringify(toggle)}`);
  say(`disturbance toggle: ${toggle.text}`);
  // Unchecking it says that the scenario's disturbance is switched off, and the base accepts it.
  await page.click("#dist-on");
  await until("the scenario's disturbance switched off, said in the log",
    () => [...document.querySelectorAll("#log li")].some((li) => /the scenario's disturbance switched off/.test(li.textContent)) &&
          [...document.querySelectorAll("#log li")].some((li) => /ack \d+: accepted by tandem-base-uav/.test(li.textContent)),
    20000);
  const planned = [[5, 0], [7, 2]];
  await until("the scenario's desired path drawn", (want) => {
    const p = window.tandemLive.desiredPath();
    return p.length === want.length && p.every((q, i) => q[0] === want[i][0] && q[1] === want[i][1]);
  }, 20000, planned);
  // A waypoint from the form, acknowledged by the tool in the page's log.
  await page.$eval("#wp-x", (e) => { e.value = "6"; });
  await page.$eval("#wp-y", (e) => { e.value = "1"; });
  await page.$eval("#wp-d", (e) => { e.value = "2"; });
  await page.click("#wp-send");
  await until("the waypoint's acknowledgement in the page's log",
    () => [...document.querySelectorAll("#log li")].some((li) => /ack \d+: accepted by tandem-tool-uav/.test(li.textContent)),
    20000);
  const acked = await page.$$eval("#log li", (lis) => lis.map((l) => l.textContent).find((t) => /ack \d+: accepted/.test(t)));
  say(`acknowledged: ${acked}`);
  // The drawn path now ends at the waypoint (appended to the plan, as the tool did).
  const steered = [...planned, [6, 1]];
  await until("the desired path after the waypoint", (want) => {
    const p = window.tandemLive.desiredPath();
    return p.length === want.length && p.every((q, i) => q[0] === want[i][0] && q[1] === want[i][1]);
  }, 20000, steered);
  say(`desired path ${JSON.stringify(await page.evaluate(() => window.tandemLive.desiredPath()))}`);
  // Let the plots draw the latest points, then the picture.
  await until("the plots after the waypoint", (n) => window.tandemLive.plotPoints() >= n + 20, 20000, second);
  await page.screenshot({ path: shot });
  say(`screenshot ${shot}`);
  // The stop button ends the run.
  await page.click("#stop");
  await until("the stop's answer", () => [...document.querySelectorAll("#log li")].some((li) => /stopping the run/.test(li.textContent)),
              20000);
  say("stop answered");
  if (problems.length) throw new Error(problems.join("; "));
  await browser.close();
  process.exit(0);
} catch (e) {
  console.error(`page_check: FAIL: ${e.message}`);
  if (page) {
    const state = await page.evaluate(() => ({
      live: window.tandemLive ? { ...window.tandemLive.counts, points: window.tandemLive.plotPoints(),
                                  t: window.tandemLive.simTime() } : null,
      connection: document.getElementById("connection")?.textContent,
      log: [...document.querySelectorAll("#log li")].slice(0, 10).map((l) => l.textContent),
    })).catch((x) => ({ error: x.message }));
    console.error(`page_check: page state ${JSON.stringify(state)}`);
    if (problems.length) console.error(`page_check: ${problems.join("; ")}`);
    await page.screenshot({ path: shot.replace(/\.png$/, "-failed.png") }).catch(() => {});
  }
  if (browser) await browser.close().catch(() => {});
  process.exit(1);
}
