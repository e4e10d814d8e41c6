/**
 * The robot file's coupled joints (issue 33 part 1; docs/robot-format.md): a link's
 *   "mimic": { "joint": 3 | "finger_joint1", "multiplier": 1, "offset": 0 }
 * (q = multiplier · q_joint + offset, URDF's <mimic>), or the robot's
 *   "coupling": { "matrix": [[…], …], "offset": [...] }
 * (q = matrix · y + offset, one row per joint). Each problem names its field.
 */
import type { CouplingModel, LinkModel, MimicModel } from './types';

type Err = (path: string, message: string) => void;

function isRecord(x: unknown): x is Record<string, unknown> {
  return typeof x === 'object' && x !== null && !Array.isArray(x);
}

const MIMIC_KEYS = new Set(['joint', 'multiplier', 'offset']);

/**
 * Each link's `mimic` (raw: the links' objects as written), its joint found by number
 * (1-based) or by a link's name; a mimic of itself, or a loop of mimics, is refused.
 */
export function readMimics(
  raws: readonly unknown[],
  links: readonly LinkModel[],
  err: Err,
): (MimicModel | undefined)[] {
  const byName = new Map<string, number>();
  links.forEach((l, i) => l.name !== undefined && byName.set(l.name, i));
  const out = raws.map((raw, i): MimicModel | undefined => {
    if (!isRecord(raw) || raw.mimic === undefined) return undefined;
    const p = `links[${i}].mimic`;
    const m = raw.mimic;
    if (!isRecord(m)) {
      err(p, 'must be an object { "joint", "multiplier", "offset" }');
      return undefined;
    }
    for (const k of Object.keys(m)) if (!MIMIC_KEYS.has(k)) err(`${p}.${k}`, 'unknown field');
    let joint: number | undefined;
    if (typeof m.joint === 'number' && Number.isInteger(m.joint) && m.joint >= 1)
      joint = m.joint <= links.length ? m.joint - 1 : undefined;
    else if (typeof m.joint === 'string') joint = byName.get(m.joint);
    if (joint === undefined) {
      err(
        `${p}.joint`,
        m.joint === undefined
          ? 'required: the joint it follows (its number, 1 … n, or its name)'
          : `names no joint of this robot: ${JSON.stringify(m.joint)} (give its number, 1 … ${links.length}, or a link's "name")`,
      );
      return undefined;
    }
    if (joint === i) {
      err(`${p}.joint`, 'is this joint itself: a joint cannot follow itself');
      return undefined;
    }
    const num = (k: 'multiplier' | 'offset', fallback: number): number => {
      const x = m[k];
      if (x === undefined) return fallback;
      if (typeof x !== 'number' || !Number.isFinite(x)) {
        err(`${p}.${k}`, 'must be a finite number');
        return fallback;
      }
      return x;
    };
    const multiplier = num('multiplier', 1);
    if (multiplier === 0)
      err(`${p}.multiplier`, 'is 0: the joint would not move (make it a fixed joint instead)');
    return { joint, multiplier, offset: num('offset', 0) };
  });
  // a loop of mimics (a follows b follows a) has no independent joint
  out.forEach((m, i) => {
    const seen = new Set<number>([i]);
    for (let k = m?.joint; k !== undefined; k = out[k]?.joint) {
      if (seen.has(k)) {
        if (k === i)
          err(
            `links[${i}].mimic.joint`,
            'makes a loop of mimic joints: one of them must follow none',
          );
        break;
      }
      seen.add(k);
    }
  });
  return out;
}

/** The robot's `coupling` block: one row per joint, full column rank. */
export function readCouplingBlock(
  raw: unknown,
  n: number,
  hasMimic: boolean,
  err: Err,
): CouplingModel | undefined {
  if (raw === undefined) return undefined;
  if (hasMimic) {
    err(
      'coupling',
      'and links\' "mimic" both couple the joints: give one (a mimic is a row of the matrix)',
    );
    return undefined;
  }
  if (!isRecord(raw)) {
    err('coupling', 'must be an object { "matrix": [[…], …], "offset": [...] }');
    return undefined;
  }
  for (const k of Object.keys(raw))
    if (k !== 'matrix' && k !== 'offset') err(`coupling.${k}`, 'unknown field');
  const M = raw.matrix;
  const isRow = (r: unknown): r is number[] =>
    Array.isArray(r) && r.every((x) => typeof x === 'number' && Number.isFinite(x));
  if (!Array.isArray(M) || !M.every(isRow)) {
    err('coupling.matrix', 'must be an array of rows of finite numbers, one row per joint');
    return undefined;
  }
  const problem = couplingProblem(M, n);
  if (problem) {
    err('coupling.matrix', problem);
    return undefined;
  }
  const off = raw.offset ?? new Array<number>(n).fill(0);
  if (!isRow(off) || off.length !== n) {
    err('coupling.offset', `must be ${n} finite numbers, one per joint`);
    return undefined;
  }
  return { matrix: M.map((r) => [...r]), offset: [...off] };
}

/**
 * Why G cannot be a coupling, or undefined: its size, or a rank below m (Gaussian elimination
 * with partial pivoting, a pivot below 1e-12 of G's largest entry taken as zero), naming the
 * first dependent column.
 */
export function couplingProblem(G: readonly (readonly number[])[], n: number): string | undefined {
  if (G.length !== n) return `has ${G.length} rows; it needs one per joint (${n})`;
  const m = G[0]?.length ?? 0;
  if (m === 0) return 'needs at least one column (an independent coordinate)';
  if (m > n) return `has ${m} columns, more than the ${n} joints`;
  if (G.some((row) => row.length !== m)) return `rows must all have ${m} entries`;
  const big = Math.max(...G.flat().map(Math.abs));
  const a = G.map((row) => [...row]);
  let rank = 0;
  for (let c = 0; c < m; c++) {
    let best = rank;
    for (let r = rank + 1; r < n; r++) if (Math.abs(a[r]![c]!) > Math.abs(a[best]![c]!)) best = r;
    if (best >= n || Math.abs(a[best]![c]!) <= 1e-12 * big)
      return `is singular: column ${c + 1} depends on the columns before it (G needs full column rank: each independent coordinate must move some joint of its own)`;
    [a[rank], a[best]] = [a[best]!, a[rank]!];
    for (let r = rank + 1; r < n; r++) {
      const f = a[r]![c]! / a[rank]![c]!;
      for (let k = c; k < m; k++) a[r]![k] = a[r]![k]! - f * a[rank]![k]!;
    }
    rank++;
  }
  return undefined;
}
