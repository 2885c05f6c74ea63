// Profile report: uploads the files to POST /api/profiles and draws the CLI's iri/faults documents.
"use strict";
(function () {
  const form = document.getElementById("inputs");
  const report = document.getElementById("report");
  const status = document.getElementById("status");
  const progress = document.getElementById("progress");
  let exampleFile = null, last = null, sent = null;

  function options() { return JR.formItems(form); }

  function send(fileList) {
    JR.clearErrors(form);
    document.getElementById("general-error").textContent = "";
    if (!fileList.length) { JR.showError(form, { field: "files", detail: "files: choose one or more profile files" }); return; }
    const data = new FormData();
    for (const [k, v] of options()) data.append(k, v);
    for (const f of fileList) data.append("files", f, f.name);
    history.replaceState(null, "", "/profiles?" + JR.query(options()));
    document.getElementById("link").href = "/profiles?" + JR.query(options());
    const xhr = new XMLHttpRequest();
    const t0 = Date.now();
    progress.hidden = false; progress.value = 0;
    sent = { items: options(), files: [...fileList] };
    for (const b of document.querySelectorAll("[data-kind]")) b.disabled = true;
    listFailures([]);
    xhr.upload.onprogress = (e) => { if (e.lengthComputable) { progress.value = e.loaded / e.total; status.textContent = "Uploading " + Math.round(100 * e.loaded / e.total) + " %"; } };
    xhr.upload.onload = () => { progress.removeAttribute("value"); status.textContent = "Uploaded; waiting for the server..."; };
    const failed = (code, body) => {
      progress.hidden = true;
      JR.showError(form, body, document.getElementById("general-error"));
      status.textContent = "HTTP " + code + ": see the message next to the field.";
    };
    // The server processes the upload as a job (POST /api/jobs) and reports its progress.
    const poll = (url) => {
      fetch(url).then((r) => r.json().then((job) => [r.status, job])).then(([code, job]) => {
        if (code !== 200) { failed(code, job); return; }
        const secs = Math.round((Date.now() - t0) / 1000);
        if (job.state === "queued" || job.state === "running") {
          progress.max = job.files_total; progress.value = job.files_done;
          status.textContent = job.message + "... (" + secs + " s)";
          setTimeout(() => poll(url), 300);
          return;
        }
        progress.hidden = true; progress.max = 1;
        const body = job.result, took = ((Date.now() - t0) / 1000).toFixed(1);
        if (job.status === 200 || (job.status === 422 && body.iri)) show(body);
        if (job.status !== 200) failed(job.status, body);
        if (job.status === 200) status.textContent = "Done in " + took + " s (the numbers are those of jointride iri/faults --json).";
        else if (body.uploads) {
          const ok = body.uploads.filter((u) => u.ok).length;
          status.textContent = "Done in " + took + " s: " + ok + " of " + body.uploads.length + " files processed; the others are listed by the downloads.";
        }
      }).catch(() => { progress.hidden = true; status.textContent = "The server did not answer."; });
    };
    xhr.onload = () => {
      let body = null;
      try { body = JSON.parse(xhr.responseText); } catch (e) { body = { detail: "HTTP " + xhr.status + ": " + xhr.responseText.slice(0, 200) }; }
      if (xhr.status === 202) poll(body.url);
      else failed(xhr.status, body);
    };
    xhr.onerror = () => { progress.hidden = true; status.textContent = "The server did not answer."; };
    xhr.open("POST", "/api/jobs");
    xhr.send(data);
  }

  // The CLI's workbook or PDF for the same files and options (POST /api/reports/xlsx|pdf).
  async function downloadReport(button) {
    const box = document.getElementById("dl-status");
    if (!sent) return;
    const data = new FormData();
    for (const [k, v] of sent.items) data.append(k, v);
    data.append("report", button.dataset.report);
    for (const f of sent.files) data.append("files", f, f.name);
    box.textContent = "Making the " + button.textContent + "...";
    button.disabled = true;
    try {
      const r = await fetch("/api/reports/" + button.dataset.kind, { method: "POST", body: data });
      if (!r.ok) {
        const body = await r.json().catch(() => ({ detail: "HTTP " + r.status }));
        box.textContent = ""; JR.showError(form, body, document.getElementById("general-error"));
        return;
      }
      const cd = r.headers.get("content-disposition") || "";
      const m = /filename\*=utf-8''([^;]+)/i.exec(cd) || /filename="([^"]+)"/.exec(cd);
      const name = m ? decodeURIComponent(m[1]) : "report." + button.dataset.kind;
      let left = [];  // the files the server left out, with their one-line errors
      try { left = JSON.parse(r.headers.get("x-jointride-failed") || "[]"); } catch (e) { left = []; }
      const blob = await r.blob();
      JR.download(name, blob, "application/octet-stream");
      box.textContent = "Saved " + name + " (" + Math.round(blob.size / 1024) + " kB)" +
        (left.length ? "; " + left.length + " file" + (left.length > 1 ? "s" : "") + " left out (listed below)." : ".");
      box.dataset.saved = name;
      if (left.length) listFailures(left);
    } catch (e) { box.textContent = "The server did not answer."; }
    finally { button.disabled = false; }
  }

  function unitOf(doc, key) { return (doc.units === "us") ? ({ m: "ft", mm: "in", m_per_km: "in/mi" }[key]) : ({ m: "m", mm: "mm", m_per_km: "m/km" }[key]); }

  function fileSection(i, iri, flt, plot) {
    const us = last.iri.units === "us";
    const L = us ? "ft" : "m", I = us ? "in/mi" : "m/km", F = us ? "in" : "mm";
    const l = us ? "_ft" : "_m", ir = us ? "_in_per_mi" : "_m_per_km", fk = us ? "_in" : "_mm";
    let h = `<h2>${JR.esc(iri.source)}: ${JR.fmt(iri["length" + l])} ${L}, sample interval ${JR.fmt(iri["spacing" + l])} ${L}</h2>`;
    h += `<div class="results">`;
    for (const [name, ch] of Object.entries(iri.channels)) h += JR.card("IRI " + name, ch.valid ? ch["iri" + ir] : null, I).replace('class="card"', `class="card" data-iri="${JR.esc(name)}"`);
    if (iri.wheel_paths) { h += JR.card("MRI", iri["mri" + ir], I); h += JR.card("HRI", iri["hri" + ir], I); }
    for (const [name, p] of Object.entries(iri.psi || {})) h += JR.card("PSI " + name + " (from jerk)", p.valid ? p.psi : null, "PSI, 0-5 scale");
    if (flt) for (const [name, c] of Object.entries(flt.channels)) {
      if (c.error) continue;
      h += JR.card("joints " + name, c.n_joints, "joints (" + JR.fmt(c["slab_length" + l]) + " " + L + " slabs)").replace('class="card"', `class="card" data-joints="${JR.esc(name)}"`);
      h += JR.card("mean |fault| " + name, c["mean_abs_fault" + fk], F);
    }
    h += `</div>`;
    if (flt) h += layoutLines(flt, L, l);
    const warns = [...(iri.warnings || []), ...((flt && flt.warnings) || [])].map((w) => w.message || JSON.stringify(w));
    const notes = iri.notes || [];
    if (warns.length || notes.length) h += `<ul class="warnings">${[...new Set(warns)].map((w) => `<li>warning: ${JR.esc(w)}</li>`).join("")}${notes.map((n) => `<li>note: ${JR.esc(n)}</li>`).join("")}</ul>`;
    if (flt) h += smoothingTable(flt, I, ir) + sectionsTable(flt, L, F, I, l, fk, ir);
    h += `<div class="plots"><div class="plot wide" id="p-profile-${i}"></div><div class="plot" id="p-segments-${i}"></div>` +
      `<div class="plot" id="p-continuous-${i}"></div><div class="plot" id="p-faults-${i}"></div></div>`;
    return h;
  }

  // the joint layout found per channel, how its joints were found, and the skew
