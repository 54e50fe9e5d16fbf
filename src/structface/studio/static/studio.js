// structface studio: draws what the library computes. No third-party code.
"use strict";
const $ = (id) => document.getElementById(id);
const state = { model: null, face: null, mesh: null, base: null, vertices: null,
  labels: null, colors: null, highlight: -1, yaw: 0, pitch: 0, distance: 720, frames: null,
  frame: 0, playing: false, script: null, audioUrl: null, regions: {} };
const LETTERS = [["A", 0.1], ["B", 0.25], ["C", 0.5], ["D", 0.75], ["E", 1.0]];

function decode(b64, Type) {
  const bin = atob(b64); const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}
async function call(path, body, query = "") {
  const response = await fetch(path + query, body === undefined ? {} : {
    method: "POST", headers: { "Content-Type": "application/json" },
    body: typeof body === "string" ? body : JSON.stringify(body) });
  const data = await response.json();
  if (!response.ok) {
    const detail = Array.isArray(data.detail) ? data.detail.map((d) => d.msg).join("; ") : data.detail;
    throw new Error(data.error || detail || response.statusText);
  }
  return data;
}
function status(text) { $("status").textContent = text; }

// ---------------------------------------------------------------- WebGL
const gl = $("view").getContext("webgl", { antialias: true, preserveDrawingBuffer: true });
gl.getExtension("OES_element_index_uint");
// Shaded as the renderer shades (render/raster.py, its constants sent with the face): wrapped
// diffuse with the skin's scattered light, Blinn-Phong specular, rim light, per material; creases grooved across their
// direction; furrows and creases darkening; the closed skin's inside dark; sRGB out.
const VS = `attribute vec3 p; attribute vec3 n; attribute vec3 c; attribute vec4 q; attribute vec2 s;
attribute vec2 t; attribute vec2 m; attribute vec4 r; uniform mat4 mvp; uniform mat4 mv; uniform mat3 rot; uniform float wavelength;
varying vec3 vn; varying vec3 vc; varying vec3 vp; varying vec3 vq; varying float vphase;
varying vec2 vs; varying float vm; varying float vclosed; varying vec4 vr;
void main(){ gl_Position = mvp*vec4(p,1.0); vn = rot*n; vc = c; vp = (mv*vec4(p,1.0)).xyz; vr = r;
 float strength = s.x; vec2 dir; float phase;
 if (q.w >= 0.0) { strength = min((s.x + t.x)*q.w, 1.0); dir = q.yz; phase = q.x; }
 else { float r = radians(m.y); dir = vec2(-sin(r), cos(r)); phase = dot(p.xy, dir)/wavelength; }
 vq = rot*vec3(dir, 0.0); vphase = phase; vs = vec2(strength, s.y); vm = m.x; vclosed = t.y; }`;
