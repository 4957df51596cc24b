// The live page: a client of the ground station's Foxglove WebSocket protocol (foxglove.websocket.v1) on the
// port that served it. It subscribes to the tool, telemetry, base, cable and event channels, plots them with
// uPlot, draws the side view on a canvas (with the desired path that the /scene channel draws: the plan as the
// tool's acknowledgements left it), and publishes operator commands on /command as
// {"command": "LINE"} — the lines of the ground station's terminal. A dimension: 3 run (serverInfo metadata
// "dimension": "3") is drawn in 3-D instead of the side view (view3d.js, on three.js, loaded only then), with a z
// plot, σ on three axes, and a waypoint form that sends "waypoint X Y Z DURATION". With ?token=TOKEN in the page's address
// the token goes with the WebSocket (needed for commands whenever the ground station has a --live-token-file;
// without it the page watches only, and the answer to a command says so).
"use strict";

(() => {
  const MAX_POINTS = 30000;  // per series: 10 min at 50 Hz
  const TOPICS = ["/tool/state", "/tool/telemetry", "/base/state", "/cable", "/scene", "/events"];
  const $ = (id) => document.getElementById(id);

  // ---- state ----
  const meta = {};
  const channels = new Map();     // channel id -> topic
  const subscriptions = new Map();  // subscription id -> topic
  let ws = null;
  let commandChannel = 0;
  let latest = { tool: null, telemetry: null, base: null, cable: null };
  let desiredPath = [];  // planar points of the scene's "desired_path" line strip (scene (x, 0, z) is planar (x, y))
  let space = false;     // a dimension: 3 run
  let view = null;       // its 3-D view (view3d.js), once loaded
  let scene3 = null;     // the newest /scene of a 3-D run and its time stamp: [message, ns]
  let simTime = 0;
  let dirty = false;
  const counts = { messages: 0, statuses: 0 };

  // ---- plots ----
  const series = {
    x: [[], [], []], y: [[], [], []], error: [[], []], tension: [[], [], []], sigma: [[], [], [], [], []],
  };
  function makePlot(el, lines) {
    const opts = {
      width: el.clientWidth || 420, height: 200, legend: { live: false },
      scales: { x: { time: false } },
      axes: [{ label: "t [s]" }, {}],
      series: [{ label: "t" }, ...lines.map(([label, stroke, dash]) => ({ label, stroke, width: 1.5, dash }))],
    };
    return new uPlot(opts, Array.from({ length: lines.length + 1 }, () => []), el);
  }
  const plots = typeof uPlot === "function" ? {
    x: makePlot($("plot-x"), [["x", "#1f77b4"], ["x desired", "#ff7f0e", [6, 4]]]),
    y: makePlot($("plot-y"), [["y", "#1f77b4"], ["y desired", "#ff7f0e", [6, 4]]]),
    error: makePlot($("plot-error"), [["|error|", "#d62728"]]),
    tension: makePlot($("plot-tension"), [["at the tool", "#2ca02c"], ["at the base", "#9467bd"]]),
    sigma: makePlot($("plot-sigma"), [["σx true", "#1f77b4"], ["σx estimate", "#1f77b4", [6, 4]],
                                      ["σy true", "#d62728"], ["σy estimate", "#d62728", [6, 4]]]),
  } : null;
  if (!plots) log("error", "uPlot is not installed next to the page: no plots (see the ground station's log)");

  function push(name, values) {
    const s = series[name];
    for (let i = 0; i < s.length; ++i) s[i].push(values[i]);
    if (s[0].length > MAX_POINTS) for (const a of s) a.splice(0, a.length - MAX_POINTS);
    dirty = true;
  }

  // A dimension: 3 run: a z plot, σ on three axes, the 3-D view instead of the side view, z in the forms.
  function enterSpace() {
    space = true;
    $("fig-z").hidden = false;
    $("side-view").closest("figure").hidden = true;
    $("fig-3d").hidden = false;
    $("wp-z-label").hidden = false;
    const z = document.createElement("option");
    z.textContent = "z";
    $("dist-axis").append(z);
    disturbance.z = "off";
    fromScenario.z = true;
    series.z = [[], [], []];
    series.sigma = [[], [], [], [], [], [], []];
    if (plots) {
      plots.z = makePlot($("plot-z"), [["z", "#1f77b4"], ["z desired", "#ff7f0e", [6, 4]]]);
      plots.sigma.destroy();
      plots.sigma = makePlot($("plot-sigma"), [["σx true", "#1f77b4"], ["σx estimate", "#1f77b4", [6, 4]],
                                               ["σy true", "#d62728"], ["σy estimate", "#d62728", [6, 4]],
                                               ["σz true", "#2ca02c"], ["σz estimate", "#2ca02c", [6, 4]]]);
      resize();
    }
    import("./view3d.js").then((m) => {
      view = m.createView($("view-3d"));
      dirty = true;
    }).catch((e) => log("error", `no 3-D view: ${e.message} (three.js is installed beside the page: see the ground station's log)`));
  }

  // ---- messages ----
  function onToolState(m) {
    latest.tool = m;
    push("x", [m.t_s, m.p_m.x, m.p_desired_m.x]);
    push("y", [m.t_s, m.p_m.y, m.p_desired_m.y]);
    if (space) push("z", [m.t_s, m.p_m.z, m.p_desired_m.z]);
  }
  function onTelemetry(m) {
    latest.telemetry = m;
    push("error", [m.t_s, m.error_norm_m]);
    const st = m.sigma_true_mps2, sh = m.sigma_hat_mps2;
    push("sigma", space ? [m.t_s, st.x, sh.x, st.y, sh.y, st.z, sh.z] : [m.t_s, st.x, sh.x, st.y, sh.y]);
  }
  function onCable(m) {
    latest.cable = m;
    push("tension", [m.t_s, m.tension_tool_n, m.tension_base_n]);
  }
  function onEvent(e) {
    if (e.kind === "alarm" || e.kind === "alarm_cleared") {
      const list = $("alarms");
      const none = list.querySelector(".none");
      if (none) none.remove();
      if (e.kind === "alarm_cleared") {
        // "alarm cleared at step K: CableState from tandem-cable-sim again" clears "ALARM ...: no CableState from
        // tandem-cable-sim since ...".
        const m = /: (.+) again$/.exec(e.text);
        for (const li of list.querySelectorAll(".raised"))
          if (m && li.textContent.includes(`no ${m[1]} since`)) li.className = "cleared";
        return;
      }
      const li = document.createElement("li");
      li.className = "raised";
      li.textContent = e.text;
      list.prepend(li);
    } else if (e.kind === "ack" || e.kind === "refused") {
      log(e.kind === "refused" ? "error" : "info", e.text, "event");
    }
  }
  function onScene(m, tNs) {
    if (space) {  // drawn whole by the 3-D view: one step's bodies, cable, desired point and path together
      scene3 = [m, tNs];
      dirty = true;
      const e = m.entities.find((x) => x.id === "desired_path");
      if (e && e.lines.length) desiredPath = e.lines[0].points.map((p) => ({ x: p.x, y: p.y, z: p.z }));
      return;
    }
    const e = m.entities.find((x) => x.id === "desired_path");
    if (!e || !e.lines.length) return;
    const pts = e.lines[0].points;
    if (pts.length === desiredPath.length && pts.every((p, i) => p.x === desiredPath[i].x && p.z === desiredPath[i].y)) return;
    desiredPath = pts.map((p) => ({ x: p.x, y: p.z }));
    dirty = true;
  }
  const handlers = {
    "/tool/state": onToolState, "/tool/telemetry": onTelemetry, "/base/state": (m) => { latest.base = m; dirty = true; },
    "/cable": onCable, "/scene": onScene, "/events": onEvent,
  };

  const recent = [];  // the last lines logged: an answer that comes both as a status and on /events is shown once
  function log(level, text, kind) {
    if (recent.includes(text)) return;
    recent.push(text);
    if (recent.length > 20) recent.shift();
    const li = document.createElement("li");
    li.className = kind === "sent" ? "sent" : level;
    li.textContent = `${simTime.toFixed(2)} s  ${text}`;
    const ol = $("log");
    ol.prepend(li);
    while (ol.children.length > 200) ol.lastChild.remove();
  }

  // ---- WebSocket (foxglove.websocket.v1) ----
  function connect() {
    const token = new URLSearchParams(location.search).get("token");
    const url = `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/` +
                (token ? `?token=${encodeURIComponent(token)}` : "");
    ws = new WebSocket(url, ["foxglove.websocket.v1"]);
    ws.binaryType = "arraybuffer";
    ws.onopen = () => setConnection("open", "connected");
    ws.onclose = () => { setConnection("closed", "disconnected"); commandChannel = 0; };
    ws.onmessage = (ev) => (typeof ev.data === "string" ? onText(JSON.parse(ev.data)) : onBinary(ev.data));
  }
  function send(obj) { if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(obj)); }
  function setConnection(cls, text) { const b = $("connection"); b.className = `badge ${cls}`; b.textContent = text; }

  function onText(m) {
    if (m.op === "serverInfo") {
      Object.assign(meta, m.metadata || {});
      if (meta.dimension === "3" && !space) enterSpace();
      $("scenario").textContent = meta.scenario ? `${meta.scenario} · ${meta.mode}${space ? " · 3-D" : ""}` : "live";
      onDisturbanceMeta();
      commandChannel = 1;
      send({ op: "advertise", channels: [{ id: commandChannel, topic: "/command", encoding: "json",
                                           schemaName: "tandem.Command" }] });
    } else if (m.op === "advertise") {
      const subs = [];
      for (const c of m.channels) {
        channels.set(c.id, c.topic);
        if (TOPICS.includes(c.topic)) { const id = subscriptions.size + 1; subscriptions.set(id, c.topic); subs.push({ id, channelId: c.id }); }
      }
      if (subs.length) send({ op: "subscribe", subscriptions: subs });
    } else if (m.op === "status") {
      ++counts.statuses;
      log(["info", "warning", "error"][m.level] || "info", m.message);
    }
  }
  const decoder = new TextDecoder();
  function onBinary(buf) {
    const v = new DataView(buf);
    const op = v.getUint8(0);
    if (op === 1) {
      const topic = subscriptions.get(v.getUint32(1, true));
      const h = topic && handlers[topic];
      if (!h) return;
      ++counts.messages;
      h(JSON.parse(decoder.decode(new Uint8Array(buf, 13))), v.getBigUint64(5, true));
    } else if (op === 2) {
      simTime = Number(v.getBigUint64(1, true)) / 1e9;
      showProgress();
    }
  }

  function command(line) {
    if (!commandChannel || ws.readyState !== WebSocket.OPEN) { log("error", `not connected: '${line}' not sent`); return; }
    const body = new TextEncoder().encode(JSON.stringify({ command: line }));
    const frame = new Uint8Array(5 + body.length);
    new DataView(frame.buffer).setUint32(1, commandChannel, true);
    frame[0] = 1;
    frame.set(body, 5);
    ws.send(frame);
    log("info", `> ${line}`, "sent");
  }

  // ---- progress and drawing ----
  function showProgress() {
    const d = Number(meta.duration_s) || 0;
    $("progress-bar").style.width = d > 0 ? `${Math.min(100, (100 * simTime) / d).toFixed(1)}%` : "0";
    $("progress-text").textContent = `t = ${simTime.toFixed(2)} s` + (d > 0 ? ` of ${d} s` : "");
  }

  function drawSideView() {
    const cv = $("side-view");
    const g = cv.getContext("2d");
    const { tool, base, cable } = latest;
    g.clearRect(0, 0, cv.width, cv.height);
    const pts = [];
    if (cable) pts.push(...cable.nodes_m);
    if (tool) pts.push(tool.p_m, tool.p_desired_m);
    if (base) pts.push(base.p_m);
    if (!pts.length) return;
    pts.push(...desiredPath);
    let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
    for (const p of pts) { x0 = Math.min(x0, p.x); x1 = Math.max(x1, p.x); y0 = Math.min(y0, p.y); y1 = Math.max(y1, p.y); }
    const pad = 1.0, span = Math.max(x1 - x0, y1 - y0, 1) + 2 * pad;
    const s = Math.min(cv.width, cv.height) / span;
    const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    const X = (x) => cv.width / 2 + (x - cx) * s, Y = (y) => cv.height / 2 - (y - cy) * s;
    g.strokeStyle = "#e3e7eb"; g.lineWidth = 1;  // 1 m grid
    for (let gx = Math.floor(cx - cv.width / 2 / s); gx <= cx + cv.width / 2 / s; ++gx) { g.beginPath(); g.moveTo(X(gx), 0); g.lineTo(X(gx), cv.height); g.stroke(); }
    for (let gy = Math.floor(cy - cv.height / 2 / s); gy <= cy + cv.height / 2 / s; ++gy) { g.beginPath(); g.moveTo(0, Y(gy)); g.lineTo(cv.width, Y(gy)); g.stroke(); }
    if (cable) {
      g.strokeStyle = "#555"; g.lineWidth = 2; g.beginPath();
      cable.nodes_m.forEach((p, i) => (i ? g.lineTo(X(p.x), Y(p.y)) : g.moveTo(X(p.x), Y(p.y))));
      g.stroke();
    }
    const body = (p, beta, color, label) => {
      g.save(); g.translate(X(p.x), Y(p.y)); g.rotate(-beta);
      g.fillStyle = color; g.fillRect(-16, -4, 32, 8); g.restore();
      g.fillStyle = color; g.font = "12px system-ui"; g.fillText(label, X(p.x) + 18, Y(p.y) - 8);
    };
    if (desiredPath.length) {
      g.strokeStyle = "#ff7f0e"; g.lineWidth = 1.5; g.setLineDash([6, 4]); g.beginPath();
      desiredPath.forEach((p, i) => (i ? g.lineTo(X(p.x), Y(p.y)) : g.moveTo(X(p.x), Y(p.y))));
      g.stroke(); g.setLineDash([]);
      g.fillStyle = "#ff7f0e";
      for (const p of desiredPath) { g.beginPath(); g.arc(X(p.x), Y(p.y), 3, 0, 2 * Math.PI); g.fill(); }
    }
    if (tool) {
      g.strokeStyle = "#ff7f0e"; g.lineWidth = 2; g.beginPath();
      g.arc(X(tool.p_desired_m.x), Y(tool.p_desired_m.y), 6, 0, 2 * Math.PI); g.stroke();
      body(tool.p_m, tool.beta_rad, "#1f77b4", "tool");
    }
    if (base) body(base.p_m, base.beta_rad, "#9467bd", "base");
  }

  // Drawn at most 10 times a second: enough to watch, and light on a machine that also runs the simulation.
  let lastDraw = 0;
  function frame(now) {
    requestAnimationFrame(frame);
    if (!dirty || now - lastDraw < 100) return;
    lastDraw = now;
    dirty = false;
    if (plots) for (const [name, p] of Object.entries(plots)) p.setData(series[name]);
    if (!space) drawSideView();
    else if (view && scene3) view.draw(scene3[0], scene3[1]);
  }

  function resize() {
    if (!plots) return;
    for (const p of Object.values(plots)) p.setSize({ width: p.root.parentElement.clientWidth - 4, height: 200 });
    if (view) view.resize();
  }

  // ---- controls ----
  $("waypoint-form").addEventListener("submit", (ev) => {
    ev.preventDefault();
    const z = space ? ` ${$("wp-z").value}` : "";  // a 3-D run's waypoint: x y z duration
    command(`waypoint ${$("wp-x").value} ${$("wp-y").value}${z} ${$("wp-d").value}`);
  });
  // The disturbance toggle shows what acts on the chosen axis (a 3-D run's: x, y or z): the scenario's disturbance
  // (serverInfo metadata disturbance_x / _y / _z, "off" or "sin A W PHI T0" / "step A T0") until the page switches it. The base
  // goes over to a switched disturbance smoothly (a kinematic base in 1 s, docs/MODEL.md), so switching it on at
  // phase 0 or off never jolts the cable.
  const disturbance = { x: "off", y: "off" };  // per axis: "off" or the line after "disturb AXIS"
  const fromScenario = { x: true, y: true };
  function showDisturbance() {
    const axis = $("dist-axis").value;
    const d = disturbance[axis];
    $("dist-on").checked = d !== "off";
    const w = d.split(" ");
    if (w[0] === "sin") { $("dist-amp").value = w[1]; $("dist-freq").value = w[2]; }
    const unit = meta.base_mode === "dynamic" ? "N" : "m";
    $("dist-unit").textContent = unit;
    const what = d === "off" ? "off" : w[0] === "sin" ? `${w[1]} ${unit} sinusoid at ${w[2]} rad/s` : `${w[1]} ${unit} step`;
    $("dist-state").textContent = `${axis}: ${what}${fromScenario[axis] && d !== "off" ? " (the scenario's)" : ""}`;
  }
  function onDisturbanceMeta() {
    for (const axis of space ? ["x", "y", "z"] : ["x", "y"]) {
      const d = meta[`disturbance_${axis}`];
      if (d) { disturbance[axis] = d; fromScenario[axis] = true; }
    }
    showDisturbance();
  }
  $("dist-axis").addEventListener("change", showDisturbance);
  $("dist-on").addEventListener("change", (ev) => {
    const axis = $("dist-axis").value;
    const was = disturbance[axis];
    const line = ev.target.checked ? `sin ${$("dist-amp").value} ${$("dist-freq").value} 0` : "off";
    command(`disturb ${axis} ${line}`);
    if (!ev.target.checked && was !== "off" && fromScenario[axis])
      log("info", `${axis}: the scenario's disturbance switched off (the base eases out of it); check the box to switch a sinusoid on again`);
    disturbance[axis] = line;
    fromScenario[axis] = false;
    showDisturbance();
  });
  $("stop").addEventListener("click", () => command("stop"));
  window.addEventListener("resize", resize);

  // For the page's tests (tests/live/page_check.mjs): what arrived and what the plots hold.
  window.tandemLive = { counts, plotPoints: () => (plots ? plots.x.data[0].length : 0), simTime: () => simTime,
                        disturbance: () => ({ ...disturbance }),
                        desiredPath: () => desiredPath.map((p) => (space ? [p.x, p.y, p.z] : [p.x, p.y])),
                        dimension: () => (space ? 3 : 2),
                        // each plot's points and series: {x: [points, series], ...}
                        plots: () => Object.fromEntries(Object.entries(plots || {}).map(([k, p]) => [k, [p.data[0].length, p.series.length - 1]])),
                        view3d: () => (view ? view.state() : null),
                        view3dOrbit: () => (view ? { azimuth: view.orbit.azimuth, elevation: view.orbit.elevation } : null),
                        log: () => [...document.querySelectorAll("#log li")].map((l) => l.textContent) };

  connect();
  resize();
  requestAnimationFrame(frame);
})();
