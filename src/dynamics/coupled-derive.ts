/**
 * The closed form of a robot with mimic joints (issue 33 part 1): the tree's closed form
 * (derive.ts, every joint its own), then, with q = G y + q0 (model/coupling.ts; y the joints
 * that mimic nothing),
 *
 *   D_y = Gᵀ D G,   c^y_abc = Σ_ijk G_ia G_jb G_kc c_ijk,   G_y = Gᵀ G(q),
 *   τ_f,y = Gᵀ τ_f(G ẏ),   C_y = Σ_c c^y_abc ẏ_c,   τ_y = D_y ÿ + C_y ẏ + G_y + τ_f,y
 *
 * (virtual work; ∂/∂y_c = Σ_k G_kc ∂/∂q_k, so the Christoffel symbols of D_y are the
 * projected ones exactly). The equations are polynomials in the tree's joint variables; where
 * a mimic joint's own variables follow from its primary's exactly they are replaced, so that
 * the printed equations are the mechanism's own:
 *
 * - a prismatic joint that mimics a prismatic one: q_m = k q_p + o;
 * - a revolute joint that mimics a revolute one with k = ±1: sin q_m = ±sin q_p cos o +
 *   cos q_p sin o, cos q_m = cos q_p cos o ∓ sin q_p sin o.
 *
 * Any other mimic (|k| ≠ 1, a revolute joint following a prismatic one) keeps its own sin q_m,
 * cos q_m (or q_m), each printed with its relation (`coupling` in the report), and is set
 * from y where the equations are evaluated (numeric/state-values.ts). Only a joint's rate and
 * acceleration are y's everywhere: C, τ and the friction are written in ẏ, ÿ alone.
 */
import { Poly } from '../cas/poly';
import { Rational, type Coef } from '../cas/rational';
import { Real } from '../cas/real';
import { couplingOf, uncoupledModel, type Coupling } from '../model/coupling';
import { RobotConfigError, type RobotModel } from '../robot/types';
import { coriolisMatrix, coriolisVector, jointTorques } from './christoffel';
import { derive, type DeriveOptions, type Derivation } from './derive';
import type { JointSymbols } from './joint';
import type { Mat3, Transform, Vec3 } from './vec';

/** A derivation's coupling: the tree's joints and which of their variables stayed. */
export interface CoupledForm {
  readonly coupling: Coupling;
  /** every joint of the tree (d.joints are the independent ones) */
  readonly treeJoints: readonly JointSymbols[];
  /** the mimic joints whose own variables remain in the equations (set from y) */
  readonly kept: readonly number[];
}

/** A multiplier or offset as a coefficient: an integer exact, a decimal a measured double. */
function coefOf(x: number): Coef {
  return Number.isInteger(x) ? Rational.fromNumber(x) : Real.of(x);
}

/** `derive` of a robot with mimic joints, in its independent joints (the module comment). */
export function deriveCoupled(model: RobotModel, options: DeriveOptions = {}): Derivation {
  const c = couplingOf(model)!;
  if (!c.independent)
    throw new RobotConfigError([
      {
        path: 'coupling',
        message:
          'a coupling matrix: its closed form is not written yet (mimic joints have one); eval, simulate and codegen work in its coordinates',
      },
    ]);
  const tree = derive(uncoupledModel(model), { ...options, coordinates: 'joint' });
  const joints = tree.joints;
  const { rules, kept } = mimicSubstitutions(c, joints, model);
  const sub = (p: Poly) => rules.reduce((x, [v, value]) => x.substitute(v, value), p);
  const ind = c.independent;
  const m = c.m;
  // G's nonzeros by column: the joints each coordinate moves, and by how much
  const moves = Array.from({ length: m }, (_, a) =>
    c.G.flatMap((row, i) => (row[a] !== 0 ? [[i, row[a]!] as const] : [])),
  );
  const scaled = (p: Poly, k: number) => (k === 1 ? p : p.scale(coefOf(k)));
  const D = Array.from({ length: m }, (_, a) =>
    Array.from({ length: m }, (_, b) => {
      let s = Poly.ZERO;
      for (const [i, gi] of moves[a]!)
        for (const [j, gj] of moves[b]!) s = s.add(scaled(tree.D[i]![j]!, gi * gj));
      return sub(s);
    }),
  );
  const christoffel = Array.from({ length: m }, (_, a) =>
    Array.from({ length: m }, (_, b) =>
      Array.from({ length: m }, (_, e) => {
        let s = Poly.ZERO;
        for (const [i, gi] of moves[a]!)
          for (const [j, gj] of moves[b]!)
            for (const [k, gk] of moves[e]!)
              s = s.add(scaled(tree.christoffel[i]![j]![k]!, gi * gj * gk));
        return sub(s);
      }),
    ),
  );
  const G = moves.map((mv) =>
    sub(mv.reduce((s, [i, g]) => s.add(scaled(tree.G[i]!, g)), Poly.ZERO)),
  );
  // the friction at q̇_i = k ẏ_a (sgn(k ẏ_a) = sgn k · sgn ẏ_a): in y's own symbols
  const yJoints = ind.map((i) => joints[i]!);
  const friction = moves.map((mv, a) =>
    mv.reduce((s, [i, g]) => {
      const f = tree.robot.links[i]!.friction;
      const y = yJoints[a]!;
      return s.add(
        scaled(f.viscous.mul(scaled(y.qd, g)).add(f.coulomb.mul(scaled(y.sgn, Math.sign(g)))), g),
      );
    }, Poly.ZERO),
  );
  const C = coriolisMatrix(christoffel, yJoints);
  const Cqd = coriolisVector(C, yJoints);
  const tau = jointTorques(D, Cqd, G, yJoints).map((t, a) => t.add(friction[a]!));
  const coupled: CoupledForm = { coupling: c, treeJoints: joints, kept };
  return {
    method: tree.method,
    robot: tree.robot,
    n: m,
    joints: yJoints,
    T0: tree.T0.map((T): Transform => ({
      R: T.R.map((row) => row.map(sub)) as unknown as Mat3,
      p: T.p.map(sub) as unknown as Vec3,
    })),
    D,
    christoffel,
    C,
    Cqd,
    G,
    friction,
    tau,
    get V() {
      return sub(tree.V);
    },
    coupled,
  };
}