const FS = `precision highp float;
varying vec3 vn; varying vec3 vc; varying vec3 vp; varying vec3 vq; varying float vphase;
varying vec2 vs; varying float vm; varying float vclosed; varying vec4 vr;
uniform mat3 rot; uniform vec4 pore; uniform vec2 poreView; uniform mat3 poreAxes;
uniform vec3 key; uniform vec3 fill; uniform vec3 rimLight; uniform vec4 lighting; uniform vec2 rimOcc;
uniform vec4 matA[6]; uniform vec3 matB[6]; uniform vec3 crease; uniform float inside;
uniform vec4 scatter;
float cellHash(vec3 c){ vec3 h = fract(c*vec3(0.1031, 0.1030, 0.0973)); h += dot(h, h.yzx + 33.33);
 return fract((h.x + h.y)*h.z); }
// x^n as the renderer takes it: Schlick's stand-in for x^(n/8), to the eighth
float lobe(float x, float n){ float m = 0.125*n; float q = x/(m - m*x + x); q *= q; q *= q;
 return q*q; }
void main(){
 vec3 v = normalize(-vp); vec3 nrm = normalize(vn);
 float mi = floor(vm + 0.5);
 if (!gl_FrontFacing && vclosed > 0.5 && dot(nrm, v) < 0.0) mi = inside;
 if (dot(nrm, v) < 0.0) nrm = -nrm;
 vec4 A = matA[0]; vec3 B = matB[0];
 for (int k = 1; k < 6; k++) { if (float(k) == mi) { A = matA[k]; B = matB[k]; } }
 float shade = vs.y;
 float depth = vr.w*clamp(pore.x/(-vp.z/poreView.y*poreView.x) - 1.0, 0.0, 1.0);
 if (mi == 0.0 && depth > 1e-3) {      // pores: a pit in most cells of a turned lattice
  vec3 q = poreAxes*vr.xyz/pore.x; vec3 cell = floor(q);
  vec3 jitter = vec3(cellHash(cell), cellHash(cell + vec3(71.0, 0.0, 0.0)), cellHash(cell + vec3(0.0, 71.0, 0.0)));
  vec3 d = q - cell - 0.5 - (0.5 - pore.y)*(2.0*jitter - 1.0);
  float pit = max(0.0, 1.0 - dot(d, d)/(pore.y*pore.y));
  if (pit > 0.0) {
   vec3 g = rot*((2.598076*pit/pore.y)*(d*poreAxes));
   nrm = normalize(nrm - pore.z*depth*(g - dot(g, nrm)*nrm)); shade += pore.w*depth*pit;
  }
 }
 if (vs.x > 1e-3) {
  vec3 qd = normalize(vq); float cell = floor(vphase);
  float depth = vs.x*(0.6 + 0.4*sin(6.2831853*cell*0.618034));
  float u = (vphase - cell - 0.5)/crease.x; float g = 1.0/(1.0 + u*u); g *= g;
  vec3 t = qd - dot(qd, nrm)*nrm; float tl = length(t);
  if (tl > 1e-6) nrm = normalize(nrm - crease.y*depth*u*g/tl*t);
  shade += crease.z*depth*g;
 }
 float dk = max(0.0, (dot(nrm, key) + A.x)*A.y); float df = max(0.0, (dot(nrm, fill) + A.x)*A.y);
 vec3 h = key + v; float x = max(0.0, dot(nrm, h)/length(h)); float sp = A.z*lobe(x, A.w);
 h = fill + v; x = max(0.0, dot(nrm, h)/length(h)); sp += lighting.w*A.z*lobe(x, A.w);
 float gr = 1.0 - max(0.0, dot(nrm, v));
 float rl = B.x*gr*gr*gr*max(0.0, dot(nrm, rimLight) + rimOcc.x);
 float light = lighting.x + lighting.y*dk + lighting.z*df;
 float band = B.z*lighting.y*max(0.0, max(0.0, (dot(nrm, key) + A.x + scatter.x)/(1.0 + A.x + scatter.x)) - dk);
 vec3 col = (vc*B.y*(light + band*scatter.yzw) + sp + rl)*max(0.0, 1.0 - rimOcc.y*min(shade, 1.0));
 col = clamp(col, 0.0, 1.0);
 vec3 e = mix(12.92*col, 1.055*pow(col, vec3(1.0/2.4)) - 0.055, step(0.0031308, col));
 gl_FragColor = vec4(e, 1.0); }`;
function shader(type, src) { const s = gl.createShader(type); gl.shaderSource(s, src); gl.compileShader(s); return s; }
const prog = gl.createProgram();
gl.attachShader(prog, shader(gl.VERTEX_SHADER, VS)); gl.attachShader(prog, shader(gl.FRAGMENT_SHADER, FS));
gl.linkProgram(prog); gl.useProgram(prog);
const buffers = { p: gl.createBuffer(), n: gl.createBuffer(), c: gl.createBuffer(), q: gl.createBuffer(),
  s: gl.createBuffer(), t: gl.createBuffer(), m: gl.createBuffer(), r: gl.createBuffer(), i: gl.createBuffer() };
