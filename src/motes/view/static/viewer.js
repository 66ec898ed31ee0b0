"use strict";
// motes view: WebGL2 point sprites with sphere shading, a timeline and the diagnostics.
// Frames come from /api/frame/<i>?field=<name>&model=<model> as: uint32 n, uint32 channels,
// float64 time, n×3 float32 positions, n×channels float32 values. Each model of the run
// (the particles, a porous body's samples) has its own buffers and is drawn in one depth
// buffer with the others.

const COLORMAPS = {
  // A few stops each, interpolated linearly (sRGB 0..1).
  viridis: [[0.267, 0.005, 0.329], [0.283, 0.141, 0.458], [0.254, 0.265, 0.530],
            [0.207, 0.372, 0.553], [0.164, 0.471, 0.558], [0.128, 0.567, 0.551],
            [0.135, 0.659, 0.518], [0.267, 0.749, 0.441], [0.478, 0.821, 0.318],
            [0.741, 0.873, 0.150], [0.993, 0.906, 0.144]],
  inferno: [[0.001, 0.000, 0.014], [0.087, 0.045, 0.224], [0.258, 0.039, 0.406],
            [0.416, 0.090, 0.433], [0.578, 0.148, 0.404], [0.735, 0.216, 0.330],
            [0.865, 0.317, 0.226], [0.955, 0.469, 0.099], [0.988, 0.645, 0.040],
            [0.973, 0.840, 0.209], [0.988, 0.998, 0.645]],
  twilight: [[0.886, 0.851, 0.888], [0.616, 0.690, 0.799], [0.388, 0.454, 0.726],
             [0.340, 0.199, 0.561], [0.184, 0.078, 0.212], [0.431, 0.123, 0.286],
             [0.698, 0.345, 0.309], [0.822, 0.612, 0.514], [0.886, 0.851, 0.888]],
  gray: [[0.1, 0.1, 0.1], [0.95, 0.95, 0.95]],
};

const VERTEX = `#version 300 es
in vec3 position; in vec3 color;
uniform mat4 view; uniform mat4 projection; uniform float pointSize; uniform float scale;
out vec3 vColor;
void main() {
  vec4 eye = view * vec4(position, 1.0);
  gl_Position = projection * eye;
  gl_PointSize = clamp(pointSize * scale / max(-eye.z, 1e-4), 1.0, 64.0);
  vColor = color;
}`;
// Lambert plus a d^24 highlight by repeated squaring: pow() costs as much as the rest of
// the shader in a software rasteriser (llvmpipe), where most of a frame's time is spent.
const FRAGMENT = `#version 300 es
precision mediump float;
in vec3 vColor; out vec4 outColor;
void main() {
  vec2 p = gl_PointCoord * 2.0 - 1.0;
  float r2 = dot(p, p);
  if (r2 > 1.0) discard;
  vec3 n = vec3(p.x, -p.y, sqrt(1.0 - r2));
  float diffuse = max(dot(n, vec3(0.3946, 0.5919, 0.6905)), 0.0);
  float d2 = diffuse * diffuse, d4 = d2 * d2, d8 = d4 * d4;
  outColor = vec4(vColor * (0.3 + 0.7 * diffuse) + 0.15 * d8 * d8 * d8, 1.0);
}`;

const LINE_VERTEX = `#version 300 es
in vec3 position; uniform mat4 view; uniform mat4 projection;
void main() { gl_Position = projection * view * vec4(position, 1.0); }`;
const LINE_FRAGMENT = `#version 300 es
precision mediump float; out vec4 outColor;
void main() { outColor = vec4(0.55, 0.6, 0.68, 1.0); }`;

// The fluid's surface (a model with "mesh" in its info): lit, see-through water.
const MESH_VERTEX = `#version 300 es
in vec3 position; in vec3 normal; uniform mat4 view; uniform mat4 projection;
out vec3 vNormal;
void main() { gl_Position = projection * view * vec4(position, 1.0); vNormal = mat3(view) * normal; }`;
const MESH_FRAGMENT = `#version 300 es
precision mediump float;
in vec3 vNormal; out vec4 outColor;
void main() {
  vec3 n = normalize(vNormal);
  if (!gl_FrontFacing) n = -n;
  float diffuse = abs(dot(n, vec3(0.3946, 0.5919, 0.6905)));
  float facing = abs(n.z), rim = 1.0 - facing, r2 = rim * rim;
  float d2 = diffuse * diffuse, d4 = d2 * d2, d8 = d4 * d4, d16 = d8 * d8;
  vec3 water = vec3(0.10, 0.36, 0.55) * (0.35 + 0.65 * diffuse) + 0.5 * d16 * d16;
  outColor = vec4(water + 0.25 * r2 * r2, 0.55 + 0.35 * r2);
}`;

