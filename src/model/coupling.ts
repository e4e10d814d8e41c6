/**
 * Coupled joints (issue 33 part 1): the joints' values as an affine map of fewer independent
 * coordinates y,
 *
 *   q = G y + q0,   q̇ = G ẏ,   q̈ = G ÿ,
 *
 * G an n × m matrix of full column rank (n joints, m independent coordinates). A URDF's
 * `<mimic joint multiplier offset>` is one row of it (q_m = k q_j + o, made transitive: a
 * joint that mimics a mimicking joint follows the first's primary); a differential or a gear
 * train gives G whole (the robot file's `coupling` block). With G constant, the equations of
 * the coupled mechanism follow from the tree's by the principle of virtual work (the
 * constraint forces do no work along q̇ = G ẏ):
 *
 *   τ_y = Gᵀ τ(q, G ẏ, G ÿ),   M_y = Gᵀ M(q) G,   G_y = Gᵀ G(q),
 *   Γ^y_abc = Σ_ijk G_ia G_jb G_kc Γ_ijk(q)   (∂/∂y_c = Σ_k G_kc ∂/∂q_k),
 *
 * so every route (the recursion on any field, the closed form) builds the tree's equations at
 * q(y) and projects them (algorithms/coupled-dynamics.ts). A mimicking joint's own actuator
 * and friction act on it (τ_f at its own rate, Ia its own), and reach y through Gᵀ like the
 * rest.
 */
import type { RobotModel } from '../robot/types';

export interface Coupling {
  /** the joints (rows of G) */
  readonly n: number;
  /** the independent coordinates (columns of G) */
  readonly m: number;
  /** G, n × m, row-major by joint */
  readonly G: readonly (readonly number[])[];
  /** q0: the joints' values at y = 0 */
  readonly offset: readonly number[];
  /**
   * Where each independent coordinate comes from: the link whose joint it is (mimic
   * coupling: y is the joints that mimic nothing), or undefined for a `coupling` matrix.
   */
  readonly independent?: readonly number[];
  /** for mimic coupling, each joint's primary (its own index when it mimics nothing) */
  readonly primary?: readonly number[];
}

/** The robot's coupling: its links' `mimic` or its `coupling` block, or undefined for neither. */
export function couplingOf(model: Pick<RobotModel, 'links' | 'coupling'>): Coupling | undefined {
  const n = model.links.length;
  if (model.coupling)
    return {
      n,
      m: model.coupling.matrix[0]!.length,
      G: model.coupling.matrix,
      offset: model.coupling.offset,
    };
  if (!model.links.some((l) => l.mimic)) return undefined;
  // each joint as k·(its primary) + o, followed through mimics of mimics (parse refuses a cycle)
  const primary: number[] = [];
  const scale: number[] = [];
  const shift: number[] = [];
  const resolve = (i: number, depth: number): void => {
    if (primary[i] !== undefined) return;
    const mm = model.links[i]!.mimic;
    if (!mm || depth > n) {
      primary[i] = i;
      scale[i] = 1;
      shift[i] = 0;
      return;
    }
    resolve(mm.joint, depth + 1);
    primary[i] = primary[mm.joint]!;
    scale[i] = mm.multiplier * scale[mm.joint]!;
    shift[i] = mm.multiplier * shift[mm.joint]! + mm.offset;
  };
  for (let i = 0; i < n; i++) resolve(i, 0);
  const independent = primary.flatMap((p, i) => (p === i ? [i] : []));
  const column = new Map(independent.map((j, c) => [j, c]));
  const G = primary.map((p, i) => {
    const row = new Array<number>(independent.length).fill(0);
    row[column.get(p)!] = scale[i]!;
    return row;
  });
  return { n, m: independent.length, G, offset: shift, independent, primary };
}

/** q = G y + q0 on numbers (the joints' values of the independent coordinates' y). */
export function jointValues(c: Coupling, y: ArrayLike<number>, withOffset = true): number[] {
  return c.G.map((row, i) => {
    let s = withOffset ? c.offset[i]! : 0;
    for (let j = 0; j < c.m; j++) s += row[j]! * y[j]!;
    return s;
  });
}

/** The robot without its coupling: every joint its own. */
export function uncoupledModel(model: RobotModel): RobotModel {
  const links = model.links.map(({ mimic: _, ...l }) => l);
  const out: RobotModel & { coupling?: unknown } = { ...model, links };
  delete out.coupling;
  return out;
}

/**
 * What each coordinate is, as a joint: the links themselves without a coupling, the independent
 * joints' links for mimic joints, and a revolute joint without limits for each of a coupling
 * matrix's y (its ranges and units unknown).
 */
export function coordinateJoints<L extends { readonly type: 'R' | 'P' }>(
  links: readonly L[],
  c: Coupling | undefined,
): readonly (L | { readonly type: 'R'; readonly limits?: undefined })[] {
  if (!c) return links;
  if (c.independent) return c.independent.map((i) => links[i]!);
  return Array.from({ length: c.m }, () => ({ type: 'R' as const }));
}
