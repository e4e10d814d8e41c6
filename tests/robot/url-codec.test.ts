import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { deflateSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { decodeRobot, encodeRobot, fragmentValue, robotFragment } from '../../src/robot/url-codec';
import { run } from '../../src/cli/main';

const EX = join(__dirname, '../../examples');
const b64url = (bytes: Uint8Array) => Buffer.from(bytes).toString('base64url');
const pack = (text: string, version = 1) =>
  `${version}.${b64url(deflateSync(new TextEncoder().encode(text)))}`;

describe('URL codec', () => {
  for (const file of readdirSync(EX).filter((f) => f.endsWith('.json'))) {
    it(`round-trips examples/${file}`, () => {
      const doc = JSON.parse(readFileSync(join(EX, file), 'utf8'));
      const frag = robotFragment(doc);
      expect(frag).toMatch(/^#r=1\.[A-Za-z0-9_-]+$/);
      const back = decodeRobot(fragmentValue(frag)!);
      expect(back.ok).toBe(true);
      if (back.ok) expect(back.doc).toEqual(doc);
    });
  }

  const good = JSON.parse(readFileSync(join(EX, 'planar-2r.json'), 'utf8'));
  const hostile: [string, string, RegExp][] = [
    ['truncated', encodeRobot(good).slice(0, 40), /truncated or corrupted/],
    ['corrupted characters', encodeRobot(good).replace(/.$/, '*'), /corrupted/],
    [
      'garbage bytes',
      `1.${b64url(new Uint8Array([1, 2, 3, 4, 5]))}`,
      /truncated or corrupted|corrupted/,
    ],
    ['not JSON', pack('{"links": ['), /not valid JSON/],
    ['a future version', pack(JSON.stringify(good), 2), /newer version of dynagen \(format 2\)/],
    ['no version', 'abc', /not a dynagen robot link/],
    [
      'script in a name',
      pack(JSON.stringify({ ...good, name: '<img src=x onerror=alert(1)>' })),
      /name: may not contain </,
    ],
    [
      '__proto__ keys',
      pack('{"__proto__": {"polluted": true}, "links": [{"type": "R", "mass": "1"}]}'),
      /__proto__: unknown field/,
    ],
    [
      '__proto__ in a link',
      pack('{"links": [{"type": "R", "mass": "1", "__proto__": {"x": 1}}]}'),
      /links\[0\]\.__proto__: unknown field/,
    ],
    [
      'a 10 MB string',
      pack(JSON.stringify({ ...good, name: 'x'.repeat(10 * 1024 * 1024) })),
      /too large/,
    ],
    [
      '1000 links',
      pack(
        JSON.stringify({ links: Array.from({ length: 1000 }, () => ({ type: 'R', mass: '1' })) }),
      ),
      /at most 512 links|too large/,
    ],
    ['an over-long link', 'x'.repeat(200_000), /too long/],
    [
      'an expression that is code',
      pack(JSON.stringify({ links: [{ type: 'R', mass: 'process.exit(1)' }] })),
      /links\[0\]\.mass/,
    ],
  ];
  for (const [what, value, re] of hostile) {
    it(`rejects ${what} with a reason`, () => {
      const r = decodeRobot(value);
      expect(r.ok).toBe(false);
      if (!r.ok) expect(r.reason).toMatch(re);
      expect(({} as Record<string, unknown>).polluted).toBeUndefined();
    });
  }

  it('writes standard base64url (Node agrees) for every length', async () => {
    const { inflateSync } = await import('fflate');
    for (let len = 0; len < 40; len++) {
      const doc = { name: 'x'.repeat(len), links: [{ type: 'R', mass: 1 }] };
      const part = encodeRobot(doc).slice(2);
      const bytes = new Uint8Array(Buffer.from(part, 'base64url'));
      expect(JSON.parse(new TextDecoder().decode(inflateSync(bytes)))).toEqual(doc);
      expect(Buffer.from(bytes).toString('base64url')).toBe(part);
    }
  });

  it('finds the r value among other fragment parts', () => {
    expect(fragmentValue('#x=1&r=1.abc')).toBe('1.abc');
    expect(fragmentValue('#nothing')).toBeUndefined();
  });

  it('dynagen url prints the fragment of a robot file', () => {
    let out = '';
    const status = run(
      ['url', join(EX, 'stanford-1988.json'), '--base', 'http://localhost:5173/'],
      { out: (s) => (out += s), err: () => {} },
    );
    expect(status).toBe(0);
    const value = fragmentValue(out.trim().replace('http://localhost:5173/', ''))!;
    const r = decodeRobot(value);
    expect(r.ok && r.robot.links.length).toBe(3);
  });
});
