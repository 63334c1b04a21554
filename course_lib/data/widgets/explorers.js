// robocourse explorers: the one front end of course_lib.pictures.widgets, for JupyterLab and for the
// offline HTML notes alike (an anywidget ES module; no imports, nothing loaded from anywhere).
//
// The kinematics are not written here: course_lib._codegen.javascript() traces the arm's DH
// chain into straight-line JavaScript, shipped in the widget's `spec` (spec.kin.*), and this
// file only turns those functions into numbers, tables and SVG. The linear algebra around them
// (det by LU, a one-sided Jacobi SVD for singular values and the velocity ellipse, the 2x2
// solves) is small, exact-formula or Jacobi code, tested against numpy to 1e-9 in the browser.
//
// Stable hooks for tests: every number shown has its full-precision value in a data-value
// attribute; the root holds data-q (joint values, radians) and data-update-ms (the last update).

const SVGNS = "http://www.w3.org/2000/svg";
const COLOURS = { black: "#000000", orange: "#E69F00", sky: "#56B4E9", green: "#009E73",
  blue: "#0072B2", red: "#D55E00", purple: "#CC79A7", grey: "#999999" };
const ROW_NAMES = ["v<sub>x</sub>", "v<sub>y</sub>", "v<sub>z</sub>", "&omega;<sub>x</sub>",
  "&omega;<sub>y</sub>", "&omega;<sub>z</sub>"];
const DEG = Math.PI / 180;

// ------------------------------------------------------------------ DOM helpers
function h(tag, attrs, parent, html) {
  const e = document.createElement(tag);
  for (const k in attrs || {}) { e.setAttribute(k, attrs[k]); }
  if (html !== undefined) { e.innerHTML = html; }
  if (parent) { parent.appendChild(e); }
  return e;
}
function s(tag, attrs, parent) {
  const e = document.createElementNS(SVGNS, tag);
  for (const k in attrs || {}) { e.setAttribute(k, attrs[k]); }
  if (parent) { parent.appendChild(e); }
  return e;
}
function fixed(v, d) {
  const t = v.toFixed(d);
  return /^-0\.?0*$/.test(t) ? t.slice(1) : t;
}
function signed(v, d) {
  if (Math.abs(v) < 0.5 * Math.pow(10, -d)) { return (0).toFixed(d); }
  return (v > 0 ? "+" : "") + v.toFixed(d);
}
function full(v) { return String(v); }

// ------------------------------------------------------------------ small linear algebra
function gram(A) { // A A^T
  const m = A.length, n = A[0].length, G = [];
  for (let i = 0; i < m; i++) {
    G.push([]);
    for (let j = 0; j < m; j++) {
      let acc = 0;
      for (let k = 0; k < n; k++) { acc += A[i][k] * A[j][k]; }
      G[i].push(acc);
    }
  }
  return G;
}
function transpose(A) { return A[0].map((_, j) => A.map((r) => r[j])); }
function det(M) { // LU with partial pivoting, as LAPACK's getrf
  const n = M.length, A = M.map((r) => r.slice());
  let d = 1;
  for (let k = 0; k < n; k++) {
    let p = k;
    for (let i = k + 1; i < n; i++) { if (Math.abs(A[i][k]) > Math.abs(A[p][k])) { p = i; } }
    if (A[p][k] === 0) { return 0; }
    if (p !== k) { const t = A[p]; A[p] = A[k]; A[k] = t; d = -d; }
    d *= A[k][k];
    for (let i = k + 1; i < n; i++) {
      const f = A[i][k] / A[k][k];
      for (let j = k; j < n; j++) { A[i][j] -= f * A[k][j]; }
    }
  }
  return d;
}
function svd(A) { // one-sided Jacobi (Hestenes): A V = B, orthogonal columns b_i = s_i u_i
  // accurate to eps * s_max even at a singular J (no Gram matrix, whose rounding would give
  // s_min ~ 1e-8 there); returns the min(m, n) largest: {s (descending), axes: the b_i}
  const m = A.length, n = A[0].length, B = A.map((r) => r.slice());
  for (let sweep = 0; sweep < 80; sweep++) {
    let rotated = false;
    for (let p = 0; p < n; p++) {
      for (let q = p + 1; q < n; q++) {
        let alpha = 0, beta = 0, gamma = 0;
        for (let i = 0; i < m; i++) {
          alpha += B[i][p] * B[i][p]; beta += B[i][q] * B[i][q]; gamma += B[i][p] * B[i][q];
        }
        if (gamma === 0 || Math.abs(gamma) <= 1e-16 * Math.sqrt(alpha * beta)) { continue; }
        rotated = true;
        const zeta = (beta - alpha) / (2 * gamma);
        const t = (zeta >= 0 ? 1 : -1) / (Math.abs(zeta) + Math.sqrt(1 + zeta * zeta));
        const c = 1 / Math.sqrt(1 + t * t), sn = c * t;
        for (let i = 0; i < m; i++) {
          const bp = B[i][p], bq = B[i][q];
          B[i][p] = c * bp - sn * bq; B[i][q] = sn * bp + c * bq;
        }
      }
    }
    if (!rotated) { break; }
  }
  const cols = [];
  for (let j = 0; j < n; j++) {
    const b = B.map((r) => r[j]);
    cols.push({ b, norm: Math.sqrt(b.reduce((acc, x) => acc + x * x, 0)) });
  }
  cols.sort((x, y) => y.norm - x.norm);
  const k = Math.min(m, n);
  return { s: cols.slice(0, k).map((c) => c.norm), axes: cols.slice(0, k).map((c) => c.b) };
}
function singularValues(A) { return svd(A).s; }
function manipulability(A) { // sqrt(det(A A^T)) as the product of singular values (cl.manipulability)
  return singularValues(A).reduce((acc, x) => acc * x, 1);
}
function principalAxes(A, count) { // the semi-axes of the ellipse {A x : |x| <= 1} (its boundary for a square A), padded with zeros to count
  const ax = svd(A).axes;
  while (ax.length < (count || ax.length)) { ax.push(A.map(() => 0)); }
  return ax;
}

