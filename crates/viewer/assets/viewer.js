// The robosoccer viewer: draws the frames the match sends over the websocket and sends
// back what the person watching asks for (pause, speed, step, seek, the joystick).
// Plain JavaScript on purpose: nothing to build, nothing to install.
"use strict";

const COLORS = {
  blue: "#2f6df6",
  yellow: "#f2d21b",
  ball: "#ff8c00",
  grass: "#1f6b2a",
  line: "#f4f4f4",
};
const MODE_COLORS = {
  active: "#ff3b30",
  auxiliary: "#ff9f0a",
  goalkeeper: "#bf5af2",
  restart: "#64d2ff",
  defending: "#ff6482",
};

// Everything the page knows, open to scripts and tests.
const viewer = {
  scene: null,
  frame: null,
  connected: false,
  // Field millimetres to canvas pixels: px = cx + x * scale, py = cy - y * scale.
  transform: null,
  // What the last drawing put where (field mm and canvas pixels).
  drawn: null,
  layers: {},
  events: [],
  framesReceived: 0,
  // Script errors, for whoever checks the page.
  errors: [],
  // The robot clicked on, whose reasoning the side bar spells out.
  selected: null,
};
window.robosoccerViewer = viewer;
window.addEventListener("error", (e) => viewer.errors.push(String(e.message)));

const $ = (id) => document.getElementById(id);
const canvas = $("field");
const ctx = canvas.getContext("2d");
let socket = null;
let cameraSceneSeen = false;
let retry = 250;

function connect() {
  const scheme = location.protocol === "https:" ? "wss" : "ws";
  socket = new WebSocket(`${scheme}://${location.host}/ws`);
  socket.onopen = () => {
    viewer.connected = true;
    retry = 250;
    setStatus(true, "connected");
  };
  socket.onmessage = (message) => {
    let data;
    try {
      data = JSON.parse(message.data);
    } catch (e) {
      return;
    }
    if (data.type === "scene") setScene(data);
    else if (data.type === "frame") setFrame(data);
  };
  socket.onclose = () => {
    if (viewer.connected) viewer.events = [];
    viewer.connected = false;
    setStatus(false, "connection to the match lost: reconnecting…");
    setTimeout(connect, retry);
    retry = Math.min(retry * 2, 2000);
  };
}

function setStatus(ok, text) {
  const status = $("status");
  status.textContent = text;
  status.className = "status " + (ok ? "ok" : "lost");
}

function send(control) {
  if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(control));
}

function setScene(scene) {
  viewer.scene = scene;
  $("blue-name").textContent = scene.teams[0];
  $("yellow-name").textContent = scene.teams[1];
  document.title = `${scene.teams[0]} vs ${scene.teams[1]} · robosoccer`;
  const timeline = scene.timeline;
  $("timeline-box").hidden = !timeline;
  if (timeline) {
    const range = $("timeline");
    range.min = timeline.start;
    range.max = timeline.end;
    const jumps = $("jumps");
    jumps.replaceChildren();
    for (const event of timeline.events) {
      if (event.kind !== "goal" && event.kind !== "pass") continue;
      const button = document.createElement("button");
      button.textContent = `${event.kind} ${clock(event.t)}`;
      button.title = event.text;
      button.dataset.kind = event.kind;
      button.dataset.t = event.t;
      button.onclick = () => seek(event.t);
      jumps.appendChild(button);
    }
  }
  // A team playing over SSL shows its own picture of someone else's game: nothing to
  // pause there.
  $("controls").hidden = scene.source === "ssl";
  $("drive-box").hidden = !scene.driven;
  if (scene.driven) $("drive-title").textContent = `You drive ${scene.driven.team} ${scene.driven.number}`;
  $("camera-layer").hidden = !scene.camera_extent;
  if (scene.camera_extent && !cameraSceneSeen) {
    // With the camera under the drawing, what vision made of it belongs on top.
    cameraSceneSeen = true;
    const box = document.querySelector("[data-layer=detections]");
    box.checked = true;
    viewer.layers.detections = true;
  }
  draw();
}