const AHEAD = 4;  // frames requested ahead of the playhead while playing
// Frames (of all models) kept for scrubbing back and forth: up to this many bytes, but
// never fewer than the frames in flight (a 10⁶-particle frame is 16 MB, a 10⁴ one 160 kB).
const CACHE_BYTES = 512 * 2 ** 20;
const CACHE_MIN = 2 * AHEAD;

const state = { info: null, frame: 0, playing: false, speed: 1, size: 1, field: "color",
  map: "viridis", range: null, visible: {}, data: null, shown: {}, cache: new Map(),
  yaw: 0.6, pitch: 0.5, distance: 3, target: [0, 0, 0], draws: 0, ready: false,
  diagnostics: {}, column: null, time: NaN };
// state.data: the particles' frame on screen; state.shown: every model's frame on screen.
window.motesViewer = state;

const $ = (id) => document.getElementById(id);
const canvas = $("canvas");
// No multisampling: it quadruples the fragment work of a software rasteriser, and the
// sphere sprites' edges are drawn by the shader's discard anyway.
const gl = canvas.getContext("webgl2", { antialias: false, preserveDrawingBuffer: true });

function compile(type, source) {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(shader));
  return shader;
}
function link(vertex, fragment) {
  const linked = gl.createProgram();
  gl.attachShader(linked, compile(gl.VERTEX_SHADER, vertex));
  gl.attachShader(linked, compile(gl.FRAGMENT_SHADER, fragment));
  gl.linkProgram(linked);
  return linked;
}
const program = link(VERTEX, FRAGMENT);
const where = (name) => gl.getUniformLocation(program, name);
// Scene furniture (box edges, collider spheres as great circles), drawn as lines.
const lineProgram = link(LINE_VERTEX, LINE_FRAGMENT);
const lineBuffer = gl.createBuffer();
const lineArray = gl.createVertexArray();
let lineCount = 0;
function uploadLines(lines) {
  gl.bindVertexArray(lineArray);
  gl.bindBuffer(gl.ARRAY_BUFFER, lineBuffer);
  gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(lines.flat(2)), gl.STATIC_DRAW);
  const location = gl.getAttribLocation(lineProgram, "position");
  gl.enableVertexAttribArray(location);
  gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
  lineCount = lines.length * 2;
}

const meshProgram = link(MESH_VERTEX, MESH_FRAGMENT);
const isMesh = (model) => Boolean((state.info.model_info[model] || {}).mesh);

const gpu = {};  // model → { position, color, vao } (a mesh: position, normal, index, vao)
function meshBuffersOf(model) {
  if (!gpu[model]) {
    const made = { position: gl.createBuffer(), normal: gl.createBuffer(), index: gl.createBuffer(),
      vao: gl.createVertexArray() };
    gl.bindVertexArray(made.vao);
    for (const name of ["position", "normal"]) {
      const location = gl.getAttribLocation(meshProgram, name);
      gl.bindBuffer(gl.ARRAY_BUFFER, made[name]);
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
    }
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, made.index);
    gpu[model] = made;
  }
  return gpu[model];
}
function buffersOf(model) {
  if (!gpu[model]) {
    const made = { position: gl.createBuffer(), color: gl.createBuffer(), vao: gl.createVertexArray() };
    gl.bindVertexArray(made.vao);
    for (const name of ["position", "color"]) {
      const location = gl.getAttribLocation(program, name);
      gl.bindBuffer(gl.ARRAY_BUFFER, made[name]);
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
    }
    gpu[model] = made;
  }
  return gpu[model];
}

function colormap(name, t) {
  const stops = COLORMAPS[name];
  const x = Math.min(Math.max(t, 0), 1) * (stops.length - 1);
  const i = Math.min(Math.floor(x), stops.length - 2), f = x - i;
  return [0, 1, 2].map((k) => stops[i][k] * (1 - f) + stops[i + 1][k] * f);
}

function extent(values) {
  let low = Infinity, high = -Infinity;
  for (const v of values) {
    if (v === null || !Number.isFinite(v)) continue; // gaps in a diagnostics column
    if (v < low) low = v; if (v > high) high = v;
  }
  return low <= high ? [low, high] : [0, 1];
}

