/**
 * The dependencies among the base regressor's columns that the grouping rules leave
 * (base-params.ts), found numerically and applied only once checked exactly.
 */
import { factorAt } from '../cas/monomial';
import { Poly } from '../cas/poly';
import { Rational } from '../cas/rational';
import { varInfo } from '../cas/variables';
import type { BaseParameters } from './base-params';
import { mulberry32 } from '../numeric/seeded-random';
import { stackedColumns } from './evaluate';
import { backSubstitute, householderQR, matrix } from './linear-algebra';

/**
 * The dependencies the grouping rules leave (parallel axes, a prismatic joint along the one
 * before, an actuator inertia that only ever acts with ZZ_j…): found numerically by QR of
 * Y_b stacked over random states, columns in order, so that a later column leaves in favour
 * of earlier ones (Gautier 1991). The coefficients K_i are read as exact rationals
 * (continued fractions) or as polynomials of degree 2, then 3, in the geometry's free
 * variables (its symbols, the sines and cosines of twists that are not quarter turns),
 * fitted over random geometries; either way they are checked exactly (Y_d = Σ K_i Y_i as
 * polynomials) before β_i += K_i β_d and column d leaves. When the last column's
 * coefficients are not polynomials, another column of the relation may leave instead.
 * A relation none of whose columns can leave exactly stops the reduction, with a note.
 */
export function reduceDependent(b: BaseParameters): BaseParameters {
  if (!b.derivation) return b; // the numeric route: numeric-dependencies.ts does it all
  let current = b;
  const symbols = b.derivation.robot.model.symbols;
  const free = freeVariables(b);
  for (let round = 0; round < b.base.length; round++) {
    const rng = mulberry32(7 + round);
    // a random geometry: every symbol, and every constant angle's sine and cosine
    const draw = () => {
      const geometry = Object.fromEntries(symbols.map((s) => [s, 0.3 + rng()]));
      const overrides = new Map<number, number>();
      for (const [sin, cos, constant] of free.angles)
        if (constant) {
          const x = 2 * Math.PI * rng();
          overrides.set(sin, Math.sin(x));
          overrides.set(cos, Math.cos(x));
        }
      return { geometry, overrides };
    };
    const first = dependencyAt(current, draw(), rng);
    if (!first) return current;
    const { d } = first;
    // the columns in the relation; the last one leaves unless its coefficients are not
    // polynomials (1/sin α behind a prismatic joint), then another one of them may
    const support = first.x.flatMap((k, i) => (Math.abs(k) < 1e-10 ? [] : [i]));
    let found: { t: number; K: [number, Poly][] } | undefined;
    for (const t of [d, ...support.slice().reverse()]) {
      const using = [...support, d].filter((i) => i !== t);
      const K = exactCoefficients(current, t, using, draw, rng, free);
      if (K) {
        found = { t, K };
        break;
      }
    }
    if (!found) {
      return {
        ...current,
        notes: [
          ...current.notes,
          `${current.base[d]!.name} depends on the other base parameters through a ratio such as tan α of a twist that is not a quarter turn (the identifiable combination is then sin α·MZ − cos α·MY, not one parameter): kept, so there is one base parameter more than the rank`,
        ],
      };
    }
    const { t, K } = found;
    const expr = current.base[t]!.expression;
    const base = current.base
      .map((x, k) => {
        const c = K.find(([i]) => i === k)?.[1];
        if (!c) return x;
        const e = x.expression.add(expr.mul(c));
        const own = Poly.variable(current.idm.params[x.column]!.variable);
        return {
          ...x,
          expression: e,
          name: x.name.endsWith('R') || e.equals(own) ? x.name : `${x.name}R`,
        };
      })
      .filter((_, k) => k !== t);
    current = { ...current, base, Yb: current.Yb.map((row) => row.filter((_, k) => k !== t)) };
  }
  return current;
}

function holdsExactly(b: BaseParameters, t: number, K: readonly [number, Poly][]): boolean {
  return b.Yb.every((row) => Poly.sum(K.map(([k, c]) => row[k]!.mul(c))).equals(row[t]!));
}