// ------------------------------------------------------------------ kinematics from the spec
function compile(n, body) {
  const args = [];
  for (let j = 0; j < n; j++) { args.push("q" + j); }
  return new Function(...args, body); // the generated straight-line code of _codegen
}
function kinematics(spec) {
  const n = spec.n, out = {};
  for (const name in spec.kin) { out[name] = compile(n, spec.kin[name]); }
  out.J = (q) => { // full 6 x n Jacobian (rows vx vy vz wx wy wz)
    const f = out.jacobian(...q), J = [];
    for (let r = 0; r < 6; r++) { J.push(f.slice(r * n, r * n + n)); }
    return J;
  };
  out.points = (q) => { // origins of frames 0..n
    const f = out.transforms(...q), P = [];
    for (let k = 0; k <= n; k++) { P.push([f[16 * k + 3], f[16 * k + 7], f[16 * k + 11]]); }
    return P;
  };
  return out;
}
function ikPlanar3r(x, y, phi, a, elbow) { // closed form, as course_lib.ik_planar_3r
  const [a1, a2, a3] = a;
  const xw = x - a3 * Math.cos(phi), yw = y - a3 * Math.sin(phi);
  let c2 = (xw * xw + yw * yw - a1 * a1 - a2 * a2) / (2 * a1 * a2);
  if (!(Math.abs(c2) <= 1 + 1e-12)) { return null; }
  c2 = Math.min(Math.max(c2, -1), 1);
  const s2 = Math.sqrt(1 - c2 * c2) * (elbow === "down" ? 1 : -1);
  const t2 = Math.atan2(s2, c2);
  const t1 = Math.atan2(yw, xw) - Math.atan2(a2 * s2, a1 + a2 * c2);
  const t3 = phi - t1 - t2;
  return [wrap(t1), t2, wrap(t3)];
}
function wrap(a) { // to (-pi, pi], as numpy's pi - mod(pi - a, 2 pi)
  const m = (Math.PI - a) - 2 * Math.PI * Math.floor((Math.PI - a) / (2 * Math.PI));
  return Math.PI - m;
}

// ------------------------------------------------------------------ shared widgets
function slider(parent, o, onInput) {
  const row = h("div", { class: "rc-row" }, parent);
  h("label", { class: "rc-label" }, row, o.label);
  const input = h("input", { type: "range", class: "rc-slider", min: o.min, max: o.max,
    step: o.step, "data-name": o.name, "aria-label": o.label.replace(/<[^>]+>/g, "").replace(/&[a-z]+;/g, (e) =>
      ({ "&theta;": "theta", "&phi;": "phi" }[e] || "")) }, row);
  // the exact value given (from Python) is kept until the reader moves the slider, which
  // snaps to its step: a pose such as Example 3.2's is shown exactly, not rounded
  let exact = Number(o.value);
  input.value = exact;
  const readout = h("span", { class: "rc-readout" }, row);
  const show = () => { readout.textContent = fixed(exact, o.digits); };
  show();
  input.addEventListener("input", () => { exact = Number(input.value); show(); onInput(); });
  return { input, get value() { return exact; },
    set value(v) { exact = Number(v); input.value = exact; show(); } };
}
function matrixTable(parent, cls, rowNames, colNames) {
  const t = h("table", { class: "rc-matrix " + cls }, parent);
  const cells = [];
  if (colNames) {
    const tr = h("tr", {}, t);
    h("th", {}, tr, "");
    colNames.forEach((c) => h("th", {}, tr, c));
  }
  rowNames.forEach((rn) => {
    const tr = h("tr", {}, t);
    h("th", {}, tr, rn);
    const row = [];
    (colNames || rowNames).forEach(() => row.push(h("td", {}, tr)));
    cells.push(row);
  });
  return {
    el: t,
    set(M, d) {
      for (let i = 0; i < cells.length; i++) {
        for (let j = 0; j < cells[i].length; j++) {
          const v = M[i][j] + 0;
          cells[i][j].textContent = fixed(Math.abs(v) < 5e-13 ? 0 : v, d === undefined ? 4 : d);
          cells[i][j].setAttribute("data-value", full(v));
        }
      }
    },
  };
}
function setNumber(elm, text, value) {
  elm.innerHTML = text;
  elm.setAttribute("data-value", full(value));
}

// 2D view: metres in, pixels out (y up)
function view2d(parent, o) {
  const W = o.width || 380, H = o.height || 380;
  const svg = s("svg", { width: W, height: H, viewBox: `0 0 ${W} ${H}`, class: "rc-view " + (o.cls || "") }, parent);
  const [x0, x1, y0, y1] = o.box, pad = 34, topPad = o.title ? 22 : 8;
  const k = Math.min((W - pad - 8) / (x1 - x0), (H - pad - topPad) / (y1 - y0));
  const X = (x) => pad + (x - x0) * k, Y = (y) => H - pad - (y - y0) * k;
  const grid = s("g", { class: "rc-grid" }, svg);
  const step = o.tick || niceStep((x1 - x0) / 5);
  for (let t = Math.ceil(x0 / step) * step; t <= x1 + 1e-9; t += step) {
    s("line", { x1: X(t), y1: Y(y0), x2: X(t), y2: Y(y1), stroke: "#e6e6e6" }, grid);
    const lab = s("text", { x: X(t), y: H - pad + 14, "font-size": 10, "text-anchor": "middle", fill: "#444" }, grid);
    lab.textContent = fixed(t, step < 0.1 ? 2 : 1);
  }
  for (let t = Math.ceil(y0 / step) * step; t <= y1 + 1e-9; t += step) {
    s("line", { x1: X(x0), y1: Y(t), x2: X(x1), y2: Y(t), stroke: "#e6e6e6" }, grid);
    const lab = s("text", { x: pad - 4, y: Y(t) + 3, "font-size": 10, "text-anchor": "end", fill: "#444" }, grid);
    lab.textContent = fixed(t, step < 0.1 ? 2 : 1);
  }
  s("rect", { x: X(x0), y: Y(y1), width: (x1 - x0) * k, height: (y1 - y0) * k, fill: "none", stroke: "#888" }, svg);
  const xl = s("text", { x: X((x0 + x1) / 2), y: H - 4, "font-size": 11, "text-anchor": "middle" }, svg);
  xl.textContent = o.xlabel || "x0 (m)";
  const yl = s("text", { x: 10, y: Y((y0 + y1) / 2), "font-size": 11, "text-anchor": "middle",
    transform: `rotate(-90 10 ${Y((y0 + y1) / 2)})` }, svg);
  yl.textContent = o.ylabel || "y0 (m)";
  if (o.title) {
    const tt = s("text", { x: W / 2, y: 12, "font-size": 12, "text-anchor": "middle" }, svg);
    tt.textContent = o.title;
  }
  const layer = s("g", { class: "rc-moving" }, svg);
  return { svg, layer, X, Y, k, W, H,
    pts: (P) => P.map((p) => X(p[0]).toFixed(2) + "," + Y(p[1]).toFixed(2)).join(" ") };
}
function niceStep(raw) {
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  const m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}
function text(parent, attrs, str) { const t = s("text", attrs, parent); t.textContent = str; return t; }