// The field a model is coloured by: the chosen one where the model has it, else its own
// colours (a porous body has no speed), else its first field.
function fieldOf(model) {
  const fields = (state.info.model_info[model] || {}).fields || [];
  if (fields.includes(state.field)) return state.field;
  return fields.includes("color") ? "color" : fields[0] || "color";
}

// The chosen field's range is shared by every model showing it (and can be typed in);
// a model showing a field of its own is scaled to that field's extent.
function rangeOf(data) {
  if (data.field !== state.field) return data.field === "heading" ? [-Math.PI, Math.PI] : extent(data.values);
  if (!state.range) {
    state.range = state.field === "heading" ? [-Math.PI, Math.PI] : extent(data.values);
    $("low").value = state.range[0].toPrecision(4);
    $("high").value = state.range[1].toPrecision(4);
  }
  return state.range;
}

function colors(data) {
  const n = data.n, out = new Float32Array(n * 3);
  if (data.channels === 3) { out.set(data.values); return out; }
  const [low, high] = rangeOf(data), span = high > low ? high - low : 1;
  const lut = new Float32Array(3 * 256);
  for (let k = 0; k < 256; k++) lut.set(colormap(state.map, k / 255), 3 * k);
  for (let i = 0; i < n; i++) {
    const k = 3 * Math.max(0, Math.min(255, Math.round(((data.values[i] - low) / span) * 255)));
    out[3 * i] = lut[k]; out[3 * i + 1] = lut[k + 1]; out[3 * i + 2] = lut[k + 2];
  }
  return out;
}

// A surface: uint32 vertices m, uint32 triangles k, float64 time, m×3 float32 positions,
// m×3 float32 normals, k×3 uint32 corners.
function decodeMesh(buffer, index, model) {
  const head = new DataView(buffer);
  const m = head.getUint32(0, true), k = head.getUint32(4, true);
  return { index, model, mesh: true, n: m, triangles: k, time: head.getFloat64(8, true),
    positions: new Float32Array(buffer, 16, m * 3), normals: new Float32Array(buffer, 16 + 12 * m, m * 3),
    corners: new Uint32Array(buffer, 16 + 24 * m, k * 3) };
}

function decode(buffer, index, model, field) {
  const head = new DataView(buffer);
  const n = head.getUint32(0, true), channels = head.getUint32(4, true);
  return { index, model, field, n, channels, time: head.getFloat64(8, true),
    positions: new Float32Array(buffer, 16, n * 3),
    values: new Float32Array(buffer, 16 + 12 * n, n * channels) };
}

function trim() {
  let bytes = 0;
  for (const entry of state.cache.values()) bytes += entry.bytes;
  for (const [key, entry] of state.cache) {
    if (bytes <= CACHE_BYTES || state.cache.size <= CACHE_MIN) break;
    state.cache.delete(key);
    bytes -= entry.bytes;
  }
}

// One frame of one model, fetched once: { data (null until it arrives), bytes, promise }.
// The cache is least-recently-used; dropping an entry still in flight only costs a refetch.
function request(index, model) {
  const mesh = isMesh(model), field = mesh ? "mesh" : fieldOf(model), key = `${index}:${model}:${field}`;
  let entry = state.cache.get(key);
  if (entry) { state.cache.delete(key); state.cache.set(key, entry); return entry; }
  entry = { data: null, bytes: 0, promise: null };
  const target = mesh ? `api/surface/${index}`
    : `api/frame/${index}?field=${encodeURIComponent(field)}&model=${encodeURIComponent(model)}`;
  entry.promise = fetch(target).then((response) => {
    if (!response.ok) throw new Error(`frame ${index} of ${model}: HTTP ${response.status}`);
    return response.arrayBuffer();
  }).then((buffer) => {
    entry.data = mesh ? decodeMesh(buffer, index, model) : decode(buffer, index, model, field);
    entry.bytes = buffer.byteLength;
    trim();
    return entry.data;
  });
  entry.promise.catch(() => state.cache.delete(key));
  state.cache.set(key, entry);
  return entry;
}

const visibleModels = () => state.info.models.filter((model) => state.visible[model] !== false);
const requests = (index) => visibleModels().map((model) => request(index, model));

