"use strict";
// The studio's page. The design is held as the JSON of its TOML (`S.model`); every control
// edits one key of it and leaves the rest as written, so a design the controls cannot show
// in full (a jhumka's profile, a NURBS net, a curve layout) is kept, never overwritten.
// Each change is undoable, rebuilds the preview and redraws it.

const $ = (id) => document.getElementById(id);
const S = {
  meta: null, examples: [], parsed: {},
  model: null, text: "", sketches: {}, chosen: 0,
  history: [], future: [],
  key: null, bbox: null, view: { az: 30, el: 38, zoom: 1, pan: [0, 0] }, viewKind: null,
  seq: 0, controller: null, changedAt: 0, lines: [],
};
window.alankar = { lastUpdateMs: null, updates: 0, lastKey: null, builds: 0, failures: 0, fileMode: [], state: S };

const KINDS = [
  ["bangle", "bangle"], ["kada", "kada"], ["ring", "ring"], ["pendant", "pendant"],
  ["tikka", "maang tikka"], ["jhumka", "earring: jhumka"], ["stud", "earring: stud"],
  ["plate", "plate (necklace segment)"], ["revolved", "revolved (your own profile)"], ["nurbs", "NURBS panel"],
];
// Each kind starts from a bundled design that builds cleanly.
const KIND_EXAMPLE = {
  bangle: "bangle-hearts", kada: "kada-round-jau", ring: "ring-us7-jau", pendant: "pendant-lotus",
  tikka: "tikka-bund", jhumka: "earring-jhumka-bubbles", stud: "earring-stud-rosette",
  plate: "plate-necklace-segment", revolved: "revolved-vase-bead", nurbs: "bajuband-nurbs-panel",
};
const HELP = {
  kind: "What the piece is: a band (bangle, kada, ring), a plate (pendant, tikka, stud, necklace segment) or a bell (jhumka)",
  size: "The size from the chart; the inner diameter (the bore) in mm is beside each",
  inner_diameter_mm: "The inner diameter (the bore) in mm, instead of a chart size",
  width_mm: "Width of the band along the wrist or finger, mm",
  thickness_mm: "Thickness of the metal wall, mm",
  section: "The band's cross-section: flat, comfort (rounded inside), D or round",
  metal: "The alloy: sets the weight, the colour and the casting limits",
  top_mm: "A raised top: how far the crown stands above the band, mm (empty for none)",
  top_width_mm: "The raised top's width round the band at half its rise, mm",
  outline: "The plate's outline: one of the units",
  outline_size: "The outline's size, mm",
  dome_mm: "How far the face rises at its centre above the rim, mm",
  bail_mm: "The loop's inner diameter, mm (0 for none)",
  height_mm_plate: "The plate's height, mm",
  motif: "What the pattern repeats: a unit, beads, stones in a setting, or a rosette (a cluster of units)",
  cut: "The stone's cut: faceted (round, oval, princess, …), a cabochon, or flat (kundan, polki)",
  stone_mm: "The stone's girdle width, mm (0.5 to 40)",
  material: "What the stone is (its colour and its weight in carats)",
  setting: "How the metal holds the stone: a bezel's collar, prongs, a kundan's cup, sunk flush, pavé beads or a channel's rails",
  unit: "The unit (motif); the tiles below pick it too",
  unit_size: "The unit's size, mm (its height)",
  layout: "How copies are placed: a grid round and across, bubbles packed on the face, a circle, or along a curve",
  around: "Grid: copies round the piece",
  across: "Grid: rows across the piece",
  stagger: "Grid: every other row shifted half a pitch",
  spacing_mm: "Bubbles: centre-to-centre spacing; curve: spacing along it, mm",
  count: "Circle or curve: how many copies",
  radius_mm: "Circle: its radius, mm",
  operation: "Emboss raises the motif, engrave cuts it in, pierce cuts it through",
  height: "Emboss: how high the motif stands; engrave: how deep it is cut, mm",
  bead: "Each bead's diameter, mm (0.3 to 10): a ball set on the face, joined once every cut is made",
  seat: "How deep each bead sits in the face, a share of its diameter (0.2 to 0.5)",
  section: "The wire's section: round, half-round (flat side down), square, or a rope of strands twisted together",
  wire: "The wire's width across, mm (0.2 to 5): laid on the face along the whole curve (a border) or drawn as a figure at each copy",
  lay: "A rope's lay: the length along it in which each strand makes a whole turn, mm (1 to 20 times its width)",
  rotate_deg: "Every copy turned by this many degrees",
  taper_deg: "A draft on the motif's walls, degrees (0 to 30), for the mould",
  rows: "Rows of units in the cluster",
  columns: "Columns of units in the cluster",
  centre: "The unit at the rosette's centre, a stone in its setting, or none",
};
// The keys the controls show; any other is kept as written and listed.
const SHOWN = {
  band: ["kind", "size", "inner_diameter_mm", "width_mm", "thickness_mm", "section", "metal"],
  ring: ["kind", "size", "inner_diameter_mm", "width_mm", "thickness_mm", "metal", "top_mm", "top_width_mm"],
  pendant: ["kind", "outline", "thickness_mm", "dome_mm", "bail_mm", "metal"],
  jhumka: ["kind", "style", "thickness_mm", "bail_mm", "metal"],
  stud: ["kind", "style", "outline", "thickness_mm", "dome_mm", "metal"],
  plate: ["kind", "width_mm", "height_mm", "thickness_mm", "dome_mm", "bail_mm", "metal"],
  revolved: ["kind", "thickness_mm", "bail_mm", "metal"],
  nurbs: ["kind", "thickness_mm", "metal"],
};
const PATTERN_SHOWN = ["unit", "cluster", "element", "stone", "setting", "layout", "around", "across", "stagger", "spacing_mm", "count", "radius_mm",
  "operation", "height_mm", "depth_mm", "rotate_deg", "taper_deg"];

// ---------------------------------------------------------------- the model

const isTable = (v) => v !== null && typeof v === "object" && !Array.isArray(v);
const clone = (v) => JSON.parse(JSON.stringify(v));
const pathOf = (p) => (Array.isArray(p) ? p : String(p).split(".").map((k) => (/^\d+$/.test(k) ? Number(k) : k)));

function getAt(path) {
  let v = S.model;
  for (const k of pathOf(path)) { if (v == null) return undefined; v = v[k]; }
  return v;
}

function setAt(path, value) {
  const keys = pathOf(path);
  let v = S.model;
  for (const k of keys.slice(0, -1)) {
    if (v[k] == null) v[k] = {};
    v = v[k];
  }
  const last = keys[keys.length - 1];
  if (value === undefined || value === "" || (typeof value === "number" && !Number.isFinite(value))) delete v[last];
  else v[last] = value;
}