function ellipsePoints(axes, centre, scale, count) {
  const out = [];
  for (let i = 0; i < count; i++) {
    const t = (2 * Math.PI * i) / (count - 1);
    const c = Math.cos(t), sn = Math.sin(t);
    out.push(centre.map((x, d) => x + scale * (axes[0][d] * c + axes[1][d] * sn)));
  }
  return out;
}

// an arm drawn in a 2D view: links, joints, tool
function arm2d(v, colour) {
  const g = s("g", { class: "rc-arm" }, v.layer);
  const links = s("polyline", { fill: "none", stroke: colour || COLOURS.black, "stroke-width": 3.2,
    "stroke-linejoin": "round", class: "rc-links" }, g);
  const joints = s("g", {}, g);
  const tool = s("circle", { r: 4.5, fill: COLOURS.orange, stroke: "#000", class: "rc-tool" }, g);
  let nj = -1, dots = [];
  return {
    links,
    draw(P) {
      links.setAttribute("points", v.pts(P));
      if (nj !== P.length - 1) {
        joints.innerHTML = ""; dots = [];
        for (let i = 0; i < P.length - 1; i++) {
          dots.push(s("circle", { r: i === 0 ? 5.5 : 4, fill: "#fff", stroke: "#000", "stroke-width": 1.5 }, joints));
        }
        nj = P.length - 1;
      }
      dots.forEach((d, i) => { d.setAttribute("cx", v.X(P[i][0])); d.setAttribute("cy", v.Y(P[i][1])); });
      const e = P[P.length - 1];
      tool.setAttribute("cx", v.X(e[0])); tool.setAttribute("cy", v.Y(e[1]));
    },
  };
}

// 3D view: orthographic, rotated by dragging (azimuth, elevation in degrees)
function view3d(parent, o, redraw) {
  const W = o.width || 400, H = o.height || 400, R = o.reach;
  const svg = s("svg", { width: W, height: H, viewBox: `0 0 ${W} ${H}`, class: "rc-view rc-view3d" }, parent);
  svg.style.cursor = "grab";
  svg.style.touchAction = "none";
  const state = { az: o.az === undefined ? -60 : o.az, el: o.el === undefined ? 25 : o.el };
  const k = (0.42 * Math.min(W, H)) / R;
  const project = (p) => {
    const a = state.az * DEG, e = state.el * DEG;
    const xs = -Math.sin(a) * p[0] + Math.cos(a) * p[1];
    const ys = -Math.sin(e) * Math.cos(a) * p[0] - Math.sin(e) * Math.sin(a) * p[1] + Math.cos(e) * p[2];
    return [W / 2 + k * xs, H * 0.58 - k * ys];
  };
  const pts = (P) => P.map((p) => project(p).map((c) => c.toFixed(2)).join(",")).join(" ");
  const floor = s("g", { class: "rc-floor" }, svg);
  const layer = s("g", { class: "rc-moving" }, svg);
  const hint = text(svg, { x: W - 6, y: H - 6, "font-size": 10, "text-anchor": "end", fill: "#666" }, "drag to rotate");
  if (o.title) { text(svg, { x: W / 2, y: 13, "font-size": 12, "text-anchor": "middle" }, o.title); }
  function drawFloor() {
    floor.innerHTML = "";
    const step = niceStep(R / 2);
    for (let t = -Math.floor(R / step) * step; t <= R + 1e-9; t += step) {
      s("polyline", { points: pts([[t, -R, 0], [t, R, 0]]), stroke: "#e3e3e3", fill: "none" }, floor);
      s("polyline", { points: pts([[-R, t, 0], [R, t, 0]]), stroke: "#e3e3e3", fill: "none" }, floor);
    }
    const L = 0.45 * R;
    [["x0", [L, 0, 0], COLOURS.red], ["y0", [0, L, 0], COLOURS.green], ["z0", [0, 0, L], COLOURS.blue]].forEach(([name, p, c]) => {
      s("polyline", { points: pts([[0, 0, 0], p]), stroke: c, "stroke-width": 1.5, fill: "none" }, floor);
      const q = project(p);
      text(floor, { x: q[0] + 3, y: q[1] - 3, "font-size": 11, fill: c }, name);
    });
  }
  drawFloor();
  let drag = null;
  svg.addEventListener("pointerdown", (ev) => {
    drag = { x: ev.clientX, y: ev.clientY, az: state.az, el: state.el };
    svg.style.cursor = "grabbing";
    if (svg.setPointerCapture) { try { svg.setPointerCapture(ev.pointerId); } catch (e) { /* synthetic */ } }
    ev.preventDefault();
  });
  svg.addEventListener("pointermove", (ev) => {
    if (!drag) { return; }
    state.az = drag.az - 0.5 * (ev.clientX - drag.x);
    state.el = Math.max(-90, Math.min(90, drag.el + 0.5 * (ev.clientY - drag.y)));
    svg.setAttribute("data-az", state.az.toFixed(2));
    svg.setAttribute("data-el", state.el.toFixed(2));
    drawFloor();
    redraw();
  });
  const end = () => { drag = null; svg.style.cursor = "grab"; };
  svg.addEventListener("pointerup", end);
  svg.addEventListener("pointercancel", end);
  svg.setAttribute("data-az", state.az.toFixed(2));
  svg.setAttribute("data-el", state.el.toFixed(2));
  return { svg, layer, project, pts, state, hint };
}