function upload(data) {
  if (data.mesh) {
    const buffers = meshBuffersOf(data.model);
    gl.bindVertexArray(buffers.vao);
    gl.bindBuffer(gl.ARRAY_BUFFER, buffers.position);
    gl.bufferData(gl.ARRAY_BUFFER, data.positions, gl.DYNAMIC_DRAW);
    gl.bindBuffer(gl.ARRAY_BUFFER, buffers.normal);
    gl.bufferData(gl.ARRAY_BUFFER, data.normals, gl.DYNAMIC_DRAW);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, buffers.index);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, data.corners, gl.DYNAMIC_DRAW);
    state.shown[data.model] = data;
    return;
  }
  const buffers = buffersOf(data.model);
  gl.bindBuffer(gl.ARRAY_BUFFER, buffers.position);
  gl.bufferData(gl.ARRAY_BUFFER, data.positions, gl.DYNAMIC_DRAW);
  gl.bindBuffer(gl.ARRAY_BUFFER, buffers.color);
  gl.bufferData(gl.ARRAY_BUFFER, colors(data), gl.DYNAMIC_DRAW);
  state.shown[data.model] = data;
  if (data.model === "particles") state.data = data;
}
const recolour = () => { Object.values(state.shown).forEach(upload); draw(); };

// What the frame on screen holds: each shown model's count (an emitter's particles come and
// go, so it is the frame's own, not the run's first), then the run's length.
function statusLine(entries) {
  const counts = entries.map(({ data }) => data.mesh ? "the fluid's surface"
    : `${data.n.toLocaleString()} ${data.model === "particles" ? "particles" : `${data.model} samples`}`);
  return `${counts.join(", ")}, ${state.info.frames} frames`;
}

// Put frame `index` on screen from entries that have all arrived.
function display(index, entries) {
  entries.forEach((entry) => upload(entry.data));
  const time = entries.length ? entries[0].data.time : NaN;
  $("frameText").textContent = `${index} / ${state.info.frames - 1}  t = ${time.toPrecision(4)} s`;
  $("status").textContent = statusLine(entries);
  state.time = time;
  draw();
  plot();
}

async function show(index) {
  const info = state.info;
  if (!info || info.frames === 0) return;
  index = Math.max(0, Math.min(info.frames - 1, index));
  state.frame = index;
  $("frame").value = index;
  const entries = requests(index);
  await Promise.all(entries.map((entry) => entry.promise));
  if (state.frame !== index) return; // a later request won
  display(index, entries);
}

function matrices() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  const aspect = w / Math.max(h, 1), fov = 0.7, near = state.distance / 100, far = state.distance * 100;
  const f = 1 / Math.tan(fov / 2);
  const projection = [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) / (near - far), -1,
    0, 0, (2 * far * near) / (near - far), 0];
  const cp = Math.cos(state.pitch), sp = Math.sin(state.pitch);
  const cy = Math.cos(state.yaw), sy = Math.sin(state.yaw);
  const eye = [state.target[0] + state.distance * cp * sy, state.target[1] - state.distance * cp * cy,
    state.target[2] + state.distance * sp];
  const z = normalize(eye.map((e, k) => e - state.target[k]));
  const x = normalize(cross([0, 0, 1], z)), y = cross(z, x);
  const view = [x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0,
    -dot(x, eye), -dot(y, eye), -dot(z, eye), 1];
  return { view, projection, scale: h / (2 * Math.tan(fov / 2)), x, y };
}
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
function normalize(a) { const l = Math.hypot(...a) || 1; return a.map((v) => v / l); }