function setFrame(frame) {
  if (viewer.frame && frame.t < viewer.frame.t) {
    // A replay went back: the events after its time have not happened yet.
    viewer.events = viewer.events.filter((e) => e.t <= frame.t);
    renderEvents();
  }
  viewer.frame = frame;
  viewer.framesReceived += 1;
  $("score").textContent = `${frame.score[0]} : ${frame.score[1]}`;
  $("clock").textContent = clock(frame.t);
  $("rate").textContent = frame.paused ? "paused" : `x${frame.speed}`;
  $("pause").textContent = frame.paused ? "Play" : "Pause";
  const speed = $("speed");
  if (Number(speed.value) !== frame.speed && document.activeElement !== speed) {
    speed.value = String(frame.speed);
  }
  const timeline = viewer.scene && viewer.scene.timeline;
  if (timeline) {
    if (!draggingTimeline) $("timeline").value = frame.t;
    $("timeline-time").textContent = `${clock(frame.t)} of ${clock(timeline.end)}`;
  }
  addEvents(frame.events || []);
  showSelected();
  if (viewer.layers.camera && frame.camera != null) loadCamera(frame.camera);
  requestDraw();
}

function clock(t) {
  const minutes = Math.floor(t / 60);
  const seconds = t - 60 * minutes;
  return `${minutes}:${seconds.toFixed(1).padStart(4, "0")}`;
}

function addEvents(events) {
  const known = new Set(viewer.events.map((e) => e.t + e.text));
  let added = false;
  for (const event of events) {
    if (known.has(event.t + event.text)) continue;
    viewer.events.push(event);
    added = true;
  }
  if (!added) return;
  // In time order, however they arrived (a replay may jump).
  viewer.events.sort((a, b) => a.t - b.t);
  viewer.events = viewer.events.slice(-60);
  renderEvents();
}

function renderEvents() {
  const list = $("events");
  list.replaceChildren();
  for (const event of viewer.events.slice().reverse()) {
    const item = document.createElement("li");
    item.className = event.kind;
    item.textContent = `${clock(event.t)} ${event.text}`;
    list.appendChild(item);
  }
}

// --- drawing ---

let drawPending = false;
function requestDraw() {
  if (drawPending) return;
  drawPending = true;
  requestAnimationFrame(() => {
    drawPending = false;
    draw();
  });
}

function layout() {
  const rect = canvas.getBoundingClientRect();
  const ratio = window.devicePixelRatio || 1;
  const width = Math.max(1, Math.round(rect.width * ratio));
  const height = Math.max(1, Math.round(rect.height * ratio));
  if (canvas.width !== width || canvas.height !== height) {
    canvas.width = width;
    canvas.height = height;
  }
  const f = viewer.scene.field;
  const halfX = f.length / 2 + f.goal_depth + 150;
  const halfY = f.width / 2 + 150;
  const scale = Math.min(width / (2 * halfX), height / (2 * halfY));
  viewer.transform = { scale, cx: width / 2, cy: height / 2, ratio };
}

function px(x, y) {
  const t = viewer.transform;
  return [t.cx + x * t.scale, t.cy - y * t.scale];
}

function draw() {
  if (!viewer.scene) return;
  layout();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  drawField();
  const frame = viewer.frame;
  if (!frame) return;
  const drawn = { t: frame.t, robots: [], ball: null };
  if (viewer.layers.detections && frame.detections) drawDetections(frame.detections);
  if (viewer.layers.predicted && frame.predicted.length > 1) drawPredicted(frame.predicted);
  for (const robot of frame.robots) {
    if (viewer.layers.targets) drawTargets(robot);
  }
  for (const robot of frame.robots) {
    if (viewer.layers.kicks && frame.ball) drawKick(robot, frame.ball);
  }
  for (const robot of frame.robots) {
    const [x, y] = drawRobot(robot);
    drawn.robots.push({ team: robot.team, id: robot.id, x: robot.x, y: robot.y, px: x, py: y });
  }
  if (frame.ball) {
    const [x, y] = drawBall(frame.ball);
    drawn.ball = { x: frame.ball[0], y: frame.ball[1], px: x, py: y };
  }
  viewer.drawn = drawn;
}

function cameraUnder() {
  return !!(viewer.layers.camera && viewer.scene.camera_extent && cameraImage.naturalWidth);
}