function kindOf(piece) {
  if (!piece) return "bangle";
  if (piece.kind === "earring" || piece.kind === "jhumka") return piece.style === "stud" ? "stud" : "jhumka";
  if (piece.kind === "necklace-segment") return "plate";
  return piece.kind;
}

function familyOf(kind) {
  if (kind === "bangle" || kind === "kada") return "band";
  if (kind === "tikka") return "pendant";
  return kind;
}

// TOML as the design file has it: [piece], [build], then each [[sketch]], [[cluster]],
// [[pattern]]; nested values inline. `S.lines` says which key each line holds, so a
// parse error's line names its field.
const tomlKey = (k) => (/^[A-Za-z0-9_-]+$/.test(k) ? k : JSON.stringify(k));

// The order keys are written in, as the bundled designs have them; others follow.
const PIECE_ORDER = ["kind", "style", "size", "inner_diameter_mm", "outline", "profile_mm", "control_mm", "weights",
  "degree", "width_mm", "height_mm", "thickness_mm", "section", "edge_mm", "comfort_mm", "top_mm", "top_width_mm",
  "dome_mm", "bail_mm", "metal"];
const KEY_ORDER = ["kind", "name", "file", "size_mm", "arrangement", "count", "rows", "columns", "pitch_mm", "stagger",
  "mirror_columns", "radius_mm", "unit", "units", "cluster", "centre", "ring", "layout", "curve", "around", "across",
  "margin_mm", "pitch_around_mm", "pitch_across_mm", "shift_around", "centre_mm", "start_deg", "face", "spacing_mm",
  "orient", "bubble_field", "min_mm", "seed", "operation", "height_mm", "depth_mm", "rotate_deg", "taper_deg", "off_edge",
  "tolerance_mm"];
const ordered = (t, order = KEY_ORDER) => Object.entries(t).sort(([a], [b]) => {
  const i = order.indexOf(a), j = order.indexOf(b);
  return (i < 0 ? 1e9 : i) - (j < 0 ? 1e9 : j);
});

function tomlValue(v) {
  if (typeof v === "string") return JSON.stringify(v);
  if (typeof v === "boolean") return v ? "true" : "false";
  if (typeof v === "number") return String(v);
  if (Array.isArray(v)) return "[" + v.map(tomlValue).join(", ") + "]";
  if (isTable(v)) return "{ " + ordered(v).map(([k, x]) => `${tomlKey(k)} = ${tomlValue(x)}`).join(", ") + " }";
  return JSON.stringify(String(v));
}

function toToml(model) {
  const out = [], lines = [];
  const put = (text, path) => { out.push(text); lines.push(path); };
  const order = ["piece", "build", "sketch", "cluster", "pattern"];
  const keys = [...order.filter((k) => k in model), ...Object.keys(model).filter((k) => !order.includes(k))];
  for (const k of keys) {
    const v = model[k];
    if (!isTable(v) && !(Array.isArray(v) && v.length && v.every(isTable))) put(`${tomlKey(k)} = ${tomlValue(v)}`, k);
  }
  for (const k of keys) {
    const v = model[k];
    const table = (header, t, path) => {
      put(header, path);
      for (const [key, x] of ordered(t, path === "piece" ? PIECE_ORDER : KEY_ORDER)) put(`${tomlKey(key)} = ${tomlValue(x)}`, `${path}.${key}`);
      put("", "");
    };
    if (isTable(v) && Object.keys(v).length) table(`[${tomlKey(k)}]`, v, k);
    else if (Array.isArray(v) && v.length && v.every(isTable)) v.forEach((t, i) => table(`[[${tomlKey(k)}]]`, t, `${k}.${i}`));
  }
  S.lines = lines;
  return out.join("\n");
}

async function parseText(text) {
  const r = await post("/api/parse", { design: text });
  return (await r.json()).model;
}

async function exampleModel(name) {
  if (!S.parsed[name]) {
    const ex = S.examples.find((e) => e.name === name);
    S.parsed[name] = { model: await parseText(ex.design), sketches: ex.sketches };
  }
  return clone(S.parsed[name]);
}

// ---------------------------------------------------------------- history

const snap = () => JSON.stringify({ model: S.model, sketches: S.sketches, chosen: S.chosen, text: S.text });

function restore(s) {
  const v = JSON.parse(s);
  S.model = v.model; S.sketches = v.sketches; S.chosen = v.chosen; S.text = v.text;
}

function showHistory() {
  $("undo").disabled = S.history.length === 0;
  $("redo").disabled = S.future.length === 0;
  window.alankar.history = S.history.length;
}

// Applies `edit` to the model as one undoable step, then shows and rebuilds it; the
// design file becomes `text` if given (an opened file, comments and all), else the model
// written out.
function change(edit, structural, text) {
  const before = snap();
  const was = JSON.stringify([S.model, S.sketches]);
  edit();
  if (JSON.stringify([S.model, S.sketches]) === was && text === undefined) {
    if (structural) renderControls();
    return;
  }
  S.text = text === undefined ? toToml(S.model) : text;
  if (text !== undefined) S.lines = [];
  S.history.push(before);
  if (S.history.length > 200) S.history.shift();
  S.future = [];
  refresh(structural);
}

function refresh(structural) {
  showHistory();
  if (structural) renderControls(); else syncControls();
  $("design").value = S.text;
  showSketches();
  S.changedAt = performance.now();
  rebuild();
}

function undo() {
  if (!S.history.length) return;
  S.future.push(snap());
  restore(S.history.pop());
  refresh(true);
}

function redo() {
  if (!S.future.length) return;
  S.history.push(snap());
  restore(S.future.pop());
  refresh(true);
}

// ---------------------------------------------------------------- controls

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "text") e.textContent = v;
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else if (v !== undefined && v !== null && v !== false) e.setAttribute(k, v === true ? "" : v);
  }
  for (const c of children) if (c) e.append(c);
  return e;
}

const idOf = (path) => "f-" + String(path).replaceAll(".", "-");

