// jointride browser app: helpers shared by the two pages (no framework, no network but this server).
"use strict";
const JR = {};

// The value of a document key whatever its unit suffix: JR.pick(doc, "iri_total") finds
// iri_total_m_per_km or iri_total_in_per_mi; returns [value, unit, key].
JR.pick = function (doc, base) {
  if (!doc) return [null, "", ""];
  if (base in doc) return [doc[base], (doc.units || {})[base] || "", base];
  const re = new RegExp("^" + base + "_(m|mm|in|ft|m_per_km|in_per_mi|m_per_s3|ft_per_s3|m_per_s|ft_per_s|kpa|lbf_per_in2|n|lbf)$");
  for (const k of Object.keys(doc)) if (re.test(k)) return [doc[k], (doc.units || {})[k] || "", k];
  return [null, "", ""];
};

JR.fmt = function (v, digits) {
  if (v === null || v === undefined || Number.isNaN(v)) return "n/a";
  if (typeof v !== "number") return String(v);
  return Number(v.toPrecision(digits || 4)).toString();
};

// Inputs with a name: the query items of the form (empty ones left out; checkboxes true/false).
JR.formItems = function (form) {
  const items = [];
  for (const el of form.querySelectorAll("[name]")) {
    if (el.type === "file" || el.disabled) continue;
    if (el.type === "checkbox") {
      if (el.checked !== el.defaultChecked || el.dataset.always) items.push([el.name, el.checked ? "true" : "false"]);
    } else if (el.value.trim() !== "") items.push([el.name, el.value.trim()]);
  }
  return items;
};

JR.query = function (items, allowed) {
  const p = new URLSearchParams();
  for (const [k, v] of items) if (!allowed || allowed.includes(k)) p.append(k, v);
  return p.toString();
};

// Put the URL's query into the form (the link reproduces the page's state).
JR.fromUrl = function (form) {
  const p = new URLSearchParams(window.location.search);
  for (const [k, v] of p) {
    const el = form.querySelector(`[name="${CSS.escape(k)}"]`);
    if (!el) continue;
    if (el.type === "checkbox") el.checked = v === "true";
    else el.value = v;
  }
};

JR.clearErrors = function (form) {
  for (const el of form.querySelectorAll(".error")) el.textContent = "";
  for (const el of form.querySelectorAll(".bad")) el.classList.remove("bad");
};

// Show an API error next to its field (or in the fallback element).
JR.showError = function (form, err, fallback) {
  const field = err.field || "";
  const box = form.querySelector(`[data-error-for="${CSS.escape(field)}"]`) || fallback;
  if (box) box.textContent = err.detail;
  const input = form.querySelector(`[name="${CSS.escape(field)}"]`);
  if (input) input.classList.add("bad");
};

JR.getJson = async function (url) {
  const r = await fetch(url);
  const body = await r.json();
  if (!r.ok) { const e = new Error(body.detail); e.api = body; throw e; }
  return body;
};

JR.download = function (name, text, type) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([text], { type: type || "application/json" }));
  a.download = name;
  document.body.appendChild(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 0);
};

// The one escaping helper: every text the server did not write itself (channel names, file
// names, messages quoting a file) goes through it before it reaches innerHTML.
JR.esc = function (s) {
  return String(s).replace(/[&<>"'`]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;", "`": "&#96;" }[c]));
};

JR.card = function (name, value, unit, cls) {
  const n = JR.esc(name);
  return `<div class="card" data-key="${n}"><div class="name">${n}</div>` +
    `<div class="value ${JR.esc(cls || "")}">${JR.esc(JR.fmt(value))}</div><div class="unit">${JR.esc(unit || "")}</div></div>`;
};

// Forms are read by script, never submitted (an inline onsubmit would break the CSP).
document.addEventListener("submit", (e) => e.preventDefault());

JR.layout = function (title, x, y, extra) {
  return Object.assign({ title: { text: title, font: { size: 13 } }, margin: { l: 60, r: 60, t: 36, b: 44 },
    xaxis: { title: { text: x } }, yaxis: { title: { text: y } }, legend: { orientation: "h", y: -0.25 } }, extra || {});
};