function drawField() {
  const f = viewer.scene.field;
  const s = viewer.transform.scale;
  const hl = f.length / 2;
  const hw = f.width / 2;
  const extent = viewer.scene.camera_extent;
  if (cameraUnder() && cameraImage.complete) {
    const [x0, y0] = px(extent[0], extent[3]);
    const [x1, y1] = px(extent[2], extent[1]);
    ctx.drawImage(cameraImage, x0, y0, x1 - x0, y1 - y0);
  } else {
    ctx.fillStyle = COLORS.grass;
    const [x0, y0] = px(-hl, hw);
    ctx.fillRect(x0, y0, f.length * s, f.width * s);
  }
  ctx.strokeStyle = COLORS.line;
  ctx.lineWidth = Math.max(1, f.line_width * s);
  line(-hl, -hw, hl, -hw);
  line(hl, -hw, hl, hw);
  line(hl, hw, -hl, hw);
  line(-hl, hw, -hl, -hw);
  line(0, -hw, 0, hw);
  ctx.beginPath();
  const [cx, cy] = px(0, 0);
  ctx.arc(cx, cy, f.center_circle_radius * s, 0, 2 * Math.PI);
  ctx.stroke();
  for (const side of [-1, 1]) {
    // Goal area, then the goal box behind the line.
    const gx = side * (hl - f.goal_area_depth);
    const gw = f.goal_area_width / 2;
    line(side * hl, gw, gx, gw);
    line(gx, gw, gx, -gw);
    line(gx, -gw, side * hl, -gw);
    const back = side * (hl + f.goal_depth);
    const post = f.goal_width / 2;
    ctx.strokeStyle = "#cfcfcf";
    line(side * hl, post, back, post);
    line(back, post, back, -post);
    line(back, -post, side * hl, -post);
    ctx.strokeStyle = COLORS.line;
  }
  const walls = f.boundary && f.boundary.Walls;
  if (walls && walls.corner > 0) {
    ctx.fillStyle = "#555";
    for (const [sx, sy] of [[1, 1], [1, -1], [-1, 1], [-1, -1]]) {
      ctx.beginPath();
      ctx.moveTo(...px(sx * hl, sy * hw));
      ctx.lineTo(...px(sx * (hl - walls.corner), sy * hw));
      ctx.lineTo(...px(sx * hl, sy * (hw - walls.corner)));
      ctx.closePath();
      ctx.fill();
    }
  }
}

function line(x1, y1, x2, y2) {
  ctx.beginPath();
  ctx.moveTo(...px(x1, y1));
  ctx.lineTo(...px(x2, y2));
  ctx.stroke();
}