// A labelled control for the key at `path`. opts: type (number, int, text, select,
// check), options [[value, text]], help, applies (false disables it), read (model →
// shown value), write (shown value → model edit), structural.
function field(parent, label, path, opts = {}) {
  const type = opts.type || "number";
  let input;
  if (type === "select") {
    input = el("select");
    for (const [value, text] of opts.options) input.append(el("option", { value, text }));
  } else if (type === "check") {
    input = el("input", { type: "checkbox" });
  } else {
    input = el("input", { type: type === "text" ? "text" : "number", step: opts.step || (type === "int" ? 1 : "any") });
  }
  input.id = idOf(opts.id || path);
  input.dataset.key = opts.id || path;
  const read = opts.read || (() => getAt(path));
  const show = () => {
    const v = read();
    if (type === "check") input.checked = !!v;
    else if (type === "select") {
      const s = v === undefined ? "" : String(v);
      if (s && ![...input.options].some((o) => o.value === s)) input.append(el("option", { value: s, text: s }));
      input.value = s;
    } else input.value = v === undefined ? "" : v;
  };
  show();
  input.addEventListener("change", () => {
    let v;
    if (type === "check") v = input.checked || undefined;
    else if (type === "number" || type === "int") v = input.value === "" ? undefined : Number(input.value);
    else v = input.value;
    change(() => (opts.write ? opts.write(v) : setAt(path, v)), !!opts.structural);
  });
  const applies = opts.applies === undefined ? true : opts.applies;
  input.disabled = !applies;
  input._sync = () => { show(); if (opts.appliesNow) input.disabled = !opts.appliesNow(); };
  const lab = el("label", { title: opts.help || HELP[path.split(".").pop()] || "", class: applies ? "" : "disabled" }, label, input);
  parent.append(lab);
  return input;
}

function syncControls() {
  for (const i of document.querySelectorAll("#controls [data-key]")) if (i._sync) i._sync();
  for (const l of document.querySelectorAll("#controls label")) {
    const i = l.querySelector("[data-key]");
    if (i) l.classList.toggle("disabled", i.disabled);
  }
}

function unitOptions(withNone) {
  const names = S.meta.units.map((u) => [u.name, u.name]);
  for (const s of S.model.sketch || []) names.push([s.name, `${s.name} (sketch)`]);
  return withNone ? [["", "none"], ...names] : names;
}

function keptNote(parent, table, shown, what) {
  const kept = Object.keys(table || {}).filter((k) => !shown.includes(k));
  if (!kept.length) return [];
  const words = kept.map((k) => `${k} = ${tomlValue(table[k]).slice(0, 60)}`);
  parent.append(el("div", { class: "kept-keys", text: `kept as written: ${words.join("; ")}` }));
  return kept.map((k) => `${what} ${k}`);
}

function sizeOptions(list) {
  return list.map((s) => [s.size, `${s.size} — Ø ${s.inner_mm.toFixed(2)} mm`]);
}

function ringSystem(size) {
  const m = /^\s*(US|UK|IN|ISO)\b/i.exec(size || "");
  return m ? m[1].toUpperCase() : "US";
}

function renderPiece(kept) {
  const box = $("piece");
  box.replaceChildren(el("legend", { text: "Piece" }));
  const p = S.model.piece || {};
  const kind = kindOf(p);
  const family = familyOf(kind);
  box.classList.toggle("kept", family === "revolved" || family === "nurbs");
  field(box, "kind", "piece.kind", {
    type: "select", options: KINDS, read: () => kind, help: HELP.kind,
    write: () => {}, structural: true,
  }).addEventListener("change", (e) => newKind(e.target.value));
  if (family === "band" || family === "ring") {
    const usesMm = p.inner_diameter_mm !== undefined && p.size === undefined;
    let chart = S.meta.bangle_sizes;
    if (family === "ring") {
      const system = ringSystem(p.size);
      field(box, "size chart", "piece.size", {
        id: "piece.size_chart", type: "select", options: Object.keys(S.meta.ring_charts).map((k) => [k, k]),
        read: () => system, help: "The ring size chart: US, UK, Indian or ISO (inner circumference)",
        structural: true,
        write: (v) => {
          const bore = boreOf(p);
          const near = S.meta.ring_charts[v].reduce((a, b) => (Math.abs(b.inner_mm - bore) < Math.abs(a.inner_mm - bore) ? b : a));
          setAt("piece.size", near.size); setAt("piece.inner_diameter_mm", undefined);
        },
      });
      chart = S.meta.ring_charts[system];
    }
    field(box, "size", "piece.size", {
      type: "select", options: [...sizeOptions(chart), ["mm", "inner Ø in mm…"]], structural: true,
      read: () => (usesMm ? "mm" : p.size),
      write: (v) => {
        if (v === "mm") { setAt("piece.inner_diameter_mm", Number(boreOf(p).toFixed(2))); setAt("piece.size", undefined); }
        else { setAt("piece.size", v); setAt("piece.inner_diameter_mm", undefined); }
      },
    });
    if (usesMm) field(box, "inner Ø mm", "piece.inner_diameter_mm", { step: 0.1 });
    field(box, "width mm", "piece.width_mm", { step: 0.5 });
    field(box, "thickness mm", "piece.thickness_mm", { step: 0.1 });
    if (family === "band") {
      field(box, "section", "piece.section", {
        type: "select", options: [["flat", "flat"], ["comfort", "comfort"], ["d", "D"], ["round", "round"]],
        read: () => p.section || "flat", write: (v) => setAt("piece.section", v === "flat" ? undefined : v),
      });
    } else {
      field(box, "raised top mm", "piece.top_mm", { step: 0.1 });
      field(box, "top width mm", "piece.top_width_mm", {
        step: 0.5, applies: !!p.top_mm, appliesNow: () => !!getAt("piece.top_mm"),
      });
    }
  } else if (family === "pendant" || family === "stud") {
    field(box, "outline", "piece.outline.name", { type: "select", options: unitOptions(false), help: HELP.outline });
    field(box, "outline mm", "piece.outline.size_mm", { step: 0.5, help: HELP.outline_size });
    field(box, "thickness mm", "piece.thickness_mm", { step: 0.1 });
    field(box, "dome mm", "piece.dome_mm", { step: 0.1 });
    if (family === "pendant") field(box, "bail Ø mm", "piece.bail_mm", { step: 0.1 });
  } else if (family === "plate") {
    field(box, "width mm", "piece.width_mm", { step: 0.5 });
    field(box, "height mm", "piece.height_mm", { step: 0.5, help: HELP.height_mm_plate });
    field(box, "thickness mm", "piece.thickness_mm", { step: 0.1 });
    field(box, "dome mm", "piece.dome_mm", { step: 0.1 });
    field(box, "bail Ø mm", "piece.bail_mm", { step: 0.1 });
  } else {
    field(box, "thickness mm", "piece.thickness_mm", { step: 0.1 });
    if (family !== "nurbs") field(box, "loop Ø mm", "piece.bail_mm", { step: 0.1 });
    if (family === "jhumka" && !p.profile_mm) box.append(el("div", { class: "kept-keys", text: "the standard bell (give profile_mm in the file for your own)" }));
  }
  field(box, "metal", "piece.metal", {
    type: "select", options: S.meta.metals.map((m) => [m.key, m.name]), read: () => p.metal || "22k",
  });
  kept.push(...keptNote(box, p, SHOWN[family] || [], "the piece's"));
}

