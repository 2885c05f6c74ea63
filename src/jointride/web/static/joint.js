// Joint calculator: every change asks the JSON API (the CLI's documents) and redraws.
"use strict";
(function () {
  const form = document.getElementById("inputs");
  const GEOMETRY = ["slab_length", "joint_width", "pattern", "contact_length", "tire_pressure",
    "wheel_load", "tire_width", "tire_radius"];
  const VEHICLE = ["vehicle", "k1", "k2", "c", "mu", "ct", "speed"];
  // The Golden Car (ASTM E1926 clause 7.1), filled in when "custom parameters" is chosen.
  const GOLDEN = { k1: "653/s^2", k2: "63.3/s^2", c: "6/s", mu: "0.15", ct: "0/s" };
  const M_PER_FT = 0.3048, MM_PER_IN = 25.4, KMH_PER_MPH = 1.609344;
  const JOINT = [...GEOMETRY, "fault", ...VEHICLE, "iri_vehicle", "iri_speed", "sigma_j0", "beta",
    "base_road", "no_time_domain", "units"];
  const MAXFAULT = [...GEOMETRY, ...VEHICLE, "base_road", "target", "limit", "units"];
  const SWEEP = [...GEOMETRY, ...VEHICLE, "base_road", "units"];
  const SHAPE = [...GEOMETRY, "fault", ...VEHICLE];
  // GET /api/joint/workbook: the options of jointride joint that the workbook holds
  const WORKBOOK = [...GEOMETRY, "fault", ...VEHICLE, "iri_vehicle", "iri_speed", "sigma_j0", "beta", "base_road"];
  // 23 CFR 490.313(b)(1): IRI Good below 95 in/mi, Poor above 170 in/mi (jointride.profiles.sections).
  const IRI_GOOD_BELOW_IN_PER_MI = 95, IRI_POOR_ABOVE_IN_PER_MI = 170, IN_PER_MI_PER_M_PER_KM = 63.36;
  let seq = 0, timer = null, last = null;
  // The results are those of the inputs shown only in the state "current"; "updating" (a
  // recompute pending or running) and "invalid" (an input refused) grey them out, say so
  // above them and disable the JSON/CSV downloads (they would save the previous case).
  const NOTE = { current: "", updating: "updating: the greyed results are for the previous inputs",
    invalid: "not computed: the greyed results are for the previous inputs" };

  function setState(state, text) {
    for (const id of ["results", "plots"]) document.getElementById(id).dataset.state = state;
    document.getElementById("stale-note").textContent = NOTE[state];
    document.getElementById("status").textContent = text;
    for (const id of ["dl-json", "dl-csv"]) document.getElementById(id).disabled = state !== "current";
  }

  function band(value, unit) {
    if (value === null) return "";
    const inmi = unit === "in/mi" ? value : value * IN_PER_MI_PER_M_PER_KM;
    return inmi < IRI_GOOD_BELOW_IN_PER_MI ? "good" : (inmi <= IRI_POOR_ABOVE_IN_PER_MI ? "fair" : "poor");
  }

  function tireMode() {
    const mode = form.querySelector("[name=tire_mode_ui]:checked").value;
    for (const el of form.querySelectorAll("[data-group]")) el.disabled = el.dataset.group !== mode;
  }

  function vehicleMode(fill) {
    const custom = form.querySelector("[name=vehicle]").value === "custom";
    for (const el of form.querySelectorAll("[data-vehicle]")) {
      el.disabled = !custom;
      if (custom && fill && !el.value.trim()) el.value = GOLDEN[el.name];
    }
  }

  function us() { return form.querySelector("[name=units]").value === "us"; }

  function sweepValues(doc) {
    const f = JR.pick(doc, "fault")[0] || 0;
    const fmm = JR.pick(doc, "fault")[2] === "fault_in" ? f * 25.4 : f;
    const top = Math.min(25, Math.max(10, 2 * fmm));
    const vals = [];
    for (let i = 0; i <= 20; i++) vals.push((top * i / 20).toFixed(3) + "mm");
    return vals.join(",");
  }

  function cards(doc, mf) {
    const rows = [
      ["iri_gaussian", "IRI, Eq. 12"], ["iri_exact", "IRI, exact"], ["iri_e1926", "IRI, E1926 simulation"],
      ["sigma_j", "sigma_J (Eq. 9)"], ["psi", "PSI (Eq. 10)"], ["iri_increase", "IRI increase on the base road"],
      ["psi_reduction", "PSI loss on the base road"], ["iri_total", "IRI, joints on the base road"],
      ["psi_total", "PSI, joints on the base road"]];
    let html = "";
    for (const [key, name] of rows) {
      const [v, u] = JR.pick(doc, key);
      if (v === null && !(key in doc)) continue;
      html += JR.card(name, v, u).replace(`data-key="${JR.esc(name)}"`, `data-key="${key}"`);
    }
    const [it, iu] = JR.pick(doc, "iri_total");
    const [ie, eu] = JR.pick(doc, "iri_exact");
    const b = it !== null ? band(it, iu) : band(ie, eu);
    html += `<div class="card" data-key="band"><div class="name">23 CFR 490.313 IRI band</div><div class="value ${b}">${b || "n/a"}</div>` +
      `<div class="unit">${it !== null ? "of the IRI with the base road" : "of the joints' IRI"}</div></div>`;
    if (mf) {
      const [v, u] = JR.pick(mf, "max_fault");
      html += `<div class="card" data-key="max_fault"><div class="name">Largest fault meeting ${JR.esc(mf.target)}</div>` +
        `<div class="value">${JR.fmt(v)}</div><div class="unit">${u} (${JR.esc(mf.status)})</div></div>`;
    }
    document.getElementById("results").innerHTML = html;
  }

  function plotSweep(sw, doc) {
    const rows = sw.rows, fk = JR.pick(rows[0], "fault")[2], ik = JR.pick(rows[0], "iri_increase")[2];
    const fu = sw.units[fk], iu = sw.units[ik];
    const x = rows.map((r) => r[fk]);
    const traces = [
      { x, y: rows.map((r) => r[ik]), name: "IRI increase [" + iu + "]", mode: "lines" },
      { x, y: rows.map((r) => r.psi_reduction), name: "PSI reduction", mode: "lines", yaxis: "y2" },
      { x: [JR.pick(doc, "fault")[0]], y: [JR.pick(doc, "iri_increase")[0]], name: "this case", mode: "markers",
        marker: { size: 11, color: "#c62828" } },
      { x: [JR.pick(doc, "fault")[0]], y: [doc.psi_reduction], name: "this case (PSI)", mode: "markers", yaxis: "y2",
        marker: { size: 11, color: "#c62828", symbol: "diamond" }, showlegend: false }];
    Plotly.react("plot-sweep", traces, JR.layout("Fault sweep on " + (doc.base_label || "the base road") + " (the paper's Figures 3 and 4)",
      "fault [" + fu + "]", "IRI increase [" + iu + "]",
      { yaxis: { title: { text: "IRI increase [" + iu + "]" }, rangemode: "tozero" }, yaxis2: { title: { text: "PSI reduction [PSI, 0-5]" }, overlaying: "y", side: "right", tickmode: "auto", rangemode: "tozero", showgrid: false } }), { responsive: true });
  }

  // The shape and response in the page's unit system (the API answers in SI: m, mm, Hz).
  function plotShape(sh) {
    const u = us(), x = u ? sh.distance_m.map((v) => v / M_PER_FT) : sh.distance_m;
    const y = u ? sh.elevation_mm.map((v) => v / MM_PER_IN) : sh.elevation_mm;
    Plotly.react("plot-shape", [{ x, y, mode: "lines", name: "profile" }],
      JR.layout("Profile the tire follows (" + sh.pattern + ", 2 periods)", "distance [" + (u ? "ft" : "m") + "]",
        "elevation [" + (u ? "in" : "mm") + "]"), { responsive: true });
  }

  function plotResponse(r) {
    const u = us(), au = u ? "in" : "mm", wu = u ? "cycles/ft" : "cycles/m";
    const amp = u ? r.harmonic_amplitude_mm.map((v) => v / MM_PER_IN) : r.harmonic_amplitude_mm;
    // spatial frequency of harmonic n: n / P = f_n / v [cycles/m], x 0.3048 in cycles/ft
    const wave = r.harmonic_frequency_hz.map((f) => (f / r.speed_m_per_s) * (u ? M_PER_FT : 1));
    const traces = [
      { x: r.frequency_hz, y: r.jerk_gain_per_s3, name: "jerk gain w^3 |Hs| [1/s^3]", mode: "lines" },
      { x: r.harmonic_frequency_hz, y: amp, name: "harmonic amplitude A_n [" + au + "]", mode: "markers",
        marker: { size: 4 }, yaxis: "y2", text: wave.map((w) => JR.fmt(w) + " " + wu), hovertemplate: "%{x:.3g} Hz, %{text}: %{y:.3g} " + au + "<extra></extra>" }];
    const speed = u ? JR.fmt(r.speed_m_per_s * 3.6 / KMH_PER_MPH, 3) + " mph" : JR.fmt(r.speed_m_per_s * 3.6, 3) + " km/h";
    Plotly.react("plot-response", traces, JR.layout(r.vehicle + " at " + speed + ": response and harmonics",
      "frequency [Hz]", "jerk gain [1/s^3]", { xaxis: { type: "log", title: { text: "frequency [Hz] (harmonic n at n v / P; hover: n / P in " + wu + ")" } },
        yaxis: { type: "log", title: { text: "jerk gain [1/s^3]" } },
        yaxis2: { type: "log", overlaying: "y", side: "right", exponentformat: "power", title: { text: "A_n [" + au + "]" } } }), { responsive: true });
  }

  async function update() {
    const my = ++seq;
    const items = JR.formItems(form).filter(([k]) => k !== "tire_mode_ui");
    const q = (allowed) => JR.query(items, allowed);
    history.replaceState(null, "", "/joint?" + q());
    document.getElementById("link").href = "/joint?" + q();
    setState("updating", "Updating: computing the case...");
    JR.clearErrors(form);
    document.getElementById("general-error").textContent = "";
    try {
      const doc = await JR.getJson("/api/joint?" + q(JOINT));
      const [mf, sw, sh, rsp] = await Promise.all([
        JR.getJson("/api/max-fault?" + q(MAXFAULT)).catch((e) => { if (my === seq) JR.showError(form, e.api || { detail: e.message }, document.getElementById("general-error")); return null; }),
        JR.getJson("/api/sweep?parameter=fault&values=" + sweepValues(doc) + "&" + q(SWEEP)),
        JR.getJson("/api/joint/shape?" + q(SHAPE)),
        JR.getJson("/api/joint/response?" + q(SHAPE))]);
      if (my !== seq) return;
      last = { joint: doc, max_fault: mf };
      cards(doc, mf);
      plotSweep(sw, doc); plotShape(sh); plotResponse(rsp);
      setState("current", "Up to date: the numbers are those of jointride joint --json" +
        (mf ? "." : "; the largest fault is not computed (see the message)."));
    } catch (e) {
      if (my !== seq) return;
      JR.showError(form, e.api || { detail: e.message }, document.getElementById("general-error"));
      setState("invalid", "Not computed: see the message next to the field; the greyed results are for the previous inputs.");
    }
  }

  // Any change makes the results shown stale at once (and a request under way obsolete),
  // not only when the recompute starts 250 ms later.
  function later() {
    seq++;
    clearTimeout(timer);
    setState("updating", "Updating: the greyed results are for the previous inputs...");
    timer = setTimeout(update, 250);
  }

  // The live workbook of jointride joint --xlsx for the inputs shown (GET /api/joint/workbook).
  async function downloadWorkbook() {
    const box = document.getElementById("dl-status"), button = document.getElementById("dl-xlsx");
    const items = JR.formItems(form).filter(([k]) => k !== "tire_mode_ui");
    box.textContent = "Making the workbook (a few seconds)...";
    delete box.dataset.saved;
    button.disabled = true;
    try {
      const r = await fetch("/api/joint/workbook?" + JR.query(items, WORKBOOK));
      if (!r.ok) {
        const body = await r.json().catch(() => ({ detail: "HTTP " + r.status }));
        box.textContent = "No workbook: " + body.detail;
        JR.showError(form, body, document.getElementById("general-error"));
        return;
      }
      const blob = await r.blob();
      JR.download("jointride-joint.xlsx", blob, "application/octet-stream");
      box.textContent = "Saved jointride-joint.xlsx (" + Math.round(blob.size / 1024) + " kB), the workbook of jointride joint --xlsx for these inputs.";
      box.dataset.saved = "jointride-joint.xlsx";
    } catch (e) { box.textContent = "The server did not answer."; }
    finally { button.disabled = false; }
  }

  function csv() {
    const lines = ["quantity,value,unit"];
    for (const [name, doc] of Object.entries(last || {})) {
      if (!doc) continue;
      for (const [k, v] of Object.entries(doc)) {
        if (k === "units") continue;
        lines.push([name + "." + k, v === null ? "" : v, (doc.units || {})[k] || ""].map((c) => {
          const s = String(c); return /[",\n]/.test(s) ? '"' + s.replace(/"/g, '""') + '"' : s;
        }).join(","));
      }
    }
    return lines.join("\n") + "\n";
  }

  JR.fromUrl(form);
  // The page opens on the README's case (contact length 150 mm); a link (a URL with a query)
  // takes the contact length from the tire unless it names contact_length.
  const linked = new URLSearchParams(window.location.search);
  if ([...linked.keys()].length)
    form.querySelector(`[name=tire_mode_ui][value=${linked.has("contact_length") ? "contact" : "tire"}]`).checked = true;
  tireMode();
  vehicleMode(false);
  form.addEventListener("input", later);
  form.addEventListener("change", (ev) => {
    if (ev.target.name === "tire_mode_ui") tireMode();
    if (ev.target.name === "vehicle") vehicleMode(true);
    later();
  });
  document.getElementById("dl-json").addEventListener("click", () => JR.download("joint-case.json", JSON.stringify(last, null, 2)));
  document.getElementById("dl-csv").addEventListener("click", () => JR.download("joint-case.csv", csv(), "text/csv"));
  document.getElementById("dl-xlsx").addEventListener("click", downloadWorkbook);
  update();
})();
