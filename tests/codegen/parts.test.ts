/**
 * A large function's body in parts (src/codegen/lang/parts.ts): the statements in order, each
 * temporary that a later part reads stored by its own part and loaded by each reader, a slot
 * reused once its last reader has run; small bodies stay whole. The generated code in parts is
 * compiled and run against the JavaScript in tests/codegen/derivatives.test.ts (C) and
 * cpp.test.ts (C++).
 */
import { describe, expect, it } from 'vitest';
import { bodyStatements, splitBody } from '../../src/codegen/lang/parts';

describe('splitBody', () => {
  const temps: [string, string][] = [
    ['t0', 'sin(q[0])'],
    ['t1', 'cos(q[0])'],
    ['t2', 't0*t1'],
    ['t3', 't2 + t0'],
    ['t4', 'q[1]*t3'],
    ['t5', 't4 - t1'],
  ];
  const results = ['t5 + t2', 't4'];

  it('writes each result as soon as the last temporary it reads is made', () => {
    const order = bodyStatements([...temps], [...results, 'q[2]']).map(
      (s) => s.defines ?? `r${s.index}`,
    );
    expect(order).toEqual(['r2', 't0', 't1', 't2', 't3', 't4', 'r1', 't5', 'r0']);
  });

  it('keeps a small body whole', () => {
    expect(splitBody(bodyStatements(temps, results), 100, 10)).toBeUndefined();
  });

  it('splits a large one in order, each crossing temporary stored once and loaded where read', () => {
    const p = splitBody(bodyStatements(temps, results), 3, 2)!;
    expect(p.parts.map((x) => x.statements.map((s) => s.defines ?? `r${s.index}`))).toEqual([
      ['t0', 't1'],
      ['t2', 't3'],
      ['t4', 'r1'],
      ['t5', 'r0'],
    ]);
    const slotOf = new Map<string, number>();
    p.parts.forEach((part) => part.stores.forEach(([t, s]) => slotOf.set(t, s)));
    // t0, t1 cross into part 1 (t1 into part 3 too); t3 into part 2; t2, t4 into part 3
    expect([...slotOf.keys()].sort()).toEqual(['t0', 't1', 't2', 't3', 't4']);
    expect(p.parts[1]!.loads.map(([t]) => t).sort()).toEqual(['t0', 't1']);
    expect(p.parts[2]!.loads.map(([t]) => t).sort()).toEqual(['t3']);
    expect(p.parts[3]!.loads.map(([t]) => t).sort()).toEqual(['t1', 't2', 't4']);
    for (const part of p.parts)
      for (const [t, s] of part.loads) expect(slotOf.get(t), `${t}'s slot`).toBe(s);
    // t0's last reader is part 1: its slot is free for part 2's t4 or t5
    expect(p.slots).toBeLessThan(6);
    // no two temporaries alive in the same part share a slot
    const alive = (k: number) => [...p.parts[k]!.loads, ...p.parts[k]!.stores].map(([, s]) => s);
    for (let k = 0; k < p.parts.length; k++) expect(new Set(alive(k)).size).toBe(alive(k).length);
  });

  it('never gives a slot to a temporary while another still needs it (random bodies)', () => {
    let seed = 7;
    const r = () => (seed = (seed * 1103515245 + 12345) % 2 ** 31) / 2 ** 31;
    for (let trial = 0; trial < 20; trial++) {
      const n = 200;
      const body: [string, string][] = Array.from({ length: n }, (_, k) => {
        const a = Math.floor(r() * k);
        const b = Math.floor(r() * k);
        return [`t${k}`, k < 2 ? `q[${k}]` : `t${a}*t${b} + t${Math.max(0, k - 1)}`];
      });
      const outs = Array.from({ length: 30 }, () => `t${Math.floor(r() * n)}`);
      const p = splitBody(bodyStatements(body, outs), 10, 1 + Math.floor(r() * 40))!;
      // each temporary's life: stored at the end of part `from`, last loaded at the start of `to`
      const life = new Map<string, { slot: number; from: number; to: number }>();
      p.parts.forEach((part, k) =>
        part.stores.forEach(([t, slot]) => life.set(t, { slot, from: k, to: k })),
      );
      p.parts.forEach((part, k) =>
        part.loads.forEach(([t, slot]) => {
          const l = life.get(t)!;
          expect(l.slot).toBe(slot);
          expect(k).toBeGreaterThan(l.from);
          l.to = Math.max(l.to, k);
        }),
      );
      const lives = [...life.values()];
      for (const a of lives)
        for (const b of lives)
          if (a !== b && a.slot === b.slot) expect(a.to <= b.from || b.to <= a.from).toBe(true);
      // every read of an earlier part's temporary is loaded
      p.parts.forEach((part, k) => {
        const own = new Set(part.statements.flatMap((s) => (s.defines ? [s.defines] : [])));
        const loaded = new Set(part.loads.map(([t]) => t));
        for (const s of part.statements)
          for (const t of s.expression.match(/\bt\d+\b/g) ?? [])
            if (!own.has(t)) expect(loaded.has(t), `part ${k} reads ${t}`).toBe(true);
      });
    }
  });
});