function attribute(name, buffer, size = 3) {
  const loc = gl.getAttribLocation(prog, name); gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
  gl.enableVertexAttribArray(loc); gl.vertexAttribPointer(loc, size, gl.FLOAT, false, 0, 0);
}
function shading(sh) {      // the renderer's lights and materials
  const u = (name) => gl.getUniformLocation(prog, name);
  gl.uniform3fv(u("key"), sh.key); gl.uniform3fv(u("fill"), sh.fill); gl.uniform3fv(u("rimLight"), sh.rim);
  gl.uniform4f(u("lighting"), sh.ambient, sh.key_gain, sh.fill_gain, sh.fill_specular);
  gl.uniform2f(u("rimOcc"), sh.rim_offset, sh.occlusion);
  gl.uniform4fv(u("matA"), sh.materials.flatMap((r) => r.slice(0, 4)));
  gl.uniform3fv(u("matB"), sh.materials.flatMap((r) => r.slice(4, 7)));
  gl.uniform4fv(u("scatter"), sh.scatter);
  gl.uniform3fv(u("crease"), sh.crease); gl.uniform1f(u("inside"), sh.inside);
  gl.uniform4fv(u("pore"), sh.pores.slice(0, 4)); state.porePixels = sh.pores[4];
  // the lattice's axes as rows (raster.PORE_AXES): GLSL's matrices are filled column by column
  gl.uniformMatrix3fv(u("poreAxes"), false, new Float32Array([0, 1, 2].flatMap((j) => sh.pore_axes.map((row) => row[j]))));
  gl.uniform1f(u("wavelength"), sh.wavelength);
}
// per vertex: the pose's wrinkle and shade, interleaved (a frame's come so, as bytes)
function surface(wrinkle, shade) {
  const n = state.base.length / 3, out = new Float32Array(2 * n);
  if (wrinkle) for (let i = 0; i < n; i++) { out[2 * i] = wrinkle[i]; out[2 * i + 1] = shade[i]; }
  return out;
}
function materials(angle) {    // per vertex: material, wrinkle angle
  const n = state.base.length / 3, out = new Float32Array(2 * n);
  for (let i = 0; i < n; i++) { out[2 * i] = state.material[i]; out[2 * i + 1] = angle ? angle[i] : 0; }
  gl.bindBuffer(gl.ARRAY_BUFFER, buffers.m); gl.bufferData(gl.ARRAY_BUFFER, out, gl.DYNAMIC_DRAW);
}
function normals(v, idx) {
  const n = new Float32Array(v.length);
  for (let t = 0; t < idx.length; t += 3) {
    const a = idx[t] * 3, b = idx[t + 1] * 3, c = idx[t + 2] * 3;
    const ux = v[b] - v[a], uy = v[b + 1] - v[a + 1], uz = v[b + 2] - v[a + 2];
    const wx = v[c] - v[a], wy = v[c + 1] - v[a + 1], wz = v[c + 2] - v[a + 2];
    const nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
    for (const k of [a, b, c]) { n[k] += nx; n[k + 1] += ny; n[k + 2] += nz; }
  }
  return n;
}
function upload(vertices, surfaces = surface(null, null)) {
  state.vertices = vertices;
  gl.bindBuffer(gl.ARRAY_BUFFER, buffers.s); gl.bufferData(gl.ARRAY_BUFFER, surfaces, gl.DYNAMIC_DRAW);
  gl.bindBuffer(gl.ARRAY_BUFFER, buffers.p); gl.bufferData(gl.ARRAY_BUFFER, vertices, gl.DYNAMIC_DRAW);
  gl.bindBuffer(gl.ARRAY_BUFFER, buffers.n);
  gl.bufferData(gl.ARRAY_BUFFER, normals(vertices, state.mesh.indices), gl.DYNAMIC_DRAW);
  draw();
}
function uploadColors() {
  const c = new Float32Array(state.colors);
  if (state.highlight >= 0) {
    for (let i = 0; i < state.labels.length; i++)
      if (state.highlight === state.labels[i] || (state.highlightSet && state.highlightSet.has(state.labels[i]))) {
        c[3 * i] = 1.0; c[3 * i + 1] = 0.62; c[3 * i + 2] = 0.1; }
  }
  gl.bindBuffer(gl.ARRAY_BUFFER, buffers.c); gl.bufferData(gl.ARRAY_BUFFER, c, gl.STATIC_DRAW);
  draw();
}
// The renderer's camera (render/base.py view_camera): it orbits the face's centre, turned `yaw`
// toward the subject's left and `pitch` above, `distance` mm away, 21 degrees of field of view;
// so that the page and a PNG download show the same view.
const TARGET = [0, -22, -30];
function matrices() {
  const cy = Math.cos(state.yaw), sy = Math.sin(state.yaw), cp = Math.cos(state.pitch), sp = Math.sin(state.pitch);
  const back = [sy * cp, sp, cy * cp];
  let right = [back[2], 0, -back[0]]; const len = Math.hypot(right[0], right[2]); right = right.map((x) => x / len);
  const up = [back[1] * right[2] - back[2] * right[1], back[2] * right[0] - back[0] * right[2], back[0] * right[1] - back[1] * right[0]];
  const rows = [right, up, back];
  const eye = TARGET.map((x, i) => x + state.distance * back[i]);
  const f = 1 / Math.tan((21 * Math.PI / 180) / 2), near = 50, far = 3000;
  const m = new Float32Array(16);                  // world to camera, column-major
  for (let i = 0; i < 3; i++) {
    for (let j = 0; j < 3; j++) m[j * 4 + i] = rows[i][j];
    m[12 + i] = -(rows[i][0] * eye[0] + rows[i][1] * eye[1] + rows[i][2] * eye[2]);
  }
  m[15] = 1;
  const p = new Float32Array(16);
  p[0] = f; p[5] = f; p[10] = (far + near) / (near - far); p[11] = -1; p[14] = 2 * far * near / (near - far);
  const out = new Float32Array(16);
  for (let i = 0; i < 4; i++) for (let j = 0; j < 4; j++) {
    let s = 0; for (let k = 0; k < 4; k++) s += p[k * 4 + i] * m[j * 4 + k]; out[j * 4 + i] = s; }
  return { mvp: out, mv: m, rot: new Float32Array([rows[0][0], rows[1][0], rows[2][0], rows[0][1], rows[1][1], rows[2][1], rows[0][2], rows[1][2], rows[2][2]]) };
}
function draw() {
  if (!state.mesh) return;
  gl.viewport(0, 0, gl.canvas.width, gl.canvas.height);
  gl.clearColor(0.93, 0.94, 0.95, 1); gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  gl.enable(gl.DEPTH_TEST);
  const { mvp, mv, rot } = matrices();
  gl.uniformMatrix4fv(gl.getUniformLocation(prog, "mvp"), false, mvp);
  gl.uniformMatrix4fv(gl.getUniformLocation(prog, "mv"), false, mv);
  gl.uniformMatrix3fv(gl.getUniformLocation(prog, "rot"), false, rot);
  attribute("p", buffers.p); attribute("n", buffers.n); attribute("c", buffers.c);
  attribute("q", buffers.q, 4); attribute("s", buffers.s, 2); attribute("t", buffers.t, 2);
  attribute("m", buffers.m, 2); attribute("r", buffers.r, 4);
  // a pixel's width in mm is depth / focal (in pixels), as the renderer's pores need it
  gl.uniform2f(gl.getUniformLocation(prog, "poreView"), state.porePixels,
    gl.canvas.height / (2 * Math.tan((21 * Math.PI / 180) / 2)));
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, buffers.i);
  // as the renderer: two-sided surfaces, then the linings seen only from within (the mouth's
  // cavity, whose near wall would hide the teeth)
  gl.drawElements(gl.TRIANGLES, state.mesh.twoSided, gl.UNSIGNED_INT, 0);
  const lining = state.mesh.indices.length - state.mesh.twoSided;
  if (lining > 0) {
    gl.enable(gl.CULL_FACE); gl.cullFace(gl.BACK);
    gl.drawElements(gl.TRIANGLES, lining, gl.UNSIGNED_INT, 4 * state.mesh.twoSided);
    gl.disable(gl.CULL_FACE);
  }
}
let drag = null;
$("view").addEventListener("mousedown", (e) => { drag = [e.clientX, e.clientY]; });
window.addEventListener("mouseup", () => { drag = null; });
window.addEventListener("mousemove", (e) => {
  if (!drag) return;
  state.yaw -= (e.clientX - drag[0]) * 0.01; state.pitch = Math.max(-1.2, Math.min(1.2, state.pitch + (e.clientY - drag[1]) * 0.01));
  drag = [e.clientX, e.clientY]; draw();
});
$("view").addEventListener("wheel", (e) => { e.preventDefault();
  state.distance = Math.max(250, Math.min(2000, state.distance * (1 + Math.sign(e.deltaY) * 0.08))); draw(); });
