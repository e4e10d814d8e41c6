/**
 * The robot with every symbol replaced by its number from `values`: the same equations,
 * evaluated in the parameters first. The simulation compiles these (a fully symbolic
 * 7-joint arm's C q̇ has over 10⁵ terms; with its numbers, a few thousand).
 */
import type { ExprNode } from './expr';
import { MissingValueError } from './evaluate-expr';
import type { LinkModel, Param, RobotModel } from './types';
import { RobotConfigError } from './types';

function subst(
  e: ExprNode,
  values: Readonly<Record<string, number>>,
  path: string,
  missing: Set<string>,
): ExprNode {
  switch (e.k) {
    case 'num':
      return e;
    case 'sym': {
      if (e.name === 'pi' || e.name === 'deg') return e;
      if (!Object.prototype.hasOwnProperty.call(values, e.name)) {
        missing.add(`${e.name}\u0000${path}`);
        return e;
      }
      const x = values[e.name]!;
      // the number as the user gave it (its shortest decimal); negatives as unary minus
      const num: ExprNode = { k: 'num', text: String(Math.abs(x)) };
      return x < 0 ? { k: 'neg', a: num } : num;
    }
    case 'neg':
    case 'call':
      return { ...e, a: subst(e.a, values, path, missing) };
    default:
      return { ...e, a: subst(e.a, values, path, missing), b: subst(e.b, values, path, missing) };
  }
}

export function substituteValues(model: RobotModel): RobotModel {
  const missing = new Set<string>();
  const p = (prm: Param, path: string): Param => ({
    source: prm.source,
    expr: subst(prm.expr, model.values, path, missing),
  });
  const links = model.links.map((l, i): LinkModel => {
    const base = `links[${i}]`;
    const vec = (v: readonly [Param, Param, Param], field: string) =>
      v.map((x, k) => p(x, `${base}.${field}[${k}]`)) as unknown as readonly [Param, Param, Param];
    const origin = l.origin && {
      xyz: vec(l.origin.xyz, 'xyz'),
      rpy: vec(l.origin.rpy, 'rpy'),
      axis: vec(l.origin.axis, 'axis'),
    };
    return {
      ...l,
      ...(origin ? { origin } : {}),
      theta: p(l.theta, `${base}.theta`),
      d: p(l.d, `${base}.d`),
      a: p(l.a, `${base}.a`),
      alpha: p(l.alpha, `${base}.alpha`),
      mass: p(l.mass, `${base}.mass`),
      com: l.com.map((c, k) => p(c, `${base}.com[${k}]`)) as unknown as LinkModel['com'],
      inertia: Object.fromEntries(
        Object.entries(l.inertia).map(([k, v]) => [k, p(v, `${base}.inertia.${k}`)]),
      ) as unknown as LinkModel['inertia'],
      Ia: p(l.Ia, `${base}.Ia`),
      friction: {
        viscous: p(l.friction.viscous, `${base}.friction.viscous`),
        coulomb: p(l.friction.coulomb, `${base}.friction.coulomb`),
      },
    };
  });
  const gravity = model.gravity.map((g, k) =>
    p(g, `gravity[${k}]`),
  ) as unknown as RobotModel['gravity'];
  if (missing.size > 0) {
    throw new RobotConfigError(
      [...missing].map((m) => {
        const [sym, path] = m.split('\u0000') as [string, string];
        return {
          path: `values.${sym}`,
          message: `${new MissingValueError(sym).message}, used in ${path}`,
        };
      }),
    );
  }
  return { ...model, links, gravity, symbols: [] };
}