// The bore a size stands for, mm (what the chart says, else the given diameter).
function boreOf(p) {
  const all = [...S.meta.bangle_sizes, ...Object.values(S.meta.ring_charts).flat()];
  const hit = all.find((s) => s.size === p.size);
  return hit ? hit.inner_mm : p.inner_diameter_mm || 17.3;
}

async function newKind(kind) {
  const ex = await exampleModel(KIND_EXAMPLE[kind]);
  const metal = S.model.piece && S.model.piece.metal;
  change(() => {
    S.model = ex.model; S.sketches = ex.sketches; S.chosen = 0;
    if (metal) S.model.piece.metal = metal;
    $("name").value = KIND_EXAMPLE[kind];
  }, true);
}

function renderClusters(kept) {
  const box = $("clusters");
  box.replaceChildren();
  (S.model.cluster || []).forEach((c, i) => {
    const at = `cluster.${i}`;
    const circular = c.arrangement === "circular";
    const used = (S.model.pattern || []).some((p) => p.cluster === c.name);
    const fs = el("fieldset", {}, el("legend", { text: `${circular ? "Rosette" : "Cluster"} “${c.name}”` },
      used ? null : el("button", { text: "remove", title: "Remove this cluster (no pattern uses it)", onclick: () => change(() => S.model.cluster.splice(i, 1), true) })));
    if (circular) {
      field(fs, "units round", `${at}.count`, { type: "int", help: "How many units stand in the ring" });
      field(fs, "radius mm", `${at}.radius_mm`, { step: 0.1, help: "The ring's radius, mm" });
    } else {
      field(fs, "rows", `${at}.rows`, { type: "int" });
      field(fs, "columns", `${at}.columns`, { type: "int" });
    }
    if (c.unit && c.unit.stone) {
      stoneFields(fs, `${at}.unit`, c.unit);
    } else if (c.unit) {
      field(fs, "unit", `${at}.unit.name`, { type: "select", options: unitOptions(false) });
      field(fs, "unit mm", `${at}.unit.size_mm`, { step: 0.1, help: HELP.unit_size });
    }
    if (circular) {
      field(fs, "centre", `${at}.centre.name`, {
        type: "select", options: [...unitOptions(true), ["stone", "a stone"]],
        read: () => (c.centre ? (c.centre.stone ? "stone" : c.centre.name) : ""),
        write: (v) => setAt(`${at}.centre`, v === "stone"
          ? { stone: { cut: "kundan", size_mm: 3 }, setting: { kind: "kundan" } }
          : v ? { name: v, size_mm: (c.centre && c.centre.size_mm) || 1.2 } : undefined),
        structural: true, help: HELP.centre,
      });
      if (c.centre && c.centre.stone) stoneFields(fs, `${at}.centre`, c.centre);
      else if (c.centre) field(fs, "centre mm", `${at}.centre.size_mm`, { step: 0.1 });
    }
    const shown = circular ? ["name", "arrangement", "count", "radius_mm", "unit", "centre"] : ["name", "arrangement", "rows", "columns", "unit"];
    kept.push(...keptNote(fs, c, shown, `cluster “${c.name}”'s`));
    box.append(fs);
  });
}

function renderPatterns(kept) {
  const box = $("patterns");
  box.replaceChildren();
  const patterns = S.model.pattern || [];
  if (S.chosen >= patterns.length) S.chosen = Math.max(0, patterns.length - 1);
  patterns.forEach((p, i) => {
    const at = `pattern.${i}`;
    const fs = el("fieldset", { class: i === S.chosen ? "chosen" : "", "data-pattern": i },
      el("legend", { text: `Pattern ${i + 1}` },
        el("button", { text: "remove", title: "Remove this pattern", onclick: (e) => { e.stopPropagation(); change(() => { S.model.pattern.splice(i, 1); }, true); } })));
    fs.addEventListener("click", () => {
      if (S.chosen === i) return;
      S.chosen = i;
      for (const f of box.children) f.classList.toggle("chosen", Number(f.dataset.pattern) === i);
      markTiles();
    });
    const clusters = (S.model.cluster || []).map((c) => [`cluster:${c.name}`, `rosette “${c.name}”`]);
    const bead = !!(p.element && p.element.bead), stone = !!p.stone, wire = !!(p.element && p.element.wire);
    field(fs, "motif", `${at}.motif`, {
      id: `${at}.motif`, type: "select", options: [["unit", "a unit"], ["bead", "beads"], ["wire", "wire"], ["stone", "stones"], ...clusters], structural: true,
      read: () => (bead ? "bead" : wire ? "wire" : stone ? "stone" : p.cluster ? `cluster:${p.cluster}` : "unit"), help: HELP.motif,
      write: (v) => newMotif(i, v),
    });
    if (stone) {
      stoneFields(fs, at, p);
    } else if (bead) {
      field(fs, "bead mm", `${at}.element.bead.diameter_mm`, { step: 0.1, help: HELP.bead });
      field(fs, "seat", `${at}.element.bead.seat`, { step: 0.05, help: HELP.seat });
    } else if (wire) {
      field(fs, "section", `${at}.element.wire.section`, {
        type: "select", options: [["rope", "rope"], ["round", "round"], ["half-round", "half-round"], ["square", "square"]],
        structural: true, help: HELP.section,
        write: (v) => {
          const w = p.element.wire;
          w.section = v;
          if (v === "rope") w.pitch_mm = Number((3 * w.diameter_mm).toFixed(2));
          else { delete w.pitch_mm; delete w.strands; }
        },
      });
      field(fs, "wire mm", `${at}.element.wire.diameter_mm`, { step: 0.1, help: HELP.wire });
      field(fs, "lay mm", `${at}.element.wire.pitch_mm`, { step: 0.1, help: HELP.lay, applies: p.element.wire.section === "rope" });
    } else if (!p.cluster) {
      field(fs, "unit", `${at}.unit.name`, { type: "select", options: unitOptions(false), help: HELP.unit,
        write: (v) => { setAt(`${at}.unit.name`, v); markTiles(); } });
      field(fs, "unit mm", `${at}.unit.size_mm`, { step: 0.1, help: HELP.unit_size });
    }
    const layout = p.layout || "grid";
    field(fs, "layout", `${at}.layout`, {
      type: "select", options: [["grid", "grid"], ["bubbles", "bubbles"], ["circular", "circle"], ["curve", "curve"]],
      structural: true, write: (v) => newLayout(i, v),
    });
    const grid = layout === "grid", bubbles = layout === "bubbles", circle = layout === "circular", curve = layout === "curve";
    field(fs, "around", `${at}.around`, { type: "int", applies: grid });
    field(fs, "across", `${at}.across`, { type: "int", applies: grid });
    field(fs, "stagger rows", `${at}.stagger`, { type: "check", applies: grid });
    // A wire runs the whole curve: no count or spacing along it.
    field(fs, "spacing mm", `${at}.spacing_mm`, { step: 0.1, applies: bubbles || (curve && !wire) });
    field(fs, "count", `${at}.count`, { type: "int", applies: circle || (curve && !wire) });
    field(fs, "radius mm", `${at}.radius_mm`, { step: 0.1, applies: circle });
    if (!bead && !stone && !wire) {
      const op = p.operation || "emboss";
      field(fs, "operation", `${at}.operation`, {
        type: "select", options: [["emboss", "emboss (raise)"], ["engrave", "engrave (cut in)"], ["pierce", "pierce (cut through)"]],
        structural: true, write: (v) => newOperation(i, v),
      });
      const depthKey = op === "engrave" ? "depth_mm" : "height_mm";
      field(fs, op === "engrave" ? "depth mm" : "height mm", `${at}.${depthKey}`, {
        id: `${at}.height`, step: 0.05, applies: op !== "pierce", help: HELP.height,
      });
    }
    field(fs, "rotate °", `${at}.rotate_deg`, { step: 5 });
    if (!bead && !stone && !wire) field(fs, "taper °", `${at}.taper_deg`, { step: 1 });
    kept.push(...keptNote(fs, p, PATTERN_SHOWN, `pattern ${i + 1}'s`));
    box.append(fs);
  });
}

