/**
 * The base parameters: the fewest linear combinations β of the standard parameters π with
 * Y_b(q, q̇, q̈) β = τ for every state (Gautier & Khalil 1990; Khalil & Dombre 2002, ch. 12).
 *
 * Found exactly and symbolically by Khalil's grouping rules, derived here from their physics
 * (the same rules as codegen/grouped-rne.ts, on Polys). From the last link to the first:
 * behind a revolute joint j, the mass M_j, the first moment MZ_j along its axis and the
 * inertia YY_j·diag(1, 1, 0) form a body symmetric about z_j whose energies do not depend
 * on q_j, so it acts on τ as if fixed to link j − 1: its parameters are added there (placed
 * with the parallel-axis theorem at O_j, orientation Rx(α_j)) and XX_j becomes XX_j − YY_j;
 * behind a prismatic joint, the whole tensor moves (R = Rx(α_j) Rz(θ_j)). Behind joint 1 what
 * moves acts on the fixed base: it leaves τ. Ia_1 behind a revolute joint 1 joins ZZ_1.
 *
 *   J' = R J Rᵀ + M (|p|² E − p pᵀ) + 2 (p·s') E − p s'ᵀ − s' pᵀ,  s' = R s,  MS' = s' + M p
 *
 * Each remaining entry of each link is a base parameter (suffix R when grouping changed it),
 * its regressor column the column of its own standard parameter; entries whose column is
 * identically zero (XX_1 of a first revolute joint, …) are not identifiable and leave. The
 * result is checked by the numerical rank of Y_b stacked over random states (evaluate.ts).
 */
import { Poly } from '../cas/poly';
import { Rational } from '../cas/rational';
import { factorAt } from '../cas/monomial';
import { fillDerivedValues, findVar, variableCount, varInfo } from '../cas/variables';
import type { Derivation, DeriveOptions } from '../dynamics/derive';
import type { Mat3, Vec3 } from '../dynamics/vec';
import { toPoly, trigOf } from '../robot/to-poly';
import { mulberry32, randomState, regressorEvaluator } from './evaluate';
import { backSubstitute, householderQR, matrix, type Matrix } from './linear-algebra';
import { regressor } from './regressor';
import {
  BODY_KEYS,
  type BodyKey,
  type IdentificationModel,
  type ParamKey,
  type StandardParam,
} from './standard-params';

export interface BaseParam {
  /** `ZZ2R`, `MX3`, `Ia2`, `Fv1` */
  readonly name: string;
  /** β as a linear combination of the standard parameters */
  readonly expression: Poly;
  /** the standard parameter whose regressor column is this one's */
  readonly column: number;
}

export interface BaseParameters {
  readonly idm: IdentificationModel;
  readonly derivation: Derivation;
  /** the standard parameters' regressor, n × P */
  readonly Y: readonly (readonly Poly[])[];
  readonly base: readonly BaseParam[];
  /** n × B: Y_b β = τ */
  readonly Yb: readonly (readonly Poly[])[];
  /** what the reduction could not do exactly */
  readonly notes: readonly string[];
}

type Body = { M: Poly; MS: Vec3; J: Mat3 };