const CSS = `
.rc-explorer { font-family: var(--jp-ui-font-family, system-ui, sans-serif); font-size: 13px;
  color: var(--jp-ui-font-color1, #111); background: var(--jp-layout-color0, #fff); padding: 4px; }
.rc-explorer .rc-title { font-weight: bold; margin-bottom: 4px; }
.rc-explorer .rc-top { display: flex; flex-wrap: wrap; gap: 14px; align-items: flex-start; }
.rc-explorer .rc-row { display: flex; align-items: center; gap: 6px; margin: 2px 0; }
.rc-explorer .rc-label { min-width: 74px; }
.rc-explorer .rc-slider { width: 190px; }
.rc-explorer .rc-readout { min-width: 46px; font-variant-numeric: tabular-nums; }
.rc-explorer table.rc-matrix { border-collapse: collapse; margin: 2px 0 4px 0; font-variant-numeric: tabular-nums; }
.rc-explorer table.rc-matrix td { padding: 1px 7px; text-align: right; border-left: 1px solid #ccc; border-right: 1px solid #ccc; }
.rc-explorer table.rc-matrix th { padding: 1px 6px; font-weight: normal; color: #555; }
.rc-explorer .rc-views { display: flex; flex-wrap: wrap; gap: 8px; margin-top: 4px; }
.rc-explorer svg.rc-view { background: #fff; border: 1px solid #ddd; max-width: 100%; height: auto; }
.rc-explorer .rc-warn { color: #D55E00; font-weight: bold; }
.rc-explorer .rc-ok { color: #009E73; }
.rc-explorer .rc-note { font-size: 90%; color: #555; margin-top: 4px; }
.rc-explorer button.rc-toggle { margin-right: 4px; padding: 1px 10px; border: 1px solid #999; background: #f4f4f4; cursor: pointer; }
.rc-explorer button.rc-toggle.rc-on { background: #0072B2; color: #fff; border-color: #0072B2; }
.rc-explorer table.rc-signs td { padding: 0 8px; text-align: right; font-variant-numeric: tabular-nums; }
`;

function shell(el, title, spec) {
  if (!document.getElementById("robocourse-explorer-css")) {
    const st = document.createElement("style");
    st.id = "robocourse-explorer-css";
    st.textContent = CSS;
    document.head.appendChild(st);
  }
  const root = h("div", { class: "rc-explorer rc-" + spec.kind }, el);
  h("div", { class: "rc-title" }, root, title);
  return root;
}
function timed(root, fn) {
  return function () {
    const t0 = performance.now();
    fn();
    const ms = performance.now() - t0;
    root.setAttribute("data-update-ms", ms.toFixed(3));
    root.setAttribute("data-updates", String(Number(root.getAttribute("data-updates") || 0) + 1));
  };
}
function toggles(parent, label, options, value, onChange) {
  const row = h("div", { class: "rc-row" }, parent);
  h("label", { class: "rc-label" }, row, label);
  const buttons = options.map((opt) => {
    const b = h("button", { class: "rc-toggle", "data-value": opt, type: "button" }, row, opt);
    b.addEventListener("click", () => { set(opt); onChange(); });
    return b;
  });
  let current = value;
  function set(v) { current = v; buttons.forEach((b) => b.classList.toggle("rc-on", b.getAttribute("data-value") === v)); }
  set(value);
  return { get value() { return current; }, set value(v) { set(v); } };
}
function pushState(model, values) {
  try {
    for (const k in values) { model.set(k, values[k]); }
    model.save_changes();
  } catch (e) { /* a static page has no kernel to tell */ }
}

// ================================================================== (a) arm explorer
function renderArm(model, el) {
  const spec = model.get("spec"), n = spec.n, kin = kinematics(spec);
  const root = shell(el, `Arm explorer: ${spec.title} <span style="font-weight:normal">(sliders in degrees and metres; computations in radians)</span>`, spec);
  const top = h("div", { class: "rc-top" }, root);
  const left = h("div", {}, top), right = h("div", {}, top);
  let q = model.get("q").slice();
  const sliders = spec.joint_types.split("").map((t, i) => slider(left, t === "R"
    ? { label: `&theta;${i + 1} (deg)`, min: -180, max: 180, step: 0.1, value: q[i] / DEG, digits: 1, name: "q" + i }
    : { label: `d${i + 1} (m)`, min: spec.prismatic_range[0], max: spec.prismatic_range[1], step: 0.01, value: q[i], digits: 2, name: "q" + i },
  () => { q = readQ(); update(); pushState(model, { q: q }); }));
  const readQ = () => sliders.map((sl, i) => (spec.joint_types[i] === "R" ? sl.value * DEG : sl.value));
  const rows = spec.rows, m = rows.length;
  h("div", {}, right, "J(q), rows " + rows.map((r) => ROW_NAMES[r]).join(", ") + ":");
  const cols = spec.joint_types.split("").map((t, i) => (t === "R" ? "&theta;" : "d") + `<sub>${i + 1}</sub>`);
  const Jt = matrixTable(right, "robocourse-J", rows.map((r) => ROW_NAMES[r]), cols);
  const detEl = h("div", { class: "robocourse-detj" }, right);
  const detVal = h("span", { class: "robocourse-detj-value" }, detEl);
  const manEl = h("div", { class: "robocourse-manipulability" }, right);
  const statusEl = h("div", { class: "robocourse-singular" }, right);
  const views = h("div", { class: "rc-views" }, root);
  const R = spec.reach * 1.12;
  let v2 = null, v3 = null, arm = null, ellipse = null, sections = [], links3 = null, dots3 = null, tool3 = null, warn = null;
  if (spec.dims === 2) {
    v2 = view2d(views, { box: [-R, R, -R, R], title: spec.title });
    ellipse = s("polyline", { fill: "none", stroke: COLOURS.blue, "stroke-width": 1.6, class: "rc-ellipse" }, v2.layer);
    arm = arm2d(v2);
    warn = text(v2.layer, { x: 40, y: 30, "font-size": 12, fill: COLOURS.red, class: "rc-warn-text" }, "");
    text(v2.svg, { x: 40, y: v2.H - 42, "font-size": 10, fill: COLOURS.blue }, `velocity ellipse (x${spec.ellipse_scale})`);
  } else {
    v3 = view3d(views, { reach: R, title: spec.title }, () => draw());
    sections = [0, 1, 2].map(() => s("polyline", { fill: "none", stroke: COLOURS.blue, "stroke-width": 1.2, class: "rc-ellipse" }, v3.layer));
    links3 = s("polyline", { fill: "none", stroke: COLOURS.black, "stroke-width": 3.2, "stroke-linejoin": "round", class: "rc-links" }, v3.layer);
    dots3 = s("g", {}, v3.layer);
    tool3 = s("circle", { r: 4.5, fill: COLOURS.orange, stroke: "#000", class: "rc-tool" }, v3.layer);
    warn = text(v3.svg, { x: 8, y: 30, "font-size": 12, fill: COLOURS.red, class: "rc-warn-text" }, "");
  }
  let P = null, J = null, near = false;
  function compute() {
    J = kin.J(q);
    P = kin.points(q);
    const Jb = rows.map((r) => J[r]);
    Jt.set(Jb);
    const sv = singularValues(Jb);
    const ratio = sv[0] > 0 ? sv[sv.length - 1] / sv[0] : 0;
    const man = manipulability(Jb);
    near = ratio < spec.singular_ratio;
    if (m === n) {
      const d = det(Jb);
      setNumber(detVal, "det J = " + fixed(d, 4), d);
    } else {
      detVal.removeAttribute("data-value");
      detVal.innerHTML = `det J: not defined (J is ${m}&times;${n}, not square)`;
    }
    setNumber(manEl, `manipulability &radic;det(J J<sup>T</sup>) = ${fixed(man, 4)}; ` +
      `&sigma;<sub>min</sub>/&sigma;<sub>max</sub> = ${fixed(ratio, 3)}`, man);
    manEl.setAttribute("data-ratio", full(ratio));
    statusEl.setAttribute("data-near", near ? "1" : "0");
    statusEl.innerHTML = near
      ? "<span class='rc-warn'>&#9888; near a singularity</span> (J loses rank: some tool velocities need huge joint rates)"
      : "<span class='rc-ok'>away from singularities</span>";
    root.setAttribute("data-q", JSON.stringify(q));
  }
  function draw() {
    const tool = P[P.length - 1];
    if (v2) {
      const ax = principalAxes([J[0], J[1]]);
      ellipse.setAttribute("points", v2.pts(ellipsePoints(ax, [tool[0], tool[1]], spec.ellipse_scale, 121)));
      ellipse.setAttribute("data-axes", JSON.stringify(ax));
      arm.draw(P);
      arm.links.setAttribute("stroke", near ? COLOURS.red : COLOURS.black);
    } else {
      const ax = principalAxes([J[0], J[1], J[2]], 3);
      sections[0].setAttribute("data-axes", JSON.stringify(ax));
      [[0, 1], [1, 2], [0, 2]].forEach(([i, j], k) => {
        sections[k].setAttribute("points", v3.pts(ellipsePoints([ax[i], ax[j]], tool, spec.ellipse_scale, 121)));
      });
      links3.setAttribute("points", v3.pts(P));
      links3.setAttribute("stroke", near ? COLOURS.red : COLOURS.black);
      dots3.innerHTML = "";
      P.slice(0, -1).forEach((p) => {
        const c = v3.project(p);
        s("circle", { cx: c[0], cy: c[1], r: 4, fill: "#fff", stroke: "#000", "stroke-width": 1.5 }, dots3);
      });
      const c = v3.project(tool);
      tool3.setAttribute("cx", c[0]); tool3.setAttribute("cy", c[1]);
    }
    warn.textContent = near ? "near a singularity" : "";
  }
  const update = timed(root, () => { compute(); draw(); });
  update();
  model.on("change:q", () => {
    const nq = model.get("q");
    if (JSON.stringify(nq) === JSON.stringify(q)) { return; }
    q = nq.slice();
    sliders.forEach((sl, i) => { sl.value = spec.joint_types[i] === "R" ? q[i] / DEG : q[i]; });
    update();
  });
  return root;
}

