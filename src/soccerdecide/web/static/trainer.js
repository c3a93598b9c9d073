// soccerdecide Trainer page: draws what the server sends, sends what the operator does.
// All logic (world, logging, trials) lives on the server (web/session.py); this file only displays.
"use strict";

const trainer = (window.trainer = { hello: null, state: null, rate: 0, replies: [], errors: [], ws: null });
const $ = (id) => document.getElementById(id);
const canvas = $("field");
const ctx = canvas.getContext("2d");
const trail = [];
let nextId = 1;
let received = 0;

// ------------------------------------------------------------------ channel
function open() {
  const proto = location.protocol === "https:" ? "wss" : "ws";
  const ws = new WebSocket(`${proto}://${location.host}/ws`);
  trainer.ws = ws;
  ws.onopen = () => setPill($("link"), "page: online", true);
  ws.onclose = () => {
    setPill($("link"), "page: offline (reconnecting)", false);
    setTimeout(open, 1000);
  };
  ws.onmessage = (ev) => {
    const msg = JSON.parse(ev.data);
    if (msg.type === "state") {
      received += 1;
      onState(msg);
    } else if (msg.type === "hello") {
      onHello(msg);
    } else if (msg.type === "reply") {
      trainer.replies.push(msg);
      onReply(msg);
    } else if (msg.type === "error") {
      trainer.errors.push(msg);
      say(msg.message, false);
    }
  };
}

function send(message) {
  if (!trainer.ws || trainer.ws.readyState !== WebSocket.OPEN) {
    say("not connected to the Trainer server", false);
    return;
  }
  trainer.ws.send(JSON.stringify({ ...message, id: nextId++ }));
}
trainer.send = send;

setInterval(() => {
  trainer.rate = received;
  received = 0;
  $("rate").textContent = `${trainer.rate} updates/s`;
}, 1000);

function say(text, ok) {
  const m = $("message");
  m.textContent = text;
  m.className = ok ? "message ok" : "message";
}

function setPill(el, text, on, cls) {
  el.textContent = text;
  el.className = "pill" + (on ? "" : " off") + (cls ? " " + cls : "");
}

// ------------------------------------------------------------------ messages in
function onHello(h) {
  trainer.hello = h;
  $("worldname").textContent = `world: ${h.world} · field ${h.field.name} ${h.field.length}×${h.field.width} m`;
  $("trial-index").max = h.trials.count - 1;
  const tbody = $("keys").querySelector("tbody");
  tbody.innerHTML = "";
  for (const k of h.keys) {
    const tr = document.createElement("tr");
    const keys = k.keys.map((key) => `<kbd>${keyLabel(key)}</kbd>`).join("");
    tr.innerHTML = `<td>${k.label}</td><td>${keys}</td>`;
    tbody.appendChild(tr);
  }
  const fr = $("feature-rows");
  fr.innerHTML = "";
  for (const name of h.features) {
    const tr = document.createElement("tr");
    tr.innerHTML = `<th>${name}</th><td id="f-${name}">-</td>`;
    fr.appendChild(tr);
  }
}

function keyLabel(key) {
  return { " ": "Space", arrowup: "↑", arrowdown: "↓", arrowleft: "←", arrowright: "→" }[key] || key.toUpperCase();
}

function onReply(r) {
  const texts = {
    connect: () => `connected; data file ${r.file}`,
    disconnect: () => (r.file ? `disconnected; wrote ${r.file} (${r.rows} rows)` : "disconnected (no rows logged)"),
    drop: () => `episode ${r.episode}: ball at (${r.ball.map((v) => v.toFixed(2)).join(", ")})` +
      (r.velocity ? ` thrown at (${r.velocity.map((v) => v.toFixed(1)).join(", ")}) m/s` : ""),
    action: () => r.action,
    stop: () => (r.trial ? `trial ${r.trial.index}: ${r.trial.outcome}` : "STOP: logging paused"),
    trial_start: () => `trial ${r.trial.index}: waiting for the first action`,
    operator: () => `operator: ${r.operator}`,
    engine_load: () => `model ${r.model} (${r.kind}) loaded: round ${r.round}; corrections go to ${r.file}`,
    engine_drive: () => `the engine drives (round ${r.round}); an action key takes over`,
    retrain: () => `retrained in ${fmt(r.fit_s, 1)} s on ${r.rows} rows (${r.correction_rows} corrections): ` +
      `round ${r.round} engine ${r.model} drives from now on`,
  };
  if (r.command === "engine_load" || r.command === "retrain") $("engine-text").textContent = r.text;
  say((texts[r.command] || (() => r.command))(), true);
}

