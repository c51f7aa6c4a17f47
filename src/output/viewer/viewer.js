// hilight's viewer: every model of a render side by side, from the EXR's
// own linear values, tone-mapped here so that the exposure and the curve
// can change while you look. It needs no server: the frames arrive as
// scripts beside this page (see src/output/viewer/frame.rs).
"use strict";
(() => {
  const M = HILIGHT;
  const $ = (id) => document.getElementById(id);
  const PIXELS = M.width * M.height;

  // ---- numbers exactly as the renderer computes them (f32) ----------------
  const f32 = Math.fround;
  const KNEE = f32(M.filmic_knee);
  // thresholds[k - 1]: the least linear value that encodes to sRGB code k.
  const THRESHOLDS = new Float32Array(255);
  for (let k = 1; k <= 255; k++) {
    const e = (k - 0.5) / 255;
    THRESHOLDS[k - 1] = e <= 0.04045 ? e / 12.92 : Math.pow((e + 0.055) / 1.055, 2.4);
  }
  function srgb8(v) {
    if (!(v > 0)) return 0;
    if (v > 1) v = 1;
    let lo = 0, hi = 255; // the number of thresholds <= v
    while (lo < hi) { const mid = (lo + hi) >> 1; if (THRESHOLDS[mid] <= v) lo = mid + 1; else hi = mid; }
    return lo;
  }
  function curve(name, x) {
    if (!(x > 0)) return 0;
    if (name === "clip") return Math.min(x, 1);
    if (x <= KNEE) return x;
    const t = f32(f32(x - KNEE) / f32(1 - KNEE));
    return f32(1 - f32(f32(1 - KNEE) / f32(1 + t)));
  }
  // The display code of a linear value: as film::ToneMap::apply.
  const code = (v, scale, name) => srgb8(curve(name, f32(v * scale)));
  const HALF = new Float32Array(65536);
  for (let h = 0; h < 65536; h++) {
    const s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 31, m = h & 1023;
    HALF[h] = e === 0 ? s * m * 2 ** -24 : e === 31 ? (m ? NaN : s * Infinity) : s * (1 + m / 1024) * 2 ** (e - 15);
  }
  const INFERNO = M.inferno;
  const inferno = (t) => INFERNO[Math.max(0, Math.min(255, Math.round(t * 255))) | 0];
  // The heat map spans these stops of exposed luminance.
  const HEAT_LOW = -10, HEAT_HIGH = 4;

  // ---- state ---------------------------------------------------------------
  const cells = [];
  M.parts.forEach((part, p) => part.models.forEach((model, m) => cells.push({
    part: p, model: m, label: model, sub: part.name,
    name: part.name ? `${part.name} · ${model}` : model,
  })));
  const state = {
    frame: 1, playing: false, loop: true, exposure: M.exposure, curve: M.curve,
    scale: 1, x: 0, y: 0, a: 0, b: Math.max(0, cells.length - 1), showB: false,
    mode: "flip", wipe: 0.5, differenceScale: M.difference_scale, cursor: null,
  };
  if (M.difference) { state.a = M.difference.a; state.b = M.difference.b; }
  // A link can say where to start: index.html#frame=22&exposure=-1&curve=heat&mode=wipe&a=1&b=3
  for (const [name, text] of new URLSearchParams(location.hash.slice(1))) {
    const number = Number(text);
    if (name === "frame" && number >= 1 && number <= M.frames) state.frame = Math.round(number);
    if (name === "exposure" && Number.isFinite(number)) state.exposure = number;
    if (name === "curve" && ["clip", "filmic", "heat"].includes(text)) state.curve = text;
    if (name === "mode" && ["flip", "wipe", "difference"].includes(text)) state.mode = text;
    if ((name === "a" || name === "b") && number >= 0 && number < cells.length) state[name] = number;
  }

  // ---- frames: scripts beside the page, decoded on demand ----------------
  const arrived = new Map(); // "part:frame" -> {header, data}
  const waiting = new Map(); // "part:frame" -> resolve
  const decoded = new Map(); // "part:frame" -> Promise of the planes
  const key = (part, frame) => `${part}:${frame}`;
  window.hilight = {
    frame(header, data) {
      const k = key(header.part, header.frame);
      arrived.set(k, { header, data });
      const resolve = waiting.get(k);
      if (resolve) { waiting.delete(k); resolve(); }
    },
  };
  function scriptPath(part, frame) {
    const p = M.parts[part];
    return `${p.folder}${p.prefix}${String(frame).padStart(p.digits, "0")}.js`;
  }
  function load(part, frame) {
    const k = key(part, frame);
    if (arrived.has(k)) return Promise.resolve();
    return new Promise((resolve, reject) => {
      waiting.set(k, resolve);
      const script = document.createElement("script");
      script.src = scriptPath(part, frame);
      script.onerror = () => reject(new Error(`cannot load ${script.src}`));
      script.onload = () => script.remove();
      document.head.appendChild(script);
    });
  }
  async function inflate(base64) {
    const text = atob(base64);
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
    const predicted = new Uint8Array(await new Response(stream).arrayBuffer());
    // Undo OpenEXR's ZIP predictor: differences, then low bytes | high bytes.
    const n = predicted.length >> 1;
    const raw = predicted;
    for (let i = 1; i < raw.length; i++) raw[i] = (raw[i - 1] + (raw[i] ^ 0x80)) & 255;
    const words = new Uint16Array(n);
    for (let i = 0; i < n; i++) words[i] = raw[i] | (raw[n + i] << 8);
    return words;
  }
  function frameData(part, frame) {
    const k = key(part, frame);
    if (!decoded.has(k)) {
      decoded.set(k, load(part, frame).then(async () => {
        const { header, data } = arrived.get(k);
        arrived.set(k, { header, data: null });
        const words = await inflate(data);
        const half = header.precision === "half";
        const samples = half ? words : new Float32Array(words.buffer);
        const plane = (i) => samples.subarray(i * PIXELS, (i + 1) * PIXELS);
        let next = 1;
        const models = header.channels.map((n) => {
          const planes = n === 1 ? [plane(next), plane(next), plane(next)] : [plane(next), plane(next + 1), plane(next + 2)];
          next += n;
          return planes;
        });
        return { half, alpha: plane(0), models };
      }));
    }
    return decoded.get(k);
  }
  const value = (data, i) => (data.half ? HALF[i] : i);
  const linear = (data, model, c, p) => (data.half ? HALF[data.models[model][c][p]] : data.models[model][c][p]);

  // ---- tone mapping into each cell's native-size image --------------------
  let lut = null, lutFor = "";
  function codeTable() {
    const id = `${state.exposure}|${state.curve}`;
    if (lutFor !== id) {
      const scale = f32(2 ** state.exposure);
      lut = new Uint8Array(65536);
      for (let h = 0; h < 65536; h++) lut[h] = code(HALF[h], scale, state.curve);
      lutFor = id;
    }
    return lut;
  }
  function toneMap(data, model, image) {
    const [r, g, b] = data.models[model];
    const out = image.data;
    const scale = f32(2 ** state.exposure);
    if (state.curve === "heat") {
      for (let p = 0, o = 0; p < PIXELS; p++, o += 4) {
        const y = 0.2126 * linear(data, model, 0, p) + 0.7152 * linear(data, model, 1, p) + 0.0722 * linear(data, model, 2, p);
        const c = y > 0 ? inferno((Math.log2(y * scale) - HEAT_LOW) / (HEAT_HIGH - HEAT_LOW)) : [0, 0, 0];
        out[o] = c[0]; out[o + 1] = c[1]; out[o + 2] = c[2]; out[o + 3] = 255;
      }
    } else if (data.half) {
      const t = codeTable();
      for (let p = 0, o = 0; p < PIXELS; p++, o += 4) {
        out[o] = t[r[p]]; out[o + 1] = t[g[p]]; out[o + 2] = t[b[p]]; out[o + 3] = 255;
      }
    } else {
      for (let p = 0, o = 0; p < PIXELS; p++, o += 4) {
        out[o] = code(r[p], scale, state.curve); out[o + 1] = code(g[p], scale, state.curve);
        out[o + 2] = code(b[p], scale, state.curve); out[o + 3] = 255;
      }
    }
  }
  function differenceImage(dataA, ma, dataB, mb, image) {
    const out = image.data;
    for (let p = 0, o = 0; p < PIXELS; p++, o += 4) {
      let d = 0;
      for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(linear(dataA, ma, c, p) - linear(dataB, mb, c, p)));
      const col = inferno(d / state.differenceScale);
      out[o] = col[0]; out[o + 1] = col[1]; out[o + 2] = col[2]; out[o + 3] = 255;
    }
  }

  // ---- the page -------------------------------------------------------------
  // Each picture as large as four fit across the window, small renders
  // magnified by a whole factor (nearest neighbour) up to about 256 px.
  // (Each cell adds 22 px of padding, border and gap; the page 50 px of
  // margins and scroll bar.)
  const columns = Math.min(cells.length, 4);
  const across = (window.innerWidth - 50 - 22 * columns) / columns / M.width;
  const fit = across >= 1 ? Math.max(1, Math.min(Math.floor(across), Math.floor(256 / M.width))) : across;
  const side = (n) => Math.max(64, Math.round(n * fit));
  const views = [];
  function makeOffscreen() {
    const canvas = document.createElement("canvas");
    canvas.width = M.width; canvas.height = M.height;
    const context = canvas.getContext("2d");
    return { canvas, context, image: context.createImageData(M.width, M.height) };
  }
  cells.forEach((cell, i) => {
    const figure = document.createElement("figure");
    figure.className = "cell";
    const canvas = document.createElement("canvas");
    canvas.width = side(M.width); canvas.height = side(M.height);
    canvas.dataset.cell = i;
    const caption = document.createElement("figcaption");
    caption.innerHTML = `<span class="label"></span><span class="tag"></span>`;
    caption.firstChild.textContent = cell.name;
    figure.append(canvas, caption);
    $("cells").appendChild(figure);
    views.push({ figure, canvas, tag: caption.lastChild, offscreen: makeOffscreen(), drawn: "" });
    for (const select of [$("a"), $("b")]) select.add(new Option(cell.name, i));
  });
  state.scale = fit;
  const ab = $("ab");
  ab.width = side(M.width); ab.height = side(M.height);
  const abOff = [makeOffscreen(), makeOffscreen()];

  function blit(target, offscreen) {
    const context = target.getContext("2d");
    context.setTransform(1, 0, 0, 1, 0, 0);
    context.fillStyle = "#000";
    context.fillRect(0, 0, target.width, target.height);
    // Magnified pixels stay square: nearest neighbour above 1:1.
    context.imageSmoothingEnabled = state.scale < 1;
    context.setTransform(state.scale, 0, 0, state.scale, state.x, state.y);
    context.drawImage(offscreen.canvas, 0, 0);
    context.setTransform(1, 0, 0, 1, 0, 0);
  }
  let drawing = null, drawAgain = false;
  async function draw() {
    if (drawing) { drawAgain = true; return drawing; }
    drawing = (async () => {
      do {
        drawAgain = false;
        const frame = state.frame;
        const datas = await Promise.all(M.parts.map((_, p) => frameData(p, frame)));
        if (frame !== state.frame) { drawAgain = true; continue; }
        const id = `${frame}|${state.exposure}|${state.curve}`;
        cells.forEach((cell, i) => {
          const view = views[i];
          if (view.drawn !== id) {
            toneMap(datas[cell.part], cell.model, view.offscreen.image);
            view.offscreen.context.putImageData(view.offscreen.image, 0, 0);
            view.drawn = id;
          }
          blit(view.canvas, view.offscreen);
          view.figure.classList.toggle("a", i === state.a);
          view.figure.classList.toggle("b", i === state.b);
          view.tag.textContent = i === state.a ? "A" : i === state.b ? "B" : "";
        });
        drawAB(datas);
        readout(datas);
        labels();
        drawCurves();
      } while (drawAgain);
    })();
    try { await drawing; } finally { drawing = null; }
  }
  function drawAB(datas) {
    const [A, B] = [cells[state.a], cells[state.b]];
    const showing = $("ab-showing");
    const context = ab.getContext("2d");
    if (state.mode === "difference") {
      differenceImage(datas[A.part], A.model, datas[B.part], B.model, abOff[0].image);
      abOff[0].context.putImageData(abOff[0].image, 0, 0);
      blit(ab, abOff[0]);
      showing.textContent = `|${A.name} − ${B.name}|`;
      scaleBar($("difference-bar"), 0, state.differenceScale, (t) => inferno(t), "|Δ| linear");
      $("difference-bar").hidden = false;
      return;
    }
    $("difference-bar").hidden = true;
    const which = state.mode === "flip" && state.showB ? 1 : 0;
    copyImage(views[which ? state.b : state.a].offscreen, abOff[0]);
    blit(ab, abOff[0]);
    if (state.mode === "wipe") {
      const split = Math.round(state.wipe * ab.width);
      copyImage(views[state.b].offscreen, abOff[1]);
      context.save();
      context.beginPath();
      context.rect(split, 0, ab.width - split, ab.height);
      context.clip();
      blit(ab, abOff[1]);
      context.restore();
      context.fillStyle = "#f0b030";
      context.fillRect(split - 1, 0, 2, ab.height);
      showing.textContent = `A: ${A.name} | B: ${B.name}`;
    } else {
      showing.textContent = which ? `B: ${B.name}` : `A: ${A.name}`;
    }
    ab.dataset.showing = which ? "b" : "a";
  }
  function copyImage(from, to) {
    to.context.drawImage(from.canvas, 0, 0);
  }
  function scaleBar(canvas, low, high, colour, caption, log) {
    const context = canvas.getContext("2d");
    const w = canvas.width - 20;
    context.clearRect(0, 0, canvas.width, canvas.height);
    for (let x = 0; x < w; x++) {
      const c = colour(x / (w - 1));
      context.fillStyle = `rgb(${c[0]},${c[1]},${c[2]})`;
      context.fillRect(10 + x, 2, 1, 12);
    }
    context.fillStyle = "#ddd";
    context.font = "12px system-ui, sans-serif";
    context.textAlign = "left";
    context.fillText(log ? low.toPrecision(2) : String(low), 10, 28);
    context.textAlign = "right";
    context.fillText(log ? high.toPrecision(2) : high.toPrecision(3), 10 + w, 28);
    context.textAlign = "center";
    context.fillText(caption, 10 + w / 2, 28);
  }
  function lightOf(frame, part = 0) {
    const light = M.parts[part].lights[frame - 1];
    return light || [NaN, NaN];
  }
  function labels() {
    $("frame").textContent = state.frame;
    $("scrubber").value = state.frame;
    const [azimuth, elevation] = lightOf(state.frame);
    $("azimuth").textContent = azimuth.toFixed(1);
    $("elevation").textContent = elevation.toFixed(1);
    // Each variant's own light.
    $("first-variant").textContent = M.parts.length > 1 ? `${M.parts[0].name}: ` : "";
    $("variant-lights").textContent = M.parts.slice(1).map((part, i) => {
      const [a, e] = lightOf(state.frame, i + 1);
      return ` · ${part.name}: ${a.toFixed(1)}°, ${e.toFixed(1)}°`;
    }).join("");
    $("exposure-value").textContent = state.exposure.toFixed(1);
    $("exposure").value = state.exposure;
    $("curve").value = state.curve;
    $("play").textContent = state.playing ? "❚❚ pause" : "▶ play";
    $("a").value = state.a; $("b").value = state.b;
    $("scale-box").hidden = state.mode !== "difference";
    $("wipe").hidden = state.mode !== "wipe";
    const heat = $("heat-bar");
    heat.hidden = state.curve !== "heat";
    if (!heat.hidden) {
      const s = 2 ** state.exposure;
      scaleBar(heat, 2 ** HEAT_LOW / s, 2 ** HEAT_HIGH / s, inferno, "luminance (log scale)", true);
    }
  }
  const significant = (v) => (Number.isFinite(v) ? Number(v.toPrecision(4)).toString() : String(v));
  function readout(datas) {
    const body = $("readout").tBodies[0];
    if (!state.cursor) { body.textContent = ""; return; }
    const [x, y] = state.cursor;
    $("cursor").textContent = `pixel (${x}, ${y}), frame ${state.frame}`;
    const p = y * M.width + x;
    const rows = cells.map((cell) => {
      const data = datas[cell.part];
      const values = [0, 1, 2].map((c) => significant(linear(data, cell.model, c, p)));
      const alpha = significant(value(data, data.alpha[p]));
      return [cell.name, ...values, alpha];
    });
    if (body.rows.length !== rows.length) {
      body.textContent = "";
      rows.forEach(() => { const tr = body.insertRow(); for (let i = 0; i < 5; i++) tr.insertCell(); });
    }
    rows.forEach((row, r) => row.forEach((text, c) => { body.rows[r].cells[c].textContent = text; }));
  }

  // ---- the difference curves --------------------------------------------------
  const COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"];
  const curves = $("curves");
  const plot = { left: 62, right: 16, top: 34, bottom: 40 };
  function drawCurves() {
    const context = curves.getContext("2d");
    const metric = $("metric").value;
    const series = [];
    M.metrics.series.forEach((s) => series.push({ name: s.name, values: s[metric] }));
    const W = curves.width, H = curves.height;
    context.clearRect(0, 0, W, H);
    const x0 = plot.left, x1 = W - plot.right, y0 = H - plot.bottom, y1 = plot.top;
    const top = Math.max(1e-9, ...series.flatMap((s) => s.values.filter(Number.isFinite))) * 1.08;
    const X = (f) => x0 + ((f - 1) / Math.max(1, M.frames - 1)) * (x1 - x0);
    const Y = (v) => y0 - (v / top) * (y0 - y1);
    context.strokeStyle = "#555"; context.lineWidth = 1;
    context.strokeRect(x0, y1, x1 - x0, y0 - y1);
    context.fillStyle = "#bbb"; context.font = "12px system-ui, sans-serif";
    context.textAlign = "center";
    const ticks = Math.min(M.frames, 10);
    for (let i = 0; i < ticks; i++) {
      const f = Math.round(1 + (i * (M.frames - 1)) / Math.max(1, ticks - 1));
      context.fillText(String(f), X(f), y0 + 15);
      const [azimuth] = lightOf(f);
      context.fillText(`${azimuth.toFixed(0)}°`, X(f), y1 - 6);
    }
    context.fillText("frame", (x0 + x1) / 2, y0 + 32);
    context.fillText("light azimuth", (x0 + x1) / 2, 12);
    context.textAlign = "right";
    for (let i = 0; i <= 4; i++) {
      const v = (top / 1.08) * (i / 4);
      context.fillText(v.toPrecision(2), x0 - 6, Y(v) + 4);
    }
    series.forEach((s, i) => {
      context.strokeStyle = COLOURS[i % COLOURS.length]; context.lineWidth = 2;
      context.beginPath();
      s.values.forEach((v, f) => { if (Number.isFinite(v)) context[f ? "lineTo" : "moveTo"](X(f + 1), Y(v)); });
      context.stroke();
      context.fillStyle = COLOURS[i % COLOURS.length];
      context.textAlign = "left";
      context.fillText(s.name, x0 + 8, y1 + 16 + 15 * i);
    });
    context.strokeStyle = "#f0b030"; context.lineWidth = 1.5;
    context.beginPath(); context.moveTo(X(state.frame), y1); context.lineTo(X(state.frame), y0); context.stroke();
  }
  curves.addEventListener("click", (event) => {
    const rect = curves.getBoundingClientRect();
    const x = ((event.clientX - rect.left) * curves.width) / rect.width;
    const f = 1 + ((x - plot.left) / (curves.width - plot.left - plot.right)) * (M.frames - 1);
    go(Math.round(f));
  });
  $("metric").addEventListener("change", drawCurves);

  // ---- controls -------------------------------------------------------------
  function go(frame) {
    state.frame = Math.max(1, Math.min(M.frames, frame));
    draw();
  }
  function step(by) {
    let f = state.frame + by;
    if (f > M.frames) f = state.loop ? 1 : M.frames;
    if (f < 1) f = state.loop ? M.frames : 1;
    go(f);
  }
  let last = 0;
  function tick(now) {
    if (!state.playing) return;
    if (now - last >= 1000 / M.fps && !drawing) {
      last = now;
      if (!state.loop && state.frame === M.frames) { state.playing = false; labels(); return; }
      step(1);
    }
    requestAnimationFrame(tick);
  }
  function togglePlay() {
    state.playing = !state.playing;
    labels();
    if (state.playing) requestAnimationFrame(tick);
  }
  function setExposure(stops) {
    state.exposure = Math.round(Math.max(-12, Math.min(12, stops)) * 10) / 10;
    draw();
  }
  function reset() {
    Object.assign(state, { exposure: M.exposure, curve: M.curve, scale: fit, x: 0, y: 0 });
    draw();
  }
  $("play").addEventListener("click", togglePlay);
  $("prev").addEventListener("click", () => step(-1));
  $("next").addEventListener("click", () => step(1));
  $("loop").addEventListener("change", (e) => { state.loop = e.target.checked; });
  $("scrubber").addEventListener("input", (e) => go(Number(e.target.value)));
  $("exposure").addEventListener("input", (e) => setExposure(Number(e.target.value)));
  $("curve").addEventListener("change", (e) => { state.curve = e.target.value; draw(); });
  $("reset").addEventListener("click", reset);
  $("a").addEventListener("change", (e) => { state.a = Number(e.target.value); draw(); });
  $("b").addEventListener("change", (e) => { state.b = Number(e.target.value); draw(); });
  $("wipe").addEventListener("input", (e) => { state.wipe = Number(e.target.value); draw(); });
  $("difference-scale").addEventListener("input", (e) => {
    const v = Number(e.target.value);
    if (v > 0) { state.differenceScale = v; draw(); }
  });
  document.querySelectorAll("input[name=mode]").forEach((radio) =>
    radio.addEventListener("change", (e) => { state.mode = e.target.value; draw(); }));
  document.addEventListener("keydown", (event) => {
    if (event.target.tagName === "INPUT" && event.target.type === "number") return;
    if (event.target.tagName === "SELECT") return;
    const actions = {
      " ": togglePlay, ArrowRight: () => step(1), ArrowLeft: () => step(-1),
      f: () => { state.showB = !state.showB; if (state.mode !== "flip") state.mode = "flip"; syncMode(); draw(); },
      l: () => { state.loop = !state.loop; $("loop").checked = state.loop; },
      "0": reset, "+": () => setExposure(state.exposure + 0.5), "-": () => setExposure(state.exposure - 0.5),
    };
    const action = actions[event.key];
    if (action) { event.preventDefault(); action(); }
  });
  function syncMode() {
    document.querySelectorAll("input[name=mode]").forEach((r) => { r.checked = r.value === state.mode; });
  }

  // Zoom, pan and the cursor: one view for every picture.
  let dragging = null;
  for (const canvas of [...views.map((v) => v.canvas), ab]) {
    canvas.addEventListener("wheel", (event) => {
      event.preventDefault();
      const rect = canvas.getBoundingClientRect();
      const [cx, cy] = [event.clientX - rect.left, event.clientY - rect.top];
      const factor = event.deltaY < 0 ? 1.25 : 0.8;
      const scale = Math.max(fit * 0.5, Math.min(64, state.scale * factor));
      state.x = cx - ((cx - state.x) * scale) / state.scale;
      state.y = cy - ((cy - state.y) * scale) / state.scale;
      state.scale = scale;
      draw();
    }, { passive: false });
    canvas.addEventListener("mousedown", (event) => {
      dragging = { x: event.clientX, y: event.clientY, moved: false, shift: event.shiftKey, canvas };
    });
    canvas.addEventListener("mousemove", (event) => {
      const rect = canvas.getBoundingClientRect();
      const ix = Math.floor((event.clientX - rect.left - state.x) / state.scale);
      const iy = Math.floor((event.clientY - rect.top - state.y) / state.scale);
      if (ix >= 0 && iy >= 0 && ix < M.width && iy < M.height) {
        state.cursor = [ix, iy];
        Promise.all(M.parts.map((_, p) => frameData(p, state.frame))).then(readout);
      }
    });
  }
  window.addEventListener("mousemove", (event) => {
    if (!dragging) return;
    const [dx, dy] = [event.clientX - dragging.x, event.clientY - dragging.y];
    if (Math.abs(dx) + Math.abs(dy) > 2) dragging.moved = true;
    if (dragging.moved) {
      state.x += dx; state.y += dy;
      dragging.x = event.clientX; dragging.y = event.clientY;
      draw();
    }
  });
  window.addEventListener("mouseup", () => {
    if (dragging && !dragging.moved && dragging.canvas.dataset.cell !== undefined) {
      const i = Number(dragging.canvas.dataset.cell);
      if (dragging.shift) state.b = i; else state.a = i;
      draw();
    }
    dragging = null;
  });

  // ---- start ------------------------------------------------------------------
  document.title = `hilight · ${M.name}`;
  $("title").textContent = M.name;
  $("frames").textContent = M.frames;
  $("scrubber").max = M.frames;
  $("reference").textContent = M.metrics.reference;
  $("difference-scale").value = state.differenceScale;
  syncMode();
  $("movies").innerHTML = "";
  for (const movie of M.movies) {
    const a = document.createElement("a");
    a.href = movie; a.textContent = movie;
    $("movies").append(a, " ");
  }
  $("curves-box").hidden = M.metrics.series.length === 0;
  // The largest |Δ| shows best where the models part (the edge-lit rim).
  $("metric").value = "max_abs";
  // ꟻLIP is measured only when the timeline asks for it (output.flip).
  if (M.metrics.series.every((s) => s.flip_mean.every((v) => v === null))) {
    $("metric").querySelector("option[value=flip_mean]").remove();
  }
  $("ab-box").hidden = cells.length < 2;
  draw().then(() => {
    // Since the page began to load (the navigation's start).
    window.hilightViewer.firstFrameMs = performance.now();
    $("status").textContent = "";
    // Then every other frame, a few at a time, so that playback does not wait.
    let next = 2;
    const more = () => {
      if (next > M.frames) return Promise.resolve();
      const f = next++;
      return Promise.all(M.parts.map((_, p) => load(p, f))).then(more);
    };
    return Promise.all([more(), more(), more()]);
  }).then(() => { window.hilightViewer.loaded = true; })
    .catch((error) => { $("status").textContent = String(error); console.error(error); });
  window.hilightViewer = { state, cells, draw, loaded: false, firstFrameMs: null,
    // The display code a cell's canvas shows at picture pixel (x, y) at 1:1.
    shown(cell, x, y) { return Array.from(views[cell].offscreen.context.getImageData(x, y, 1, 1).data.slice(0, 3)); },
  };
})();
