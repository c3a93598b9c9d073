// soccerdecide supervisor page: draws the replay, sends the person's choices.
// All logic (situations, labels, saving, undo) lives on the server (web/supervisor_session.py).
"use strict";

const sup = (window.supervisor = { hello: null, state: null, frame: null, shown: 0, playing: false,
                                   pending: 0, errors: [] });
const $ = (id) => document.getElementById(id);
const field = $("field");
const fctx = field.getContext("2d");
const timeline = $("timeline");
const tctx = timeline.getContext("2d");
const frameCache = new Map();
let chain = Promise.resolve();
let keyCommand = new Map();
let playTimer = null;
let lastPosition = null;

// ------------------------------------------------------------------ server
async function getJSON(url) {
  const r = await fetch(url);
  const body = await r.json();
  if (!r.ok) throw new Error(body.message || `HTTP ${r.status}`);
  return body;
}

// Commands go one after another (a fast typist's keys are never reordered or lost). Label, accept and
// undo name the situation this page shows (filled in when the command is sent, after the replies
// before it): if another tab moved the session on, the server refuses (409) and the page reloads.
function command(message) {
  sup.pending += 1;
  chain = chain.then(async () => {
    try {
      const st = sup.state || {};
      if (message.type === "label" || message.type === "accept") message = { ...message, situation: st.position };
      else if (message.type === "undo") message = { ...message, situation: st.undo_situation };
      const r = await fetch("/api/command", { method: "POST", headers: { "Content-Type": "application/json" },
                                              body: JSON.stringify(message) });
      const body = await r.json();
      if (!r.ok) {
        sup.errors.push(body);
        if (r.status === 409) await onState(await getJSON("/api/state"));
        say(body.message, false);
        return;
      }
      await onState(body);
      if (body.message) say(body.message, true);
    } catch (exc) {
      sup.errors.push({ message: String(exc) });
      say(`server not reachable: ${exc}`, false);
    } finally {
      sup.pending -= 1;
    }
  });
  return chain;
}
sup.command = command;

async function frameData(i) {
  if (!frameCache.has(i)) frameCache.set(i, getJSON(`/api/frame/${i}`));
  try {
    return await frameCache.get(i);
  } catch (exc) {
    frameCache.delete(i);
    throw exc;
  }
}

function say(text, ok) {
  const m = $("message");
  m.textContent = text || "";
  m.className = ok ? "message" : "message bad";
}

// ------------------------------------------------------------------ hello: actions, keys
function keyName(k) {
  return { " ": "space", enter: "Enter", backspace: "Backspace", arrowright: "→", arrowleft: "←", home: "Home" }[k] || k;
}

function onHello(h) {
  sup.hello = h;
  $("logname").textContent = h.log;
  $("team-l").textContent = h.teams[0];
  $("team-r").textContent = h.teams[1];
  const box = $("actions");
  box.innerHTML = "";
  keyCommand = new Map();
  for (const a of h.actions) {
    const b = document.createElement("button");
    b.dataset.action = a.number;
    b.title = a.description;
    b.innerHTML = `<span class="num">${a.number}</span><span class="name">${a.name.replaceAll("_", " ")}</span><kbd>${keyName(a.key)}</kbd>`;
    b.addEventListener("click", () => command({ type: "label", action: a.number }));
    box.appendChild(b);
    keyCommand.set(a.key, { type: "label", action: a.number });
  }
  for (const k of h.keys) for (const key of k.keys) keyCommand.set(key, { type: k.command });
}