function fmt(v, digits = 3) {
  return typeof v === "number" ? v.toFixed(digits) : v === null || v === undefined ? "-" : String(v);
}

function onState(s) {
  const prev = trainer.state;
  trainer.state = s;
  setPill($("connstate"), s.connected ? "connected" : "disconnected", s.connected);
  $("connect").disabled = s.connected;
  $("disconnect").disabled = !s.connected;
  for (const b of document.querySelectorAll(".actions button")) {
    b.classList.toggle("active", b.dataset.skill === s.action);
  }
  const L = s.logging;
  if (L.recording) setPill($("rec"), "● logging", true, "rec");
  else setPill($("rec"), s.trial ? "trial (no dataset rows)" : s.paused || "not logging (STOP)", false);
  $("log-rows").textContent = L.rows;
  $("log-episode").textContent = L.episode < 0 ? "-" : L.episode;
  $("log-file").textContent = L.file || "-";
  $("log-journal").textContent = L.journal || "-";
  $("log-finished").textContent = L.finished.length ? L.finished.join(", ") : "-";
  if (s.features) {
    for (const [k, v] of Object.entries(s.features)) {
      const cell = $(`f-${k}`);
      if (cell) cell.textContent = k === "current_skill" ? (v === null ? "- (STOP)" : `${v} ${trainer.hello.skills[v]}`) : fmt(v);
    }
  }
  const e = s.engine;
  $("engine-info").textContent = e
    ? `${e.model} (${e.kind}), round ${e.round} · ${e.driver === "engine" ? "the engine drives" :
      e.driver === "person" ? "you drive (correcting)" : "nobody drives"} · engine proposes ${e.proposal || "-"} · ` +
      `${e.corrections} correction rows${e.busy ? " · retraining…" : ""}`
    : "no model loaded";
  $("engine-drive").disabled = !e;
  $("retrain").disabled = !e || e.busy;
  const t = s.trial;
  if (t) {
    const p = t.placement;
    $("trial-info").textContent =
      `trial ${t.index}: ball (${fmt(p.ball[0], 2)}, ${fmt(p.ball[1], 2)}), ` +
      `robot (${fmt(p.robot[0], 2)}, ${fmt(p.robot[1], 2)}, ${fmt((p.robot[2] * 180) / Math.PI, 0)}°)\n` +
      (t.started ? `time ${fmt(t.time_s, 2)} s / ${t.timeout_s} s · changes ${t.action_changes} · falls ${t.falls}`
        : "timer starts with the first action; STOP ends the trial");
  } else {
    $("trial-info").textContent = "";
    if (!prev || prev.next_trial !== s.next_trial) $("trial-index").value = s.next_trial;
  }
  const lt = s.last_trial;
  $("trial-last").textContent = lt
    ? `last: trial ${lt.index} ${lt.outcome}` + (lt.files ? ` in ${fmt(lt.time_s, 2)} s, ${lt.action_changes} changes, ` +
      `${lt.falls} falls\n${lt.files[0]}` : "")
    : "";
  if (s.robot) {
    if (prev && prev.robot && s.cycle < prev.cycle) trail.length = 0;
    if (!trail.length || Math.hypot(trail[trail.length - 1][0] - s.robot[0], trail[trail.length - 1][1] - s.robot[1]) > 0.02) {
      trail.push([s.robot[0], s.robot[1]]);
      if (trail.length > 2000) trail.shift();
    }
    $("status").textContent =
      `t ${fmt(s.time_s, 2)} s · cycle ${s.cycle} · robot (${fmt(s.robot[0], 2)}, ${fmt(s.robot[1], 2)}, ` +
      `${fmt((s.robot[2] * 180) / Math.PI, 1)}°) · ball (${fmt(s.ball[0], 2)}, ${fmt(s.ball[1], 2)}) · ` +
      `action ${s.action || "STOP"}${s.fallen ? " · FALLEN" : ""} · falls ${s.falls}`;
  }
  if (prev && prev.logging.episode !== L.episode) trail.length = 0;
  if (prev && !prev.trial && t) trail.length = 0;
  draw(s);
}

