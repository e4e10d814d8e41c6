import { describe, expect, it } from 'vitest';
import { rnea } from '../../src/numeric/newton-euler';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import {
  addLink,
  cellErrors,
  docSymbols,
  linkFields,
  moveLink,
  removeLink,
  setLinkField,
  toJson,
  toRobotDoc,
  valueRows,
} from '../../src/ui/form-model';
import { derive } from '../../src/dynamics/derive';
import { parseRobotOrThrow } from '../../src/robot/parse';

const EX = join(__dirname, '../../examples');
const load = (f: string) =>
  JSON.parse(readFileSync(join(EX, f), 'utf8')) as Record<string, unknown>;

describe('form model', () => {
  for (const f of readdirSync(EX).filter((f) => f.endsWith('.json'))) {
    it(`round-trips examples/${f} through the form without changing its equations`, () => {
      const raw = load(f);
      const viaForm = parseRobotOrThrow(toJson(toRobotDoc(raw)));
      const direct = parseRobotOrThrow(raw);
      expect(viaForm.symbols).toEqual(direct.symbols);
      expect(viaForm.base).toEqual(direct.base);
      expect(viaForm.baseBody).toEqual(direct.baseBody);
      if (direct.base === 'floating') {
        // no closed form: the same numbers
        const n = direct.links.length;
        const q = [0.1, 0.2, 0.3, 0, 0.6, 0, 0.8, ...new Array<number>(n).fill(0.4)];
        const v = new Array<number>(6 + n).fill(0.3);
        expect(rnea(numericRobot(viaForm), q, v, v)).toEqual(rnea(numericRobot(direct), q, v, v));
      } else if (direct.links.length <= 3) {
        const a = derive(viaForm);
        const b = derive(direct);
        a.tau.forEach((t, i) => expect(t.equals(b.tau[i]!)).toBe(true));
      }
    });
  }

  it('the urdf convention: its own columns, and switching keeps what was typed in either', () => {
    const doc = toRobotDoc(load('planar-2r.json'));
    setLinkField(doc.links[0]!, 'a', 'L9');
    doc.convention = 'urdf';
    setLinkField(doc.links[0]!, 'xyz[2]', 'h1');
    setLinkField(doc.links[1]!, 'axis[0]', '2');
    const json = toJson(doc) as { links: Record<string, unknown>[] };
    expect(json.links[0]).toHaveProperty('xyz', ['0', '0', 'h1']);
    expect(json.links[0]).not.toHaveProperty('a');
    expect(docSymbols(doc)).toContain('h1');
    expect(docSymbols(doc)).not.toContain('L9');
    expect(cellErrors(doc).get('links[1].axis')).toMatch(/unit vector/);
    doc.convention = 'standard';
    const back = toJson(doc) as { links: Record<string, unknown>[] };
    expect(back.links[0]).toHaveProperty('a', 'L9');
    expect(back.links[0]).not.toHaveProperty('xyz');
    expect(docSymbols(doc)).toContain('L9');
    expect(linkFields('urdf').map(([f]) => f)).toContain('rpy[2]');
  });

  it('adds, removes and reorders links', () => {
    const doc = toRobotDoc(load('planar-3r.json'));
    const added = addLink(doc);
    expect(added.links).toHaveLength(4);
    expect(doc.links).toHaveLength(3); // the original is untouched
    const moved = moveLink(doc, 0, 1);
    expect(moved.links[1]!.a).toBe('l1');
    expect(moved.links[0]!.a).toBe('l2');
    expect(moveLink(doc, 0, -1)).toBe(doc);
    expect(removeLink(doc, 1).links.map((l) => l.a)).toEqual(['l1', 'l3']);
  });

  it('frames are kept through the document and follow their links as links come and go', () => {
    const doc = toRobotDoc({
      ...load('planar-3r.json'),
      frames: [
        { name: 'tool', link: 3, xyz: [0.1, 0, 0] },
        { name: 'elbow', link: 2 },
        { name: 'table', link: 0 },
      ],
    });
    expect(toJson(doc).frames).toEqual(doc.frames);
    const links = (d: typeof doc) =>
      d.frames!.map((f) => [(f as { name: string }).name, (f as { link: number }).link]);
    expect(links(moveLink(doc, 1, 1))).toEqual([
      ['tool', 2],
      ['elbow', 3],
      ['table', 0],
    ]);
    expect(links(removeLink(doc, 1))).toEqual([
      ['tool', 2],
      ['table', 0],
    ]);
    expect(links(addLink(doc, 0))).toEqual([
      ['tool', 4],
      ['elbow', 3],
      ['table', 0],
    ]);
  });

  it('a tree: the parent cell, kept through the document and as links come and go', () => {
    const doc = toRobotDoc(load('two-branch.json'));
    expect(doc.links.map((l) => l.parent)).toEqual([
      undefined,
      undefined,
      0,
      undefined,
      undefined,
      undefined,
    ]);
    const parents = (d: typeof doc) =>
      parseRobotOrThrow(toJson(d)).links.map((l, i) => l.parent ?? i - 1);
    expect(parents(doc)).toEqual([-1, 0, -1, 2, 3, 4]);
    // removing the 2R's second link: the SCARA still hangs from the base
    expect(parents(removeLink(doc, 1))).toEqual([-1, -1, 1, 2, 3]);
    // a link added at the top: every named parent still names the same link
    expect(parents(addLink(doc, 0))).toEqual([-1, 0, 1, -1, 3, 4, 5]);
    // the SCARA's first link moved up past the 2R's second: still on the base, and the
    // 2R's second, which names no parent, hangs from the link now before it
    expect(parents(moveLink(doc, 2, -1))).toEqual([-1, -1, 1, 2, 3, 4]);
    // a link named as parent removed: its child takes the removed link's parent
    const named = toRobotDoc(load('two-branch.json'));
    setLinkField(named.links[4]!, 'parent', '3');
    expect(parents(removeLink(named, 2))).toEqual([-1, 0, -1, -1, 3]);
    // typed text: empty is the default; text that is no number is named by the parser
    setLinkField(named.links[4]!, 'parent', '');
    expect(named.links[4]!.parent).toBeUndefined();
    setLinkField(named.links[4]!, 'parent', 'x');
    expect(cellErrors(named).get('links[4].parent')).toMatch(/must be the number of a link before/);
  });

  it('names each invalid cell by its path', () => {
    const doc = toRobotDoc(load('planar-2r.json'));
    setLinkField(doc.links[1]!, 'alpha', 'foo(1)');
    setLinkField(doc.links[0]!, 'inertia.xy', '');
    setLinkField(doc.links[0]!, 'com[2]', 'q1');
    const errors = cellErrors(doc);
    expect(errors.get('links[1].alpha')).toMatch(/unknown function "foo"/);
    expect(errors.get('links[0].inertia.xy')).toMatch(/empty expression/);
    expect(errors.get('links[0].com[2]')).toMatch(/reserved/);
    expect(errors.has('links[0].a')).toBe(false);
  });

  it('lists every free symbol, keeping numbers already given and dropping unused ones', () => {
    const doc = toRobotDoc(load('planar-2r.json'));
    setLinkField(doc.links[0]!, 'd', 'h0 + 2*pi');
    expect(docSymbols(doc)).toContain('h0');
    expect(docSymbols(doc)).not.toContain('pi');
    const rows = valueRows(doc);
    expect(rows.find((r) => r.symbol === 'h0')!.value).toBeUndefined();
    expect(rows.find((r) => r.symbol === 'l1')!.value).toBe(1);
    setLinkField(doc.links[0]!, 'a', '1');
    expect(Object.keys(toJson(doc).values as Record<string, number>)).not.toContain('l1');
  });
});