// ================================================================== (b) repeatability
function renderRepeatability(model, el) {
  const spec = model.get("spec"), kin = kinematics(spec), a = spec.a;
  const root = shell(el, `Repeatability explorer <span style="font-weight:normal">(planar 3R, a = ${a.join(", ")} m)</span>`, spec);
  const top = h("div", { class: "rc-top" }, root);
  const c1 = h("div", {}, top), c2 = h("div", {}, top);
  const st = model.get("pose");
  const on = () => { update(); pushState(model, { pose: read() }); };
  const es = [0, 1, 2].map((i) => slider(c1, { label: `e${i + 1} (deg)`, min: 0, max: 0.5, step: 0.01, value: st.e[i] / DEG, digits: 2, name: "e" + i }, on));
  const reach = a[0] + a[1] + a[2];
  const xs = slider(c2, { label: "x (m)", min: -reach, max: reach, step: 0.01, value: st.x, digits: 2, name: "x" }, on);
  const ys = slider(c2, { label: "y (m)", min: -reach, max: reach, step: 0.01, value: st.y, digits: 2, name: "y" }, on);
  const ps = slider(c2, { label: "&phi; (deg)", min: -180, max: 180, step: 1, value: st.phi / DEG, digits: 0, name: "phi" }, on);
  const elbow = toggles(c2, "elbow", ["down", "up"], st.elbow, on);
  const read = () => ({ x: xs.value, y: ys.value, phi: ps.value * DEG, e: es.map((e) => e.value * DEG), elbow: elbow.value });
  const views = h("div", { class: "rc-views" }, root);
  const R = reach * 1.08;
  const va = view2d(views, { box: [-R, R, -R, R], title: "arm at the tool pose", width: 330, height: 330 });
  const arm = arm2d(va);
  const warn = text(va.layer, { x: 40, y: 30, "font-size": 12, fill: COLOURS.red, class: "rc-warn-text" }, "");
  const errHolder = h("div", {}, views);
  const out = h("div", { class: "robocourse-repeatability" }, root);
  const qLine = h("div", { class: "rc-q" }, out);
  const bounds = h("div", { class: "robocourse-bounds" }, out);
  const table = h("table", { class: "rc-signs", style: "font-size:85%" }, out);
  h("tr", {}, table, "<th>signs</th><th>e<sub>x</sub> (mm)</th><th>e<sub>y</sub> (mm)</th><th>e<sub>rz</sub> (deg)</th>");
  const rowsEl = spec.signs.map((sg) => {
    const tr = h("tr", { class: "rc-sign-row" }, table);
    h("td", { style: "white-space:nowrap" }, tr, sg.map((x, j) => (x > 0 ? "+" : "&minus;") + `e<sub>${j + 1}</sub>`).join(" "));
    return [h("td", {}, tr), h("td", {}, tr), h("td", {}, tr)];
  });
  let errView = null, lim = null, pts = [], box = null;
  function errPlot(l) {
    errHolder.innerHTML = "";
    errView = view2d(errHolder, { box: [-l, l, -l, l], title: "predicted tool errors", xlabel: "e_x (mm)", ylabel: "e_y (mm)", width: 330, height: 330 });
    s("line", { x1: errView.X(-l), y1: errView.Y(0), x2: errView.X(l), y2: errView.Y(0), stroke: "#bbb" }, errView.layer);
    s("line", { x1: errView.X(0), y1: errView.Y(-l), x2: errView.X(0), y2: errView.Y(l), stroke: "#bbb" }, errView.layer);
    box = s("rect", { fill: "none", stroke: COLOURS.orange, "stroke-width": 1.5, "stroke-dasharray": "5,3", class: "rc-box" }, errView.layer);
    pts = spec.signs.map(() => s("circle", { r: 4, fill: COLOURS.blue, stroke: "#000", "stroke-width": 0.6, class: "rc-err-point" }, errView.layer));
    lim = l;
  }
  function compute() {
    const p = read();
    const q = ikPlanar3r(p.x, p.y, p.phi, a, p.elbow);
    root.setAttribute("data-pose", JSON.stringify(p));
    if (q === null) {
      root.setAttribute("data-q", "null");
      warn.textContent = "unreachable with this orientation";
      bounds.innerHTML = "<b style='color:#D55E00'>This tool pose is out of reach</b>: the wrist point " +
        "(x - a3 cos&phi;, y - a3 sin&phi;) is farther than a1 + a2 from the base (or closer than |a1 - a2|).";
      bounds.removeAttribute("data-value");
      rowsEl.forEach((r) => r.forEach((c) => { c.textContent = ""; c.removeAttribute("data-value"); }));
      qLine.textContent = "";
      pts.forEach((c) => c.setAttribute("visibility", "hidden"));
      if (box) { box.setAttribute("visibility", "hidden"); }
      return;
    }
    root.setAttribute("data-q", JSON.stringify(q));
    warn.textContent = "";
    const J = kin.J(q), Jp = [J[0], J[1], J[5]];
    const tab = spec.signs.map((sg) => Jp.map((row) => row.reduce((acc, v, j) => acc + v * sg[j] * p.e[j], 0)));
    const b = Jp.map((row) => row.reduce((acc, v, j) => acc + Math.abs(v) * Math.abs(p.e[j]), 0));
    arm.draw(kin.points(q));
    qLine.textContent = "q = (" + q.map((v) => fixed(v / DEG, 1)).join(", ") + ") deg";
    bounds.innerHTML = `bounds: e<sub>x</sub> = &plusmn;${fixed(1000 * b[0], 3)} mm, ` +
      `e<sub>y</sub> = &plusmn;${fixed(1000 * b[1], 3)} mm, e<sub>rz</sub> = &plusmn;${fixed(b[2] / DEG, 3)} deg`;
    bounds.setAttribute("data-value", JSON.stringify(b));
    tab.forEach((t, i) => {
      rowsEl[i][0].textContent = signed(1000 * t[0], 3); rowsEl[i][1].textContent = signed(1000 * t[1], 3);
      rowsEl[i][2].textContent = signed(t[2] / DEG, 3);
      rowsEl[i].forEach((c, k) => c.setAttribute("data-value", full(t[k])));
    });
    const want = 1.25 * Math.max(1000 * Math.max(b[0], b[1]), 1e-6);
    if (lim === null || want > lim || want < 0.5 * lim) { errPlot(want * 1.2); }
    pts.forEach((c, i) => {
      c.setAttribute("visibility", "visible");
      c.setAttribute("cx", errView.X(1000 * tab[i][0])); c.setAttribute("cy", errView.Y(1000 * tab[i][1]));
    });
    box.setAttribute("visibility", "visible");
    box.setAttribute("x", errView.X(-1000 * b[0])); box.setAttribute("y", errView.Y(1000 * b[1]));
    box.setAttribute("width", 2000 * b[0] * errView.k); box.setAttribute("height", 2000 * b[1] * errView.k);
  }
  const update = timed(root, compute);
  update();
  model.on("change:pose", () => {
    const p = model.get("pose"), now = read();
    if (JSON.stringify(p) === JSON.stringify(now)) { return; }
    xs.value = p.x; ys.value = p.y; ps.value = p.phi / DEG; elbow.value = p.elbow;
    es.forEach((e, i) => { e.value = p.e[i] / DEG; });
    update();
  });
  return root;
}