document.querySelectorAll("[data-view]").forEach((b) => b.addEventListener("click", () => {
  state.yaw = { front: 0, "three-quarter": 40 * Math.PI / 180, profile: Math.PI / 2 }[b.dataset.view];
  state.pitch = 0; draw(); }));

// ---------------------------------------------------------------- FACS <-> sliders
// One state: `state.values` holds each AU term's intensity ("12" both sides, "L12", "R12",
// "T22", "B22"); the sliders show it, the FACS box prints it, the face is posed from it. A box
// that does not parse leaves all three as they were and shows the library's own message.
state.values = {}; state.linked = {};
function letterFor(v) { const cuts = [0.175, 0.375, 0.625, 0.875]; let i = 0; while (i < 4 && v >= cuts[i]) i++; return "ABCDE"[i]; }
function formatValue(v) { for (const [l, x] of LETTERS) if (Math.abs(v - x) < 1e-6) return l; return "@" + (+v.toFixed(3)); }
function auInfo(au) { return state.model.aus.find((a) => a.au === au); }
function rowKind(info) {
  if (info.lips) return "lips";
  if (info.unilateral && info.bilateral) return "pair";
  if (info.unilateral) return "sides";
  return "single";
}
function slidersToFacs() {
  const terms = [];
  for (const info of state.model.aus) {
    const au = info.au, v = state.values, kind = rowKind(info);
    if (kind === "pair" || kind === "sides") {
      const l = v["L" + au] || 0, r = v["R" + au] || 0;
      if (kind === "pair" && l > 0 && Math.abs(l - r) < 1e-9) terms.push(au + formatValue(l));
      else { if (l > 0) terms.push("L" + au + formatValue(l)); if (r > 0) terms.push("R" + au + formatValue(r)); }
    } else {
      for (const side of ["", "T", "B"]) if ((v[side + au] || 0) > 0) terms.push(side + au + formatValue(v[side + au]));
    }
  }
  return terms.length ? terms.join("+") : "0";
}
function setFromTerms(aus) {
  state.values = {}; state.unshown = [];
  for (const term of aus) {
    const kind = rowKind(auInfo(term.au)), side = term.side;
    if (side === "U") { state.unshown.push("U" + term.au); continue; }
    if (kind === "pair" && (side === null || side === "A" || side === "S")) {
      state.values["L" + term.au] = term.intensity; state.values["R" + term.au] = term.intensity;
    } else state.values[(side === "A" || side === "S" || side === null ? "" : side) + term.au] = term.intensity;
  }
  for (const info of state.model.aus) if (rowKind(info) === "pair") {
    const l = state.values["L" + info.au] || 0, r = state.values["R" + info.au] || 0;
    if (Math.abs(l - r) > 1e-9) state.linked[info.au] = false;   // an asymmetric pose: unlinked
  }
  showSliders();
}
function setFromChannels(channels, frame) {
  const values = {};
  for (const [key, curve] of Object.entries(channels)) {
    const v = curve[frame]; if (!(v > 0.005)) continue;
    const m = key.match(/^([LRTB]?)(\d+)$/); const au = +m[2]; const kind = rowKind(auInfo(au));
    const add = (k) => { values[k] = Math.min(1, (values[k] || 0) + v); };
    if (kind === "pair" && !m[1]) { add("L" + au); add("R" + au); } else add(m[1] + au);
  }
  for (const k of Object.keys(values)) values[k] = Math.round(values[k] * 100) / 100;
  state.values = values; showSliders(); $("facs").value = slidersToFacs();
}
function showSliders() {
  document.querySelectorAll(".au").forEach((row) => {
    const au = +row.dataset.au;
    row.querySelectorAll("input[type=range]").forEach((input) => {
      const key = input.dataset.key === "" ? (row.querySelector("select") ? row.querySelector("select").value : "") + au : input.dataset.key;
      const v = state.values[key] || 0; input.value = v;
      const letter = input.parentElement.querySelector(`.letter[data-key="${input.dataset.key}"]`);
      if (letter) letter.textContent = v > 0 ? letterFor(v) : "";
    });
    const link = row.querySelector(".link"); if (link) link.checked = state.linked[au] !== false;
    const sel = row.querySelector("select");
    if (sel) { const side = ["T", "B"].find((s) => (state.values[s + au] || 0) > 0) || ""; sel.value = side;
      const input = row.querySelector("input[type=range]"); input.value = state.values[side + au] || 0;
      row.querySelector(".letter").textContent = input.value > 0 ? letterFor(+input.value) : ""; }
  });
}
function buildSliders() {
  const box = $("sliders"); box.innerHTML = "";
  for (const info of state.model.aus) {
    const au = info.au, kind = rowKind(info);
    const row = document.createElement("div"); row.className = "au " + kind; row.dataset.au = au;
    const slider = (key, label) => `<input type="range" min="0" max="1" step="0.01" value="0" data-key="${key}" aria-label="${label}"><span class="letter" data-key="${key}"></span>`;
    let html = `<span class="name" title="${info.name}">${au} ${info.name}</span>`;
    if (kind === "pair" || kind === "sides") {
      html += `<span class="side">L</span>${slider("L" + au, "AU" + au + " left")}<span class="side">R</span>${slider("R" + au, "AU" + au + " right")}`;
      if (kind === "pair") html += `<label class="linker" title="move both sides together"><input type="checkbox" class="link" checked aria-label="link the sides of AU${au}">link</label>`;
    } else {
      html += slider(kind === "lips" ? "" : String(au), "AU" + au);   // a lip AU's key follows its select
      if (kind === "lips") html += `<select aria-label="lip of AU${au}"><option value="">both</option><option value="T">T</option><option value="B">B</option></select>`;
    }
    row.innerHTML = html;
    row.querySelectorAll("input[type=range]").forEach((input) => input.addEventListener("input", () => {
      const v = +input.value; let key = input.dataset.key;
      if (key === "") { const side = row.querySelector("select") ? row.querySelector("select").value : "";
        for (const s of ["", "T", "B"]) delete state.values[s + au]; key = side + au; }
      state.values[key] = v;
      if (kind === "pair" && state.linked[au] !== false) { state.values["L" + au] = v; state.values["R" + au] = v; }
      showSliders(); $("facs").value = slidersToFacs(); $("facs-error").textContent = ""; schedulePose();
    }));
    const link = row.querySelector(".link");
    if (link) link.addEventListener("change", () => { state.linked[au] = link.checked;
      if (link.checked) { const v = Math.max(state.values["L" + au] || 0, state.values["R" + au] || 0);
        state.values["L" + au] = v; state.values["R" + au] = v; showSliders(); $("facs").value = slidersToFacs(); schedulePose(); } });
    const sel = row.querySelector("select");
    if (sel) sel.addEventListener("change", () => { const v = +row.querySelector("input[type=range]").value;
      for (const s of ["", "T", "B"]) delete state.values[s + au]; if (v > 0) state.values[sel.value + au] = v;
      $("facs").value = slidersToFacs(); schedulePose(); });
    box.appendChild(row);
  }
}
// typing in the box: the server parses it (the CLI's parser and messages); sliders follow it
$("facs").addEventListener("input", () => { state.fromBox = true; schedulePose(); });