function draw() {
  const ratio = window.devicePixelRatio || 1;
  const w = Math.round(canvas.clientWidth * ratio), h = Math.round(canvas.clientHeight * ratio);
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  gl.viewport(0, 0, w, h);
  gl.clearColor(0.063, 0.071, 0.086, 1);
  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  gl.enable(gl.DEPTH_TEST);
  const m = matrices();
  if (lineCount) {
    gl.useProgram(lineProgram);
    gl.uniformMatrix4fv(gl.getUniformLocation(lineProgram, "view"), false, m.view);
    gl.uniformMatrix4fv(gl.getUniformLocation(lineProgram, "projection"), false, m.projection);
    gl.bindVertexArray(lineArray);
    gl.drawArrays(gl.LINES, 0, lineCount);
  }
  if (!state.info) return;
  gl.useProgram(program);
  gl.uniformMatrix4fv(where("view"), false, m.view);
  gl.uniformMatrix4fv(where("projection"), false, m.projection);
  gl.uniform1f(where("scale"), m.scale * ratio);
  for (const model of visibleModels()) {
    const data = state.shown[model];
    if (!data || data.mesh) continue;
    const radius = (state.info.model_info[model] || {}).radius || state.info.radius;
    gl.uniform1f(where("pointSize"), 2 * radius * state.size);
    gl.bindVertexArray(buffersOf(model).vao);
    gl.drawArrays(gl.POINTS, 0, data.n);
  }
  // Surfaces last, blended over what is behind them, without hiding each other.
  const meshes = visibleModels().filter((model) => state.shown[model] && state.shown[model].mesh);
  if (meshes.length) {
    gl.useProgram(meshProgram);
    gl.uniformMatrix4fv(gl.getUniformLocation(meshProgram, "view"), false, m.view);
    gl.uniformMatrix4fv(gl.getUniformLocation(meshProgram, "projection"), false, m.projection);
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    gl.depthMask(false);
    for (const model of meshes) {
      gl.bindVertexArray(meshBuffersOf(model).vao);
      gl.drawElements(gl.TRIANGLES, 3 * state.shown[model].triangles, gl.UNSIGNED_INT, 0);
    }
    gl.depthMask(true);
    gl.disable(gl.BLEND);
  }
  state.draws += 1;
}

// The diagnostics curve is drawn once per column, size or new rows; the cursor that follows
// the timeline is a positioned element over it, so a frame step repaints nothing here.
let plotted = "";
function plot() {
  const c = $("plot"), ctx = c.getContext("2d");
  const ys = state.diagnostics[state.column] || [];
  const xs = state.diagnostics.time || ys.map((_, i) => i);
  const [x0, x1] = extent(xs);
  const px = (x) => 40 + ((x - x0) / (x1 - x0 || 1)) * (c.clientWidth - 50);
  const key = `${state.column}:${ys.length}:${c.clientWidth}x${c.clientHeight}`;
  if (key !== plotted) {
    plotted = key;
    c.width = c.clientWidth; c.height = c.clientHeight;
    ctx.fillStyle = "#14161b"; ctx.fillRect(0, 0, c.width, c.height);
    if (ys.length) {
      const [y0, y1] = extent(ys);
      const py = (y) => c.height - 18 - ((y - y0) / (y1 - y0 || 1)) * (c.height - 30);
      ctx.strokeStyle = "#6fb0ff"; ctx.beginPath();
      let gap = true;  // a null cell breaks the line
      ys.forEach((y, i) => {
        if (y === null) { gap = true; return; }
        if (gap) ctx.moveTo(px(xs[i]), py(y)); else ctx.lineTo(px(xs[i]), py(y));
        gap = false;
      });
      ctx.stroke();
      ctx.fillStyle = "#8a93a3";
      ctx.fillText(`${state.column}  [${y0.toPrecision(4)}, ${y1.toPrecision(4)}]`, 44, 12);
    }
  }
  const cursor = $("cursor");
  cursor.hidden = !(ys.length && Number.isFinite(state.time));
  if (!cursor.hidden) cursor.style.transform = `translateX(${px(state.time).toFixed(1)}px)`;
}

function frameBounds(info) {
  const [low, high] = info.bounds;
  state.target = low.map((v, k) => 0.5 * (v + high[k]));
  const size = Math.hypot(...high.map((v, k) => v - low[k])) || 1;
  state.distance = 1.4 * size;
  if (info.dim === 2) { state.yaw = 0; state.pitch = Math.PI / 2 - 1e-3; }
}

async function refreshInfo(first) {
  const response = await fetch("api/info");
  const info = await response.json();
  if (state.info && state.info.radius) info.radius = state.info.radius;
  const grew = state.info && info.frames > state.info.frames;
  state.info = info;
  $("frame").max = Math.max(0, info.frames - 1);
  if (first) {
    frameBounds(info);
    uploadLines(info.lines || []);
    const fields = [...new Set(info.models.flatMap((m) => (info.model_info[m] || {}).fields || []))];
    $("field").innerHTML = fields.map((f) => `<option>${f}</option>`).join("");
    state.field = fields[0] || "speed";
    $("models").innerHTML = info.models.map((m) =>
      `<label><input type="checkbox" data-model="${m}" checked>${m}</label>`).join("");
    document.querySelectorAll("[data-model]").forEach((box) => box.addEventListener("change", () => {
      state.visible[box.dataset.model] = box.checked;
      if (box.checked) show(state.frame); else draw();
    }));
  }
  if (first || grew) {
    state.diagnostics = await (await fetch("api/diagnostics")).json();
    const columns = Object.keys(state.diagnostics).filter((k) => !["frame", "step", "time"].includes(k));
    if (first || !state.column) {
      $("column").innerHTML = columns.map((k) => `<option>${k}</option>`).join("");
      state.column = columns[0] || null;
    }
  }
}