function newLayout(i, layout) {
  const p = S.model.pattern[i];
  const stone = p.stone && (p.stone.size_mm || (p.stone.unit && p.stone.unit.size_mm));
  const wire = p.element && p.element.wire;
  const size = (p.unit && p.unit.size_mm) || stone || (wire && 1.2) || 3;
  for (const k of ["around", "across", "stagger", "spacing_mm", "count", "radius_mm", "curve", "centre_mm",
    "bubble_field", "min_mm", "seed", "orient", "start_deg", "face", "pitch_around_mm", "pitch_across_mm", "shift_around", "margin_mm"]) delete p[k];
  p.layout = layout;
  if (layout === "grid") { p.around = 24; p.across = 1; }
  if (layout === "bubbles") p.spacing_mm = Number((1.3 * size).toFixed(2));
  if (layout === "circular") { p.count = 8; p.radius_mm = Number((1.5 * size).toFixed(2)); }
  if (layout === "curve") {
    // A border: along a band's lower edge, or round a pendant's, plate's or stud's outline.
    const outlined = ["pendant", "stud", "plate", "nurbs"].includes(familyOf(kindOf(S.model.piece)));
    p.curve = outlined ? { kind: "border", offset_mm: Number((0.8 * size).toFixed(2)) }
      : { kind: "border", edge: "lower", offset_mm: Number((0.8 * size).toFixed(2)) };
    if (!wire) p.spacing_mm = Number((1.2 * size).toFixed(2));
  }
  // A wire follows a curve's whole length; laid by any other layout it draws a scroll at
  // each copy.
  if (wire && layout === "curve") delete wire.figure;
  else if (wire) wire.figure = { kind: "scroll", size_mm: 4, turns: 1.25 };
}

// The settings that hold a cut: a flat stone (kundan, polki) in a bezel or a kundan's
// cup; a faceted or domed one in a bezel, prongs, flush, pavé or a channel.
function settingsFor(cut) {
  const c = S.meta.cuts.find((x) => x.name === cut);
  if (c && c.flat) return [["kundan", "kundan cup"], ["bezel", "bezel"]];
  return [["bezel", "bezel"], ["prongs", "prongs"], ["flush", "flush"], ["pave", "pavé"], ["channel", "channel"]];
}

// A stone pattern's controls: its cut, size (or the unit a kundan is cut to), material
// and setting.
function stoneFields(fs, at, p) {
  field(fs, "cut", `${at}.stone.cut`, {
    type: "select", options: S.meta.cuts.map((c) => [c.name, c.title]), help: HELP.cut, structural: true,
    write: (v) => {
      const flat = (name) => !!S.meta.cuts.find((c) => c.name === name && c.flat);
      const crossed = flat(p.stone.cut) !== flat(v);
      p.stone.cut = v;
      // From faceted to flat (or back) the stone takes its kind's usual setting, a
      // kundan's cup or a bezel; between two faceted cuts the setting chosen stays.
      const kinds = settingsFor(v).map((k) => k[0]);
      if (crossed || !kinds.includes(p.setting && p.setting.kind)) p.setting = { kind: kinds[0] };
      if (p.stone.unit && !S.meta.cuts.find((c) => c.name === v && c.flat)) {
        p.stone.size_mm = p.stone.unit.size_mm; delete p.stone.unit;
      }
    },
  });
  if (p.stone.unit) {
    field(fs, "outline", `${at}.stone.unit.name`, { type: "select", options: unitOptions(false), help: HELP.unit });
    field(fs, "stone mm", `${at}.stone.unit.size_mm`, { step: 0.1, help: HELP.stone_mm });
  } else {
    field(fs, "stone mm", `${at}.stone.size_mm`, { step: 0.1, help: HELP.stone_mm });
  }
  const cut = S.meta.cuts.find((c) => c.name === p.stone.cut);
  field(fs, "material", `${at}.stone.material`, {
    type: "select", options: S.meta.materials.map((m) => [m.key, m.name]), help: HELP.material,
    read: () => p.stone.material || (cut ? cut.material : ""),
  });
  field(fs, "setting", `${at}.setting.kind`, {
    type: "select", options: settingsFor(p.stone.cut), help: HELP.setting, structural: true,
    write: (v) => { p.setting = { kind: v }; },
  });
}