// ---------------------------------------------------------------- emotions
function buildEmotions() {
  const presets = $("presets");
  for (const name of state.model.emotions) {
    const b = document.createElement("button"); b.textContent = name;
    b.addEventListener("click", () => { $("facs").value = state.model.prototypes[name]; state.fromBox = true; schedulePose(); });
    presets.appendChild(b);
    for (const id of ["blend-a", "blend-b", "say-emotion"]) { const o = document.createElement("option"); o.textContent = name; $(id).appendChild(o); }
  }
  $("blend-b").value = "surprise";
  const blend = () => {
    const parse = (s) => { const out = {}; if (s.trim() === "0") return out;
      for (const t of s.split("+")) { const m = t.match(/^(\d+)([A-E])?$/); out[+m[1]] = m[2] ? LETTERS.find((l) => l[0] === m[2])[1] : 0.5; } return out; };
    const a = parse(state.model.prototypes[$("blend-a").value]), b = parse(state.model.prototypes[$("blend-b").value]);
    const w = +$("blend").value, terms = [];
    for (const au of new Set([...Object.keys(a), ...Object.keys(b)].map(Number))) {
      const v = (1 - w) * (a[au] || 0) + w * (b[au] || 0); if (v > 0.001) terms.push(au + formatValue(+v.toFixed(3)));
    }
    $("facs").value = terms.length ? terms.join("+") : "0"; state.fromBox = true; schedulePose();
  };
  for (const id of ["blend", "blend-a", "blend-b"]) $(id).addEventListener("input", blend);
}