// ------------------------------------------------------------------ state: the situation panel
async function onState(st) {
  sup.state = st;
  const h = sup.hello;
  $("counter").textContent = `${st.labelled} / ${st.total} labelled`;
  const when = st.saved_at ? ` at ${st.saved_at}` : "";
  $("status").textContent = st.saved
    ? `saved to ${st.examples_file} (${st.file_rows} example(s), ${st.log_rows} of this log)${when}`
    : `examples will be saved to ${st.examples_file} (nothing labelled yet)`;
  $("undo").disabled = !st.can_undo;
  const s = st.situation;
  for (const b of $("actions").querySelectorAll("button")) {
    const n = Number(b.dataset.action);
    b.classList.toggle("suggested", !!s && s.suggestion.action === n);
    b.classList.toggle("model", !!(s && s.model && s.model.action === n));
    b.classList.toggle("chosen", !!(s && s.label && s.label.action === n));
    b.disabled = !s;
  }
  $("accept").disabled = !s;
  $("skip").disabled = !s;
  if (!s) {
    $("who").textContent = "no situation in this log for the chosen side and play modes";
    $("suggestion").textContent = "";
    $("labelnow").textContent = "";
    $("attributes").querySelector("tbody").innerHTML = "";
  } else {
    const team = h.teams[s.side === "l" ? 0 : 1];
    $("who").textContent = `#${s.index + 1} of ${st.total}: ${team} ${s.unum} (${s.side}) at ${s.who.split(" ")[0]} ` +
      `${s.time}${s.stoppage ? "." + s.stoppage : ""}, ${s.playmode}`;
    const k = s.kicked;
    const did = !k ? "did not kick in this cycle"
      : k.power === null ? "kicked in this cycle" : `kicked: power ${k.power.toFixed(0)}, direction ${k.direction.toFixed(1)}° (to his body)`;
    $("labelnow").textContent = (s.label ? `labelled: ${s.label.action} ${s.label.name} (by ${s.label.labeller})`
                                         : "not labelled yet") + ` · in the log he ${did}`;
    $("suggestion").innerHTML = `scheme suggests <b>${s.suggestion.action} ${s.suggestion.name}</b>` +
      `<div class="rule">rule ${escapeHtml(s.suggestion.rule)}</div>` +
      (s.model ? `<div id="model-decision">model decides <b>${s.model.action} ${s.model.name}</b>` +
        `${s.model.action === s.suggestion.action ? " (the same)" : ""}</div>` : "");
    const rows = s.attributes.map((a) =>
      `<tr><th title="${escapeHtml(a.description)}">${a.name}</th>` +
      `<td class="${a.value === null ? "unknown" : ""}">${escapeHtml(a.text)}</td></tr>`);
    $("attributes").querySelector("tbody").innerHTML = rows.join("");
  }
  if (s && st.position !== lastPosition) {
    lastPosition = st.position;
    pause();
    await show(s.frame);
  } else {
    drawTimeline();
  }
}

function escapeHtml(t) {
  return String(t).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[c]));
}

// ------------------------------------------------------------------ replay
async function show(i) {
  const h = sup.hello;
  i = Math.max(0, Math.min(h.frames - 1, i));
  const f = await frameData(i);
  sup.frame = f;
  sup.shown = i;
  drawField(f);
  drawTimeline();
  $("scoreline").textContent = `${h.teams[0]} ${f.score[0]} : ${f.score[1]} ${h.teams[1]}`;
  $("frameinfo").textContent = `frame ${i + 1} / ${h.frames} · cycle ${f.time}${f.stoppage ? "." + f.stoppage : ""}` +
    ` · ${f.playmode || "-"}` + (f.situations.length ? ` · situation here: #${f.situations.map((k) => k + 1).join(", #")}` : "");
  return f;
}

function pause() {
  sup.playing = false;
  if (playTimer !== null) clearTimeout(playTimer);
  playTimer = null;
  $("play").innerHTML = "&#x25B6; play <kbd>space</kbd>";
}

function play() {
  if (sup.playing) return pause();
  sup.playing = true;
  $("play").innerHTML = "|| pause <kbd>space</kbd>";
  const tick = async () => {
    if (!sup.playing) return;
    if (sup.shown >= sup.hello.frames - 1) return pause();
    const f = await show(sup.shown + 1);
    const st = sup.state;
    if ($("stop-at").checked && f.situations.some((k) => !st.labels[k])) {
      const k = f.situations.find((j) => !st.labels[j]);
      pause();
      if (k !== st.position) await command({ type: "goto", situation: k });
      return;
    }
    playTimer = setTimeout(tick, 100 / Number($("speed").value));
  };
  tick();
}

function situationJump(kind) {
  pause();
  return command({ type: kind, from_frame: sup.shown });
}