// A pattern's motif changed: a unit, beads or stones (which take no operation), or a
// cluster.
function newMotif(i, v) {
  const p = S.model.pattern[i];
  const wasBare = !!p.element || !!p.stone;
  delete p.unit; delete p.cluster; delete p.element; delete p.stone; delete p.setting;
  if (v === "bead" || v === "stone" || v === "wire") {
    for (const k of ["operation", "height_mm", "depth_mm", "taper_deg"]) delete p[k];
    if (v === "bead") p.element = { bead: { diameter_mm: 1, seat: 0.3 } };
    else if (v === "wire") {
      // A rope border, round the piece.
      p.element = { wire: { section: "rope", diameter_mm: 1, pitch_mm: 3 } };
      newLayout(i, "curve");
    }
    else { p.stone = { cut: "round", size_mm: 3, material: "diamond" }; p.setting = { kind: "bezel" }; }
  } else {
    if (v === "unit") p.unit = { name: "heart", size_mm: 3 };
    else p.cluster = v.slice(8);
    if (wasBare) { p.operation = "emboss"; p.height_mm = 0.35; }
  }
  // Copies along a curve need a spacing (a wire had none).
  if (v !== "wire" && p.layout === "curve" && p.count === undefined && p.spacing_mm === undefined) p.spacing_mm = 3.6;
}

function newOperation(i, op) {
  const p = S.model.pattern[i];
  const h = p.height_mm !== undefined ? p.height_mm : p.depth_mm !== undefined ? p.depth_mm : 0.35;
  delete p.height_mm; delete p.depth_mm;
  p.operation = op;
  if (op === "emboss") p.height_mm = h;
  if (op === "engrave") p.depth_mm = h;
}

function markTiles() {
  const p = (S.model.pattern || [])[S.chosen];
  let name = p && p.unit && p.unit.name;
  if (p && p.stone) name = p.stone.unit && p.stone.unit.name;
  if (p && p.cluster) {
    const c = (S.model.cluster || []).find((x) => x.name === p.cluster);
    name = c && c.unit && c.unit.name;
  }
  for (const b of $("units").children) b.classList.toggle("chosen", b.dataset.unit === name);
}

function pickUnit(name) {
  const p = (S.model.pattern || [])[S.chosen];
  if (!p) return;
  change(() => {
    if (p.cluster) {
      const c = S.model.cluster.find((x) => x.name === p.cluster);
      if (c && c.unit && !c.unit.stone) c.unit.name = name;
    } else if (p.stone) {
      // A unit picked for stones cuts a kundan (or the polki it is) to its outline.
      const size = p.stone.unit ? p.stone.unit.size_mm : p.stone.size_mm || 4;
      if (p.stone.cut !== "polki") p.stone.cut = "kundan";
      delete p.stone.size_mm;
      p.stone.unit = { name, size_mm: size };
      if (!["kundan", "bezel"].includes(p.setting && p.setting.kind)) p.setting = { kind: "kundan" };
    } else {
      p.unit = p.unit || { size_mm: 3 };
      p.unit.name = name;
    }
  }, true);
}

function renderControls() {
  const kept = [];
  renderPiece(kept);
  renderClusters(kept);
  renderPatterns(kept);
  for (const s of S.model.sketch || []) kept.push(`the sketch “${s.name}” (${s.file})`);
  if (S.model.build) kept.push(...Object.keys(S.model.build).map((k) => `build.${k}`));
  window.alankar.fileMode = kept;
  const note = $("file-mode");
  note.hidden = kept.length === 0;
  note.textContent = kept.length ? `Kept as written, edited in the design file: ${kept.join("; ")}.` : "";
  markTiles();
  syncControls();
}

// ---------------------------------------------------------------- building and drawing

async function post(path, body, signal) {
  const r = await fetch(path, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body), signal });
  if (!r.ok) {
    let message = `${r.status}`;
    try { message = (await r.json()).error; } catch (e) { /* not JSON */ }
    const err = new Error(message);
    err.status = r.status;
    throw err;
  }
  return r;
}

function clearFieldErrors() {
  for (const e of document.querySelectorAll(".field-error")) e.remove();
  for (const e of document.querySelectorAll(".invalid")) e.classList.remove("invalid");
}

// The control a message is about: `design: pattern[0].unit.size_mm = …` names its key;
// a TOML error names a line of the file we wrote.
function fieldOf(message) {
  let key = null;
  const m = /^design: ([A-Za-z0-9_.[\]]+) = /.exec(message);
  if (m) key = m[1].replace(/\[(\d+)\]/g, ".$1");
  const line = /at line (\d+)/.exec(message);
  if (!key && line && S.text === $("design").value) key = S.lines[Number(line[1]) - 1];
  while (key) {
    const alias = { height_mm: "height", depth_mm: "height" };
    const parts = key.split(".");
    const tail = parts[parts.length - 1];
    const tries = [key];
    if (alias[tail]) tries.push([...parts.slice(0, -1), alias[tail]].join("."));
    if (tail === "size" && parts[0] === "piece") tries.push("piece.size");
    for (const k of tries) {
      const input = document.querySelector(`#controls [data-key="${k}"]`);
      if (input) return input;
    }
    key = parts.slice(0, -1).join(".");
  }
  return null;
}

// The message in a jeweller's words: the field's name, what was given, what is allowed.
function plain(message, input) {
  const m = /^design: [A-Za-z0-9_.[\]]+ = (.*?): (.*)$/s.exec(message);
  const label = input ? input.closest("label").firstChild.textContent.trim() : "";
  if (m) return `${label ? label + " " : ""}${m[1]}: ${m[2]}`;
  return message.replace(/^design: /, "");
}

function showFailure(message) {
  clearFieldErrors();
  const input = fieldOf(message);
  const words = plain(message, input);
  if (input) {
    input.classList.add("invalid");
    input.closest("label").after(el("div", { class: "field-error", role: "alert", text: words }));
  }
  $("error").textContent = words;
  $("viewbox").classList.add("stale");
  $("report").classList.add("stale");
  const note = $("stale-note");
  note.hidden = false;
  note.textContent = "Not built: the picture and report are of the last design that built.";
}

function showSuccess() {
  clearFieldErrors();
  $("error").textContent = "";
  $("viewbox").classList.remove("stale");
  $("report").classList.remove("stale");
  $("stale-note").hidden = true;
}

function pxPerMm(size) {
  if (!S.bbox) return null;
  const [lo, hi] = S.bbox;
  const diag = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  return (0.9 * size / Math.max(diag, 1e-6)) * S.view.zoom;
}

function viewQuery(size) {
  const v = S.view;
  let q = `az=${v.az.toFixed(1)}&el=${v.el.toFixed(1)}&size=${size}`;
  const scale = pxPerMm(size);
  if (scale) q += `&scale=${scale.toFixed(5)}&pan_x=${v.pan[0].toFixed(3)}&pan_y=${v.pan[1].toFixed(3)}`;
  return q;
}

