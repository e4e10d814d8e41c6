/**
 * A closed chain's passive joints in closed form, where the loops allow it (issue 33 part 2);
 * elsewhere Newton's method (closed-chain.ts) solves them.
 *
 * - Linear: q = q₀ + W q_a with W constant (a parallelogram: the palletizer's elbow follows
 *   the crank, q_e = q₂ − q₁). Found by W and the assembled poses at a few q_a agreeing with
 *   the affine map to 1e-10; then q needs no iteration.
 * - A planar four-bar: one loop whose path holds three revolute joints with parallel axes,
 *   one of them actuated (a ball joint at the cut acting as the fourth, in the plane). The
 *   polygon of the pivots v₀ … v₃ (the joints' axes and the cut point, projected on the plane)
 *   keeps its sides; the actuated joint's angle sets its vertex's interior angle, θ_a = θ_a⁰ ±
 *   Δq_a, the diagonal by the cosine rule and the opposite vertex as the meeting of two
 *   circles (the assembly's branch kept from q = 0), and each passive joint's Δq from its
 *   vertex's interior angle: a joint turning its child link by Δq about an axis along ±n turns
 *   the angle between its sides by ∓Δq (on the side of frame A) or ±Δq (on B's).
 *
 * Each result is checked by the loops' residual before it is used (Newton takes over if not).
 */
import { treeKinematics } from '../algorithms/frame-kinematics';
import { branch } from '../algorithms/frame-kinematics';
import { numberField } from '../spatial/field';
import type { ClosedChain } from './closed-chain';

export type ClosedForm =
  | {
      readonly kind: 'linear';
      readonly q0: readonly number[];
      readonly W: readonly (readonly number[])[];
    }
  | {
      readonly kind: 'four-bar';
      /** the loop joints in polygon order (−1: the cut point), and each vertex's sign σ */
      readonly vertices: readonly { readonly joint: number; readonly sign: number }[];
      /** the actuated vertex's place in `vertices` */
      readonly active: number;
      readonly sides: readonly number[];
      /** the interior angles at q = 0 (from the next vertex's side to the previous one's) */
      readonly theta0: readonly number[];
      /** the side of v_{a+1} → v_{a−1} on which the opposite vertex lies at q = 0 */
      readonly branch: number;
    };

type V2 = readonly [number, number];
const sub2 = (a: V2, b: V2): V2 => [a[0] - b[0], a[1] - b[1]];
const cross2 = (a: V2, b: V2) => a[0] * b[1] - a[1] * b[0];
const dot2 = (a: V2, b: V2) => a[0] * b[0] + a[1] * b[1];
const angle = (u: V2, w: V2) => Math.atan2(cross2(u, w), dot2(u, w));
const wrap = (x: number) => Math.atan2(Math.sin(x), Math.cos(x));

