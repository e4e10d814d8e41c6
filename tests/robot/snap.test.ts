/**
 * A twist written as URDFs write π/2 (1.57079632679, 5·10⁻¹² off) is the quarter turn:
 * the same canonical equations as `pi/2`, on the fast exact path.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { derive } from '../../src/dynamics/derive';
import { parseRobotOrThrow } from '../../src/robot/parse';

describe('quarter turns written as decimals', () => {
  it('1.57079632679 and -1.5707963267949 give the equations of pi/2 and -pi/2', () => {
    const doc = JSON.parse(
      readFileSync(join(__dirname, '..', '..', 'examples', 'puma560.json'), 'utf8'),
    ) as { links: { alpha: string | number }[] };
    const decimals = {
      ...doc,
      links: doc.links.map((l) => ({
        ...l,
        alpha:
          l.alpha === 'pi/2' ? 1.57079632679 : l.alpha === '-pi/2' ? -1.5707963267949 : l.alpha,
      })),
    };
    const a = derive(parseRobotOrThrow(doc));
    const b = derive(parseRobotOrThrow(decimals));
    for (let i = 0; i < a.n; i++) expect(b.tau[i]!.equals(a.tau[i]!)).toBe(true);
  });
});
