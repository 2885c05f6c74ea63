"use strict";
// The API's OpenAPI schema as a page (the framework's own docs pages load scripts from a CDN).
(async function () {
  const spec = await (await fetch("/openapi.json")).json();
  let h = `<p>${JR.esc(spec.info.summary || "")} ${JR.esc(spec.info.description || "")}</p>` +
    `<p>The schema: <a href="/openapi.json">/openapi.json</a>.</p>`;
  for (const [path, ops] of Object.entries(spec.paths)) {
    for (const [method, op] of Object.entries(ops)) {
      h += `<h2><code>${method.toUpperCase()} ${JR.esc(path)}</code></h2><p>${JR.esc(op.description || op.summary || "")}</p>`;
      const params = op.parameters || [];
      const body = (((op.requestBody || {}).content || {})["multipart/form-data"] || {}).schema;
      const rows = params.map((p) => [p.name, p.schema && p.schema.default, (p.schema && p.schema.enum || []).join(", "), p.description]);
      if (body) for (const [n, p] of Object.entries(body.properties)) rows.push([n, p.default, (p.enum || []).join(", "), p.description]);
      if (rows.length) h += `<table><tr><th>${body ? "form field" : "query"}</th><th>default</th><th>choices</th><th>meaning</th></tr>` +
        rows.map((r) => `<tr>${r.map((c) => `<td>${JR.esc(c === undefined || c === null ? "" : c)}</td>`).join("")}</tr>`).join("") + `</table>`;
      const codes = Object.entries(op.responses || {}).filter(([c]) => c !== "200").map(([c, r]) => `${c}: ${JR.esc(r.description)}`);
      if (codes.length) h += `<p class="status">${codes.join("; ")}</p>`;
    }
  }
  document.getElementById("api").innerHTML = h;
})();