// ================================================================== (c) singularity approach
function renderSingularity(model, el) {
  const spec = model.get("spec"), kin = kinematics(spec);
  const root = shell(el, "Approaching the singularity &theta;<sub>2</sub> = 0 <span style='font-weight:normal'>(RR arm, &theta;<sub>1</sub> = &minus;&theta;<sub>2</sub>/2)</span>", spec);
  const top = h("div", { class: "rc-top" }, root);
  const ctl = h("div", {}, top);
  const th = slider(ctl, { label: "&theta;2 (deg)", min: spec.range[0], max: spec.range[1], step: spec.step, value: model.get("theta2") / DEG, digits: 1, name: "theta2" },
    () => { update(); pushState(model, { theta2: th.value * DEG }); });
  const play = h("button", { class: "rc-toggle rc-play", type: "button" }, ctl, "&#9654; play");
  const out = h("div", {}, top);
  const detEl = h("div", { class: "robocourse-detj" }, out);
  const detVal = h("span", { class: "robocourse-detj-value" }, detEl);
  const qdEl = h("div", { class: "robocourse-qdot" }, out);
  const views = h("div", { class: "rc-views" }, root);
  const R = (spec.a[0] + spec.a[1]) * 1.1;
  const va = view2d(views, { box: [-0.15 * R, R, -0.6 * R, 0.6 * R], title: `RR arm, v = (${spec.v.join(", ")}) m/s`, width: 330, height: 280 });
  const ellipse = s("polyline", { fill: "none", stroke: COLOURS.blue, "stroke-width": 1.4, class: "rc-ellipse" }, va.layer);
  const arm = arm2d(va);
  // the demanded joint speeds along the whole path: a table computed by course_lib in Python
  const cur = spec.curve, W = 330, H = 280, pad = 40;
  const svg = s("svg", { width: W, height: H, viewBox: `0 0 ${W} ${H}`, class: "rc-view rc-blowup" }, views);
  const lo = Math.log10(spec.ylim[0]), hi = Math.log10(spec.ylim[1]);
  const X = (d) => pad + ((d - spec.range[0]) / (spec.range[1] - spec.range[0])) * (W - pad - 10);
  const Y = (v) => H - pad - ((Math.log10(Math.max(v, spec.ylim[0])) - lo) / (hi - lo)) * (H - pad - 22);
  for (let e = Math.ceil(lo); e <= hi; e++) {
    s("line", { x1: pad, x2: W - 10, y1: Y(Math.pow(10, e)), y2: Y(Math.pow(10, e)), stroke: "#e6e6e6" }, svg);
    text(svg, { x: pad - 4, y: Y(Math.pow(10, e)) + 3, "font-size": 10, "text-anchor": "end" }, "1e" + e);
  }
  for (let d = -90; d <= 0; d += 15) {
    if (d < spec.range[0] || d > spec.range[1]) { continue; }
    text(svg, { x: X(d), y: H - pad + 14, "font-size": 10, "text-anchor": "middle" }, String(d));
  }
  text(svg, { x: W / 2, y: H - 6, "font-size": 11, "text-anchor": "middle" }, "θ2 (deg)");
  text(svg, { x: W / 2, y: 13, "font-size": 12, "text-anchor": "middle" }, "demanded joint speeds |θ̇i| (rad/s)");
  const colours = [COLOURS.blue, COLOURS.orange];
  [0, 1].forEach((k) => {
    s("polyline", { fill: "none", stroke: colours[k], "stroke-width": 1.6,
      points: cur.theta2_deg.map((d, i) => X(d).toFixed(2) + "," + Y(cur.qdot_abs[k][i]).toFixed(2)).join(" ") }, svg);
    text(svg, { x: pad + 8, y: 34 + 14 * k, "font-size": 11, fill: colours[k] }, `|θ̇${k + 1}|`);
  });
  const markers = [0, 1].map((k) => s("circle", { r: 5.5, fill: colours[k], stroke: "#000", class: "rc-marker" }, svg));
  function compute() {
    const t2 = th.value * DEG, q = [-t2 / 2, t2];
    root.setAttribute("data-q", JSON.stringify(q));
    const Jf = kin.J(q), J = [Jf[0], Jf[1]];
    const d = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    setNumber(detVal, "det J = " + fixed(det(J), 5), det(J));
    const sv = singularValues(J), cond = sv[1] > 0 ? sv[0] / sv[1] : Infinity;
    if (!(cond <= spec.cond_limit)) {
      qdEl.innerHTML = `<b style='color:#D55E00'>singular: J cannot be inverted</b> (condition number ${cond === Infinity ? "infinite" : cond.toPrecision(3)} &gt; ${spec.cond_limit.toExponential(0)})`;
      qdEl.removeAttribute("data-value");
      markers.forEach((mk) => mk.setAttribute("visibility", "hidden"));
    } else {
      const v = spec.v, qd = [(J[1][1] * v[0] - J[0][1] * v[1]) / d, (-J[1][0] * v[0] + J[0][0] * v[1]) / d];
      qdEl.innerHTML = `&theta;<sub>1</sub> = ${fixed(q[0] / DEG, 1)}&deg;, &theta;<sub>2</sub> = ${fixed(q[1] / DEG, 1)}&deg;: ` +
        `&theta;&#775;<sub>1</sub> = ${fixed(qd[0], 2)} rad/s, &theta;&#775;<sub>2</sub> = ${fixed(qd[1], 2)} rad/s`;
      qdEl.setAttribute("data-value", JSON.stringify(qd));
      markers.forEach((mk, k) => {
        mk.setAttribute("visibility", "visible");
        mk.setAttribute("cx", X(t2 / DEG)); mk.setAttribute("cy", Y(Math.abs(qd[k])));
      });
    }
    const P = kin.points(q), tool = P[P.length - 1];
    arm.draw(P);
    ellipse.setAttribute("points", va.pts(ellipsePoints(principalAxes(J), [tool[0], tool[1]], 0.3, 121)));
  }
  const update = timed(root, compute);
  update();
  let timer = null;
  play.addEventListener("click", () => {
    if (timer) { clearInterval(timer); timer = null; play.innerHTML = "&#9654; play"; return; }
    if (th.value >= spec.range[1]) { th.value = spec.range[0]; }
    play.innerHTML = "&#10074;&#10074; pause";
    timer = setInterval(() => {
      th.value = Math.min(th.value + spec.step, spec.range[1]);
      update();
      if (th.value >= spec.range[1]) { clearInterval(timer); timer = null; play.innerHTML = "&#9654; play"; }
    }, 80);
  });
  model.on("change:theta2", () => {
    const t = model.get("theta2");
    if (Math.abs(t - th.value * DEG) < 1e-12) { return; }
    th.value = t / DEG; update();
  });
  return root;
}

