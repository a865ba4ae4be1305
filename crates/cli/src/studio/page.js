"use strict";
const $ = (id) => document.getElementById(id);
const state = { unit: "heart", key: null, az: 30, el: 38, seq: 0, controller: null, changedAt: 0, ownText: true };
window.alankar = { lastUpdateMs: null, updates: 0, lastKey: null };

function designText() {
  const kind = $("kind").value;
  const lines = ["[piece]", `kind = "${kind}"`];
  if (kind === "bangle") {
    lines.push(`size = "${$("size").value}"`, `width_mm = ${$("width").value}`);
  } else if (kind === "ring") {
    lines.push(`size = "${$("size").value}"`, `width_mm = ${$("width").value}`);
  } else {
    lines.push(`outline = { name = "circle", size_mm = ${$("width").value} }`, "dome_mm = 2", "bail_mm = 2.5");
  }
  lines.push(`thickness_mm = ${$("thickness").value}`, `metal = "${$("metal").value}"`, "");
  const unit = `{ name = "${state.unit}", size_mm = ${$("unit_size").value} }`;
  const layout = $("layout").value;
  if (layout === "cluster") {
    lines.push("[[cluster]]", 'name = "rosette"', 'arrangement = "circular"', "count = 6",
      `radius_mm = ${(0.8 * $("unit_size").value).toFixed(2)}`, `unit = ${unit}`, "");
  }
  lines.push("[[pattern]]", layout === "cluster" ? 'cluster = "rosette"' : `unit = ${unit}`);
  if (layout === "bubbles") {
    lines.push('layout = "bubbles"', `spacing_mm = ${$("spacing").value}`);
  } else {
    lines.push('layout = "grid"', `around = ${$("around").value}`, `across = ${$("across").value}`);
  }
  const op = $("operation").value;
  lines.push(`operation = "${op}"`);
  if (op === "emboss") lines.push(`height_mm = ${$("height").value}`);
  if (op === "engrave") lines.push(`depth_mm = ${$("height").value}`);
  return lines.join("\n") + "\n";
}

function showFlat(svg) {
  const img = document.createElement("img");
  img.alt = "the pattern laid flat";
  img.src = URL.createObjectURL(svg);
  img.onload = () => URL.revokeObjectURL(img.src);
  $("flat").replaceChildren(img);
}

function showError(message) { $("error").textContent = message || ""; }

async function post(path, body, signal) {
  const r = await fetch(path, { method: "POST", headers: { "Content-Type": "application/json" },
                                body: JSON.stringify(body), signal });
  if (!r.ok) {
    let message = `${r.status}`;
    try { message = (await r.json()).error; } catch (e) {}
    throw new Error(message);
  }
  return r;
}

function drawView() {
  if (!state.key) return;
  const img = $("view");
  const started = state.changedAt;
  const key = state.key;
  img.onload = () => {
    if (started && key === state.key) {
      window.alankar.lastUpdateMs = performance.now() - started;
      window.alankar.updates += 1;
      window.alankar.lastKey = key;
      state.changedAt = 0;
    }
  };
  img.src = `/api/view/${key}?az=${state.az.toFixed(1)}&el=${state.el.toFixed(1)}&size=512`;
}

function showReport(r, ms) {
  const rows = [
    ["piece", r.piece], ["metal", r.metal], ["weight", `${r.weight_g.toFixed(2)} g`],
    ["volume", `${r.volume_mm3.toFixed(1)} mm³`],
    ["size", r.size_mm.map((x) => x.toFixed(2)).join(" × ") + " mm"],
    ["inner Ø", r.inner_diameter_mm > 0 ? `${r.inner_diameter_mm.toFixed(3)} mm` : "—"],
    ["triangles", r.triangles], ["motifs", r.features.placed],
    ["valid solid", r.checks.manifold && r.checks.self_intersections === 0 ? "yes" : "NO"],
  ];
  for (const k of Object.keys(r.weight_g_by_metal)) {
    if (["24k", "18k-yellow", "silver-925", "platinum-950"].includes(k)) rows.push([`in ${k}`, `${r.weight_g_by_metal[k].toFixed(2)} g`]);
  }
  for (const w of r.warnings) rows.push(["warning", w]);
  $("report").innerHTML = "";
  for (const [k, v] of rows) {
    const tr = document.createElement("tr");
    const a = document.createElement("td"); a.textContent = k;
    const b = document.createElement("td"); b.textContent = v;
    tr.append(a, b); $("report").append(tr);
  }
  $("status").textContent = `built ${r.triangles} triangles in ${ms.toFixed(0)} ms (preview tolerance)`;
}