// ------------------------------------------------------------------ drawing
function geometry() {
  const f = trainer.hello.field;
  const w = f.length + 2 * f.border, h = f.width + 2 * f.border;
  const scale = Math.min(canvas.width / w, canvas.height / h);
  const ox = canvas.width / 2, oy = canvas.height / 2;
  return { f, scale, px: (x) => ox + x * scale, py: (y) => oy - y * scale };
}

function drawField(T) {
  const { f, scale, px, py } = T;
  ctx.strokeStyle = "rgba(255,255,255,.9)";
  ctx.lineWidth = 2;
  ctx.strokeRect(px(-f.length / 2), py(f.width / 2), f.length * scale, f.width * scale);
  ctx.beginPath(); ctx.moveTo(px(0), py(f.width / 2)); ctx.lineTo(px(0), py(-f.width / 2)); ctx.stroke();
  ctx.beginPath(); ctx.arc(px(0), py(0), 2 * scale, 0, 2 * Math.PI); ctx.stroke();
  const gw = f.goal_width / 2;
  ctx.lineWidth = 6;
  ctx.strokeStyle = "#ffeb3b"; // opponent goal (+x)
  ctx.beginPath(); ctx.moveTo(px(f.length / 2), py(gw)); ctx.lineTo(px(f.length / 2), py(-gw)); ctx.stroke();
  ctx.strokeStyle = "#64b5f6"; // own goal
  ctx.beginPath(); ctx.moveTo(px(-f.length / 2), py(gw)); ctx.lineTo(px(-f.length / 2), py(-gw)); ctx.stroke();
}