/** The four-bar's description, or undefined where the chain is not one. */
export function fourBar(chain: ClosedChain): ClosedForm | undefined {
  if (chain.loops.length !== 1 || chain.loops[0]!.type !== '3D') return undefined;
  const loop = chain.loops[0]!;
  const parents = chain.links.map((_, i) => {
    const p = chain.model.links[i]!.parent;
    return p ?? i - 1;
  });
  const up = (k: number) => (k < 0 ? [] : [...branch(parents, k)]);
  const onA = up(loop.a.link);
  const onB = up(loop.b.link);
  const common = onA.find((j) => onB.includes(j)) ?? -1;
  // the links from the frame's up to the common ancestor (excluded), bottom first
  const chainOf = (line: number[]) =>
    line.slice(0, common < 0 ? line.length : line.indexOf(common));
  const a = chainOf(onA);
  const b = chainOf(onB);
  const joints = [...a, ...b];
  if (joints.length !== 3 || joints.some((j) => chain.model.links[j]!.type !== 'R'))
    return undefined;
  const activeJoints = joints.filter((j) => chain.active.includes(j));
  if (activeJoints.length !== 1 || chain.passive.some((j) => !joints.includes(j))) return undefined;
  const kin = treeKinematics(numberField, chain.links, chain.reference);
  const world = joints.map((j) => {
    const { R, p } = kin.poses[j]!;
    const u = kin.units[j]![0]!;
    const w = R.map((row) => row[0]! * u.w[0] + row[1]! * u.w[1] + row[2]! * u.w[2]);
    const v = R.map((row) => row[0]! * u.v[0] + row[1]! * u.v[1] + row[2]! * u.v[2]);
    // a point of the axis: O + w × v (|w| = 1)
    const pivot = [
      p[0]! + (w[1]! * v[2]! - w[2]! * v[1]!),
      p[1]! + (w[2]! * v[0]! - w[0]! * v[2]!),
      p[2]! + (w[0]! * v[1]! - w[1]! * v[0]!),
    ];
    return { j, w, pivot };
  });
  const n = world[0]!.w;
  for (const x of world)
    if (
      Math.hypot(
        x.w[1]! * n[2]! - x.w[2]! * n[1]!,
        x.w[2]! * n[0]! - x.w[0]! * n[2]!,
        x.w[0]! * n[1]! - x.w[1]! * n[0]!,
      ) > 1e-9
    )
      return undefined;
  // the plane's axes
  const t = Math.abs(n[0]!) < 0.9 ? [1, 0, 0] : [0, 1, 0];
  const dotn = t[0]! * n[0]! + t[1]! * n[1]! + t[2]! * n[2]!;
  const e1r = t.map((x, i) => x - dotn * n[i]!);
  const e1l = Math.hypot(...e1r);
  const e1 = e1r.map((x) => x / e1l);
  const e2 = [
    n[1]! * e1[2]! - n[2]! * e1[1]!,
    n[2]! * e1[0]! - n[0]! * e1[2]!,
    n[0]! * e1[1]! - n[1]! * e1[0]!,
  ];
  const flat = (p: readonly number[]): V2 => [
    p[0]! * e1[0]! + p[1]! * e1[1]! + p[2]! * e1[2]!,
    p[0]! * e2[0]! + p[1]! * e2[1]! + p[2]! * e2[2]!,
  ];
  const A = kin.poses[loop.a.link]!;
  const cut = A.R.map(
    (row, i) =>
      A.p[i]! +
      row[0]! * loop.a.placement.p[0] +
      row[1]! * loop.a.placement.p[1] +
      row[2]! * loop.a.placement.p[2],
  );
  const at = (j: number) => world.find((x) => x.j === j)!;
  const sOf = (j: number) => Math.sign(at(j).w.reduce((s, x, i) => s + x * n[i]!, 0));
  // polygon order: A's chain from the top down, the cut, B's chain from the bottom up
  const vertices = [
    ...[...a].reverse().map((j) => ({ joint: j, sign: -sOf(j), p: flat(at(j).pivot) })),
    { joint: -1, sign: 0, p: flat(cut) },
    ...b.map((j) => ({ joint: j, sign: sOf(j), p: flat(at(j).pivot) })),
  ];
  const P = vertices.map((v) => v.p);
  const next = (k: number) => (k + 1) % 4;
  const prev = (k: number) => (k + 3) % 4;
  const sides = P.map((p, k) => Math.hypot(...sub2(P[next(k)]!, p)));
  if (sides.some((s) => !(s > 1e-9 * chain.scale))) return undefined;
  const theta0 = P.map((p, k) => angle(sub2(P[next(k)]!, p), sub2(P[prev(k)]!, p)));
  const active = vertices.findIndex((v) => v.joint === activeJoints[0]);
  const opp = (active + 2) % 4;
  const from = P[next(active)]!;
  const branchSide = Math.sign(cross2(sub2(P[prev(active)]!, from), sub2(P[opp]!, from)));
  if (branchSide === 0) return undefined;
  return {
    kind: 'four-bar',
    vertices: vertices.map(({ joint, sign }) => ({ joint, sign })),
    active,
    sides,
    theta0,
    branch: branchSide,
  };
}

/** The tree's q by the closed form at q_a, nearest `guess` (whole turns), or undefined. */
export function closedFormPose(
  chain: ClosedChain,
  form: ClosedForm,
  qa: ArrayLike<number>,
  guess: ArrayLike<number>,
): number[] | undefined {
  const q = Array.from(guess);
  chain.active.forEach((j, i) => (q[j] = qa[i]!));
  if (form.kind === 'linear') {
    form.W.forEach((row, j) => {
      if (chain.active.includes(j)) return;
      q[j] = row.reduce((s, w, i) => s + w * qa[i]!, form.q0[j]!);
    });
    return q;
  }
  const { vertices, sides, theta0, active } = form;
  const next = (k: number) => (k + 1) % 4;
  const prev = (k: number) => (k + 3) % 4;
  const v = vertices[active]!;
  const th = theta0[active]! + v.sign * (q[v.joint]! - chain.reference[v.joint]!);
  const P: V2[] = new Array<V2>(4);
  P[active] = [0, 0];
  P[next(active)] = [sides[active]!, 0];
  P[prev(active)] = [sides[prev(active)]! * Math.cos(th), sides[prev(active)]! * Math.sin(th)];
  // the opposite vertex: the circles about v_{a+1} and v_{a−1}, on the branch of q = 0
  const c1 = P[next(active)]!;
  const c2 = P[prev(active)]!;
  const r1 = sides[next(active)]!;
  const r2 = sides[(active + 2) % 4]!;
  const d = sub2(c2, c1);
  const L = Math.hypot(...d);
  const x = (r1 * r1 - r2 * r2 + L * L) / (2 * L);
  const h2 = r1 * r1 - x * x;
  if (!(h2 >= 0) || !(L > 0)) return undefined;
  const h = Math.sqrt(h2) * form.branch;
  P[(active + 2) % 4] = [c1[0] + (x * d[0] - h * d[1]) / L, c1[1] + (x * d[1] + h * d[0]) / L];
  vertices.forEach((vx, k) => {
    if (vx.joint < 0 || k === active) return;
    const t = angle(sub2(P[next(k)]!, P[k]!), sub2(P[prev(k)]!, P[k]!));
    const target = chain.reference[vx.joint]! + (t - theta0[k]!) / vx.sign;
    q[vx.joint] = guess[vx.joint]! + wrap(target - guess[vx.joint]!);
  });
  return q;
}
