// Where the page marks a problem in the editor (src/locate.js): JSON Pointers found in the text
// as written, malformed JSON by its line and column, XML by its line.
import test from 'node:test';
import assert from 'node:assert/strict';
import { jsonValueRanges, problemMarks, lineOf } from '../src/locate.js';

const doc = `{
  "conditions": ["a", "b"],
  "actions": {"A/B": {"pre": ["a"], "post": []}, "C~": {"pre": [], "post": ["b"]}},
  "tree": {"type": "sequence", "children": [
    {"type": "action", "action": "A/B"},
    {"type": "action", "action": "Nope"}]}
}`;

const at = (text, range) => text.slice(range[0], range[1]);

test('every value is found by its pointer, escapes included', () => {
  const r = jsonValueRanges(doc);
  assert.equal(at(doc, r.get('/conditions/1')), '"b"');
  assert.equal(at(doc, r.get('/actions/A~1B/pre')), '["a"]');
  assert.equal(at(doc, r.get('/actions/C~0/post/0')), '"b"');
  assert.equal(at(doc, r.get('/tree/children/1/action')), '"Nope"');
  assert.deepEqual(r.get(''), [0, doc.length]);
});

test('numbers, literals and strings with escaped quotes', () => {
  const text = '{"a": [1, -2.5e3, true, null], "b\\"c": "x\\"y", "d": {}}';
  const r = jsonValueRanges(text);
  assert.equal(at(text, r.get('/a/1')), '-2.5e3');
  assert.equal(at(text, r.get('/a/3')), 'null');
  assert.equal(at(text, r.get('/b"c')), '"x\\"y"');
  assert.equal(at(text, r.get('/d')), '{}');
});

test('a text broken midway keeps the values before the break', () => {
  const r = jsonValueRanges('{"a": 1, "b": [2, ');
  assert.deepEqual(r.get('/a'), [6, 7]);
  assert.equal(r.has('/b/1'), false);
});

test('a problem is marked at its pointer, or at the nearest value above it', () => {
  const problem = {
    type: 'urn:cbtreq:problem:model-check-failed', title: 'Model check failed',
    errors: [{ pointer: '/tree/children/1/action', detail: "unknown action 'Nope'" },
             { pointer: '/tree/children/0/colour', detail: "unknown field 'colour'" }],
  };
  const [unknown, field] = problemMarks(doc, problem);
  assert.equal(at(doc, unknown.range), '"Nope"');
  assert.equal(lineOf(doc, unknown.range[0]), 6);
  assert.equal(at(doc, field.range), '{"type": "action", "action": "A/B"}');
  assert.match(unknown.message, /^Model check failed: unknown action 'Nope'/);
});

test('malformed JSON by the line and column of its detail', () => {
  const text = '{\n  "a": [1,\n  }\n}';
  const [m] = problemMarks(text, {
    type: 'urn:cbtreq:problem:malformed-json', title: 'Malformed JSON',
    detail: "line 3, column 3: syntax error while parsing value - unexpected '}'",
    errors: [{ pointer: '/a/1', detail: "line 3, column 3: syntax error while parsing value - unexpected '}'" }],
  });
  assert.equal(lineOf(text, m.range[0]), 3);
  assert.equal(m.range[0], text.indexOf('}'));
});

test('an XML error by its line and column', () => {
  const text = '<root>\n <BehaviorTree ID="Main">\n  <Foo>\n </BehaviorTree>\n</root>';
  const [m] = problemMarks(text, {
    type: 'urn:cbtreq:problem:malformed-xml', title: 'Malformed XML',
    errors: [{ pointer: '/btcpp_xml', detail: 'mismatched element', line: 3, column: 3 }],
  });
  assert.equal(lineOf(text, m.range[0]), 3);
  assert.equal(at(text, m.range), '<Foo>');
});

test('a problem without errors has no place; one at the whole document marks its start', () => {
  assert.deepEqual(problemMarks('{}', { title: 'Timeout', detail: 'no answer within 10 ms' }), []);
  const [m] = problemMarks('[1]', { title: 'Invalid document', errors: [{ pointer: '', detail: 'must be an object' }] });
  assert.deepEqual(m.range, [0, 1]);
  assert.equal(m.message, 'Invalid document: must be an object');
});
