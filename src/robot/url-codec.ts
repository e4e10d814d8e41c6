/**
 * The robot in a URL fragment: `#r=1.<base64url(deflate-raw(JSON))>`, versioned so that
 * later versions can change the encoding. Decoding never trusts its input: sizes are
 * bounded before and after inflating, the JSON goes through parseRobot like any file, and
 * every failure is a reason for a notice (the page then opens the default robot).
 */
import { deflateSync, inflateSync, strFromU8, strToU8 } from 'fflate';
import { parseRobot } from './parse';
import type { RobotModel } from './types';

export const URL_CODEC_VERSION = 1;
/** The longest fragment accepted (characters). */
export const MAX_FRAGMENT_LENGTH = 100_000;
/** The largest inflated document accepted (bytes). */
export const MAX_DOCUMENT_BYTES = 256 * 1024;

export type DecodeResult =
  { ok: true; doc: Record<string, unknown>; robot: RobotModel } | { ok: false; reason: string };

const ALPHABET = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';
const DECODE = new Int16Array(128).fill(-1);
for (let i = 0; i < ALPHABET.length; i++) DECODE[ALPHABET.charCodeAt(i)] = i;

/** base64url without padding (RFC 4648 §5); written here so the core needs no DOM. */
function toBase64Url(bytes: Uint8Array): string {
  const out: string[] = [];
  for (let i = 0; i < bytes.length; i += 3) {
    const [a, b, c] = [bytes[i]!, bytes[i + 1], bytes[i + 2]];
    const n = (a << 16) | ((b ?? 0) << 8) | (c ?? 0);
    out.push(ALPHABET[(n >> 18) & 63]!, ALPHABET[(n >> 12) & 63]!);
    if (b !== undefined) out.push(ALPHABET[(n >> 6) & 63]!);
    if (c !== undefined) out.push(ALPHABET[n & 63]!);
  }
  return out.join('');
}

function fromBase64Url(text: string): Uint8Array | undefined {
  if (text.length % 4 === 1) return undefined;
  const out = new Uint8Array(Math.floor((text.length * 3) / 4));
  let o = 0;
  for (let i = 0; i < text.length; i += 4) {
    let n = 0;
    const chunk = Math.min(4, text.length - i);
    for (let k = 0; k < 4; k++) {
      const code = k < chunk ? text.charCodeAt(i + k) : 65; // 'A' pads
      const v = code < 128 ? DECODE[code]! : -1;
      if (v < 0) return undefined;
      n = (n << 6) | v;
    }
    out[o++] = (n >> 16) & 255;
    if (chunk > 2) out[o++] = (n >> 8) & 255;
    if (chunk > 3) out[o++] = n & 255;
  }
  return out.subarray(0, o);
}

/** The fragment value for a robot document (without the leading `#r=`). */
export function encodeRobot(doc: unknown): string {
  const json = strToU8(JSON.stringify(doc));
  return `${URL_CODEC_VERSION}.${toBase64Url(deflateSync(json, { level: 9 }))}`;
}

/** `#r=…` for a robot document. */
export function robotFragment(doc: unknown): string {
  return `#r=${encodeRobot(doc)}`;
}

/** The `r` value of a location hash such as `#r=1.xyz`, or undefined when there is none. */
export function fragmentValue(hash: string): string | undefined {
  const h = hash.startsWith('#') ? hash.slice(1) : hash;
  for (const part of h.split('&')) {
    if (part.startsWith('r=')) return part.slice(2);
  }
  return undefined;
}

export function decodeRobot(value: string): DecodeResult {
  if (value.length > MAX_FRAGMENT_LENGTH)
    return { ok: false, reason: `the link is too long (${value.length} characters)` };
  const dot = value.indexOf('.');
  const version = dot > 0 ? Number(value.slice(0, dot)) : NaN;
  if (!Number.isInteger(version))
    return { ok: false, reason: 'the link is not a dynagen robot link' };
  if (version > URL_CODEC_VERSION) {
    return {
      ok: false,
      reason: `the link is from a newer version of dynagen (format ${version}); this page reads format ${URL_CODEC_VERSION}`,
    };
  }
  if (version < 1) return { ok: false, reason: `unknown link format ${version}` };
  const bytes = fromBase64Url(value.slice(dot + 1));
  if (!bytes || bytes.length === 0)
    return { ok: false, reason: 'the link is corrupted (not base64url)' };
  let json: Uint8Array;
  try {
    const out = new Uint8Array(MAX_DOCUMENT_BYTES + 1);
    json = inflateSync(bytes, { out });
    if (json.length > MAX_DOCUMENT_BYTES)
      return { ok: false, reason: 'the robot in the link is too large' };
  } catch {
    return { ok: false, reason: 'the link is truncated or corrupted (it does not decompress)' };
  }
  let doc: unknown;
  try {
    doc = JSON.parse(strFromU8(json));
  } catch {
    return { ok: false, reason: 'the link is corrupted (not valid JSON)' };
  }
  const parsed = parseRobot(doc);
  if (!parsed.ok) {
    const e = parsed.errors[0]!;
    return {
      ok: false,
      reason: `the robot in the link is invalid: ${e.path ? `${e.path}: ` : ''}${e.message}`,
    };
  }
  return { ok: true, doc: doc as Record<string, unknown>, robot: parsed.robot };
}