async function rebuild(text) {
  if (state.controller) state.controller.abort();
  const controller = new AbortController();
  state.controller = controller;
  const seq = ++state.seq;
  const began = performance.now();
  $("status").textContent = "building…";
  clearInterval(state.ticker);
  state.ticker = setInterval(() => {
    if (seq === state.seq) $("status").textContent = `building… ${((performance.now() - began) / 1000).toFixed(1)} s`;
  }, 250);
  try {
    const r = await post("/api/build", { design: text, preview: true }, controller.signal);
    const answer = await r.json();
    if (seq !== state.seq) return;
    clearInterval(state.ticker);
    showError("");
    state.key = answer.key;
    if (state.lastKind !== $("kind").value) { state.az = answer.view.az; state.el = answer.view.el; state.lastKind = $("kind").value; }
    showReport(answer.report, answer.ms);
    drawView();
    const flat = await post("/api/flat", { design: text }, controller.signal);
    if (seq === state.seq) showFlat(await flat.blob());
  } catch (e) {
    if (e.name === "AbortError") return;
    if (seq === state.seq) clearInterval(state.ticker);
    if (seq === state.seq) { showError(e.message); $("status").textContent = "not built"; state.changedAt = 0; }
  }
}

function edited() {
  state.changedAt = performance.now();
  const text = designText();
  $("design").value = text;
  rebuild(text);
}

function fillSizes(meta) {
  const kind = $("kind").value;
  const sel = $("size");
  sel.innerHTML = "";
  const list = kind === "bangle" ? meta.bangle_sizes : kind === "ring" ? meta.ring_sizes : ["—"];
  for (const s of list) {
    const o = document.createElement("option");
    if (typeof s === "string") { o.textContent = s; } else { o.value = s.size; o.textContent = `${s.size} (Ø ${s.inner_mm.toFixed(1)} mm)`; }
    sel.append(o);
  }
  if (kind === "bangle") { sel.value = "2-6"; $("width").value = 12; $("thickness").value = 1.6; $("unit_size").value = 3; $("around").value = 24; $("across").value = 2; }
  if (kind === "ring") { sel.value = "US 7"; $("width").value = 6; $("thickness").value = 1.6; $("unit_size").value = 1.5; $("around").value = 16; $("across").value = 1; }
  if (kind === "pendant") { $("width").value = 30; $("thickness").value = 1.2; $("unit_size").value = 2.4; $("layout").value = "bubbles"; $("spacing").value = 3; }
  sel.disabled = kind === "pendant";
}

async function start() {
  const meta = await (await fetch("/api/meta")).json();
  for (const m of meta.metals) { const o = document.createElement("option"); o.value = m.key; o.textContent = m.name; $("metal").append(o); }
  $("metal").value = "22k";
  for (const u of meta.units) {
    const b = document.createElement("button");
    b.title = `${u.name} — ${u.looks} (${u.symmetry})`;
    b.dataset.unit = u.name;
    const img = document.createElement("img"); img.src = `/api/unit/${u.name}`; img.alt = u.name;
    b.append(img);
    if (u.name === state.unit) b.classList.add("chosen");
    b.onclick = () => {
      state.unit = u.name;
      for (const x of $("units").children) x.classList.toggle("chosen", x.dataset.unit === u.name);
      edited();
    };
    $("units").append(b);
  }
  fillSizes(meta);
  $("kind").onchange = () => { fillSizes(meta); edited(); };
  for (const id of ["size", "width", "thickness", "metal", "unit_size", "layout", "around", "across", "spacing", "operation", "height"]) {
    $(id).addEventListener("change", edited);
  }
  $("apply").onclick = () => { state.changedAt = performance.now(); rebuild($("design").value); };
  $("open").onchange = async (e) => {
    const f = e.target.files[0]; if (!f) return;
    $("design").value = await f.text();
    state.changedAt = performance.now();
    rebuild($("design").value);
  };
  for (const b of document.querySelectorAll("button[data-format]")) {
    b.onclick = async () => {
      try {
        const r = await post("/api/download", { design: $("design").value, format: b.dataset.format, name: "alankar-design" });
        const blob = await r.blob();
        const a = document.createElement("a");
        a.href = URL.createObjectURL(blob);
        a.download = `alankar-design.${b.dataset.format}`;
        document.body.append(a); a.click(); a.remove();
        showError("");
      } catch (e) { showError(e.message); }
    };
  }
  $("vary").onclick = async () => {
    $("gallery").textContent = "making variations…";
    try {
      const r = await post("/api/gallery", { design: $("design").value, count: 6, seed: Math.floor(Math.random() * 1000) });
      const g = await r.json();
      $("gallery").innerHTML = "";
      for (const v of g.variations) {
        const fig = document.createElement("figure");
        const img = document.createElement("img"); img.src = `/api/view/${v.key}?size=200`;
        const cap = document.createElement("figcaption"); cap.textContent = v.changes.join(", ");
        fig.append(img, cap);
        fig.onclick = () => { $("design").value = v.design; state.changedAt = performance.now(); rebuild(v.design); };
        $("gallery").append(fig);
      }
    } catch (e) { $("gallery").textContent = ""; showError(e.message); }
  };
  // Turning the piece: drag the view.
  let drag = null;
  const view = $("view");
  view.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY, az: state.az, el: state.el }; view.setPointerCapture(e.pointerId); });
  view.addEventListener("pointermove", (e) => {
    if (!drag) return;
    state.az = drag.az - (e.clientX - drag.x) * 0.5;
    state.el = Math.max(-89, Math.min(89, drag.el + (e.clientY - drag.y) * 0.5));
    if (!state.pending) { state.pending = true; requestAnimationFrame(() => { state.pending = false; drawView(); }); }
  });
  view.addEventListener("pointerup", () => { drag = null; });
  edited();
}
start();