export function baseParameters(
  idm: IdentificationModel,
  options: DeriveOptions = {},
): BaseParameters {
  const { derivation, Y } = regressor(idm, options);
  const n = idm.robot.n;
  const geometry = idm.robot.model;
  const index = new Map(idm.params.map((p, k) => [`${p.key}${p.link}`, k]));
  const variable = (key: ParamKey, j: number) => {
    const k = index.get(`${key}${j}`);
    return k === undefined ? Poly.ZERO : Poly.variable(idm.params[k]!.variable);
  };
  const bodies: Body[] = Array.from({ length: n }, (_, j) => {
    const [xx, xy, xz, yy, yz, zz, mx, my, mz, m] = BODY_KEYS.map((k) => variable(k, j)) as Poly[];
    return {
      M: m!,
      MS: [mx!, my!, mz!],
      J: [
        [xx!, xy!, xz!],
        [xy!, yy!, yz!],
        [xz!, yz!, zz!],
      ],
    };
  });
  const extra = new Map<string, Poly>(); // Ia, Fv, Fc per link
  for (const p of idm.params)
    if (p.key === 'Ia' || p.key === 'Fv' || p.key === 'Fc')
      extra.set(`${p.key}${p.link}`, Poly.variable(p.variable));
  for (let j = n - 1; j >= 0; j--) {
    const l = geometry.links[j]!;
    const body = bodies[j]!;
    const alpha = trigOf(toPoly(l.alpha.expr));
    const Rx: Mat3 = [
      [Poly.ONE, Poly.ZERO, Poly.ZERO],
      [Poly.ZERO, alpha.cos, alpha.sin.neg()],
      [Poly.ZERO, alpha.sin, alpha.cos],
    ];
    let moved: Body;
    let R: Mat3;
    if (l.type === 'R') {
      const YY = body.J[1][1];
      moved = {
        M: body.M,
        MS: [Poly.ZERO, Poly.ZERO, body.MS[2]],
        J: diag(YY, YY, Poly.ZERO),
      };
      bodies[j] = {
        M: Poly.ZERO,
        MS: [body.MS[0], body.MS[1], Poly.ZERO],
        J: sym((r, c) =>
          r === 0 && c === 0
            ? body.J[0][0].sub(YY)
            : r === 1 && c === 1
              ? Poly.ZERO
              : body.J[r]![c]!,
        ),
      };
      R = Rx;
    } else {
      moved = { M: Poly.ZERO, MS: [Poly.ZERO, Poly.ZERO, Poly.ZERO], J: body.J };
      bodies[j] = { M: body.M, MS: body.MS, J: diag(Poly.ZERO, Poly.ZERO, Poly.ZERO) };
      const th = trigOf(toPoly(l.theta.expr));
      R = matMul(Rx, [
        [th.cos, th.sin.neg(), Poly.ZERO],
        [th.sin, th.cos, Poly.ZERO],
        [Poly.ZERO, Poly.ZERO, Poly.ONE],
      ]);
    }
    if (j === 0) {
      if (l.type === 'R') {
        const Ia = extra.get('Ia0') ?? Poly.ZERO;
        const b = bodies[0]!;
        bodies[0] = {
          ...b,
          J: sym((r, c) => (r === 2 && c === 2 ? b.J[2][2].add(Ia) : b.J[r]![c]!)),
        };
        extra.delete('Ia0');
      }
      continue;
    }
    const a = toPoly(l.a.expr);
    const d = toPoly(l.d.expr);
    const p: Vec3 = [a, alpha.sin.mul(d).neg(), alpha.cos.mul(d)];
    bodies[j - 1] = addBody(bodies[j - 1]!, place(moved, R, p));
  }
  const base: BaseParam[] = [];
  for (let j = 0; j < n; j++) {
    const b = bodies[j]!;
    const entries: Record<BodyKey, Poly> = {
      XX: b.J[0][0],
      XY: b.J[0][1],
      XZ: b.J[0][2],
      YY: b.J[1][1],
      YZ: b.J[1][2],
      ZZ: b.J[2][2],
      MX: b.MS[0],
      MY: b.MS[1],
      MZ: b.MS[2],
      M: b.M,
    };
    const add = (key: ParamKey, e: Poly) => {
      if (e.isZero()) return;
      const column = index.get(`${key}${j}`)!;
      if (Y.every((row) => row[column]!.isZero())) return; // acts on no torque
      const own = Poly.variable(idm.params[column]!.variable);
      base.push({ name: `${key}${j + 1}${e.equals(own) ? '' : 'R'}`, expression: e, column });
    };
    for (const key of BODY_KEYS) add(key, entries[key]);
    for (const key of ['Ia', 'Fv', 'Fc'] as const) {
      const e = extra.get(`${key}${j}`);
      if (e) add(key, e);
    }
  }
  const grouped: BaseParameters = {
    idm,
    derivation,
    Y,
    base,
    Yb: Y.map((row) => base.map((b) => row[b.column]!)),
    notes: [],
  };
  return reduceDependent(grouped);
}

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
function reduceDependent(b: BaseParameters): BaseParameters {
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

/** Y_b at random states (geometry `at`), columns scaled to unit norm. */
function stackedColumns(
  b: BaseParameters,
  at: { geometry: Readonly<Record<string, number>>; overrides?: ReadonlyMap<number, number> },
  rng: () => number,
): { A: Matrix; scale: Float64Array; values: Float64Array } {
  const B = b.base.length;
  const ev = regressorEvaluator(b, { ...b.idm.model.values, ...at.geometry }, at.overrides);
  const n = ev.n;
  const states = Math.ceil((3 * B) / n) + 10;
  const A = matrix(states * n, B);
  const row = new Float64Array(n * B);
  for (let s = 0; s < states; s++) {
    ev.evaluate(randomState(rng, b), row);
    A.data.set(row, s * n * B);
  }
  const scale = new Float64Array(B);
  for (let c = 0; c < B; c++) {
    let norm = 0;
    for (let i = 0; i < A.rows; i++) norm += A.data[i * B + c]! ** 2;
    scale[c] = Math.sqrt(norm) || 1;
    for (let i = 0; i < A.rows; i++) A.data[i * B + c] = A.data[i * B + c]! / scale[c]!;
  }
  return { A, scale, values: ev.values };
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

/** Y_b β for the base parameters as expressions of π: τ again, exactly (a check). */
export function baseTorques(b: BaseParameters): Poly[] {
  return b.Yb.map((row) => Poly.sum(row.map((y, k) => y.mul(b.base[k]!.expression))));
}

/** The value of each base parameter from the standard parameters' values. */
export function baseValues(b: BaseParameters, standard: readonly number[]): number[] {
  // the expressions hold the geometry's symbols (a2, d3) and constant sines, besides π
  const values = new Float64Array(variableCount()).fill(NaN);
  for (const [name, x] of Object.entries(b.idm.model.values)) {
    const v = findVar(name);
    if (v && v.kind === 'param') values[v.index] = x;
  }
  fillDerivedValues(values);
  b.idm.params.forEach((p, k) => (values[p.variable.index] = standard[k]!));
  return b.base.map((x) => x.expression.evaluate(values));
}

export function standardParamOf(b: BaseParameters, x: BaseParam): StandardParam {
  return b.idm.params[x.column]!;
}

function sym(f: (r: number, c: number) => Poly): Mat3 {
  const m = [0, 1, 2].map((r) => [0, 1, 2].map((c) => (c >= r ? f(r, c) : Poly.ZERO)));
  for (let r = 0; r < 3; r++) for (let c = 0; c < r; c++) m[r]![c] = m[c]![r]!;
  return m as unknown as Mat3;
}

function diag(a: Poly, b: Poly, c: Poly): Mat3 {
  return sym((r, k) => (r !== k ? Poly.ZERO : [a, b, c][r]!));
}

const dot3 = (a: readonly Poly[], b: readonly Poly[]) =>
  a[0]!.mul(b[0]!).add(a[1]!.mul(b[1]!)).add(a[2]!.mul(b[2]!));

function matVec(A: Mat3, x: Vec3): Vec3 {
  return [dot3(A[0], x), dot3(A[1], x), dot3(A[2], x)];
}

function matMul(A: Mat3, B: Mat3): Mat3 {
  const col = (c: number) => [B[0][c]!, B[1][c]!, B[2][c]!];
  return A.map((row) => [0, 1, 2].map((c) => dot3(row, col(c)))) as unknown as Mat3;
}

function addBody(x: Body, y: Body): Body {
  return {
    M: x.M.add(y.M),
    MS: [x.MS[0].add(y.MS[0]), x.MS[1].add(y.MS[1]), x.MS[2].add(y.MS[2])],
    J: sym((r, c) => x.J[r]![c]!.add(y.J[r]![c]!)),
  };
}

/** The body placed at p with orientation R, about the new origin (module comment). */
function place(b: Body, R: Mat3, p: Vec3): Body {
  const s = matVec(R, b.MS);
  const Mp: Vec3 = [p[0].mul(b.M), p[1].mul(b.M), p[2].mul(b.M)];
  const pp = dot3(p, Mp);
  const ps = dot3(p, s).scale(Rational.of(2n));
  const RJ = matMul(R, b.J);
  const RJRt = sym((r, c) => dot3(RJ[r]!, R[c]!));
  return {
    M: b.M,
    MS: [s[0].add(Mp[0]), s[1].add(Mp[1]), s[2].add(Mp[2])],
    J: sym((r, c) => {
      let x = RJRt[r]![c]!.sub(p[r]!.mul(Mp[c]!)).sub(p[r]!.mul(s[c]!)).sub(s[r]!.mul(p[c]!));
      if (r === c) x = x.add(pp).add(ps);
      return x;
    }),
  };
}