// ================================================================== (d) null-space motion
function renderNullspace(model, el) {
  const spec = model.get("spec"), kin = kinematics(spec), a = spec.a;
  const root = shell(el, `Null-space motion <span style="font-weight:normal">(planar 3R, a = ${a.join(", ")} m; task: the tool point only, rows v<sub>x</sub>, v<sub>y</sub>)</span>`, spec);
  const top = h("div", { class: "rc-top" }, root);
  const c1 = h("div", {}, top), c2 = h("div", {}, top);
  const st = model.get("pose");
  const on = () => { update(); pushState(model, { pose: read() }); };
  const reach = a[0] + a[1] + a[2];
  const ps = slider(c1, { label: "self-motion &phi; (deg)", min: -180, max: 180, step: 0.5, value: st.phi / DEG, digits: 1, name: "phi" }, on);
  const xs = slider(c1, { label: "tool x (m)", min: -reach, max: reach, step: 0.01, value: st.x, digits: 2, name: "x" }, on);
  const ys = slider(c1, { label: "tool y (m)", min: -reach, max: reach, step: 0.01, value: st.y, digits: 2, name: "y" }, on);
  const elbow = toggles(c1, "elbow", ["down", "up"], st.elbow, on);
  const read = () => ({ x: xs.value, y: ys.value, phi: ps.value * DEG, elbow: elbow.value });
  h("div", { class: "rc-note" }, c1, "&phi; = &theta;<sub>1</sub>+&theta;<sub>2</sub>+&theta;<sub>3</sub> is free: the task fixes only the tool point,<br>so moving &phi; is motion in the null space of J.");
  h("div", {}, c2, "J(q), rows v<sub>x</sub>, v<sub>y</sub>:");
  const cols = ["&theta;<sub>1</sub>", "&theta;<sub>2</sub>", "&theta;<sub>3</sub>"];
  const Jt = matrixTable(c2, "robocourse-J", [ROW_NAMES[0], ROW_NAMES[1]], cols);
  h("div", {}, c2, "q&#775; = J<sup>+</sup>v + (I &minus; J<sup>+</sup>J) z with v = 0, z = (0, 0, 1) rad/s; its unit direction n:");
  const nt = matrixTable(c2, "robocourse-null", ["n"], cols);
  const jn = h("div", { class: "robocourse-jn" }, c2);
  const manEl = h("div", { class: "robocourse-manipulability" }, c2);
  const statusEl = h("div", { class: "robocourse-singular" }, c2);
  const views = h("div", { class: "rc-views" }, root);
  const R = reach * 1.08;
  const va = view2d(views, { box: [-R, R, -R, R], title: "self-motion: the tool point stays, the elbow moves" });
  const defs = s("defs", {}, va.svg);
  const head = s("marker", { id: "rc-head-" + Math.random().toString(36).slice(2), viewBox: "0 0 10 10", refX: 9, refY: 5,
    markerWidth: 7, markerHeight: 7, orient: "auto-start-reverse" }, defs);
  s("path", { d: "M0,0 L10,5 L0,10 z", fill: COLOURS.green }, head);
  const wristTrail = s("polyline", { fill: "none", stroke: "#cccccc", "stroke-width": 1, "stroke-dasharray": "2,3", class: "rc-wrist-trail" }, va.layer);
  const trail = s("polyline", { fill: "none", stroke: COLOURS.sky, "stroke-width": 1.4, "stroke-dasharray": "5,3", class: "rc-trail" }, va.layer);
  const arm = arm2d(va);
  const arrow = s("line", { stroke: COLOURS.green, "stroke-width": 2.2, class: "rc-elbow-velocity", "marker-end": `url(#${head.id})` }, va.layer);
  const target = s("circle", { r: 8, fill: "none", stroke: COLOURS.red, "stroke-width": 1.5 }, va.layer);
  const warn = text(va.layer, { x: 40, y: 30, "font-size": 12, fill: COLOURS.red, class: "rc-warn-text" }, "");
  text(va.svg, { x: 40, y: va.H - 54, "font-size": 10, fill: COLOURS.sky }, "- - elbow (joint 2) over the whole self-motion");
  text(va.svg, { x: 40, y: va.H - 42, "font-size": 10, fill: COLOURS.green }, "→ elbow velocity for q̇ = n (x0.5 s)");
  let trailKey = null;
  function compute() {
    const p = read();
    root.setAttribute("data-pose", JSON.stringify(p));
    target.setAttribute("cx", va.X(p.x)); target.setAttribute("cy", va.Y(p.y));
    const key = [p.x, p.y, p.elbow].join();
    if (key !== trailKey) {
      const T = [], Wt = [];
      for (let d = -180; d <= 180; d += 2) {
        const qq = ikPlanar3r(p.x, p.y, d * DEG, a, p.elbow);
        if (qq) { const P = kin.points(qq); T.push(P[1]); Wt.push(P[2]); }
      }
      trail.setAttribute("points", va.pts(T));
      wristTrail.setAttribute("points", va.pts(Wt));
      trailKey = key;
    }
    const q = ikPlanar3r(p.x, p.y, p.phi, a, p.elbow);
    if (q === null) {
      root.setAttribute("data-q", "null");
      warn.textContent = "tool point out of reach with this φ";
      statusEl.innerHTML = "<b style='color:#D55E00'>out of reach</b>: no arm pose puts the tool there with this &phi;";
      return;
    }
    root.setAttribute("data-q", JSON.stringify(q));
    warn.textContent = "";
    const Jf = kin.J(q), J = [Jf[0], Jf[1]];
    Jt.set(J);
    const G = gram(J), g = det(G);
    const man = manipulability(J);
    setNumber(manEl, `manipulability &radic;det(J J<sup>T</sup>) = ${fixed(man, 4)}`, man);
    // J+ = J^T (J J^T)^-1 and the projector onto the null space, N = I - J+ J
    const Gi = [[G[1][1] / g, -G[0][1] / g], [-G[1][0] / g, G[0][0] / g]];
    const Jp = [0, 1, 2].map((i) => [0, 1].map((k) => J[0][i] * Gi[0][k] + J[1][i] * Gi[1][k]));
    const N = [0, 1, 2].map((i) => [0, 1, 2].map((j) => (i === j ? 1 : 0) - (Jp[i][0] * J[0][j] + Jp[i][1] * J[1][j])));
    const z = N.map((r) => r[2]), len = Math.hypot(z[0], z[1], z[2]);
    const nvec = z.map((x) => x / len);
    nt.set([nvec]);
    nt.el.setAttribute("data-projector", JSON.stringify(N));
    nt.el.setAttribute("data-pinv", JSON.stringify(Jp));
    const Jn = J.map((r) => r[0] * nvec[0] + r[1] * nvec[1] + r[2] * nvec[2]);
    jn.innerHTML = `J n = (${Jn.map((x) => x.toExponential(1)).join(", ")}) m/s: the tool point does not move`;
    jn.setAttribute("data-value", JSON.stringify(Jn));
    const sv = singularValues(J), ratio = sv[1] / sv[0];
    statusEl.setAttribute("data-near", ratio < spec.singular_ratio ? "1" : "0");
    statusEl.innerHTML = ratio < spec.singular_ratio
      ? "<span class='rc-warn'>&#9888; near a singularity</span> of the position task"
      : "<span class='rc-ok'>away from singularities</span>";
    const P = kin.points(q);
    arm.draw(P);
    const Je = kin.J_elbow(...q), ve = [0, 1].map((r) => Je[3 * r] * nvec[0] + Je[3 * r + 1] * nvec[1] + Je[3 * r + 2] * nvec[2]);
    arrow.setAttribute("x1", va.X(P[1][0])); arrow.setAttribute("y1", va.Y(P[1][1]));
    arrow.setAttribute("x2", va.X(P[1][0] + 0.5 * ve[0])); arrow.setAttribute("y2", va.Y(P[1][1] + 0.5 * ve[1]));
    arrow.setAttribute("data-value", JSON.stringify(ve));
  }
  const update = timed(root, compute);
  update();
  model.on("change:pose", () => {
    const p = model.get("pose"), now = read();
    if (JSON.stringify(p) === JSON.stringify(now)) { return; }
    xs.value = p.x; ys.value = p.y; ps.value = p.phi / DEG; elbow.value = p.elbow;
    update();
  });
  return root;
}

const RENDER = { arm: renderArm, repeatability: renderRepeatability, singularity: renderSingularity, nullspace: renderNullspace };

export default {
  render({ model, el }) {
    const kind = model.get("spec").kind;
    const fn = RENDER[kind];
    if (!fn) { el.textContent = "robocourse: unknown explorer " + kind; return; }
    fn(model, el);
  },
};