function drawRuler() {
  const img = $("view");
  const scale = pxPerMm(img.clientWidth || 512);
  if (!scale) return;
  const nice = [0.5, 1, 2, 5, 10, 20, 50, 100];
  const mm = nice.find((n) => n * scale >= 50) || 100;
  $("ruler-bar").style.width = `${(mm * scale).toFixed(1)}px`;
  $("ruler-label").textContent = `${mm} mm`;
  window.alankar.rulerMm = mm;
  window.alankar.rulerPx = mm * scale;
}

// Draws the current solid; resolves once the picture has come (or failed).
function drawView() {
  if (!S.key) return Promise.resolve();
  const img = $("view");
  const started = S.changedAt;
  const key = S.key;
  const size = Math.min(1024, Math.max(256, Math.round((img.clientWidth || 512) * (window.devicePixelRatio || 1) / 64) * 64));
  // A picture asked for before this one, not yet come, is superseded: its waiter goes on.
  if (S.viewWaiting) S.viewWaiting();
  return new Promise((resolve) => {
    S.viewWaiting = resolve;
    img.onload = () => {
      if (started && key === S.key) {
        window.alankar.lastUpdateMs = performance.now() - started;
        window.alankar.updates += 1;
        window.alankar.lastKey = key;
        S.changedAt = 0;
      }
      drawRuler();
      resolve();
    };
    img.onerror = () => resolve();
    img.src = `/api/view/${key}?${viewQuery(size)}`;
  });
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
  if (r.stones) {
    const st = r.stones;
    rows.push(["stones", `${st.count}, ${st.carats.toFixed(3)} ct: ` + st.by_material.map((m) => `${m.count} ${m.material} ${m.carats.toFixed(3)} ct`).join(", ")]);
    rows.push(["with stones", `${st.with_stones_g.toFixed(2)} g`]);
    if (st.min_gap_mm !== null && st.min_gap_mm !== undefined) rows.push(["closest stones", `${st.min_gap_mm.toFixed(3)} mm apart`]);
  }
  for (const w of r.warnings) rows.push(["warning", w]);
  $("report").replaceChildren(...rows.map(([k, v]) => el("tr", {}, el("td", { text: k }), el("td", { text: String(v) }))));
  $("status").textContent = `built ${r.triangles} triangles in ${ms.toFixed(0)} ms (preview tolerance)`;
}

function showFlat(svg) {
  const img = el("img", { alt: "the pattern laid flat" });
  img.src = URL.createObjectURL(svg);
  img.onload = () => URL.revokeObjectURL(img.src);
  $("flat").replaceChildren(img);
}

async function rebuild() {
  if (S.controller) S.controller.abort();
  const controller = new AbortController();
  S.controller = controller;
  const seq = ++S.seq;
  const began = performance.now();
  const text = S.text;
  $("status").textContent = "building…";
  clearInterval(S.ticker);
  S.ticker = setInterval(() => {
    if (seq === S.seq) $("status").textContent = `building… ${((performance.now() - began) / 1000).toFixed(1)} s`;
  }, 250);
  try {
    const r = await post("/api/build", { design: text, sketches: S.sketches, preview: true }, controller.signal);
    const answer = await r.json();
    if (seq !== S.seq) return;
    clearInterval(S.ticker);
    showSuccess();
    window.alankar.builds += 1;
    S.key = answer.key;
    S.bbox = answer.report.bbox_mm;
    const kind = kindOf(S.model && S.model.piece);
    if (S.viewKind !== kind) { S.view = { az: answer.view.az, el: answer.view.el, zoom: 1, pan: [0, 0] }; S.viewKind = kind; }
    showReport(answer.report, answer.ms);
    // The picture first; the flat pattern once it has come (on two cores the two
    // would share them, and the picture is what the jeweller waits for).
    await drawView();
    if (seq !== S.seq) return;
    const flat = await post("/api/flat", { design: text, sketches: S.sketches }, controller.signal);
    if (seq === S.seq) showFlat(await flat.blob());
  } catch (e) {
    if (e.name === "AbortError") return;
    if (seq !== S.seq) return;
    clearInterval(S.ticker);
    window.alankar.failures += 1;
    showFailure(e.message);
    $("status").textContent = "not built";
    S.changedAt = 0;
  }
}

// ---------------------------------------------------------------- opening and saving

// Opens `text` (with `sketches`) as the design: the controls set from it, one undoable step.
async function openDesign(text, sketches, name) {
  let model;
  try {
    model = await parseText(text);
  } catch (e) {
    showFailure(e.message);
    return false;
  }
  // The file as written (its comments too) stays the design until a control changes it.
  change(() => {
    S.model = model; S.sketches = sketches || {}; S.chosen = 0;
    if (name) $("name").value = name;
  }, true, text);
  return true;
}

function showSketches() {
  const names = (S.model.sketch || []).map((s) => `${s.file}${S.sketches[s.file] ? " ✓" : " — not sent: open it with the design"}`);
  $("sketch-list").textContent = names.length ? `sketches: ${names.join(", ")}` : "";
}

// Files picked together: the one with [piece] is the design; the rest are its sketches,
// matched to its [[sketch]] files by name.
async function readPicked(files) {
  const read = await Promise.all([...files].map(async (f) => ({ name: f.name, text: await f.text() })));
  return { design: read.find((f) => /^\s*\[piece\]/m.test(f.text)), others: read.filter((f) => !/^\s*\[piece\]/m.test(f.text)) };
}

function matchSketches(model, others, into) {
  const out = { ...into };
  for (const s of (model && model.sketch) || []) {
    const base = s.file.split("/").pop();
    const hit = others.find((f) => f.name === base || f.name === s.file);
    if (hit) out[s.file] = hit.text;
  }
  return out;
}

const SAVED = "alankar.saved";
const savedAll = () => { try { return JSON.parse(localStorage.getItem(SAVED) || "{}"); } catch (e) { return {}; } };

function listSaved() {
  const all = savedAll();
  $("saved").replaceChildren(el("option", { value: "", text: "saved designs…" }),
    ...Object.keys(all).sort().map((n) => el("option", { value: n, text: n })));
}

const fileName = () => ($("name").value.replace(/[^A-Za-z0-9_-]+/g, "-").replace(/^-+|-+$/g, "") || "design");

// ---------------------------------------------------------------- start

