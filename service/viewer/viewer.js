// The OracleNet viewer: plain JavaScript, no build step, no library. Everything it shows comes from the
// service's public API (the same calls a REST client makes), so what it draws is what a client gets.
"use strict";

const $ = (selector) => document.querySelector(selector);
const PLANNERS = ["oraclenet", "astar", "rrtconnect", "rrtstar"];
const ENDED = new Set(["finished", "failed", "canceled", "stopped"]);
const COLOURS = { a: "#d62728", b: "#1f77b4" };
const OBSTACLE = "#5b6270";

// What the page last drew, for people in the console and for the browser test, which checks the
// drawing against the API's answer.
const viewer = { plans: {}, drawn: {}, clickToPathMs: null, environment: null };
window.oraclenetViewer = viewer;
// Where a world point of a 2D map is on the first view, in the canvas element's own CSS pixels.
// Where a world point is on a canvas, in the element's own CSS pixels: on the first view of a 2D map,
// or (`drawing`) on the canvas that draws a new environment.
viewer.cssPoint = (x, y, drawing) => {
  const canvas = drawing ? $("#draw") : $("#view-a");
  const [u, v] = (drawing ? drawingFrame() : page.view.frame).px(x, y);
  const box = canvas.getBoundingClientRect();
  return { x: (u * box.width) / canvas.width, y: (v * box.height) / canvas.height };
};

class ApiError extends Error {
  constructor(status, code, message, field) {
    super(message);
    this.status = status;
    this.code = code;
    this.field = field;
  }
}

