/**
 * The robot's parameters as DAG nodes: numbers are constants, every free symbol is an entry
 * of the parameter vector p (in the order of `robot.symbols`, which the generated code
 * states), `pi` and `deg` are constants. Integer powers become products.
 */
import type { ExprNode } from '../robot/expr';
import { RobotConfigError, type Convention, type RobotModel } from '../robot/types';
import type { Dag, Node } from './dag';
import type { Mat3 as SpatialMat3, Vec3 as SpatialVec3 } from '../spatial/vec3';

/** spatial/vec3.ts's vectors and matrices, of DAG nodes */
export type Vec3 = SpatialVec3<Node>;
export type Mat3 = SpatialMat3<Node>;

/** A `urdf` joint (robot/types.ts): xyz, F = Rz(yaw) Ry(pitch) Rx(roll), the axis k. */
export interface OriginNodes {
  readonly xyz: Vec3;
  readonly F: Mat3;
  readonly axis: Vec3;
}

export interface LinkNodes {
  readonly type: 'R' | 'P';
  /** urdf convention only (then theta … alpha are 0) */
  readonly origin?: OriginNodes;
  readonly theta: Node;
  readonly d: Node;
  readonly a: Node;
  readonly alpha: Node;
  readonly mass: Node;
  readonly com: Vec3;
  /** The inertia tensor about the centre of mass, axes of frame i. */
  readonly inertiaCom: Mat3;
  readonly Ia: Node;
  /** friction: τ_f = viscous·q̇ + coulomb·sgn(q̇) */
  readonly viscous: Node;
  readonly coulomb: Node;
}

export interface RobotNodes {
  readonly convention: Convention;
  readonly links: readonly LinkNodes[];
  readonly gravity: Vec3;
  /** The names of p, in order. */
  readonly params: readonly string[];
}

export function exprNode(dag: Dag, e: ExprNode, params: ReadonlyMap<string, number>): Node {
  const go = (x: ExprNode): Node => {
    switch (x.k) {
      case 'num':
        return dag.constant(Number(x.text));
      case 'sym':
        if (x.name === 'pi') return dag.constant(Math.PI);
        if (x.name === 'deg') return dag.constant(Math.PI / 180);
        return dag.input('p', params.get(x.name)!);
      case 'neg':
        return dag.neg(go(x.a));
      case 'add':
        return dag.add(go(x.a), go(x.b));
      case 'sub':
        return dag.sub(go(x.a), go(x.b));
      case 'mul':
        return dag.mul(go(x.a), go(x.b));
      case 'div':
        return dag.div(go(x.a), go(x.b));
      case 'pow': {
        const base = go(x.a);
        const exp = go(x.b);
        if (exp.op !== 'const' || !Number.isInteger(exp.value) || Math.abs(exp.value) > 64)
          throw new RangeError('only integer powers (up to 64) can be generated as code');
        const p = dag.powInt(base, Math.abs(exp.value));
        return exp.value < 0 ? dag.div(dag.one, p) : p;
      }
      case 'call': {
        const a = go(x.a);
        return x.fn === 'sqrt' ? dag.sqrt(a) : x.fn === 'sin' ? dag.sin(a) : dag.cos(a);
      }
    }
  };
  return go(e);
}

/** Rz(yaw) Ry(pitch) Rx(roll) multiplied out; quarter turns fold to 0 and ±1 in the DAG. */
function rpyNodes(dag: Dag, [roll, pitch, yaw]: Vec3): Mat3 {
  const [cr, sr, cp, sp, cy, sy] = [
    dag.cos(roll),
    dag.sin(roll),
    dag.cos(pitch),
    dag.sin(pitch),
    dag.cos(yaw),
    dag.sin(yaw),
  ];
  const m = (a: Node, b: Node) => dag.mul(a, b);
  return [
    [m(cy, cp), dag.sub(m(m(cy, sp), sr), m(sy, cr)), dag.add(m(m(cy, sp), cr), m(sy, sr))],
    [m(sy, cp), dag.add(m(m(sy, sp), sr), m(cy, cr)), dag.sub(m(m(sy, sp), cr), m(cy, sr))],
    [dag.neg(sp), m(cp, sr), m(cp, cr)],
  ];
}

export function robotNodes(dag: Dag, model: RobotModel): RobotNodes {
  const params = model.symbols;
  const index = new Map(params.map((s, i) => [s, i]));
  /** A parameter's node; what cannot be generated is a RobotConfigError naming the field. */
  const at = (path: string, e: ExprNode) => {
    try {
      return exprNode(dag, e, index);
    } catch (err) {
      if (err instanceof RangeError) throw new RobotConfigError([{ path, message: err.message }]);
      throw err;
    }
  };
  const links = model.links.map((l, i): LinkNodes => {
    const node = (field: string, e: ExprNode) => at(`links[${i}].${field}`, e);
    const mass = node('mass', l.mass.expr);
    const com = l.com.map((c, k) => node(`com[${k}]`, c.expr)) as unknown as Vec3;
    const t = (k: keyof typeof l.inertia) => node(`inertia.${k}`, l.inertia[k].expr);
    const [xx, yy, zz, xy, xz, yz] = [t('xx'), t('yy'), t('zz'), t('xy'), t('xz'), t('yz')];
    let I: Mat3 = [
      [xx, xy, xz],
      [xy, yy, yz],
      [xz, yz, zz],
    ];
    if (model.inertiaFrame === 'origin') {
      // about the centre of mass: I_c = I_o − m (|r|² E − r rᵀ) (parallel axes)
      const r2 = dag.add(
        dag.add(dag.mul(com[0], com[0]), dag.mul(com[1], com[1])),
        dag.mul(com[2], com[2]),
      );
      I = I.map((row, a) =>
        row.map((x, b) =>
          dag.sub(x, dag.mul(mass, dag.sub(a === b ? r2 : dag.zero, dag.mul(com[a]!, com[b]!)))),
        ),
      ) as unknown as Mat3;
    }
    const vec = (field: string, v: readonly { expr: ExprNode }[]) =>
      v.map((x, k) => node(`${field}[${k}]`, x.expr)) as unknown as Vec3;
    const origin = l.origin && {
      xyz: vec('xyz', l.origin.xyz),
      F: rpyNodes(dag, vec('rpy', l.origin.rpy)),
      axis: vec('axis', l.origin.axis),
    };
    return {
      type: l.type,
      ...(origin ? { origin } : {}),
      theta: node('theta', l.theta.expr),
      d: node('d', l.d.expr),
      a: node('a', l.a.expr),
      alpha: node('alpha', l.alpha.expr),
      mass,
      com,
      inertiaCom: I,
      Ia: node('Ia', l.Ia.expr),
      viscous: node('friction.viscous', l.friction.viscous.expr),
      coulomb: node('friction.coulomb', l.friction.coulomb.expr),
    };
  });
  return {
    convention: model.convention,
    links,
    gravity: model.gravity.map((g, k) => at(`gravity[${k}]`, g.expr)) as unknown as Vec3,
    params,
  };
}
