/**
 * The robot's parameters as DAG nodes (model/robot-scalars.ts on a DAG): numbers are
 * constants, every free symbol is an entry of the parameter vector p (in the order of
 * `robot.symbols`, which the generated code states), `pi` and `deg` are constants. Integer
 * powers become products.
 */
import type { ExprNode } from '../robot/expr';
import { RobotConfigError, type RobotModel } from '../robot/types';
import { robotScalars, type LinkScalars, type RobotScalars } from '../model/robot-scalars';
import type { UrdfOrigin } from '../model/urdf-joint';
import type { Dag, Node } from './dag';
import type { Mat3 as SpatialMat3, Vec3 as SpatialVec3 } from '../spatial/vec3';

/** spatial/vec3.ts's vectors and matrices, of DAG nodes */
export type Vec3 = SpatialVec3<Node>;
export type Mat3 = SpatialMat3<Node>;
export type OriginNodes = UrdfOrigin<Node>;
export type LinkNodes = LinkScalars<Node>;

export interface RobotNodes extends RobotScalars<Node> {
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
  return { ...robotScalars(dag, model, at), params };
}