async function api(method, path, body) {
  const headers = { accept: "application/json" };
  if (body !== undefined) headers["content-type"] = "application/json";
  const key = $("#api-key").value.trim();
  if (key) headers.authorization = `Bearer ${key}`;
  const response = await fetch(path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  const text = await response.text();
  let data = null;
  try { data = text ? JSON.parse(text) : null; } catch (_) { data = null; }
  if (!response.ok) {
    const e = (data && data.error) || { code: `HTTP_${response.status}`, message: text.slice(0, 300) };
    throw new ApiError(response.status, e.code, e.message, e.field);
  }
  return { data, response };
}

function showError(error) {
  const box = $("#error");
  if (!error) { box.hidden = true; return; }
  $("#error-code").textContent = error.code || "ERROR";
  $("#error-message").textContent = error.message + (error.field ? ` (field: ${error.field})` : "");
  box.hidden = false;
}

// --- geometry --------------------------------------------------------------------------------------

// A uniform world-to-canvas map with y up; `world` inverts it for clicks.
function frame(x0, x1, y0, y1, left, top, width, height) {
  const pad = 8;
  const s = Math.min((width - 2 * pad) / (x1 - x0), (height - 2 * pad) / (y1 - y0));
  const ox = left + (width - s * (x1 - x0)) / 2;
  const oy = top + (height - s * (y1 - y0)) / 2;
  return {
    s,
    px: (x, y) => [ox + s * (x - x0), oy + s * (y1 - y)],
    world: (u, v) => [x0 + (u - ox) / s, y1 - (v - oy) / s],
  };
}

function rotation(rpy) {
  const [r, p, y] = rpy || [0, 0, 0];
  const [cr, sr, cp, sp, cy, sy] = [Math.cos(r), Math.sin(r), Math.cos(p), Math.sin(p), Math.cos(y), Math.sin(y)];
  // URDF's convention: R = Rz(yaw) Ry(pitch) Rx(roll)
  return [
    [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
    [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
    [-sp, cp * sr, cp * cr],
  ];
}

function transform(xyz, rpy) {
  const R = rotation(rpy);
  const t = xyz || [0, 0, 0];
  return [[...R[0], t[0]], [...R[1], t[1]], [...R[2], t[2]], [0, 0, 0, 1]];
}

function multiply(A, B) {
  return A.map((row) => [0, 1, 2, 3].map((j) => row.reduce((sum, a, k) => sum + a * B[k][j], 0)));
}

function apply(T, p) {
  return [0, 1, 2].map((i) => T[i][0] * p[0] + T[i][1] * p[1] + T[i][2] * p[2] + T[i][3]);
}

function axisAngle(axis, angle) {
  const n = Math.hypot(...axis) || 1;
  const [x, y, z] = axis.map((a) => a / n);
  const c = Math.cos(angle), s = Math.sin(angle), v = 1 - c;
  return [
    [x * x * v + c, x * y * v - z * s, x * z * v + y * s, 0],
    [x * y * v + z * s, y * y * v + c, y * z * v - x * s, 0],
    [x * z * v - y * s, y * z * v + x * s, z * z * v + c, 0],
    [0, 0, 0, 1],
  ];
}

// The step from a to b on each joint: a continuous joint goes the short way round, as the planners do.
function delta(a, b, continuous) {
  return b.map((bi, i) => {
    let d = bi - a[i];
    if (continuous && continuous[i]) d = ((((d + Math.PI) % (2 * Math.PI)) + 2 * Math.PI) % (2 * Math.PI)) - Math.PI;
    return d;
  });
}

// The configuration a fraction t (0..1) of the way along a path, by its c-space length; a continuous
// joint's angle is wrapped back into its bounds.
function along(path, t, spec) {
  const continuous = spec.continuous;
  const wrap = (q) => q.map((v, i) => {
    if (!continuous || !continuous[i]) return v;
    const lo = spec.bounds[i][0];
    return lo + ((((v - lo) % (2 * Math.PI)) + 2 * Math.PI) % (2 * Math.PI));
  });
  if (path.length === 1) return path[0];
  const steps = path.slice(1).map((q, i) => delta(path[i], q, continuous));
  const lengths = steps.map((d) => Math.hypot(...d));
  let rest = t * lengths.reduce((a, b) => a + b, 0);
  for (let i = 0; i < steps.length; i++) {
    if (rest <= lengths[i] || i === steps.length - 1) {
      const u = lengths[i] > 0 ? Math.min(1, rest / lengths[i]) : 0;
      return wrap(path[i].map((qi, j) => qi + u * steps[i][j]));
    }
    rest -= lengths[i];
  }
  return path[path.length - 1];
}

function densify(path, spec, count) {
  const out = [];
  for (let i = 0; i <= count; i++) out.push(along(path, i / count, spec));
  return out;
}

// --- obstacles in the plane z = 0 (2D maps and planar arms) --------------------------------------------

function planarOutline(o) {
  const pose = o.pose || {};
  const [cx, cy, cz] = pose.xyz || [0, 0, 0];
  const yaw = (pose.rpy || [0, 0, 0])[2];
  const place = ([x, y]) => [cx + x * Math.cos(yaw) - y * Math.sin(yaw), cy + x * Math.sin(yaw) + y * Math.cos(yaw)];
  if (o.type === "box") {
    const [sx, sy] = o.size;
    return { polygons: [[[-sx / 2, -sy / 2], [sx / 2, -sy / 2], [sx / 2, sy / 2], [-sx / 2, sy / 2]].map(place)] };
  }
  if (o.type === "cylinder") return { circle: [cx, cy, o.radius] };
  if (o.type === "sphere") {
    const r = Math.sqrt(Math.max(0, o.radius * o.radius - cz * cz)); // its cross-section with z = 0
    return { circle: [cx, cy, r] };
  }
  if (o.type === "polygon") return { polygons: [o.vertices.map(place)] };
  if (o.type === "mesh" && o.vertices) {
    const k = o.scale || 1;
    return { polygons: o.faces.map((f) => f.map((i) => place([o.vertices[i][0] * k, o.vertices[i][1] * k]))) };
  }
  return {}; // a mesh given as file data: the server's PNG draws it
}

function fillPlanar(ctx, f, obstacles) {
  ctx.fillStyle = OBSTACLE;
  for (const o of obstacles) {
    const shape = planarOutline(o);
    for (const polygon of shape.polygons || []) {
      ctx.beginPath();
      polygon.forEach(([x, y], i) => { const [u, v] = f.px(x, y); if (i) ctx.lineTo(u, v); else ctx.moveTo(u, v); });
      ctx.closePath();
      ctx.fill();
    }
    if (shape.circle && shape.circle[2] > 0) {
      const [u, v] = f.px(shape.circle[0], shape.circle[1]);
      ctx.beginPath();
      ctx.arc(u, v, shape.circle[2] * f.s, 0, 2 * Math.PI);
      ctx.fill();
    }
  }
}

function polyline(ctx, points, colour, width) {
  ctx.strokeStyle = colour;
  ctx.lineWidth = width;
  ctx.lineJoin = "round";
  ctx.beginPath();
  points.forEach(([u, v], i) => { if (i) ctx.lineTo(u, v); else ctx.moveTo(u, v); });
  ctx.stroke();
}

function dot(ctx, [u, v], colour, radius) {
  ctx.fillStyle = colour;
  ctx.beginPath();
  ctx.arc(u, v, radius, 0, 2 * Math.PI);
  ctx.fill();
}

// --- views: one per robot kind, each drawing the spec and a plan on a canvas ---------------------------

function pointView(spec) {
  const [[x0, x1], [y0, y1]] = spec.bounds;
  return {
    clickable: true,
    draw(ctx, canvas, query, plan, colour) {
      const f = frame(x0, x1, y0, y1, 0, 0, canvas.width, canvas.height);
      this.frame = f;
      ctx.strokeStyle = "#999";
      const [a, b] = [f.px(x0, y1), f.px(x1, y0)];
      ctx.strokeRect(a[0], a[1], b[0] - a[0], b[1] - a[1]);
      fillPlanar(ctx, f, spec.obstacles);
      let pixels = [];
      if (plan && plan.path.length) {
        pixels = plan.path.map(([x, y]) => f.px(x, y));
        polyline(ctx, pixels, colour, 2.5);
        pixels.forEach((p) => dot(ctx, p, colour, 2.5));
      }
      const radius = Math.max(4, (spec.robot.radius || 0) * f.s);
      if (query.start) dot(ctx, f.px(...query.start), "#1a7f37", radius);
      if (query.goal) dot(ctx, f.px(...query.goal), "#7c3aed", radius);
      return pixels;
    },
    toWorld(u, v) { return this.frame.world(u, v); },
  };
}

function planarArmPoints(robot, q) {
  let [x, y] = robot.base || [0, 0];
  let angle = 0;
  const points = [[x, y]];
  robot.links.forEach((link, i) => {
    angle += q[i];
    x += link.length * Math.cos(angle);
    y += link.length * Math.sin(angle);
    points.push([x, y]);
  });
  return points;
}

function planarArmView(spec) {
  const robot = spec.robot;
  const reach = robot.links.reduce((sum, l) => sum + l.length, 0) * 1.1;
  const [bx, by] = robot.base || [0, 0];
  const drawArm = (ctx, f, q, colour, alpha) => {
    ctx.globalAlpha = alpha;
    const pts = planarArmPoints(robot, q).map(([x, y]) => f.px(x, y));
    pts.slice(1).forEach((p, i) => polyline(ctx, [pts[i], p], colour, Math.max(2, robot.links[i].width * f.s)));
    pts.forEach((p) => dot(ctx, p, "#222", 3));
    ctx.globalAlpha = 1;
  };
  return {
    clickable: false,
    draw(ctx, canvas, query, plan, colour, t) {
      const f = frame(bx - reach, bx + reach, by - reach, by + reach, 0, 0, canvas.width, canvas.height);
      fillPlanar(ctx, f, spec.obstacles);
      if (query.start) drawArm(ctx, f, query.start, "#1a7f37", 0.35);
      if (query.goal) drawArm(ctx, f, query.goal, "#7c3aed", 0.35);
      let pixels = [];
      if (plan && plan.path.length) {
        const trail = densify(plan.path, spec, 200).map((q) => planarArmPoints(robot, q).at(-1));
        pixels = trail.map(([x, y]) => f.px(x, y));
        polyline(ctx, pixels, colour, 2);
        drawArm(ctx, f, along(plan.path, t, spec), colour, 0.9);
      }
      return pixels;
    },
  };
}

function urdfChain(robot) {
  const doc = new DOMParser().parseFromString(robot.urdf, "application/xml");
  const numbers = (el, name, fallback) => (el && el.getAttribute(name) ? el.getAttribute(name).trim().split(/\s+/).map(Number) : fallback);
  const joints = [...doc.documentElement.children].filter((el) => el.tagName === "joint").map((el) => {
    const origin = el.querySelector("origin");
    return {
      type: el.getAttribute("type"),
      parent: el.querySelector("parent").getAttribute("link"),
      child: el.querySelector("child").getAttribute("link"),
      xyz: numbers(origin, "xyz", [0, 0, 0]),
      rpy: numbers(origin, "rpy", [0, 0, 0]),
      axis: numbers(el.querySelector("axis"), "xyz", [1, 0, 0]),
    };
  });
  const byChild = new Map(joints.map((j) => [j.child, j]));
  const parents = new Set(joints.map((j) => j.parent));
  let link = robot.tip_link || [...byChild.keys()].find((l) => !parents.has(l));
  const chain = [];
  while (byChild.has(link) && link !== robot.base_link) {
    const joint = byChild.get(link);
    chain.unshift(joint);
    link = joint.parent;
  }
  return chain;
}

// The arm's joint origins and its tool point, in the world, at configuration q.
function urdfPoints(robot, chain, q) {
  const base = robot.base || {};
  let T = transform(base.xyz, base.rpy);
  const points = [apply(T, [0, 0, 0])];
  let i = 0;
  for (const joint of chain) {
    T = multiply(T, transform(joint.xyz, joint.rpy));
    if (joint.type === "revolute" || joint.type === "continuous") T = multiply(T, axisAngle(joint.axis, q[i++]));
    else if (joint.type === "prismatic") T = multiply(T, transform(joint.axis.map((a) => a * q[i++]), [0, 0, 0]));
    points.push(apply(T, [0, 0, 0]));
  }
  points.push(apply(T, robot.tool_point || [0, 0, 0]));
  return points;
}

function hull(points) {
  const p = [...points].sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  const half = (list) => {
    const out = [];
    for (const q of list) {
      while (out.length >= 2 && cross(out.at(-2), out.at(-1), q) <= 0) out.pop();
      out.push(q);
    }
    return out.slice(0, -1);
  };
  return [...half(p), ...half([...p].reverse())];
}

function boxCorners(o) {
  const T = transform((o.pose || {}).xyz, (o.pose || {}).rpy);
  const [sx, sy, sz] = o.type === "box" ? o.size : [2 * o.radius, 2 * o.radius, o.type === "cylinder" ? o.height : 2 * o.radius];
  const corners = [];
  for (const a of [-0.5, 0.5]) for (const b of [-0.5, 0.5]) for (const c of [-0.5, 0.5]) corners.push(apply(T, [a * sx, b * sy, c * sz]));
  return corners;
}

// Three projections side by side: from above (x, y), from the front (y, z) and from the side (x, z).
function urdfView(spec) {
  const robot = spec.robot;
  const chain = urdfChain(robot);
  const reach = Math.max(0.5, chain.reduce((sum, j) => sum + Math.hypot(...j.xyz), 0) + Math.hypot(...(robot.tool_point || [0, 0, 0])));
  const axes = [[0, 1, "from above: x →, y ↑"], [1, 2, "from the front: y →, z ↑"], [0, 2, "from the side: x →, z ↑"]];
  const solids = spec.obstacles.filter((o) => ["box", "sphere", "cylinder"].includes(o.type)).map(boxCorners);
  return {
    clickable: false,
    draw(ctx, canvas, query, plan, colour, t) {
      // a 2 × 2 grid: the three views, and a legend in the fourth cell
      const panel = canvas.width / 2;
      let pixels = [];
      ctx.fillStyle = "#444";
      [["green: start, purple: goal", 0], ["the path's pose at the slider,", 1], ["and the tool point's trace", 2]]
        .forEach(([text, n]) => ctx.fillText(text, panel + 12, panel + 30 + 16 * n));
      axes.forEach(([i, j, label], k) => {
        const lo = (axis) => (axis === 2 ? -0.1 : -reach), hi = (axis) => (axis === 2 ? reach + 0.3 : reach);
        const [left, top] = [(k % 2) * panel, Math.floor(k / 2) * panel];
        const f = frame(lo(i), hi(i), lo(j), hi(j), left, top + 16, panel, panel - 16);
        ctx.fillStyle = "#444";
        ctx.fillText(label, left + 6, top + 12);
        ctx.fillStyle = OBSTACLE;
        ctx.globalAlpha = 0.35;
        for (const corners of solids) {
          ctx.beginPath();
          hull(corners.map((c) => [c[i], c[j]])).forEach(([x, y], n) => { const [u, v] = f.px(x, y); if (n) ctx.lineTo(u, v); else ctx.moveTo(u, v); });
          ctx.closePath();
          ctx.fill();
        }
        ctx.globalAlpha = 1;
        const drawArm = (q, armColour, alpha) => {
          ctx.globalAlpha = alpha;
          polyline(ctx, urdfPoints(robot, chain, q).map((p) => f.px(p[i], p[j])), armColour, 3);
          ctx.globalAlpha = 1;
        };
        if (query.start) drawArm(query.start, "#1a7f37", 0.4);
        if (query.goal) drawArm(query.goal, "#7c3aed", 0.4);
        if (plan && plan.path.length) {
          const trace = densify(plan.path, spec, 150).map((q) => urdfPoints(robot, chain, q).at(-1));
          const traced = trace.map((p) => f.px(p[i], p[j]));
          polyline(ctx, traced, colour, 1.5);
          drawArm(along(plan.path, t, spec), colour, 0.95);
          if (k === 0) pixels = traced;
        }
      });
      return pixels;
    },
  };
}

function viewFor(spec) {
  if (spec.robot.kind === "point") return pointView(spec);
  if (spec.robot.kind === "planar_arm") return planarArmView(spec);
  return urdfView(spec);
}

// --- environments ------------------------------------------------------------------------------------

const page = { environment: null, view: null, query: {}, t: 0, clickedAt: null };

async function loadEnvironments(select) {
  const { data } = await api("GET", "/environments");
  const list = $("#environments");
  list.replaceChildren();
  for (const env of data.environments) {
    const item = document.createElement("li");
    item.dataset.name = env.name;
    item.title = `${env.description}\n${env.robot}, ${env.dof} DOF`;
    const state = document.createElement("span");
    state.className = `state ${env.trained ? "trained" : "untrained"}`;
    state.textContent = env.trained ? "trained" : "not trained";
    item.append(env.name, state);
    item.addEventListener("click", () => selectEnvironment(env.name).catch(showError));
    if (page.environment && page.environment.name === env.name) item.classList.add("selected");
    list.append(item);
  }
  if (select) await selectEnvironment(select);
}

async function selectEnvironment(name) {
  const { data } = await api("GET", `/environments/${encodeURIComponent(name)}`);
  page.environment = data;
  page.view = viewFor(data.spec);
  page.query = {};
  viewer.plans = {};
  viewer.drawn = {};
  viewer.environment = name;
  for (const li of document.querySelectorAll("#environments li")) li.classList.toggle("selected", li.dataset.name === name);
  $("#env-title").textContent = `${name} · ${data.spec.robot.kind === "point" ? "point robot" : data.spec.robot.kind} · ${data.spec.bounds.length} DOF`
    + (data.trained ? "" : " · not trained");
  $("#env-description").textContent = data.spec.description || "";
  $("#config-inputs").hidden = page.view.clickable;
  $("#slider-row").hidden = page.view.clickable;
  $("#hint").textContent = page.view.clickable ? "Click a start, then a goal." : "Give a start and a goal (radians), or draw a random valid pair.";
  $("#start").value = "";
  $("#goal").value = "";
  $("#results tbody").replaceChildren();
  showError(null);
  redraw();
}

// --- planning ------------------------------------------------------------------------------------------

function planners() {
  return [["a", $("#planner-a").value], ["b", $("#planner-b").value]].filter(([, p]) => p);
}

function redraw() {
  if (!page.view) return;
  $("#figure-b").hidden = !$("#planner-b").value;
  for (const [side, planner] of [["a", $("#planner-a").value], ["b", $("#planner-b").value]]) {
    const canvas = $(`#view-${side}`);
    const height = Math.round(canvas.width * (page.view.aspect || 1));
    if (canvas.height !== height) canvas.height = height;
    const ctx = canvas.getContext("2d");
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    if (side === "b" && !planner) continue;
    const plan = viewer.plans[side];
    viewer.drawn[side] = { planner, pixels: page.view.draw(ctx, canvas, page.query, plan, COLOURS[side], page.t) };
    $(`#caption-${side}`).textContent = plan ? `${planner}: length ${plan.length.toFixed(3)}` : planner;
  }
}

function resultRow(planner, plan, roundTripMs) {
  const row = document.createElement("tr");
  row.dataset.planner = planner;
  const cells = [planner, plan.success ? "yes" : "no", plan.length.toFixed(3), ((plan.timings.total_s || 0) * 1e3).toFixed(1),
    plan.stats.steps, plan.stats.repairs, plan.stats.fallback ? "yes" : "no", plan.stats.direct ? "yes" : "no", roundTripMs.toFixed(0)];
  for (const c of cells) {
    const td = document.createElement("td");
    td.textContent = String(c);
    row.append(td);
  }
  return row;
}

async function plan() {
  const { start, goal } = page.query;
  if (!start || !goal || !page.environment) return;
  showError(null);
  const seed = Number($("#seed").value || 0);
  const environment = page.environment.name;
  const chosen = planners();
  // One planner after the other, so that neither's time includes the other's work on the same cores.
  const answers = [];
  for (const [side, planner] of chosen) {
    const t0 = performance.now();
    try {
      const { data } = await api("POST", "/plan", { environment, start, goal, planner, options: { seed } });
      answers.push({ side, planner, plan: data, ms: performance.now() - t0 });
    } catch (error) {
      answers.push({ side, planner, error });
    }
  }
  if (!page.environment || page.environment.name !== environment) return; // the user moved on
  const body = $("#results tbody");
  body.replaceChildren();
  viewer.plans = {};
  for (const answer of answers) {
    if (answer.error) { showError(answer.error); continue; }
    viewer.plans[answer.side] = answer.plan;
    body.append(resultRow(answer.planner, answer.plan, answer.ms));
  }
  page.t = 0;
  $("#along").value = 0;
  redraw();
  if (page.clickedAt !== null) viewer.clickToPathMs = performance.now() - page.clickedAt;
  page.clickedAt = null;
}

// Where a mouse event is on a canvas, in the canvas's own pixels (it may be drawn scaled).
function canvasPixel(event, canvas) {
  const box = canvas.getBoundingClientRect();
  return [((event.clientX - box.left) * canvas.width) / box.width, ((event.clientY - box.top) * canvas.height) / box.height];
}

function clicked(event) {
  if (!page.view || !page.view.clickable) return;
  const [u, v] = canvasPixel(event, event.currentTarget);
  // A click on the map's edge means the edge: clamp what a pixel's rounding puts just outside.
  const bounds = page.environment.spec.bounds;
  const point = page.view.toWorld(u, v).map((c, i) => Math.min(bounds[i][1], Math.max(bounds[i][0], Math.round(c * 100) / 100)));
  if (!page.query.start || page.query.goal) {
    page.query = { start: point };
    viewer.plans = {};
    $("#results tbody").replaceChildren();
    redraw();
  } else {
    page.query.goal = point;
    page.clickedAt = performance.now();
    redraw();
    plan().catch(showError);
  }
}

function parseConfig(text, which) {
  const values = text.split(",").map((s) => Number(s.trim()));
  if (!text.trim() || values.some((v) => !Number.isFinite(v))) throw new ApiError(0, `${which.toUpperCase()}_STATE_INVALID`, `${which}: comma-separated numbers, please`, which);
  return values;
}

function planTyped() {
  try {
    page.query = { start: parseConfig($("#start").value, "start"), goal: parseConfig($("#goal").value, "goal") };
  } catch (error) { showError(error); return; }
  page.clickedAt = performance.now();
  plan().catch(showError);
}

// Random configurations within the bounds, checked by the service itself: a batch of queries from a
// configuration to itself answers each with its plan, or with the code it would get (in collision...).
async function randomPair() {
  const spec = page.environment.spec;
  const draws = Array.from({ length: 48 }, () => spec.bounds.map(([lo, hi]) => Math.round((lo + Math.random() * (hi - lo)) * 1000) / 1000));
  const { data } = await api("POST", "/plan/batch", {
    environment: page.environment.name, planner: page.environment.trained ? "oraclenet" : "rrtconnect", queries: draws.map((q) => ({ start: q, goal: q })),
  });
  const valid = draws.filter((_, i) => data.results[i].ok);
  if (valid.length < 2) throw new ApiError(0, "NO_FREE_PAIR", "no two of 48 random configurations were free; try again");
  $("#start").value = valid[0].join(", ");
  $("#goal").value = valid[1].join(", ");
}

// --- jobs ----------------------------------------------------------------------------------------------

let jobsTimer = null;
const seenRunning = new Set();

function eta(seconds) {
  if (seconds === null || seconds === undefined) return "";
  return seconds >= 90 ? `${(seconds / 60).toFixed(1)} min` : `${Math.round(seconds)} s`;
}

async function pollJobs() {
  clearTimeout(jobsTimer);
  let running = false;
  try {
    const { data } = await api("GET", "/jobs?limit=12");
    $("#jobs-error").textContent = "";
    const body = $("#jobs tbody");
    body.replaceChildren();
    for (const job of data.jobs) {
      running ||= !ENDED.has(job.status);
      const row = document.createElement("tr");
      row.dataset.job = job.id;
      row.dataset.status = job.status;
      const bar = document.createElement("progress");
      bar.max = 1;
      bar.value = job.progress || 0;
      bar.title = job.message || "";
      const cells = [job.id.slice(0, 8), job.env || "", job.kind || "", job.stage ? `${job.status} (${job.stage})` : job.status, bar,
        job.loss === null || job.loss === undefined ? "" : job.loss.toExponential(2), ENDED.has(job.status) ? "" : eta(job.eta_s)];
      for (const c of cells) {
        const td = document.createElement("td");
        td.append(c);
        row.append(td);
      }
      const td = document.createElement("td");
      if (!ENDED.has(job.status)) {
        const cancel = document.createElement("button");
        cancel.textContent = "cancel";
        cancel.addEventListener("click", () => api("POST", `/jobs/${job.id}/cancel`).then(pollJobs).catch(showError));
        td.append(cancel);
      } else if (job.error) {
        td.textContent = job.error.slice(0, 80);
      }
      row.append(td);
      body.append(row);
      // A job seen running that has now finished may have made a model active: list the states again.
      if (!ENDED.has(job.status)) seenRunning.add(job.id);
      else if (seenRunning.delete(job.id) && job.status === "finished") loadEnvironments().catch(() => {});
    }
  } catch (error) {
    $("#jobs-error").textContent = `${error.code}: ${error.message}`;
  }
  jobsTimer = setTimeout(pollJobs, running ? 1000 : 5000);
}

// --- drawing a new environment ---------------------------------------------------------------------------

const drawing = { boxes: [], from: null, to: null };

function drawingFrame() {
  const canvas = $("#draw");
  return frame(0, Number($("#new-width").value) || 100, 0, Number($("#new-height").value) || 100, 0, 0, canvas.width, canvas.height);
}

function redrawDrawing() {
  const canvas = $("#draw");
  const ctx = canvas.getContext("2d");
  const f = drawingFrame();
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const boxes = drawing.from && drawing.to ? [...drawing.boxes, [drawing.from, drawing.to]] : drawing.boxes;
  ctx.fillStyle = OBSTACLE;
  for (const [a, b] of boxes) {
    const [u0, v0] = f.px(Math.min(a[0], b[0]), Math.max(a[1], b[1]));
    const [u1, v1] = f.px(Math.max(a[0], b[0]), Math.min(a[1], b[1]));
    ctx.fillRect(u0, v0, u1 - u0, v1 - v0);
  }
}

function drawingPoint(event) {
  const [x, y] = drawingFrame().world(...canvasPixel(event, $("#draw")));
  const w = Number($("#new-width").value) || 100, h = Number($("#new-height").value) || 100;
  return [Math.min(w, Math.max(0, x)), Math.min(h, Math.max(0, y))];
}

function newSpec() {
  const width = Number($("#new-width").value), height = Number($("#new-height").value);
  const obstacles = drawing.boxes
    .map(([a, b]) => [Math.abs(a[0] - b[0]), Math.abs(a[1] - b[1]), (a[0] + b[0]) / 2, (a[1] + b[1]) / 2])
    .filter(([sx, sy]) => sx > 0 && sy > 0)
    .map(([sx, sy, cx, cy]) => ({ type: "box", size: [round(sx), round(sy), 2], pose: { xyz: [round(cx), round(cy), 0] } }));
  return {
    name: $("#new-name").value.trim(),
    description: "drawn in the viewer",
    bounds: [[0, width], [0, height]],
    obstacles,
    oracle: { nodes_per_axis: 50, paths: Number($("#new-paths").value) },
    training: { max_minutes: Number($("#new-minutes").value), threads: 1 },
  };
}

function round(x) { return Math.round(x * 1000) / 1000; }

async function createEnvironment() {
  showError(null);
  const spec = newSpec();
  $("#create-status").textContent = "creating…";
  try {
    await api("POST", "/environments", spec);
    const { data } = await api("POST", `/environments/${encodeURIComponent(spec.name)}/jobs`, { kind: "pipeline" });
    $("#create-status").textContent = `pipeline ${data.id.slice(0, 8)} queued`;
    await loadEnvironments(spec.name);
    pollJobs();
  } catch (error) {
    $("#create-status").textContent = "";
    showError(error);
  }
}

// --- wiring ----------------------------------------------------------------------------------------------

function start() {
  $("#api-key").value = sessionStorage.getItem("oraclenet-key") || "";
  $("#api-key").addEventListener("change", () => sessionStorage.setItem("oraclenet-key", $("#api-key").value));
  for (const p of PLANNERS) {
    $("#planner-a").append(new Option(p, p));
    $("#planner-b").append(new Option(p, p));
  }
  $("#planner-a").addEventListener("change", () => plan().then(redraw).catch(showError));
  $("#planner-b").addEventListener("change", () => { redraw(); plan().catch(showError); });
  $("#view-a").addEventListener("click", clicked);
  $("#view-b").addEventListener("click", clicked);
  $("#plan").addEventListener("click", planTyped);
  $("#random-query").addEventListener("click", () => randomPair().catch(showError));
  $("#along").addEventListener("input", () => {
    page.t = Number($("#along").value) / 1000;
    const plan = viewer.plans.a;
    if (plan && plan.path.length) $("#along-config").textContent = along(plan.path, page.t, page.environment.spec).map((v) => v.toFixed(2)).join(", ");
    redraw();
  });
  $("#refresh-environments").addEventListener("click", () => loadEnvironments().catch(showError));
  const canvas = $("#draw");
  canvas.addEventListener("mousedown", (e) => { drawing.from = drawingPoint(e); drawing.to = null; });
  canvas.addEventListener("mousemove", (e) => { if (drawing.from) { drawing.to = drawingPoint(e); redrawDrawing(); } });
  window.addEventListener("mouseup", (e) => {
    if (drawing.from && drawing.to) drawing.boxes.push([drawing.from, drawingPoint(e)]);
    drawing.from = drawing.to = null;
    redrawDrawing();
  });
  $("#undo-box").addEventListener("click", () => { drawing.boxes.pop(); redrawDrawing(); });
  $("#new-width").addEventListener("change", redrawDrawing);
  $("#new-height").addEventListener("change", redrawDrawing);
  $("#create").addEventListener("click", createEnvironment);
  redrawDrawing();
  const wanted = new URLSearchParams(location.search).get("env");
  loadEnvironments(wanted || undefined).then(() => { document.body.dataset.ready = "true"; }).catch(showError);
  pollJobs();
}

start();