function drawRobot(robot) {
  const s = viewer.transform.scale;
  const [x, y] = px(robot.x, robot.y);
  const heading = robot.heading == null ? 0 : robot.heading;
  const length = robot.length * s;
  const width = robot.width * s;
  const thought = robot.thought;
  ctx.save();
  ctx.translate(x, y);
  ctx.rotate(-heading);
  const mode = thought && thought.mode;
  if (viewer.layers.roles && MODE_COLORS[mode]) {
    ctx.strokeStyle = MODE_COLORS[mode];
    ctx.lineWidth = 3;
    ctx.strokeRect(-length / 2 - 3, -width / 2 - 3, length + 6, width + 6);
  }
  ctx.fillStyle = COLORS[robot.team];
  // Over the camera frame the bodies let the camera's robots show through.
  ctx.globalAlpha = cameraUnder() ? 0.55 : 1;
  ctx.fillRect(-length / 2, -width / 2, length, width);
  ctx.globalAlpha = 1;
  ctx.strokeStyle = "#111";
  ctx.lineWidth = 1;
  ctx.strokeRect(-length / 2, -width / 2, length, width);
  if (robot.heading != null) {
    // The nose: from a quarter of the body to its front, leaving the centre clear.
    ctx.strokeStyle = "#111";
    ctx.lineWidth = Math.max(2, 0.12 * width);
    ctx.beginPath();
    ctx.moveTo(0.2 * length, 0);
    ctx.lineTo(length / 2, 0);
    ctx.stroke();
  }
  ctx.restore();
  if (robot.driven) {
    ctx.strokeStyle = "#ffffff";
    ctx.setLineDash([4, 3]);
    ctx.beginPath();
    ctx.arc(x, y, Math.max(length, width) * 0.9, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.setLineDash([]);
  }
  const r = Math.max(length, width) / 2;
  ctx.fillStyle = "#ffffff";
  ctx.font = `${Math.max(11, Math.round(13 * viewer.transform.ratio))}px system-ui, sans-serif`;
  ctx.textBaseline = "top";
  ctx.fillText(String(robot.id), x + r + 2, y + r * 0.2);
  if (viewer.layers.roles && thought) {
    const label = [thought.position, thought.mode].filter(Boolean).join(" · ");
    ctx.fillStyle = "#e0e0e0";
    ctx.textBaseline = "bottom";
    const text = label + (thought.unsticking ? " (unsticking)" : "");
    // Kept inside the canvas, for robots at the edges.
    const left = Math.max(2, Math.min(x - r, canvas.width - ctx.measureText(text).width - 2));
    ctx.fillText(text, left, y - r - 4);
  }
  return [x, y];
}

function drawBall(ball) {
  const s = viewer.transform.scale;
  const [x, y] = px(ball[0], ball[1]);
  ctx.fillStyle = COLORS.ball;
  ctx.beginPath();
  ctx.arc(x, y, Math.max(3, viewer.scene.ball_radius * s), 0, 2 * Math.PI);
  ctx.fill();
  return [x, y];
}

function drawPredicted(points) {
  ctx.strokeStyle = "rgba(255, 140, 0, 0.8)";
  ctx.lineWidth = 2;
  ctx.setLineDash([6, 4]);
  ctx.beginPath();
  ctx.moveTo(...px(points[0][0], points[0][1]));
  for (const p of points.slice(1)) ctx.lineTo(...px(p[0], p[1]));
  ctx.stroke();
  ctx.setLineDash([]);
  const last = points[points.length - 1];
  const [x, y] = px(last[0], last[1]);
  ctx.strokeRect(x - 3, y - 3, 6, 6);
}

function drawTargets(robot) {
  const thought = robot.thought;
  if (!thought || !thought.intermediate) return;
  const [ix, iy] = thought.intermediate;
  ctx.strokeStyle = "#9ad0ff";
  ctx.lineWidth = 1.5;
  ctx.setLineDash([3, 3]);
  ctx.beginPath();
  ctx.moveTo(...px(robot.x, robot.y));
  ctx.lineTo(...px(ix, iy));
  if (thought.target) ctx.lineTo(...px(thought.target[0], thought.target[1]));
  ctx.stroke();
  ctx.setLineDash([]);
  const [x, y] = px(ix, iy);
  ctx.beginPath();
  ctx.arc(x, y, 4, 0, 2 * Math.PI);
  ctx.stroke();
}

function drawKick(robot, ball) {
  const kick = robot.thought && robot.thought.kick;
  if (!kick) return;
  const [bx, by] = px(ball[0], ball[1]);
  ctx.font = `${Math.max(11, Math.round(12 * viewer.transform.ratio))}px system-ui, sans-serif`;
  ctx.textBaseline = "middle";
  for (const option of kick.options) {
    const chosen = option.pass_to === kick.chosen.pass_to;
    const [ax, ay] = px(option.aim[0], option.aim[1]);
    ctx.strokeStyle = chosen ? (option.pass_to == null ? "#ff3b30" : "#ffffff") : "rgba(255,255,255,0.35)";
    ctx.lineWidth = chosen ? 3 : 1;
    if (!chosen) ctx.setLineDash([2, 4]);
    ctx.beginPath();
    ctx.moveTo(bx, by);
    ctx.lineTo(ax, ay);
    ctx.stroke();
    ctx.setLineDash([]);
    const name = option.pass_to == null ? "shot" : `pass ${option.pass_to}`;
    ctx.fillStyle = chosen ? "#ffffff" : "#cccccc";
    ctx.fillText(`${name} ${option.value.toFixed(2)}`, (bx + ax) / 2 + 4, (by + ay) / 2);
  }
}

function drawDetections(detections) {
  ctx.lineWidth = 1.5;
  for (const [team, p] of detections.robots) {
    const [x, y] = px(p[0], p[1]);
    ctx.strokeStyle = COLORS[team];
    ctx.beginPath();
    ctx.arc(x, y, 8, 0, 2 * Math.PI);
    ctx.stroke();
  }
  ctx.strokeStyle = COLORS.ball;
  for (const b of detections.balls) {
    const [x, y] = px(b[0], b[1]);
    ctx.beginPath();
    ctx.moveTo(x - 4, y - 4);
    ctx.lineTo(x + 4, y + 4);
    ctx.moveTo(x + 4, y - 4);
    ctx.lineTo(x - 4, y + 4);
    ctx.stroke();
  }
}

// --- the robot clicked on ---

canvas.addEventListener("click", (e) => {
  if (!viewer.frame || !viewer.transform) return;
  const rect = canvas.getBoundingClientRect();
  const ratio = viewer.transform.ratio;
  const x = (e.clientX - rect.left) * ratio;
  const y = (e.clientY - rect.top) * ratio;
  let best = null;
  for (const robot of viewer.frame.robots) {
    const [rx, ry] = px(robot.x, robot.y);
    const d = Math.hypot(rx - x, ry - y);
    const reach = Math.max(robot.length, robot.width) * viewer.transform.scale;
    if (d < reach && (!best || d < best.d)) best = { d, team: robot.team, id: robot.id };
  }
  viewer.selected = best ? { team: best.team, id: best.id } : null;
  showSelected();
});

function showSelected() {
  const box = $("robot-box");
  const selected = viewer.selected;
  const robot =
    selected && viewer.frame && viewer.frame.robots.find((r) => r.team === selected.team && r.id === selected.id);
  box.hidden = !robot;
  if (!robot) return;
  $("robot-title").textContent = `${robot.team} ${robot.id}${robot.driven ? " (you drive)" : ""}`;
  const mm = (p) => `(${Math.round(p[0])}, ${Math.round(p[1])})`;
  const rows = [["at", mm([robot.x, robot.y])]];
  if (robot.heading != null) rows.push(["heading", `${Math.round((robot.heading * 180) / Math.PI)}°`]);
  const thought = robot.thought;
  if (thought) {
    if (thought.position) rows.push(["position", thought.position]);
    if (thought.mode) rows.push(["mode", thought.mode + (thought.unsticking ? ", unsticking" : "")]);
    if (thought.target) rows.push(["target", mm(thought.target)]);
    if (thought.intermediate) rows.push(["avoiding via", mm(thought.intermediate)]);
    if (thought.kick) {
      for (const option of thought.kick.options) {
        const name = option.pass_to == null ? "shot" : `pass to ${option.pass_to}`;
        const chosen = option.pass_to === thought.kick.chosen.pass_to ? " (chosen)" : "";
        rows.push([name, `${option.value.toFixed(3)}${chosen}`]);
      }
    }
  } else {
    rows.push(["thinks", "(its brain does not say)"]);
  }
  if (robot.wheels) rows.push(["wheels sent", `${Math.round(robot.wheels[0])}, ${Math.round(robot.wheels[1])} mm/s`]);
  const list = $("robot-details");
  list.replaceChildren();
  for (const [term, value] of rows) {
    const dt = document.createElement("dt");
    dt.textContent = term;
    const dd = document.createElement("dd");
    dd.textContent = value;
    list.append(dt, dd);
  }
}

// --- the camera frame ---

const cameraImage = new Image();
let cameraLoading = false;
let cameraShown = null;
cameraImage.onload = cameraImage.onerror = () => {
  cameraLoading = false;
  requestDraw();
};
let cameraAsked = 0;
function loadCamera(number) {
  // A few images a second: each is made for the asking.
  const now = performance.now();
  if (cameraLoading || number === cameraShown || now - cameraAsked < 200) return;
  cameraAsked = now;
  cameraLoading = true;
  cameraShown = number;
  cameraImage.src = `camera.png?n=${number}`;
}

// --- controls ---

function seek(t) {
  send({ type: "seek", t: Number(t) });
}

let draggingTimeline = false;
$("timeline").addEventListener("input", (e) => {
  draggingTimeline = true;
  seek(e.target.value);
});
$("timeline").addEventListener("change", () => {
  draggingTimeline = false;
});
$("pause").addEventListener("click", () => {
  send({ type: viewer.frame && viewer.frame.paused ? "play" : "pause" });
});
$("step").addEventListener("click", () => send({ type: "step" }));
$("speed").addEventListener("change", (e) => send({ type: "speed", speed: Number(e.target.value) }));
for (const box of document.querySelectorAll("[data-layer]")) {
  viewer.layers[box.dataset.layer] = box.checked;
  box.addEventListener("change", () => {
    viewer.layers[box.dataset.layer] = box.checked;
    requestDraw();
  });
}

// The joystick: arrow keys held down, sent as they change and while held (the robots
// stop by themselves when commands stop coming).
const keys = { ArrowUp: false, ArrowDown: false, ArrowLeft: false, ArrowRight: false };
function sendDrive() {
  const forward = (keys.ArrowUp ? 1 : 0) - (keys.ArrowDown ? 1 : 0);
  const turn = (keys.ArrowLeft ? 1 : 0) - (keys.ArrowRight ? 1 : 0);
  send({ type: "drive", forward, turn });
}
function driving() {
  return viewer.scene && viewer.scene.driven;
}
document.addEventListener("keydown", (e) => {
  if (e.target.tagName === "INPUT" || e.target.tagName === "SELECT") return;
  if (e.key in keys && driving()) {
    e.preventDefault();
    if (!keys[e.key]) {
      keys[e.key] = true;
      sendDrive();
    }
  } else if (e.key === " ") {
    e.preventDefault();
    $("pause").click();
  } else if (e.key === ".") {
    send({ type: "step" });
  }
});
document.addEventListener("keyup", (e) => {
  if (e.key in keys && driving()) {
    keys[e.key] = false;
    sendDrive();
  }
});
window.addEventListener("blur", () => {
  for (const k in keys) keys[k] = false;
  if (driving()) sendDrive();
});
setInterval(() => {
  if (driving() && Object.values(keys).some(Boolean)) sendDrive();
}, 150);

window.addEventListener("resize", requestDraw);
connect();