$("play").addEventListener("click", play);
$("step").addEventListener("click", () => { pause(); show(sup.shown + 1); });
$("step-back").addEventListener("click", () => { pause(); show(sup.shown - 1); });
$("home").addEventListener("click", () => { pause(); if (sup.state.situation) show(sup.state.situation.frame); });
$("next-sit").addEventListener("click", () => situationJump("next"));
$("prev-sit").addEventListener("click", () => situationJump("prev"));
$("accept").addEventListener("click", () => command({ type: "accept" }));
$("undo").addEventListener("click", () => command({ type: "undo" }));
$("skip").addEventListener("click", () => command({ type: "skip" }));
timeline.addEventListener("click", (ev) => {
  const r = timeline.getBoundingClientRect();
  pause();
  show(Math.round(((ev.clientX - r.left) / r.width) * (sup.hello.frames - 1)));
});

document.addEventListener("keydown", (ev) => {
  if (ev.ctrlKey || ev.metaKey || ev.altKey) return;
  const tag = ev.target && ev.target.tagName;
  if (tag === "INPUT" || tag === "SELECT" || tag === "TEXTAREA") return;
  const key = ev.key.toLowerCase();
  const c = keyCommand.get(key);
  if (!c) return;
  ev.preventDefault();
  if (ev.repeat && c.type !== "step" && c.type !== "back") return; // holding a key labels (or undoes) once

  if (c.type === "play") play();
  else if (c.type === "step") { pause(); show(sup.shown + 1); }
  else if (c.type === "back") { pause(); show(sup.shown - 1); }
  else if (c.type === "home") { pause(); if (sup.state.situation) show(sup.state.situation.frame); }
  else if (c.type === "next" || c.type === "prev") situationJump(c.type);
  else command(c);
});

// A clicked button must not keep the focus: Enter or Space would then "click" it again on top of
// what the key itself does (e.g. a second label).
document.addEventListener("click", (ev) => {
  const b = ev.target.closest && ev.target.closest("button");
  if (b) b.blur();
});
document.addEventListener("keyup", (ev) => {
  if (keyCommand.has(ev.key.toLowerCase()) && ev.target && ev.target.tagName === "BUTTON") ev.preventDefault();
});

// ------------------------------------------------------------------ drawing
function geometry() {
  const F = sup.hello.field;
  const margin = 4;
  const s = Math.min(field.width / (F.length + 2 * margin), field.height / (F.width + 2 * margin));
  const ox = field.width / 2, oy = field.height / 2;
  return { F, s, X: (x) => ox + x * s, Y: (y) => oy + y * s };
}

function drawPitch(g) {
  const { F, s, X, Y } = g;
  const c = fctx;
  c.clearRect(0, 0, field.width, field.height);
  c.strokeStyle = "rgba(255,255,255,.85)";
  c.lineWidth = 1.5;
  const hl = F.length / 2, hw = F.width / 2;
  c.strokeRect(X(-hl), Y(-hw), F.length * s, F.width * s);
  c.beginPath(); c.moveTo(X(0), Y(-hw)); c.lineTo(X(0), Y(hw)); c.stroke();
  c.beginPath(); c.arc(X(0), Y(0), F.centre_circle * s, 0, 2 * Math.PI); c.stroke();
  for (const sgn of [-1, 1]) {
    const gx = sgn * hl;
    c.strokeRect(Math.min(X(gx), X(gx - sgn * F.penalty_length)), Y(-F.penalty_width / 2), F.penalty_length * s, F.penalty_width * s);
    c.strokeRect(Math.min(X(gx), X(gx - sgn * F.goal_area_length)), Y(-F.goal_area_width / 2), F.goal_area_length * s, F.goal_area_width * s);
    c.fillStyle = "rgba(255,255,255,.35)";
    c.fillRect(Math.min(X(gx), X(gx + sgn * F.goal_depth)), Y(-F.goal_width / 2), F.goal_depth * s, F.goal_width * s);
  }
}

