// Requests to the cbtreq serving this page (same origin only). A document is the editor's
// text: a JSON CBT document or BehaviorTree.CPP XML; options go as query parameters, which
// take either kind, and a state to check goes into the document (XML is wrapped for it as
// {"btcpp_xml": text, "initial_state": ...}).

export function isXml(text) {
  return text.trimStart().startsWith('<');
}

function body(text, initialState) {
  if (!initialState) {
    return { text, type: isXml(text) ? 'application/xml' : 'application/json' };
  }
  let doc;
  if (isXml(text)) {
    doc = { btcpp_xml: text };
  } else {
    try {
      doc = JSON.parse(text);
    } catch {
      return { text, type: 'application/json' };  // the server says where it is malformed
    }
  }
  if (doc === null || typeof doc !== 'object' || Array.isArray(doc)) return { text, type: 'application/json' };
  doc.initial_state = initialState;
  return { text: JSON.stringify(doc), type: 'application/json' };
}

// POSTs the document to `route` with `options` as query parameters; resolves to
// {ok, status, json} (a problem document when !ok), or rejects when the server is unreachable.
export async function post(route, text, options = {}, initialState = null, raw = false) {
  const query = new URLSearchParams();
  for (const [k, v] of Object.entries(options)) if (v !== undefined && v !== '') query.set(k, String(v));
  const b = body(text, initialState);
  const q = query.toString();
  const url = q ? `${route}?${q}` : route;
  const res = await fetch(url, { method: 'POST', headers: { 'Content-Type': b.type }, body: b.text });
  const type = res.headers.get('Content-Type') || '';
  // raw: a 200's body as text in `detail` (an exported document, its key order as written)
  const json = type.includes('json') && !(raw && res.ok) ? await res.json() : { detail: await res.text() };
  return { ok: res.ok, status: res.status, json };
}