// ---------------------------------------------------------------- pose
let poseTimer = null, posing = false, again = false;
function schedulePose() { clearTimeout(poseTimer); poseTimer = setTimeout(pose, 60); }
async function pose() {
  if (posing) { again = true; return; }
  posing = true; const fromBox = state.fromBox; state.fromBox = false;
  const text = $("facs").value;
  try {
    const data = await call("/api/pose", { facs: text, face: state.face });
    $("facs-error").textContent = ""; state.lastPose = data; state.posed = data.facs;
    if (fromBox) setFromTerms(data.aus);
    materials(decode(data.wrinkle_angle, Float32Array));
    upload(decode(data.vertices, Float32Array),
           surface(decode(data.wrinkle, Float32Array), decode(data.shade, Float32Array)));
    const unshown = state.unshown && state.unshown.length ? ` (${state.unshown.join(", ")}: no side, not shown)` : "";
    status(`posed ${data.facs}${unshown}`); showRegion(state.current);
  } catch (err) {
    $("facs-error").textContent = err.message;
    status(state.posed ? `not posed: the FACS box has a mistake; showing ${state.posed}` : "not posed");
  }
  posing = false; if (again) { again = false; pose(); }
}

// ---------------------------------------------------------------- regions
function buildTree() {
  const names = state.model.regions.map((r) => r.name);
  state.regionIndex = Object.fromEntries(names.map((n, i) => [n, i]));
  for (const r of state.model.regions) state.regions[r.name] = r;
  state.groups = {};
  const render = (node) => {
    if (node.children.length) state.groups[node.name] = leaves(node);
    const li = document.createElement("li"); const span = document.createElement("span");
    span.textContent = node.name; span.dataset.region = node.name; li.appendChild(span);
    span.addEventListener("mouseenter", () => { state.current = node.name; highlight(node); showRegion(node.name); span.classList.add("active"); });
    span.addEventListener("mouseleave", () => { span.classList.remove("active"); state.highlight = -1; state.highlightSet = null; uploadColors(); });
    if (node.children.length) { const ul = document.createElement("ul"); node.children.forEach((c) => ul.appendChild(render(c))); li.appendChild(ul); }
    return li;
  };
  const ul = document.createElement("ul"); ul.appendChild(render(state.model.tree)); $("tree").innerHTML = ""; $("tree").appendChild(ul);
}
function leaves(node) { return node.children.length ? node.children.flatMap(leaves) : [node.name]; }
function highlight(node) {
  state.highlightSet = new Set(leaves(node).map((n) => state.regionIndex[n]).filter((i) => i !== undefined));
  state.highlight = state.highlightSet.size ? [...state.highlightSet][0] : -1; uploadColors();
}
function showRegion(name) {
  const r = state.regions[name]; if (!r) { $("region-info").textContent = name ? groupInfo(name) : ""; return; }
  const d = state.lastPose && state.lastPose.regions[name];
  const motion = Object.entries(r.max_motion).map(([k, v]) => `${k} ${v}`).join(", ");
  $("region-info").textContent = `${name} (${r.type}${r.furrow ? ", furrow" : ""}${r.rigid ? ", rigid" : ""})\n` +
    `displacement: ${d ? d.map((x) => x.toFixed(2)).join(", ") : "0, 0, 0"} mm\n` +
    (state.lastPose && state.lastPose.furrows[name] !== undefined ? `furrow depth: ${state.lastPose.furrows[name]} mm\n` : "") +
    `maximal motion: ${motion}\nconnections: ${r.connections.join(", ") || "none"}`;
}