/**
 * The exact replacements of mimic joints' variables by their primaries' (the module
 * comment), and the mimic joints left with their own.
 */
function mimicSubstitutions(
  c: Coupling,
  joints: readonly JointSymbols[],
  model: RobotModel,
): { rules: [number, Poly][]; kept: number[] } {
  const rules: [number, Poly][] = [];
  const kept: number[] = [];
  c.primary!.forEach((p, i) => {
    if (p === i) return;
    const k = c.G[i]![c.independent!.indexOf(p)]!;
    const o = c.offset[i]!;
    const [mi, pi] = [joints[i]!, joints[p]!];
    const num = coefOf;
    if (model.links[i]!.type === 'P' && model.links[p]!.type === 'P') {
      rules.push([mi.positionVars[0]!, pi.q!.scale(num(k)).add(Poly.constant(num(o)))]);
      return;
    }
    if (mi.trig && pi.trig && !mi.offset && !pi.offset && Math.abs(k) === 1) {
      const { sin: s, cos: co } = pi.trig;
      const [so, cosO] = [o === 0 ? 0 : Math.sin(o), o === 0 ? 1 : Math.cos(o)];
      // sin(±q + o) = ±sin q cos o + cos q sin o;  cos(±q + o) = cos q cos o ∓ sin q sin o
      const sin = s.scale(num(k * cosO)).add(co.scale(num(so)));
      const cos = co.scale(num(cosO)).sub(s.scale(num(k * so)));
      rules.push([mi.positionVars[0]!, sin], [mi.positionVars[1]!, cos]);
      return;
    }
    kept.push(i);
  });
  return { rules, kept };
}

/**
 * What a coupled derivation's equations are in, one sentence for the report's header: the
 * independent joints, in the order of τ's rows, and each mimic joint's relation (whether its
 * variables were replaced or stayed).
 */
export function coupledNote(d: Derivation, model: RobotModel): string {
  const f = d.coupled!;
  const c = f.coupling;
  const ind = c.independent!;
  const joint = (i: number) => `q${i + 1}`;
  const renumbered = ind.some((j, a) => j !== a);
  const relations = c.primary!.flatMap((p, i) => {
    if (p === i) return [];
    const k = c.G[i]![ind.indexOf(p)]!;
    const o = c.offset[i]!;
    const rhs = `${k === 1 ? '' : k === -1 ? '-' : `${k}*`}${joint(p)}${o ? ` ${o < 0 ? '-' : '+'} ${Math.abs(o)}` : ''}`;
    const name = model.links[i]!.name;
    const how = f.kept.includes(i)
      ? `its own ${model.links[i]!.type === 'R' ? `S${i + 1}, C${i + 1}` : joint(i)} stay, with that value`
      : 'replaced';
    return [`${joint(i)} = ${rhs}${name ? ` ("${name}")` : ''}, ${how}`];
  });
  return `coupled (mimic): the equations are in the ${c.m} independent joints ${ind.map((j) => j + 1).join(', ')}${renumbered ? ` (rows 1 … ${c.m} in that order)` : ''}; ${relations.join('; ')}`;
}

/**
 * dD[c][a][b] = ∂D_ab/∂y_c of a coupled derivation's D (massMatrixDerivatives' counterpart,
 * without its rule that D_ab is constant in the joints before a and b, which a mimic breaks):
 * ∂/∂y_c through y_c's joint's variables and the variables a mimic of it kept, by the chain
 * rule (∂q_m/∂y_c = G_mc).
 */
export function coupledMassMatrixDerivatives(
  D: readonly (readonly Poly[])[],
  f: CoupledForm,
): Poly[][][] {
  const c = f.coupling;
  const m = D.length;
  return Array.from({ length: m }, (_, col) => {
    const rules = new Map(f.treeJoints[c.independent![col]!]!.dRules);
    for (const i of f.kept) {
      const g = c.G[i]![col]!;
      if (g === 0) continue;
      const k = coefOf(g);
      f.treeJoints[i]!.dRules.forEach((rule, v) => rules.set(v, rule.scale(k)));
    }
    const rows: Poly[][] = Array.from({ length: m }, () => new Array<Poly>(m));
    for (let a = 0; a < m; a++)
      for (let b = a; b < m; b++) rows[a]![b] = rows[b]![a] = D[a]![b]!.derivative(rules);
    return rows;
  });
}