function drawField(f) {
  const g = geometry();
  const { s, X, Y } = g;
  drawPitch(g);
  const c = fctx;
  const st = sup.state;
  const sit = st && st.situation;
  const holder = sit && f.index === sit.frame ? sit : null;
  // the supervised player's view cone (face = body + neck), drawn under the players
  if (holder) {
    const p = f.players.find((q) => q.side === holder.side && q.unum === holder.unum);
    if (p) {
      const face = ((p.body + p.neck) * Math.PI) / 180, half = ((p.view_width / 2) * Math.PI) / 180;
      c.fillStyle = "rgba(255,255,170,.18)";
      c.beginPath();
      c.moveTo(X(p.x), Y(p.y));
      c.arc(X(p.x), Y(p.y), 60 * s, face - half, face + half);
      c.closePath();
      c.fill();
    }
  }
  const r = Math.max(8.5, 0.9 * s);
  c.font = `bold ${Math.round(r * 1.15)}px system-ui, sans-serif`;
  c.textAlign = "center";
  c.textBaseline = "middle";
  for (const p of f.players) {
    const x = X(p.x), y = Y(p.y);
    const isHolder = holder && p.side === holder.side && p.unum === holder.unum;
    c.fillStyle = p.side === "l" ? (p.goalie ? "#9e8600" : "#f5d000") : (p.goalie ? "#8e1b19" : "#e53935");
    c.beginPath(); c.arc(x, y, r, 0, 2 * Math.PI); c.fill();
    const b = (p.body * Math.PI) / 180;
    c.strokeStyle = "#111"; c.lineWidth = 2;
    c.beginPath(); c.moveTo(x + Math.cos(b) * r, y + Math.sin(b) * r);
    c.lineTo(x + Math.cos(b) * r * 1.9, y + Math.sin(b) * r * 1.9); c.stroke();
    if (p.kickable || isHolder) {
      c.strokeStyle = isHolder ? "#ffffff" : "#00e5ff";
      c.lineWidth = isHolder ? 3.5 : 2;
      c.beginPath(); c.arc(x, y, r + 4, 0, 2 * Math.PI); c.stroke();
    }
    c.fillStyle = p.side === "l" ? "#111" : "#fff";
    c.fillText(String(p.unum), x, y + 0.5);
  }
  const [bx, by, bvx, bvy] = f.ball;
  const d = g.F.ball_decay, way = (1 - d ** 5) / (1 - d); // where the ball is 5 cycles on, if nobody kicks
  c.strokeStyle = "rgba(255,255,255,.9)"; c.lineWidth = 1.5;
  c.beginPath(); c.moveTo(X(bx), Y(by)); c.lineTo(X(bx + way * bvx), Y(by + way * bvy)); c.stroke();
  c.fillStyle = "#fff"; c.strokeStyle = "#000"; c.lineWidth = 1;
  c.beginPath(); c.arc(X(bx), Y(by), Math.max(3.5, 0.35 * s), 0, 2 * Math.PI); c.fill(); c.stroke();
}

function drawTimeline() {
  const h = sup.hello, st = sup.state;
  if (!h || !st) return;
  const W = timeline.width, H = timeline.height, n = Math.max(1, h.frames - 1);
  tctx.clearRect(0, 0, W, H);
  h.situations.forEach((sit, k) => {
    const x = (sit.frame / n) * (W - 2) + 1;
    tctx.fillStyle = st.labels[k] ? "#16a34a" : "#9ca3af";
    tctx.fillRect(x - 1, 4, 2, H - 8);
  });
  if (st.situation) {
    const x = (st.situation.frame / n) * (W - 2) + 1;
    tctx.fillStyle = "#f59e0b";
    tctx.fillRect(x - 2, 0, 4, H);
  }
  const x = (sup.shown / n) * (W - 2) + 1;
  tctx.strokeStyle = "#1d2330"; tctx.lineWidth = 2;
  tctx.beginPath(); tctx.moveTo(x, 0); tctx.lineTo(x, H); tctx.stroke();
}

// ------------------------------------------------------------------ start
(async () => {
  try {
    onHello(await getJSON("/api/hello"));
    await onState(await getJSON("/api/state"));
    if (!sup.state.situation) await show(0);
    sup.ready = true;
  } catch (exc) {
    sup.errors.push({ message: String(exc) });
    say(`cannot load the supervisor: ${exc}`, false);
  }
})();