function failed(error) {
  setPlaying(false);
  $("status").textContent = String(error);
}

// Playback: keep AHEAD frames in flight, and step to the next frame once it has arrived
// and its time has come, so fetching overlaps drawing.
let last = 0;
function tick(now) {
  if (state.playing && state.info) {
    // Play simulated time at the run's frame rate, but never slower than 10 or faster
    // than 60 frames a second (MD and Vicsek runs store a frame every few steps).
    const fps = Math.min(60, Math.max(10, state.info.fps));
    const interval = 1000 / (fps * state.speed);
    const next = state.frame + 1;
    if (next >= state.info.frames) setPlaying(false);
    else {
      for (let k = next; k < Math.min(state.info.frames, next + AHEAD); k++) {
        requests(k).forEach((entry) => entry.promise.catch(failed));
      }
      const entries = requests(next);
      if (now - last >= interval && entries.every((entry) => entry.data)) {
        last = now;
        state.frame = next;
        $("frame").value = next;
        display(next, entries);
      }
    }
  }
  requestAnimationFrame(tick);
}

function setPlaying(playing) { state.playing = playing; $("play").textContent = playing ? "❚❚" : "▶"; }

function wire() {
  $("play").onclick = () => setPlaying(!state.playing);
  $("back").onclick = () => show(state.frame - 1);
  $("next").onclick = () => show(state.frame + 1);
  $("frame").oninput = (e) => show(Number(e.target.value));
  $("speed").onchange = (e) => { state.speed = Number(e.target.value); };
  $("size").oninput = (e) => { state.size = Number(e.target.value); draw(); };
  $("field").onchange = (e) => { state.field = e.target.value; state.range = null; show(state.frame); };
  $("map").onchange = (e) => { state.map = e.target.value; recolour(); };
  const setRange = () => { state.range = [Number($("low").value), Number($("high").value)]; recolour(); };
  $("low").onchange = setRange; $("high").onchange = setRange;
  $("auto").onclick = () => { state.range = null; recolour(); };
  $("column").onchange = (e) => { state.column = e.target.value; plot(); };
  // Keys: space plays and pauses, ← → step a frame, Home / End jump to the ends — except
  // on a focused control, which already answers them itself (a button's click on space,
  // the timeline slider's own steps).
  const keys = { Space: () => setPlaying(!state.playing), ArrowLeft: () => show(state.frame - 1),
    ArrowRight: () => show(state.frame + 1), Home: () => show(0),
    End: () => show(state.info ? state.info.frames - 1 : 0) };
  window.addEventListener("keydown", (e) => {
    if (!keys[e.code] || ["INPUT", "SELECT", "BUTTON"].includes(e.target.tagName)) return;
    keys[e.code]();
    e.preventDefault();
  });
  window.addEventListener("resize", () => { draw(); plot(); });
  let drag = null;
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  canvas.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY, pan: e.button !== 0 || e.shiftKey }; });
  window.addEventListener("pointerup", () => { drag = null; });
  window.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      const m = matrices(), k = state.distance / canvas.clientHeight;
      state.target = state.target.map((t, i) => t - k * (dx * m.x[i] - dy * m.y[i]));
    } else {
      state.yaw += dx * 0.01;
      state.pitch = Math.max(-1.55, Math.min(1.55, state.pitch + dy * 0.01));
    }
    draw();
  });
  canvas.addEventListener("wheel", (e) => { state.distance *= Math.exp(e.deltaY * 0.001); draw(); e.preventDefault(); }, { passive: false });
}

async function main() {
  wire();
  await refreshInfo(true);
  if (state.info.frames === 0) { $("status").textContent = "no frames yet"; }
  else {
    const [low, high] = state.info.bounds;
    state.info.radius = state.info.radius || 0.004 * (Math.hypot(...high.map((v, k) => v - low[k])) || 1);
    await show(0);
  }
  state.ready = true;
  setInterval(() => refreshInfo(false).catch(() => {}), 2000); // follow a run being written
  requestAnimationFrame(tick);
}
main().catch((error) => { $("status").textContent = String(error); console.error(error); });