function layoutLines(flt, L, l) {
  let h = "";
  for (const [name, c] of Object.entries(flt.channels)) {
    if (c.error || !c.layout) continue;
    const parts = (c.layout.sections || [c.layout]).map((s) =>
      (s["start" + l] !== undefined ? JR.fmt(s["start" + l], 6) + "-" + JR.fmt(s["end" + l], 6) + " " + L + ": " : "") + JR.esc(s.description || ""));
    const skew = c.pairing && c.pairing["skew_offset" + l] !== undefined && c.pairing["skew_offset" + l] !== null
      ? `; skew to ${JR.esc(c.pairing.other_wheel_path)} ${JR.fmt(c.pairing["skew_offset" + l])} ${L}` : "";
    h += `<p class="layout" data-layout="${JR.esc(name)}">${JR.esc(name)}: layout ${parts.join("; ")}. ` +
      `${c.n_detected || 0} joints detected, ${c.n_paired || 0} from the other wheel path, ` +
      `${c.n_predicted || 0} predicted by the layout (step too small to detect; measured there), ` +
      `${c.n_crack || 0} faulted cracks${skew}.</p>`;
  }
  return h;
}

function smoothingTable(flt, I, ir) {
    let rows = "";
    for (const [name, c] of Object.entries(flt.channels)) {
      const m = c.model;
      if (!m || m["iri_measured" + ir] === undefined) continue;
      rows += `<tr><td class="text">${JR.esc(name)}</td><td>${JR.fmt(m["iri_measured" + ir])}</td><td>${JR.fmt(m["iri_joints" + ir])}</td>` +
        `<td>${JR.fmt(m["iri_smoothed_direct" + ir])}</td><td>${JR.fmt(m.psi_measured)}</td><td>${JR.fmt(m.psi_smoothed_direct)}</td></tr>`;
    }
    if (!rows) return "";
    return `<h2>What grinding or sealing the joints would buy (measured steps removed)</h2><table id="smoothing"><tr><th class="text">channel</th>` +
      `<th>IRI measured [${I}]</th><th>IRI from the faults [${I}]</th><th>IRI smoothed [${I}]</th><th>PSI measured</th><th>PSI smoothed</th></tr>${rows}</table>`;
  }

  function sectionsTable(flt, L, F, I, l, fk, ir) {
    const sec = flt.sections;
    if (!sec || !sec.sections) return "";
    let rows = "";
    for (const r of sec.sections.slice(0, 60)) {
      rows += `<tr><td>${JR.fmt(r["start" + l], 6)}</td><td>${JR.fmt(r["end" + l], 6)}</td><td>${r.n_joints}</td><td>${JR.fmt(r["faulting_metric" + fk])}</td>` +
        `<td class="text ${r.faulting_rating}">${r.faulting_rating || "n/a"}</td><td>${JR.fmt(r["mri" + ir] ?? (r.iri_by_channel[0] || {})["iri" + ir])}</td><td class="text ${r.iri_rating}">${r.iri_rating || "n/a"}</td></tr>`;
    }
    return `<h2>Sections of ${JR.fmt(sec["section_length" + l])} ${L}: ratings by 23 CFR 490.313</h2><table class="sections"><tr><th>from [${L}]</th><th>to [${L}]</th>` +
      `<th>joints</th><th>faulting metric [${F}]</th><th class="text">faulting</th><th>IRI [${I}]</th><th class="text">IRI</th></tr>${rows}</table>`;
  }

  function draw(i, iri, flt, plot) {
    const us = last.iri.units === "us";
    const L = us ? "ft" : "m", I = us ? "in/mi" : "m/km", F = us ? "in" : "mm";
    const dk = us ? "distance_ft" : "distance_m", ek = us ? "elevation_in" : "elevation_mm", ik = us ? "iri_in_per_mi" : "iri_m_per_km";
    const l = us ? "_ft" : "_m", ir = us ? "_in_per_mi" : "_m_per_km", fk = us ? "_in" : "_mm";
    if (plot && plot.profile) {
      const tr = Object.entries(plot.profile).map(([n, s]) => ({ x: s[dk], y: s[ek], name: n, mode: "lines", line: { width: 1 } }));
      if (flt) for (const [n, c] of Object.entries(flt.channels)) {
        if (!c.joints) continue;
        const s = plot.profile[n]; if (!s) continue;
        const x = c.joints.map((j) => j["position" + l]);
        tr.push({ x, y: x.map(() => Math.min(...s[ek].filter((v) => v !== null))), name: "joints " + n, mode: "markers",
          marker: { symbol: "triangle-up", size: 7 }, text: c.joints.map((j) => "fault " + JR.fmt(j["fault" + fk]) + " " + F), hoverinfo: "x+text" });
      }
      Plotly.react(`p-profile-${i}`, tr, JR.layout("Profile with the joints found (zoom: drag; reset: double-click)", "distance [" + L + "]", "elevation [" + F + "]"), { responsive: true });
    }
    const segs = {};
    for (const s of iri.segments) (segs[s.channel] = segs[s.channel] || []).push(s);
    Plotly.react(`p-segments-${i}`, Object.entries(segs).map(([n, rows]) => ({ type: "bar", name: n,
      x: rows.map((r) => (r["start" + l] + r["end" + l]) / 2), y: rows.map((r) => r["iri" + ir]), width: rows.map((r) => 0.9 * r["length" + l] / Object.keys(segs).length) })),
    JR.layout("IRI per " + JR.fmt(iri["segment_length" + l]) + " " + L + " segment", "distance [" + L + "]", "IRI [" + I + "]", { barmode: "group" }), { responsive: true });
    if (plot && plot.continuous) {
      const tr = Object.entries(plot.continuous).map(([n, s]) => ({ x: s[dk], y: s[ik], name: n, mode: "lines", line: { width: 1 } }));
      const shapes = [];
      for (const sp of Object.values(iri.localized_roughness || {})) {
        const thr = sp["threshold" + ir];
        if (thr !== undefined) shapes.push({ type: "line", xref: "paper", x0: 0, x1: 1, y0: thr, y1: thr, line: { color: "#c62828", dash: "dot" } });
        for (const s of sp.spots || []) shapes.push({ type: "rect", yref: "paper", y0: 0, y1: 1, x0: s["start" + l], x1: s["end" + l], fillcolor: "#c62828", opacity: 0.15, line: { width: 0 } });
      }
      Plotly.react(`p-continuous-${i}`, tr, JR.layout("Continuous IRI (" + JR.esc(form.querySelector("[name=continuous_window]").value || "7.62m") + " window), localized roughness", "distance [" + L + "]", "IRI [" + I + "]", { shapes }), { responsive: true });
    }
    if (flt) Plotly.react(`p-faults-${i}`, Object.entries(flt.channels).filter(([, c]) => c.joints).map(([n, c]) => ({ type: "histogram", name: n, opacity: 0.7,
      x: c.joints.map((j) => j["fault" + fk]) })), JR.layout("Fault distribution (AASHTO R 36 sign)", "fault [" + F + "]", "joints", { barmode: "overlay" }), { responsive: true });
  }

  // The files left out of the reports, each with its one-line error, beside the buttons.
  function listFailures(lines) {
    const ul = document.getElementById("dl-failures");
    ul.innerHTML = lines.length ? "<li class=\"head\">Not in the reports:</li>" + lines.map((l) => `<li>${JR.esc(l)}</li>`).join("") : "";
    ul.hidden = !lines.length;
  }

  // Records, plots and failures belong to an upload by the server's upload_id, never by
  // name: two files may both be called profile.erd.
  function show(body) {
    last = body;
    let html = "";
    (body.errors || []).forEach((e) => { html += `<p class="error">${JR.esc(e)}</p>`; });
    const of = (list, iri) => list.find((r) => r.upload_id === iri.upload_id);
    body.iri.files.forEach((iri, i) => {
      html += `<div class="file" data-upload="${JR.esc(iri.upload_id)}">` + fileSection(i, iri, of(body.faults.files, iri), of(body.plots, iri)) + "</div>";
    });
    report.innerHTML = html;
    body.iri.files.forEach((iri, i) => draw(i, iri, of(body.faults.files, iri), of(body.plots, iri)));
    document.getElementById("dl-iri").disabled = document.getElementById("dl-faults").disabled = false;
    for (const t of ["segments", "joints", "sections"]) document.getElementById("dl-" + t).disabled = !(body.csv || {})[t];
    for (const b of document.querySelectorAll("[data-kind]")) b.disabled = !body.iri.files.length;
    listFailures((body.uploads || []).filter((u) => !u.ok).flatMap((u) => u.errors));
  }

  JR.fromUrl(form);
  document.getElementById("analyse").addEventListener("click", () => send(exampleFile && !document.getElementById("files").files.length ? [exampleFile] : [...document.getElementById("files").files]));
  document.getElementById("example").addEventListener("click", async () => {
    const r = await fetch("/api/example-profile");
    exampleFile = new File([await r.blob()], "example_jcp.erd");
    document.getElementById("files").value = "";
    send([exampleFile]);
  });
  document.getElementById("files").addEventListener("change", () => { exampleFile = null; });
  document.getElementById("dl-iri").addEventListener("click", () => JR.download("iri.json", JSON.stringify(last.iri, null, 2)));
  document.getElementById("dl-faults").addEventListener("click", () => JR.download("faults.json", JSON.stringify(last.faults, null, 2)));
  for (const b of document.querySelectorAll("[data-kind]")) b.addEventListener("click", () => downloadReport(b));
  for (const t of ["segments", "joints", "sections"])
    document.getElementById("dl-" + t).addEventListener("click", () => JR.download(t + ".csv", last.csv[t], "text/csv"));
})();