function drawScene(s, T, zoomed) {
  const { f, scale, px, py } = T;
  // trail
  ctx.strokeStyle = "rgba(187,222,251,.7)"; ctx.lineWidth = 1.5;
  ctx.beginPath();
  trail.forEach(([x, y], i) => (i ? ctx.lineTo(px(x), py(y)) : ctx.moveTo(px(x), py(y))));
  ctx.stroke();
  const [rx, ry, th] = s.robot;
  // vision cone (true pose), kept to the field and its border
  const cam = trainer.hello.camera;
  const half = ((cam.fov_deg || 120) / 2) * (Math.PI / 180);
  const range = (cam.range_m || 8) * scale;
  ctx.save();
  ctx.beginPath();
  ctx.rect(px(-f.length / 2 - f.border), py(f.width / 2 + f.border), (f.length + 2 * f.border) * scale,
    (f.width + 2 * f.border) * scale);
  ctx.clip();
  ctx.fillStyle = "rgba(255,255,160,.14)";
  ctx.beginPath(); ctx.moveTo(px(rx), py(ry));
  ctx.arc(px(rx), py(ry), range, -th - half, -th + half);
  ctx.closePath(); ctx.fill();
  ctx.restore();
  // believed pose
  const [bx, by, bth] = s.believed;
  ctx.setLineDash([4, 3]); ctx.strokeStyle = "#90caf9"; ctx.lineWidth = 2;
  ctx.beginPath(); ctx.arc(px(bx), py(by), Math.max(6, 0.2 * scale), 0, 2 * Math.PI); ctx.stroke();
  ctx.setLineDash([]);
  ctx.beginPath(); ctx.moveTo(px(bx), py(by));
  ctx.lineTo(px(bx + 0.5 * Math.cos(bth)), py(by + 0.5 * Math.sin(bth))); ctx.stroke();
  // seen ball and ball
  ctx.strokeStyle = "#ffcc80"; ctx.lineWidth = 2;
  ctx.beginPath(); ctx.arc(px(s.seen_ball[0]), py(s.seen_ball[1]), Math.max(5, 0.11 * scale), 0, 2 * Math.PI); ctx.stroke();
  ctx.fillStyle = "#ff8f00";
  ctx.beginPath(); ctx.arc(px(s.ball[0]), py(s.ball[1]), Math.max(4, 0.11 * scale), 0, 2 * Math.PI); ctx.fill();
  // robot
  ctx.fillStyle = s.fallen ? "#b71c1c" : "#1e88e5";
  ctx.beginPath(); ctx.arc(px(rx), py(ry), Math.max(6, 0.2 * scale), 0, 2 * Math.PI); ctx.fill();
  ctx.strokeStyle = "#fff"; ctx.lineWidth = 3;
  ctx.beginPath(); ctx.moveTo(px(rx), py(ry));
  ctx.lineTo(px(rx + Math.max(0.6, 24 / scale) * Math.cos(th)), py(ry + Math.max(0.6, 24 / scale) * Math.sin(th)));
  ctx.stroke();
  // (on top) target behind the ball, on the line goal -> ball, with the referee's tolerance circle
  const [tx, ty] = s.target;
  ctx.setLineDash([6, 5]); ctx.strokeStyle = "rgba(224,64,251,.7)"; ctx.lineWidth = 1.5;
  ctx.beginPath(); ctx.moveTo(px(f.length / 2), py(0)); ctx.lineTo(px(tx), py(ty)); ctx.stroke();
  ctx.setLineDash([]);
  ctx.strokeStyle = "#e040fb"; ctx.lineWidth = zoomed ? 2 : 3;
  const m = 6;
  ctx.beginPath(); ctx.moveTo(px(tx) - m, py(ty) - m); ctx.lineTo(px(tx) + m, py(ty) + m);
  ctx.moveTo(px(tx) + m, py(ty) - m); ctx.lineTo(px(tx) - m, py(ty) + m); ctx.stroke();
  if (zoomed) {
    ctx.lineWidth = 1;
    ctx.beginPath(); ctx.arc(px(tx), py(ty), trainer.hello.goal.target_tolerance * scale, 0, 2 * Math.PI); ctx.stroke();
  }
}

const ZOOM = { size: 230, metres: 4 }; // inset: a 4 m square round the target point

function draw(s) {
  if (!trainer.hello) return;
  const T = geometry();
  const { f, px, py } = T;
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  ctx.fillStyle = "#2f7d32";
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  drawField(T);
  ctx.fillStyle = "rgba(255,255,255,.8)";
  ctx.font = "12px system-ui";
  ctx.fillText("opponent goal →", px(f.length / 2) - 110, py(f.goal_width / 2) - 8);
  if (!s || !s.robot) {
    ctx.fillStyle = "rgba(255,255,255,.85)";
    ctx.font = "20px system-ui";
    ctx.fillText("Connect, then Drop Ball", px(-4), py(0) - 20);
    return;
  }
  drawScene(s, T, false);
  // zoomed inset (bottom right) for the final alignment
  const x0 = canvas.width - ZOOM.size - 8, y0 = canvas.height - ZOOM.size - 8;
  const zs = ZOOM.size / ZOOM.metres;
  const [cx, cy] = s.target;
  const Z = { f, scale: zs, px: (x) => x0 + ZOOM.size / 2 + (x - cx) * zs, py: (y) => y0 + ZOOM.size / 2 - (y - cy) * zs };
  ctx.save();
  ctx.beginPath(); ctx.rect(x0, y0, ZOOM.size, ZOOM.size); ctx.clip();
  ctx.fillStyle = "#276b2a";
  ctx.fillRect(x0, y0, ZOOM.size, ZOOM.size);
  drawField(Z);
  drawScene(s, Z, true);
  ctx.restore();
  ctx.strokeStyle = "rgba(255,255,255,.9)"; ctx.lineWidth = 1;
  ctx.strokeRect(x0 + 0.5, y0 + 0.5, ZOOM.size - 1, ZOOM.size - 1);
  ctx.fillStyle = "rgba(255,255,255,.85)"; ctx.font = "11px system-ui";
  ctx.fillText(`zoom: ${ZOOM.metres} m round the target`, x0 + 6, y0 + 14);
}

