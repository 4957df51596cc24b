// The live page of a dimension: 3 run in headless Chromium (Debian's /usr/bin/chromium, driven by puppeteer-core):
// the page loads from the ground station and says dimension 3; three.js comes from the ground station too (the
// page fetches nothing else); its 3-D view has a WebGL context, draws (pixels other than the background) and
// holds the tool, base, cable, desired point and path objects; dragging on it turns the view; the x, y, z,
// error, tension and σ plots fill (σ on three axes); a waypoint typed into its form goes out as
// "waypoint X Y Z DURATION" and the station's answer is shown in the page's log; the disturbance toggle on z shows
// the scenario's disturbance and, unchecked, sends "disturb z off", acknowledged by the base; a screenshot is written; the
// stop button stops the run. What the view held at one moment (its objects' poses and the time stamp of the
// scene drawn) is written to STATE.json, for the test to compare with the run's CSV files once they are complete.
//
// usage: node page_check3d.mjs WEB_DIR URL SCREENSHOT.png STATE.json
// Exits 0 when all of that holds, 1 naming what did not (within its time-outs), 2 on a usage error.
import { createRequire } from "node:module";
import { writeFileSync } from "node:fs";

const [webDir, url, shot, stateFile] = process.argv.slice(2);
if (!webDir || !url || !shot || !stateFile) {
  console.error("usage: node page_check3d.mjs WEB_DIR URL SCREENSHOT.png STATE.json");
  process.exit(2);
}
const require = createRequire(`${webDir}/package.json`);
const puppeteer = require("puppeteer-core");

