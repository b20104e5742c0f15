// The Format button: a document pretty-printed. JSON with two-space indents (keys in their
// order); BehaviorTree.CPP XML with one element per line, two-space indents, attributes,
// comments and the XML declaration kept. Throws an Error saying why a document does not parse.
import { isXml } from './api.js';

const escapeAttr = (v) => v.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;').replace(/"/g, '&quot;');
const escapeText = (v) => v.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');

function xmlLines(node, depth, out) {
  const pad = '  '.repeat(depth);
  for (const c of node.childNodes) {
    if (c.nodeType === 1) {  // an element
      const attrs = [...c.attributes].map((a) => ` ${a.name}="${escapeAttr(a.value)}"`).join('');
      const kids = [...c.childNodes].filter((k) => k.nodeType !== 3 || k.textContent.trim());
      if (!kids.length) {
        out.push(`${pad}<${c.nodeName}${attrs}/>`);
      } else if (kids.length === 1 && kids[0].nodeType === 3) {
        out.push(`${pad}<${c.nodeName}${attrs}>${escapeText(kids[0].textContent.trim())}</${c.nodeName}>`);
      } else {
        out.push(`${pad}<${c.nodeName}${attrs}>`);
        xmlLines(c, depth + 1, out);
        out.push(`${pad}</${c.nodeName}>`);
      }
    } else if (c.nodeType === 8) {
      out.push(`${pad}<!--${c.data}-->`);
    } else if (c.nodeType === 4) {
      out.push(`${pad}<![CDATA[${c.data}]]>`);
    } else if (c.nodeType === 7) {
      out.push(`${pad}<?${c.target} ${c.data}?>`);
    } else if (c.nodeType === 3 && c.textContent.trim()) {
      out.push(pad + escapeText(c.textContent.trim()));
    }
  }
}

export function formatted(doc) {
  if (!isXml(doc)) {
    try {
      return JSON.stringify(JSON.parse(doc), null, 2) + '\n';
    } catch (e) {
      throw new Error(`the JSON does not parse (${e.message})`);
    }
  }
  const parsed = new DOMParser().parseFromString(doc, 'application/xml');
  const error = parsed.querySelector('parsererror');
  if (error) throw new Error(`the XML does not parse (${error.textContent.split('\n')[0]})`);
  const out = [];
  const declaration = doc.trimStart().match(/^<\?xml[^>]*\?>/);
  if (declaration) out.push(declaration[0]);
  xmlLines(parsed, 0, out);
  return out.join('\n') + '\n';
}