function groupInfo(name) {
  // a group moves by its regions: which they are, and how far the farthest moved
  const members = (state.groups && state.groups[name]) || [];
  const moved = members.map((n) => state.lastPose && state.lastPose.regions[n]).filter(Boolean)
    .map((d) => Math.hypot(...d));
  const most = moved.length ? Math.max(...moved) : 0;
  return `${name}: a group of ${members.length} region${members.length === 1 ? "" : "s"}\n` +
    `largest displacement: ${most.toFixed(2)} mm\nregions: ${members.join(", ")}`;
}

// ---------------------------------------------------------------- faces
async function loadFace(name) {
  status(`loading ${name}`);
  const data = await call(`/api/face/${encodeURIComponent(name)}`);
  state.face = name;
  const indices = decode(data.indices, Uint32Array), cull = decode(data.cull, Int8Array);
  const ordered = new Uint32Array(indices.length); let k = 0;
  for (const wanted of [false, true])          // CULL_LINING (2) last
    for (let t = 0; t < cull.length; t++) if ((cull[t] === 2) === wanted) {
      ordered[k++] = indices[3 * t]; ordered[k++] = indices[3 * t + 1]; ordered[k++] = indices[3 * t + 2]; }
  state.mesh = { indices: ordered, twoSided: 3 * cull.filter((c) => c !== 2).length };
  state.base = decode(data.vertices, Float32Array);
  state.colors = decode(data.colors, Float32Array);
  state.labels = decode(data.labels, Uint16Array);
  state.material = decode(data.material, Uint8Array); state.closed = decode(data.closed, Uint8Array);
  state.creases = decode(data.creases, Float32Array);
  // per vertex, fixed: the crease field; its texture and whether it is closed skin; the rest
  // position and pore depth
  const q = new Float32Array(4 * data.points), t = new Float32Array(2 * data.points);
  const r = new Float32Array(4 * data.points), columns = data.crease_columns;
  for (let i = 0; i < data.points; i++) {
    for (let k = 0; k < 4; k++) { q[4 * i + k] = state.creases[columns * i + k]; r[4 * i + k] = state.creases[columns * i + 5 + k]; }
    t[2 * i] = state.creases[columns * i + 4]; t[2 * i + 1] = state.closed[i];
  }
  gl.bindBuffer(gl.ARRAY_BUFFER, buffers.q); gl.bufferData(gl.ARRAY_BUFFER, q, gl.STATIC_DRAW);
  gl.bindBuffer(gl.ARRAY_BUFFER, buffers.r); gl.bufferData(gl.ARRAY_BUFFER, r, gl.STATIC_DRAW);
  gl.bindBuffer(gl.ARRAY_BUFFER, buffers.t); gl.bufferData(gl.ARRAY_BUFFER, t, gl.STATIC_DRAW);
  shading(data.shading); materials(null);
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, buffers.i); gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, state.mesh.indices, gl.STATIC_DRAW);
  uploadColors(); upload(state.base); status(`${name}: ${data.points} points`); pose();
}
$("face").addEventListener("change", () => { $("person").value = ""; loadFace($("face").value); });
// a person drawn from the scan head: its seed and options, "7" or "7?skin=5&eyes=blue"
$("person").addEventListener("change", () => {
  const spec = $("person").value.trim();
  if (spec) $("face").value = "person";          // the picker shows whose head it is
  loadFace(spec ? `person:${spec}` : $("face").value).catch((e) => status(e.message));
});

