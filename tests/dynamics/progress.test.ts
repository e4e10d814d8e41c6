import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { derive, METHODS } from '../../src/dynamics/derive';
import { DerivationCancelled, STAGES, type ProgressEvent } from '../../src/dynamics/progress';
import { parseRobotOrThrow } from '../../src/robot/parse';

const model = parseRobotOrThrow(
  JSON.parse(readFileSync(join(__dirname, '../../examples/puma560-symbolic.json'), 'utf8')),
);

describe('progress and cancellation', () => {
  for (const method of METHODS) {
    it(`reports every stage, per link, with a rising fraction (${method})`, () => {
      const events: ProgressEvent[] = [];
      derive(model, { method, onProgress: (e) => events.push(e) });
      const stages = new Set(events.map((e) => e.stage));
      for (const s of STAGES) expect(stages.has(s), s).toBe(true);
      for (const s of ['transforms', 'jacobians', 'inertia', 'gravity'] as const) {
        const steps = events.filter((e) => e.stage === s).map((e) => e.step);
        expect(steps).toEqual([0, 1, 2, 3, 4, 5]);
      }
      for (let k = 1; k < events.length; k++)
        expect(events[k]!.fraction).toBeGreaterThanOrEqual(events[k - 1]!.fraction);
      expect(events.at(-1)!.fraction).toBeCloseTo(6 / 7, 12); // the seventh stage, simplification, is buildReport's
    });

    it(`stops when cancelled (${method})`, () => {
      let polls = 0;
      expect(() => derive(model, { method, isCancelled: () => ++polls > 3 })).toThrow(
        DerivationCancelled,
      );
      expect(polls).toBe(4);
    });
  }
});
