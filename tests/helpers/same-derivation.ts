import { expect } from 'vitest';
import type { Derivation } from '../../src/dynamics/derive';

/** D, the Christoffel symbols, G and τ of a and b are the same canonical polynomials. */
export function expectSameClosedForm(a: Derivation, b: Derivation): void {
  const n = a.n;
  for (let i = 0; i < n; i++) {
    expect(a.G[i]!.equals(b.G[i]!), `G${i + 1}`).toBe(true);
    expect(a.tau[i]!.equals(b.tau[i]!), `tau${i + 1}`).toBe(true);
    for (let j = 0; j < n; j++) {
      expect(a.D[i]![j]!.equals(b.D[i]![j]!), `D${i + 1}${j + 1}`).toBe(true);
      for (let k = 0; k < n; k++)
        expect(
          a.christoffel[i]![j]![k]!.equals(b.christoffel[i]![j]![k]!),
          `c${i + 1}${j + 1}${k + 1}`,
        ).toBe(true);
    }
  }
}
