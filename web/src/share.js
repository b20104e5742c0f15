// A shareable link holds the document in its fragment (#doc=...), deflated and base64url
// coded: browsers never send a fragment to any server, this one included.

function toBase64Url(bytes) {
  let s = '';
  for (let k = 0; k < bytes.length; k += 0x8000) s += String.fromCharCode(...bytes.subarray(k, k + 0x8000));
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text) {
  const s = atob(text.replace(/-/g, '+').replace(/_/g, '/'));
  return Uint8Array.from(s, (c) => c.charCodeAt(0));
}

async function through(stream, bytes) {
  const out = new Response(new Blob([bytes]).stream().pipeThrough(stream));
  return new Uint8Array(await out.arrayBuffer());
}

export async function shareLink(text) {
  const packed = await through(new CompressionStream('deflate-raw'), new TextEncoder().encode(text));
  return `${location.origin}${location.pathname}#doc=${toBase64Url(packed)}`;
}

// The document of a link's fragment, or null when it holds none (or one that cannot be read).
export async function documentOfLink(hash) {
  const m = /^#doc=([A-Za-z0-9_-]+)$/.exec(hash);
  if (!m) return null;
  try {
    return new TextDecoder().decode(await through(new DecompressionStream('deflate-raw'), fromBase64Url(m[1])));
  } catch {
    return null;
  }
}