// ------------------------------------------------------------------ messages out
$("connect").onclick = () => send({ type: "connect", operator: $("operator").value, file: $("file").value || null });
$("disconnect").onclick = () => send({ type: "disconnect" });
$("operator").onchange = () => {
  if (trainer.state && trainer.state.connected) send({ type: "operator", name: $("operator").value });
};
$("drop-random").onclick = () => send({ type: "drop", mode: "random", robot: $("drop-robot").checked ? "random" : null });
const velocity = () => [parseFloat($("throw-vx").value) || 0, parseFloat($("throw-vy").value) || 0];
$("throw-random").onclick = () => send({ type: "drop", mode: "throw", velocity: velocity() });
canvas.addEventListener("click", (ev) => {
  if (!trainer.hello) return;
  const r = canvas.getBoundingClientRect();
  const { scale } = geometry();
  const cx = ((ev.clientX - r.left) * canvas.width) / r.width, cy = ((ev.clientY - r.top) * canvas.height) / r.height;
  let x = (cx - canvas.width / 2) / scale, y = (canvas.height / 2 - cy) / scale;
  const x0 = canvas.width - ZOOM.size - 8, y0 = canvas.height - ZOOM.size - 8;
  const s = trainer.state;
  if (s && s.target && cx >= x0 && cy >= y0 && cx <= x0 + ZOOM.size && cy <= y0 + ZOOM.size) {
    const zs = ZOOM.size / ZOOM.metres; // a click in the zoomed inset means the point shown there
    x = s.target[0] + (cx - x0 - ZOOM.size / 2) / zs;
    y = s.target[1] - (cy - y0 - ZOOM.size / 2) / zs;
  }
  const ball = [Math.round(x * 100) / 100, Math.round(y * 100) / 100];
  if ($("throw-click").checked) send({ type: "drop", mode: "throw", ball, velocity: velocity() });
  else send({ type: "drop", mode: "place", ball });
});
for (const b of document.querySelectorAll(".actions button")) {
  b.onclick = () => send({ type: "action", skill: b.dataset.skill });
}
$("stop").onclick = () => send({ type: "stop" });
$("engine-load").onclick = () => send({ type: "engine_load", file: $("engine-file").value, data: $("engine-data").value || null });
$("engine-drive").onclick = () => send({ type: "engine_drive" });
$("retrain").onclick = () => send({ type: "retrain" });
$("trial-start").onclick = () => send({ type: "trial_start", index: parseInt($("trial-index").value, 10) });

// A clicked button gives the focus back, so that Space means STOP and never "press this button again".
document.addEventListener("click", (ev) => {
  if (ev.target && ev.target.tagName === "BUTTON") ev.target.blur();
});

document.addEventListener("keydown", (ev) => {
  const tag = (ev.target && ev.target.tagName) || "";
  if (tag === "INPUT" || tag === "TEXTAREA" || tag === "SELECT" || !trainer.hello) return;
  const key = ev.key.toLowerCase();
  if ((trainer.hello.engine_keys || []).includes(key)) {
    ev.preventDefault();
    if (!ev.repeat && trainer.state && trainer.state.engine) send({ type: "engine_drive" });
    return;
  }
  const entry = trainer.hello.keys.find((k) => k.keys.includes(key));
  if (!entry) return;
  ev.preventDefault();
  if (ev.repeat) return;
  if (entry.action === "stop") send({ type: "stop" });
  else send({ type: "action", skill: entry.action });
});

open();