type Draw = () => { geometry: Record<string, number>; overrides: Map<number, number> };

/**
 * Column t of Y_b as Σ K_i column i over `using`, with K_i exact: rationals, or polynomials
 * of degree 2 then 3 in the geometry's free variables (lengths, sines and cosines of
 * twists) fitted over random geometries; each candidate checked as a polynomial identity.
 */
function exactCoefficients(
  b: BaseParameters,
  t: number,
  using: readonly number[],
  draw: Draw,
  rng: () => number,
  free: { vars: number[]; angles: [number, number, boolean][] },
): [number, Poly][] | undefined {
  const first = coefficientsAt(b, draw(), rng, t, using);
  let K: [number, Poly][] = using.flatMap((col, k) =>
    Math.abs(first.x[k]!) < 1e-10 ? [] : [[col, Poly.constant(rationalNear(first.x[k]!))]],
  );
  for (let degree = 2; degree <= 3 && !holdsExactly(b, t, K); degree++) {
    if (free.vars.length === 0) break;
    const monos = freeMonomials(free, degree);
    if (monos.length > 300) break;
    const samples = Array.from({ length: 2 * monos.length + 4 }, () => {
      const c = coefficientsAt(b, draw(), rng, t, using);
      return { g: free.vars.map((v) => c.values[v]!), x: c.x };
    });
    K = fitCoefficients(samples, monos, using, free.vars);
  }
  return holdsExactly(b, t, K) ? K : undefined;
}

/** The least-squares coefficients of column t on the columns `using`, at one geometry. */
function coefficientsAt(
  b: BaseParameters,
  at: { geometry: Readonly<Record<string, number>>; overrides?: ReadonlyMap<number, number> },
  rng: () => number,
  t: number,
  using: readonly number[],
): { x: number[]; values: Float64Array } {
  const { A, scale, values } = stackedColumns(b, at, rng);
  const B = b.base.length;
  const m = using.length;
  const S = matrix(A.rows, m);
  const rhs = new Float64Array(A.rows);
  for (let i = 0; i < A.rows; i++) {
    for (let k = 0; k < m; k++) S.data[i * m + k] = A.data[i * B + using[k]!]!;
    rhs[i] = A.data[i * B + t]!;
  }
  const qr = householderQR(S, false, rhs);
  const x = backSubstitute(qr.R, m, qr.qtb!);
  return { x: Array.from(x, (v, k) => (v * scale[t]!) / scale[using[k]!]!), values };
}

/**
 * The variables a dependency's coefficients may hold: the geometry's symbols and the sines
 * and cosines of its constant angles (a symbolic or decimal twist), found in Y_b itself.
 * `angles`: [sin, cos, whether the angle is a number (its values are drawn directly)].
 */
function freeVariables(b: BaseParameters): {
  vars: number[];
  angles: [number, number, boolean][];
} {
  const seen = new Set<number>();
  for (const row of b.Yb)
    for (const p of row)
      for (const m of p.terms.keys())
        for (let f = 0; f < m.length; f++) seen.add(factorAt(m, f).index);
  const vars: number[] = [];
  const angles: [number, number, boolean][] = [];
  for (const v of [...seen].sort((x, y) => x - y)) {
    const info = varInfo(v);
    if (info.kind === 'param') vars.push(v);
    else if (info.kind === 'sin' && info.joint === undefined && info.partner !== undefined) {
      const constant = (info.arg as Poly | undefined)?.constantValue() !== undefined;
      angles.push([v, info.partner, constant]);
    }
  }
  for (const [s, c] of angles) vars.push(s, c);
  return { vars, angles };
}

/**
 * Exponent vectors over `free.vars` of total degree ≤ `degree`, without sin² (it is
 * 1 − cos² in the canonical ring, so sin² and cos² together would be redundant).
 */