async function start() {
  S.meta = await (await fetch("/api/meta")).json();
  S.examples = (await (await fetch("/api/examples")).json()).examples;
  for (const ex of S.examples) $("example").append(el("option", { value: ex.name, text: ex.name }));
  for (const u of S.meta.units) {
    const b = el("button", { title: `${u.name} — ${u.looks} (${u.symmetry})`, "data-unit": u.name, onclick: () => pickUnit(u.name) },
      el("img", { src: `/api/unit/${u.name}?tile`, alt: "" }), el("span", { text: u.name }));
    $("units").append(b);
  }
  listSaved();
  $("undo").onclick = undo;
  $("redo").onclick = redo;
  document.addEventListener("keydown", (e) => {
    if (!(e.ctrlKey || e.metaKey) || e.target.tagName === "TEXTAREA" || e.target.type === "text") return;
    if (e.key.toLowerCase() === "z" && !e.shiftKey) { e.preventDefault(); undo(); }
    if ((e.key.toLowerCase() === "z" && e.shiftKey) || e.key.toLowerCase() === "y") { e.preventDefault(); redo(); }
  });
  $("example").onchange = async (e) => {
    const ex = S.examples.find((x) => x.name === e.target.value);
    if (ex) await openDesign(ex.design, ex.sketches, ex.name);
    e.target.value = "";
  };
  $("open").onchange = async (e) => {
    const picked = await readPicked(e.target.files);
    e.target.value = "";
    if (!picked.design) { showFailure("none of the files picked is a design (a design file has a [piece] table)"); return; }
    let model = null;
    try { model = await parseText(picked.design.text); } catch (err) { /* openDesign says why */ }
    await openDesign(picked.design.text, matchSketches(model, picked.others, {}), picked.design.name.replace(/\.toml$/, ""));
  };
  $("sketch-files").onchange = async (e) => {
    const read = await Promise.all([...e.target.files].map(async (f) => ({ name: f.name, text: await f.text() })));
    e.target.value = "";
    change(() => { S.sketches = matchSketches(S.model, read, S.sketches); }, false);
    showSketches();
  };
  $("apply").onclick = () => openDesign($("design").value, S.sketches);
  $("add-pattern").onclick = () => change(() => {
    S.model.pattern = S.model.pattern || [];
    S.model.pattern.push({ unit: { name: "bund", size_mm: 1.2 }, layout: "grid", around: 24, across: 1, operation: "engrave", depth_mm: 0.35 });
    S.chosen = S.model.pattern.length - 1;
  }, true);
  $("add-rosette").onclick = () => change(() => {
    const names = new Set((S.model.cluster || []).map((c) => c.name));
    let n = 1;
    while (names.has(n === 1 ? "rosette" : `rosette-${n}`)) n++;
    const name = n === 1 ? "rosette" : `rosette-${n}`;
    const p = (S.model.pattern || [])[S.chosen];
    const unit = (p && p.unit && p.unit.name) || "heart";
    S.model.cluster = S.model.cluster || [];
    S.model.cluster.push({ name, arrangement: "circular", count: 6, radius_mm: 1.5, unit: { name: unit, size_mm: 1.4 }, centre: { name: "bund", size_mm: 1.2 } });
    if (p) { delete p.unit; p.cluster = name; }
  }, true);
  $("save").onclick = () => {
    const all = savedAll();
    all[fileName()] = { design: S.text, sketches: S.sketches, saved: new Date().toISOString() };
    localStorage.setItem(SAVED, JSON.stringify(all));
    listSaved();
    $("saved").value = fileName();
    $("status").textContent = `saved “${fileName()}” in this browser`;
  };
  $("load").onclick = async () => {
    const n = $("saved").value, all = savedAll();
    if (all[n]) await openDesign(all[n].design, all[n].sketches, n);
  };
  $("forget").onclick = () => {
    const all = savedAll();
    delete all[$("saved").value];
    localStorage.setItem(SAVED, JSON.stringify(all));
    listSaved();
  };
  for (const b of document.querySelectorAll("button[data-format]")) {
    b.onclick = async () => {
      const format = b.dataset.format;
      const body = { design: S.text, sketches: S.sketches, format, name: fileName() };
      if (format === "png") {
        body.az = S.view.az; body.el = S.view.el;
        const scale = pxPerMm(1024);
        if (scale) { body.scale = scale; body.pan = S.view.pan; }
      }
      $("status").textContent = `making the ${format.toUpperCase()}…`;
      try {
        const r = await post("/api/download", body);
        const a = el("a", { href: URL.createObjectURL(await r.blob()), download: `${fileName()}.${format}` });
        document.body.append(a); a.click(); a.remove();
        $("status").textContent = `downloaded ${fileName()}.${format}`;
      } catch (e) { showFailure(e.message); }
    };
  }
  $("vary").onclick = async () => {
    $("gallery").textContent = "making variations…";
    try {
      const r = await post("/api/gallery", { design: S.text, sketches: S.sketches, count: 6, seed: Math.floor(Math.random() * 1000) });
      const g = await r.json();
      $("gallery").replaceChildren(...g.variations.map((v) => {
        const fig = el("figure", { onclick: () => openDesign(v.design, S.sketches) },
          el("img", { src: `/api/view/${v.key}?size=200`, alt: v.changes.join(", ") }), el("figcaption", { text: v.changes.join(", ") }));
        return fig;
      }));
    } catch (e) { $("gallery").textContent = ""; showFailure(e.message); }
  };
  // The view: drag to turn, Shift- or right-drag to move, wheel to zoom, double-click to reset.
  let drag = null;
  const box = $("viewbox");
  const redraw = () => { if (!S.pending) { S.pending = true; requestAnimationFrame(() => { S.pending = false; drawView(); drawRuler(); }); } };
  box.addEventListener("contextmenu", (e) => e.preventDefault());
  box.addEventListener("pointerdown", (e) => {
    drag = { x: e.clientX, y: e.clientY, az: S.view.az, el: S.view.el, pan: [...S.view.pan], move: e.shiftKey || e.button === 2 };
    box.setPointerCapture(e.pointerId);
  });
  box.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    if (drag.move) {
      const scale = pxPerMm($("view").clientWidth || 512) || 1;
      S.view.pan = [drag.pan[0] + dx / scale, drag.pan[1] - dy / scale];
    } else {
      S.view.az = drag.az - dx * 0.5;
      S.view.el = Math.max(-89, Math.min(89, drag.el + dy * 0.5));
    }
    redraw();
  });
  box.addEventListener("pointerup", () => { drag = null; });
  box.addEventListener("wheel", (e) => {
    e.preventDefault();
    S.view.zoom = Math.max(0.5, Math.min(12, S.view.zoom * Math.pow(1.0015, -e.deltaY)));
    redraw();
  }, { passive: false });
  box.addEventListener("dblclick", () => { S.view.zoom = 1; S.view.pan = [0, 0]; redraw(); });
  window.addEventListener("resize", drawRuler);
  const first = await exampleModel("bangle-hearts");
  S.model = first.model; S.sketches = first.sketches; S.text = toToml(S.model);
  refresh(true);
}
start();
