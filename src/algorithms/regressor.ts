/**
 * The standard parameters' regressor Y(q, q̇, q̈) by Newton-Euler, written once over any
 * field (Atkeson, An & Hollerbach 1986; Khalil & Dombre 2002 §12.4.3): τ = Y π, with each
 * link's parameters π_j = (XX XY XZ YY YZ ZZ MX MY MZ M) about its own frame origin.
 *
 * The outward pass is newton-euler.ts's. Link j's wrench about O_j is linear in π_j,
 *
 *   F_j = M v̇ + U MS,   N_j = J ω̇ + ω × (J ω) + MS × v̇   (U = [ω̇]× + [ω]×²),
 *
 * so each parameter's column is the wrench with that parameter 1 and the others 0: for
 * XX … ZZ (0, J_k ω̇ + ω × J_k ω), for MX, MY, MZ (U e_k, e_k × v̇), for M (v̇, 0). Each
 * column is handed down to the root through the joints as the recursion hands a wrench,
 * and Y_{i,·} is its projection on joint i, for i = j and every ancestor of j (zero for the
 * other joints). Actuator inertia and friction are the caller's columns (q̈_j, q̇_j, sgn q̇_j).
 */
import type { TrigField } from '../spatial/field';
import { rigidMatrix } from '../spatial/rigid-motion';
import { vec3Ops, type Vec3 } from '../spatial/vec3';
import { coordinatesOf } from '../model/coordinates';
import { outwardPass, type NewtonEulerInputs, type TreeLink } from './newton-euler';

/** J_k x for the unit tensors of XX XY XZ YY YZ ZZ (o: the field's zero). */
const UNIT_J = [
  <T>(x: Vec3<T>, o: T): Vec3<T> => [x[0], o, o],
  <T>(x: Vec3<T>, o: T): Vec3<T> => [x[1], x[0], o],
  <T>(x: Vec3<T>, o: T): Vec3<T> => [x[2], o, x[0]],
  <T>(x: Vec3<T>, o: T): Vec3<T> => [o, x[1], o],
  <T>(x: Vec3<T>, o: T): Vec3<T> => [o, x[2], x[1]],
  <T>(x: Vec3<T>, o: T): Vec3<T> => [o, o, x[2]],
] as const;

/** The standard parameters of a link, in their order in π_j. */
export const LINK_PARAMETERS = 10;

/**
 * Y by columns: `put(i, j, k, y)` for joint i and parameter k of link j, for every j and
 * its ancestors i (the entries not put are zero).
 */
export function regressor<T>(
  F: TrigField<T>,
  links: readonly TreeLink<T>[],
  inputs: NewtonEulerInputs<T>,
  put: (i: number, j: number, k: number, y: T) => void,
): void {
  const V = vec3Ops(F);
  const [o, l] = [F.zero, F.one];
  const { joints, motions } = outwardPass(F, links, inputs);
  const at = coordinatesOf(links);
  links.forEach((_, j) => {
    const { w, dw, acc } = motions[j]!;
    const U = rigidMatrix(F, dw, w);
    const E: Vec3<T>[] = [
      [l, o, o],
      [o, l, o],
      [o, o, l],
    ];
    const columns: (readonly [Vec3<T>, Vec3<T>])[] = [
      ...UNIT_J.map((J) => [V.zero, V.add(J(dw, o), V.cross(w, J(w, o)))] as const),
      ...E.map((e) => [V.apply(U, e), V.cross(e, acc)] as const),
      [acc, V.zero],
    ];
    columns.forEach(([f0, n0], k) => {
      let [f, n] = [f0, n0];
      for (let i = j; i >= 0; i = links[i]!.parent) {
        const { tau, moment } = joints[i]!.project(f, n);
        tau.forEach((t, a) => put(at.iv[i]! + a, j, k, t));
        if (links[i]!.parent >= 0) [f, n] = joints[i]!.addTo(V.zero, V.zero, f, moment);
      }
    });
  });
}