// ---------------------------------------------------------------- playback
function loadFrames(data) {
  state.frames = decode(data.vertices, Float32Array); state.fps = data.fps; state.frameCount = data.frames;
  state.surfaces = decode(data.surface, Uint8Array);
  state.channels = Object.fromEntries(Object.entries(data.channels || {}).map(([k, v]) => [k, decode(v, Float32Array)]));
  state.script = data.script; state.audioUrl = data.audio || null;
  $("timeline").max = data.frames - 1; $("timeline").value = 0;
}
function showFrame(i) {
  const n = state.base.length; i = Math.max(0, Math.min(state.frameCount - 1, i)); state.frame = i;
  $("timeline").value = i; $("time").textContent = (i / state.fps).toFixed(2) + " s";
  const m = n / 3;      // this frame's wrinkle and shade bytes, interleaved as the shader reads
  const surfaces = Float32Array.from(state.surfaces.subarray(2 * i * m, 2 * (i + 1) * m), (v) => v / 255);
  upload(state.frames.subarray(i * n, (i + 1) * n), surfaces); setFromChannels(state.channels, i);
}
function play() {
  if (!state.frames) { status("say something or load a script first"); return; }
  const audio = $("audio"); state.playing = true; state.playId = (state.playId || 0) + 1;
  const id = state.playId, started = performance.now();
  if (state.audioUrl) { audio.src = state.audioUrl; audio.currentTime = 0; audio.play().catch(() => {}); }
  const tick = () => {
    if (!state.playing || id !== state.playId) return;
    const t = state.audioUrl && !audio.paused ? audio.currentTime : (performance.now() - started) / 1000;
    const i = Math.floor(t * state.fps);
    if (i >= state.frameCount) { state.playing = false; showFrame(state.frameCount - 1); status(`played ${state.label}`); return; }
    showFrame(i); status(`playing ${state.label}: ${(i / state.fps).toFixed(2)} s`); requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}
$("timeline").addEventListener("input", () => { state.playing = false; $("audio").pause(); if (state.frames) showFrame(+$("timeline").value); });
$("say").addEventListener("click", async () => {
  status("speaking");
  try {
    const data = await call("/api/say", { text: $("say-text").value, emotion: $("say-emotion").value, rate: $("say-rate").value, voice: $("say-voice").value || "en-us", face: state.face });
    loadFrames(data); state.label = `"${$("say-text").value}"`; play();
  } catch (err) { status(err.message); }
});
$("script-file").addEventListener("change", async () => {
  const file = $("script-file").files[0]; if (!file) return;
  status(`loading ${file.name}`);
  try { const data = await call("/api/animate", await file.text(), `?face=${encodeURIComponent(state.face)}`);
    loadFrames(data); state.label = file.name; showFrame(0);
    status(`loaded ${file.name}: ${data.duration.toFixed(2)} s; press play`); }
  catch (err) { status(`${file.name}: ${err.message}`); }
});
$("play").addEventListener("click", play);

// ---------------------------------------------------------------- downloads
function offer(url, label) { const a = document.createElement("a"); a.href = url; a.textContent = label; a.download = ""; $("downloads").appendChild(a); return a; }
function shownView() {   // the view on screen, as the renderer takes it
  return { yaw: state.yaw * 180 / Math.PI, pitch: state.pitch * 180 / Math.PI, distance: state.distance, size: gl.canvas.width };
}
$("dl-png").addEventListener("click", async () => {
  try { const d = await call("/api/render", { facs: $("facs").value, face: state.face, ...shownView() }); offer(d.url, "pose.png").click(); }
  catch (err) { status(err.message); }
});
for (const kind of ["obj", "glb"]) {      // the posed mesh: an OBJ, or a glTF with its materials
  $(`dl-${kind}`).addEventListener("click", async () => {
    try { const d = await call("/api/export", { facs: $("facs").value, face: state.face }, `?kind=${kind}`); offer(d.url, `pose.${kind}`).click(); }
    catch (err) { status(err.message); }
  });
}
// one button per format an animation can be written in (the server's format registry)
function buildAnimationDownloads() {
  for (const kind of state.model.animation_formats) {
    const b = document.createElement("button"); b.id = `dl-${kind.replace(".", "-")}`;
    b.textContent = kind.toUpperCase(); $("animation-downloads").appendChild(b);
    b.addEventListener("click", async () => {
      if (!state.script) { status("say something or load a script first"); return; }
      status(`making ${kind}`);
      try { const d = await call("/api/export-animation", { script: state.script, face: state.face, audio: state.audioUrl }, `?kind=${kind}`); offer(d.url, `animation.${kind}`); status(`made ${kind}`); }
      catch (err) { status(err.message); }
    });
  }
}

// ---------------------------------------------------------------- start
(async () => {
  state.model = await call("/api/model");
  const opening = (state.model.faces.find((f) => f.default) || state.model.faces[0]).name;
  for (const f of state.model.faces) { const o = document.createElement("option"); o.value = f.name; o.textContent = `${f.name} (${f.points})`; if (f.name === opening) o.selected = true; $("face").appendChild(o); }
  $("person").title = state.model.people;
  for (const [name, language] of state.model.voices) { const o = document.createElement("option"); o.value = name; o.textContent = `${name}: ${language}`; if (name === "en-us") o.selected = true; $("say-voice").appendChild(o); }
  buildSliders(); buildEmotions(); buildTree(); buildAnimationDownloads();
  await loadFace(opening);
  document.body.dataset.ready = "1";
})();
