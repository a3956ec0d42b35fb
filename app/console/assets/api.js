// The public API of the same origin, and nothing else: every call goes through `call`.
// The service's root is two levels above this module (<root>/console/assets/api.js).

export const ROOT = new URL("../../", import.meta.url);

let apiKey = sessionStorage.getItem("pmc-console-key") || "";

export function setApiKey(key) {
  apiKey = key || "";
  if (apiKey) sessionStorage.setItem("pmc-console-key", apiKey);
  else sessionStorage.removeItem("pmc-console-key");
}

export function getApiKey() {
  return apiKey;
}

/** An absolute URL of the service: `path` ("v1/schedule") with the query `params`. */
export function url(path, params) {
  const u = new URL(path.replace(/^\//, ""), ROOT);
  for (const [k, v] of Object.entries(params || {})) {
    if (v !== undefined && v !== null && v !== "") u.searchParams.set(k, String(v));
  }
  return u;
}

/** The error of an answer: the service's `{code, message, detail}` with the status. */
export class ApiError extends Error {
  constructor(status, body) {
    super(body && body.message ? body.message : `HTTP ${status}`);
    this.status = status;
    this.code = (body && body.code) || (status ? `http_${status}` : "network_error");
    this.detail = (body && body.detail) || {};
  }
  get field() {
    return this.detail.field ?? null;
  }
  get index() {
    return this.detail.index ?? null;
  }
  /** "422 unreachable_pose: <message> (field motion.end, index 3)" */
  describe() {
    const where = [];
    if (this.field) where.push(`field ${this.field}`);
    if (this.index !== null && this.index !== undefined) where.push(`index ${this.index}`);
    const status = this.status ? `${this.status} ` : "";
    return `${status}${this.code}: ${this.message}${where.length ? ` (${where.join(", ")})` : ""}`;
  }
}

/**
 * One request to the service: `method`, `path`, `{query, json, csv, accept}`.
 * Answers `{answer, response}`: the parsed JSON, or the text (`blob`: the bytes as they
 * came); throws an ApiError.
 */
export async function call(method, path, { query, json, csv, accept, blob } = {}) {
  const headers = { Accept: accept || "application/json" };
  let body;
  if (json !== undefined) {
    headers["Content-Type"] = "application/json";
    body = JSON.stringify(json);
  } else if (csv !== undefined) {
    headers["Content-Type"] = "text/csv";
    body = csv;
  }
  if (apiKey) headers["X-API-Key"] = apiKey;
  let response;
  try {
    response = await fetch(url(path, query), { method, headers, body });
  } catch (exc) {
    throw new ApiError(0, { code: "network_error", message: `the service did not answer (${exc.message})` });
  }
  const type = response.headers.get("content-type") || "";
  if (!response.ok) {
    let parsed = null;
    if (type.includes("json")) parsed = await response.json().catch(() => null);
    throw new ApiError(response.status, parsed || { message: response.statusText });
  }
  const answer = blob ? await response.blob() : type.includes("json") ? await response.json() : await response.text();
  return { answer, response };
}