const say = (s) => console.log(`page_check3d: ${s}`);
let browser, page;
const problems = [];
const requested = [];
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
    // Root in a container: no sandbox. No GPU here: WebGL on Chromium's software renderer (SwiftShader).
    args: ["--no-sandbox", "--disable-dev-shm-usage", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
  });
  page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 1100 });
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("console", (m) => { if (m.type() === "error") problems.push(`console: ${m.text()}`); });
  page.on("request", (r) => requested.push(r.url()));
  const res = await page.goto(url, { waitUntil: "load", timeout: 30000 });
  if (!res || res.status() !== 200) throw new Error(`GET ${url}: ${res ? res.status() : "no response"}`);
  await until("the page says dimension 3", () => window.tandemLive && window.tandemLive.dimension() === 3, 20000);
  await until("the 3-D view drew a scene", () => { const s = window.tandemLive.view3d(); return s && s.t_ns !== null && s.frames > 0; }, 30000);
  const first = await page.evaluate(() => window.tandemLive.view3d());
  say(`three.js r${first.revision}; WebGL ${first.webgl ? "yes" : "no"} (WebGL2 ${first.webgl2 ? "yes" : "no"}); objects ${first.objects.join(", ")}`);
  if (!first.webgl) throw new Error("the 3-D view has no WebGL context");
  for (const o of ["base", "tool", "cable", "desired", "desired_path"])
    if (!first.objects.includes(o)) throw new Error(`the 3-D scene holds no ${o}: ${first.objects}`);
  if (!first.tool.visible || !first.base.visible || first.cable.length < 2)
    throw new Error(`the 3-D view does not show the bodies and the cable: ${JSON.stringify(first)}`);
  if (first.painted < 0.01 * first.pixels) throw new Error(`the 3-D canvas is blank: ${first.painted} of ${first.pixels} pixels drawn`);
  say(`canvas: ${first.painted} of ${first.pixels} sampled pixels drawn`);
  // paper3d.yaml's plan: the tool's start (5, 0, 0), then (7, 1.5, 2).
  const planned = [[5, 0, 0], [7, 1.5, 2]];
  if (JSON.stringify(first.desiredPath) !== JSON.stringify(planned))
    throw new Error(`desired path drawn ${JSON.stringify(first.desiredPath)}, want ${JSON.stringify(planned)}`);
  // The plots fill, then keep filling: x, y, z against the desired, σ on three axes (6 series).
  const want = { x: 2, y: 2, z: 2, error: 1, tension: 2, sigma: 6 };
  await until("every plot fills", (w) => {
    const p = window.tandemLive.plots();
    return Object.keys(w).every((k) => p[k] && p[k][0] >= 20 && p[k][1] === w[k]);
  }, 30000, want);
  const n0 = await page.evaluate(() => window.tandemLive.plotPoints());
  await until("the plots keep filling", (n) => window.tandemLive.plotPoints() >= n + 20, 20000, n0);
  say(`plots ${JSON.stringify(await page.evaluate(() => window.tandemLive.plots()))}`);
  // The view turns: a drag on the canvas changes the camera's azimuth and draws again.
  const canvas = await page.$("#view-3d-canvas");
  const box = await canvas.boundingBox();
  const before = await page.evaluate(() => window.tandemLive.view3d());
  const az0 = await page.evaluate(() => window.tandemLive.view3dOrbit());
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2 + 30, { steps: 6 });
  await page.mouse.up();
  const az1 = await page.evaluate(() => window.tandemLive.view3dOrbit());
  const after = await page.evaluate(() => window.tandemLive.view3d());
  if (!(Math.abs(az1.azimuth - az0.azimuth) > 0.5 && az1.elevation !== az0.elevation && after.frames > before.frames))
    throw new Error(`the drag did not turn the view: ${JSON.stringify({ az0, az1, frames: [before.frames, after.frames] })}`);
  say(`dragged: azimuth ${az0.azimuth.toFixed(3)} -> ${az1.azimuth.toFixed(3)} rad, elevation ${az0.elevation.toFixed(3)} -> ${az1.elevation.toFixed(3)} rad`);
  // What the view holds now, for the comparison with the CSV files.
  writeFileSync(stateFile, JSON.stringify(await page.evaluate(() => window.tandemLive.view3d())));
  // A 3-D waypoint from the form: the command line it sends, and the station's answer in the log.
  await page.$eval("#wp-x", (e) => { e.value = "6"; });
  await page.$eval("#wp-y", (e) => { e.value = "1"; });
  await page.$eval("#wp-z", (e) => { e.value = "1.5"; });
  await page.$eval("#wp-d", (e) => { e.value = "2"; });
  await page.click("#wp-send");
  await until("the waypoint sent as 'waypoint 6 1 1.5 2'", () => window.tandemLive.log().some((t) => /s  > waypoint 6 1 1\.5 2$/.test(t)), 10000);
  await until("the station's answer to the waypoint in the page's log", () => window.tandemLive.log().some((t) =>
    /s  (error: .+|command \d+ sent to tandem-tool-uav: .*waypoint.*)$/.test(t)), 20000);
  const answer = await page.evaluate(() => window.tandemLive.log().find((t) => /s  (error: |command \d+ sent)/.test(t)));
  say(`sent 'waypoint 6 1 1.5 2'; answered: ${answer.replace(/^\S+ s  /, "")}`);
  // The disturbance toggle on z, a 3-D run's axis: it starts from the scenario's (paper3d.yaml: 0.1 sin t on z);
  // unchecked, it sends "disturb z off", which the base acknowledges; the page then waits (on the run's time) until
  // the base has flown 1.5 s past that step, for the test to find z off in base.csv.
  await page.select("#dist-axis", "z");
  const toggle = await page.evaluate(() => ({ on: document.getElementById("dist-on").checked,
    text: document.getElementById("dist-state").textContent }));
  if (!toggle.on || toggle.text !== "z: 0.1 m sinusoid at 1 rad/s (the scenario's)")
    throw new Error(`the z disturbance toggle does not show the scenario's disturbance: ${JSON.stringify(toggle)}`);
  await page.click("#dist-on");
  await until("'disturb z off' sent and acknowledged by the base", () => window.tandemLive.log().some((t) => /s  > disturb z off$/.test(t)) &&
    window.tandemLive.log().some((t) => /ack \d+: accepted by tandem-base-uav at step \d+/.test(t)), 20000);
  const baseAck = await page.evaluate(() => window.tandemLive.log().find((t) => /ack \d+: accepted by tandem-base-uav/.test(t)));
  const ackStep = Number(/at step (\d+)/.exec(baseAck)[1]);
  await until("the run 1.5 s past the base's step", (k) => window.tandemLive.simTime() >= k * 1e-3 + 1.5, 60000, ackStep);
  say(`z disturbance toggle: '${toggle.text}', unchecked: ${baseAck.replace(/^\S+ s  /, "")}`);
  await page.screenshot({ path: shot });
  say(`screenshot ${shot}`);
  // Nothing but the ground station's own files (no network).
  const foreign = requested.filter((u) => !u.startsWith(url) && !u.startsWith("data:"));
  if (foreign.length) throw new Error(`the page fetched from elsewhere: ${foreign.join(", ")}`);
  for (const f of ["three.module.js", "three.core.js", "view3d.js"])
    if (!requested.some((u) => u.endsWith(`/${f}`))) throw new Error(`${f} was not loaded from the ground station`);
  await page.click("#stop");
  await until("the stop's answer", () => window.tandemLive.log().some((t) => /stopping the run/.test(t)), 20000);
  say("stop answered");
  if (problems.length) throw new Error(problems.join("; "));
  await browser.close();
  process.exit(0);
} catch (e) {
  console.error(`page_check3d: FAIL: ${e.message}`);
  if (page) {
    const state = await page.evaluate(() => ({
      live: window.tandemLive ? { ...window.tandemLive.counts, dimension: window.tandemLive.dimension(),
                                  plots: window.tandemLive.plots(), t: window.tandemLive.simTime() } : null,
      connection: document.getElementById("connection")?.textContent,
      log: [...document.querySelectorAll("#log li")].slice(0, 10).map((l) => l.textContent),
    })).catch((x) => ({ error: x.message }));
    console.error(`page_check3d: page state ${JSON.stringify(state)}`);
    if (problems.length) console.error(`page_check3d: ${problems.join("; ")}`);
    await page.screenshot({ path: shot.replace(/\.png$/, "-failed.png") }).catch(() => {});
  }
  if (browser) await browser.close().catch(() => {});
  process.exit(1);
}
