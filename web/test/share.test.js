// The shareable link (src/share.js): the document survives the trip through the fragment, and
// a fragment that holds none (or garbage) gives none.
import test from 'node:test';
import assert from 'node:assert/strict';
import { shareLink, documentOfLink } from '../src/share.js';

globalThis.location = { origin: 'http://127.0.0.1:8080', pathname: '/' };

test('a document goes into the fragment and comes back the same', async () => {
  const text = '{"conditions": ["ÄÖ", "ß"], "tree": {"type": "action", "action": "A"}}\n' + 'x'.repeat(100000);
  const link = await shareLink(text);
  assert.match(link, /^http:\/\/127\.0\.0\.1:8080\/#doc=[A-Za-z0-9_-]+$/);
  assert.ok(link.length < 2000, `deflated: ${link.length} characters`);
  assert.equal(await documentOfLink(new URL(link).hash), text);
});

test('a fragment without a document, or with garbage, gives none', async () => {
  assert.equal(await documentOfLink(''), null);
  assert.equal(await documentOfLink('#other=1'), null);
  assert.equal(await documentOfLink('#doc=not-deflate'), null);
  assert.equal(await documentOfLink('#doc=a+b'), null);
});