function freeMonomials(
  free: { vars: number[]; angles: [number, number, boolean][] },
  degree: number,
): number[][] {
  const sines = new Set(free.angles.map(([s]) => free.vars.indexOf(s)));
  const g = free.vars.length;
  const out: number[][] = [];
  const walk = (from: number, left: number, e: number[]) => {
    out.push(e.slice());
    if (left === 0) return;
    for (let v = from; v < g; v++) {
      if (sines.has(v) && e[v]! >= 1) continue;
      e[v]! += 1;
      walk(v, left - 1, e);
      e[v]! -= 1;
    }
  };
  walk(0, degree, new Array<number>(g).fill(0));
  return out;
}

function fitCoefficients(
  samples: readonly { g: number[]; x: number[] }[],
  monos: readonly number[][],
  using: readonly number[],
  vars: readonly number[],
): [number, Poly][] {
  const m = monos.length;
  const A = matrix(samples.length, m);
  samples.forEach((s, r) =>
    monos.forEach((e, c) => (A.data[r * m + c] = e.reduce((p, k, v) => p * s.g[v]! ** k, 1))),
  );
  const K: [number, Poly][] = [];
  for (let i = 0; i < using.length; i++) {
    const y = Float64Array.from(samples, (s) => s.x[i]!);
    if (y.every((v) => Math.abs(v) < 1e-10)) continue;
    const qr = householderQR({ rows: A.rows, cols: m, data: A.data.slice() }, false, y);
    const c = backSubstitute(qr.R, m, qr.qtb!);
    const terms = monos.flatMap((e, k) => {
      if (!(Math.abs(c[k]!) > 1e-9)) return [];
      let p = Poly.constant(rationalNear(c[k]!));
      e.forEach((pow, v) => {
        if (pow > 0) p = p.mul(Poly.variable(vars[v]!, pow));
      });
      return [p];
    });
    if (terms.length > 0) K.push([using[i]!, Poly.sum(terms)]);
  }
  return K;
}

/** The first column d of Y_b (at the geometry `at`) that depends on earlier ones, and how. */
function dependencyAt(
  b: BaseParameters,
  at: { geometry: Readonly<Record<string, number>>; overrides?: ReadonlyMap<number, number> },
  rng: () => number,
): { d: number; x: number[] } | undefined {
  const B = b.base.length;
  if (B < 2) return undefined;
  const { A, scale } = stackedColumns(b, at, rng);
  const R = householderQR(A, false).R;
  const r0 = Math.max(...Array.from({ length: B }, (_, k) => Math.abs(R[k * B + k]!)));
  let d = -1;
  for (let k = 0; k < B; k++)
    if (Math.abs(R[k * B + k]!) < 1e-9 * r0) {
      d = k;
      break;
    }
  if (d < 0) return undefined;
  // column d (scaled) = Σ_{i<d} x_i column i (scaled): R[0:d,0:d] x = R[0:d, d]
  const Rd = new Float64Array(d * d);
  for (let i = 0; i < d; i++) for (let j = 0; j < d; j++) Rd[i * d + j] = R[i * B + j]!;
  const x = backSubstitute(
    Rd,
    d,
    Array.from({ length: d }, (_, i) => R[i * B + d]!),
  );
  return { d, x: Array.from(x, (v, i) => (v * scale[d]!) / scale[i]!) };
}

/** The simplest rational within 1e-10 (relative) of x, by continued fractions. */
function rationalNear(x: number): Rational {
  let h0 = 1n;
  let h1 = 0n;
  let k0 = 0n;
  let k1 = 1n;
  let y = x;
  for (let i = 0; i < 40; i++) {
    const a = Math.floor(y);
    const A = BigInt(a);
    [h0, h1] = [A * h0 + h1, h0];
    [k0, k1] = [A * k0 + k1, k0];
    if (Math.abs(Number(h0) / Number(k0) - x) <= 1e-10 * Math.max(1, Math.abs(x))) break;
    const f = y - a;
    if (f === 0) break;
    y = 1 / f;
  }
  return Rational.of(h0, k0);
}
