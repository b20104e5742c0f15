// Where a problem points in the editor's text: a JSON Pointer into a JSON document (found by a
// scan of the text, so it lands on the value as written), "line L, column C" of a malformed
// JSON text, or the line (and column) an XML error carries.

// Offsets [from, to) of every value in a JSON text, by JSON Pointer; stops quietly at the
// first syntax error (the server reports that one).
export function jsonValueRanges(text) {
  const ranges = new Map();
  let i = 0;
  const ws = () => { while (i < text.length && ' \t\n\r'.includes(text[i])) i++; };
  const string = () => {
    const start = i++;
    while (i < text.length && text[i] !== '"') i += text[i] === '\\' ? 2 : 1;
    i++;
    return JSON.parse(text.slice(start, i));
  };
  const value = (pointer) => {
    ws();
    const from = i;
    const c = text[i];
    if (c === '{') {
      i++; ws();
      while (text[i] === '"') {
        const key = string(); ws();
        if (text[i] !== ':') throw new Error('syntax');
        i++;
        value(pointer + '/' + key.replace(/~/g, '~0').replace(/\//g, '~1'));
        ws();
        if (text[i] === ',') { i++; ws(); }
      }
      if (text[i] !== '}') throw new Error('syntax');
      i++;
    } else if (c === '[') {
      i++; ws();
      for (let k = 0; text[i] !== ']'; k++) {
        value(pointer + '/' + k);
        ws();
        if (text[i] === ',') i++;
        else if (text[i] !== ']') throw new Error('syntax');
      }
      i++;
    } else if (c === '"') {
      string();
    } else {
      const m = /^[^,\]\}\s]+/.exec(text.slice(i, i + 64));
      if (!m) throw new Error('syntax');
      i += m[0].length;
    }
    ranges.set(pointer, [from, i]);
  };
  try { value(''); } catch { /* the ranges up to the error stand */ }
  return ranges;
}

function lineRange(text, line, column) {
  const lines = text.split('\n');
  const l = Math.min(Math.max(line, 1), lines.length);
  let from = 0;
  for (let k = 0; k < l - 1; k++) from += lines[k].length + 1;
  const to = from + lines[l - 1].length;
  const at = column ? Math.min(from + column - 1, to) : from;
  return [at, Math.max(to, at)];
}

// The editor ranges of a problem document's errors: [{range: [from, to], message}]. A problem
// without errors (a timeout, an overload) has no place in the text: no marks. An error at the
// whole document marks its first character.
export function problemMarks(text, problem) {
  const errors = problem.errors || [];
  const ranges = text.trimStart().startsWith('<') ? null : jsonValueRanges(text);
  return errors.map((e) => {
    const message = `${problem.title || 'Error'}: ${e.detail || problem.detail || ''}`;
    if (e.line && e.file) return { range: lineRange(text, 1, 1), message: `${placeText(e)}: ${message}` };
    if (e.line) return { range: lineRange(text, e.line, e.column), message };
    const at = /line (\d+), column (\d+)/.exec(problem.detail || '');
    if (problem.type && problem.type.endsWith(':malformed-json') && at) {
      return { range: lineRange(text, Number(at[1]), Number(at[2])), message };
    }
    let p = e.pointer || '';
    while (ranges && p && !ranges.has(p)) p = p.slice(0, p.lastIndexOf('/'));  // an unknown field: its object
    const r = p && ranges && ranges.get(p);
    return { range: r || [0, Math.min(text.length, 1)], message };
  });
}

// The 1-based line of an offset.
export function lineOf(text, offset) {
  let line = 1;
  for (let k = 0; k < offset && k < text.length; k++) if (text[k] === '\n') line++;
  return line;
}

// Where an XML error or node is, in words: "line 4", or "nav2_model.xml:14" in an included file
// (which the editor does not hold).
export function placeText(at) {
  return at.file ? `${at.file}:${at.line}` : `line ${at.line}`;
}
