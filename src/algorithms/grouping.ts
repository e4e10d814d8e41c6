/**
 * Khalil's grouping of the inertial parameters (Khalil & Kleinfinger 1987; Khalil & Dombre
 * 2002, §9.5 and §12.4), written once over any field (issue 21): the grouped Newton-Euler
 * of the code generator (codegen/grouped-rne.ts, on DAG nodes) and the base parameters
 * (identification/base-params.ts, on polynomials) are its two instances.
 *
 * The rules, derived from their physics rather than copied from the tables, on bodies
 * about their own link origins in modified DH (frame j−1 → j: Rx(α_j) Tx(a_j) Rz(θ_j)
 * Tz(d_j)), from the last link to the first:
 *
 * - behind a revolute joint j, the mass M_j, the first moment MZ_j along z_j and the
 *   inertia YY_j·diag(1, 1, 0) together make a body symmetric about z_j whose kinetic and
 *   potential energies do not depend on q_j: fixed to link j − 1 instead it gives the same
 *   τ, so it moves there (placed at O_j with orientation Rx(α_j): θ_j does not matter to a
 *   body symmetric about z_j), and XX_j becomes XX_j − YY_j;
 * - behind a prismatic joint j (link j turns with link j − 1) the whole tensor J_j moves,
 *   with orientation Rx(α_j) Rz(θ_j);
 * On a tree "link j − 1" is link j's parent, and the rules hold as they are: the body that
 * moves does not depend on q_j, whichever links hang from the parent besides. A urdf joint
 * is placed in its parent by its fixed rotation F (for rotX) and xyz (origin), θ 0; one
 * along x or y is grouped in the frame whose z is its axis (GroupingLink.axis).
 *
 * - behind joint 1 what moves acts on the fixed base and leaves τ; behind a revolute
 *   joint 1, ZZ_1 acts only through ZZ_1 q̈_1 in τ_1, as the actuator's Ia_1 does, so Ia_1
 *   joins ZZ_1.
 *
 * The move is spatial/inertia.ts's moveBody (the parallel-axis theorem for a body whose
 * centre of mass is at neither origin).
 */
import type { Field } from '../spatial/field';
import { addBodies, congruence, moveBody, type BodyAtOrigin } from '../spatial/inertia';
import { symmetric, vec3Ops, type Mat3, type Vec3 } from '../spatial/vec3';

/**
 * Link j's joint and its place in frame j − 1. The frame's pieces are asked for when the
 * rules need them, in the order the rules use them: a DAG numbers its nodes as they are
 * made, and the generated code follows that order.
 */
export interface GroupingLink<T> {
  readonly type: 'R' | 'P';
  /**
   * The axis of its frame (0 x, 1 y, 2 z) the joint turns about or slides along, either way:
   * z for every DH joint; a urdf joint's ±x, ±y or ±z. The rules are written for z, and are
   * applied to a joint along x or y in the frame whose z that axis is (a cyclic permutation
   * of the axes). Undefined for an axis along none: that link keeps its body (still exact,
   * only not minimal).
   */
  readonly axis: 0 | 1 | 2 | undefined;
  /** the parent link's index (−1: the base); a chain's is j − 1 */
  readonly parent: number;
  /** Rx(α_j) */
  rotX(): Mat3<T>;
  /** Rz(θ_j) (asked for behind a prismatic joint only) */
  rotZ(): Mat3<T>;
  /** O_j in frame j − 1: (a_j, −sin α_j d_j, cos α_j d_j) */
  origin(): Vec3<T>;
}

export interface Grouped<T> {
  /** what acts in the recursion, about each link's origin */
  readonly bodies: BodyAtOrigin<T>[];
  /** whether joint 1's actuator inertia joined ZZ_1 (then it is no parameter of its own) */
  readonly actuatorInZZ1: boolean;
}

/**
 * The bodies after grouping. `ia1` is joint 1's actuator inertia (it joins ZZ_1 behind a
 * revolute joint 1).
 */
export function groupInertias<T>(
  F: Field<T>,
  links: readonly GroupingLink<T>[],
  own: readonly BodyAtOrigin<T>[],
  ia1: T,
): Grouped<T> {
  const bodies = [...own];
  let actuatorInZZ1 = false;
  for (let j = links.length - 1; j >= 0; j--) {
    const link = links[j]!;
    if (link.axis === undefined) continue;
    // for an axis x or y, the link's body in the frame Q whose z is that axis
    const Q = link.axis === 2 ? undefined : cyclicAxes(F, link.axis);
    const body = Q ? turned(F, vec3Ops(F).transpose(Q), bodies[j]!) : bodies[j]!;
    let moved: BodyAtOrigin<T>;
    let kept: BodyAtOrigin<T>;
    let R: Mat3<T>;
    if (link.type === 'R') {
      // M, MZ and YY·diag(1, 1, 0) move; XX becomes XX − YY
      const YY = body.J[1][1];
      moved = {
        M: body.M,
        MS: [F.zero, F.zero, body.MS[2]],
        J: symmetric((r, c) => (r === c && r < 2 ? YY : F.zero)),
      };
      kept = {
        M: F.zero,
        MS: [body.MS[0], body.MS[1], F.zero],
        J: symmetric((r, c) =>
          r === 0 && c === 0
            ? F.sub(body.J[0][0], YY)
            : r === 1 && c === 1
              ? F.zero
              : body.J[r]![c]!,
        ),
      };
      R = link.rotX();
    } else {
      moved = { M: F.zero, MS: [F.zero, F.zero, F.zero], J: body.J };
      kept = { M: body.M, MS: body.MS, J: symmetric(() => F.zero) };
      R = vec3Ops(F).matMul(link.rotX(), link.rotZ());
    }
    if (Q) R = vec3Ops(F).matMul(R, Q);
    if (link.parent < 0) {
      // onto the fixed base: no effect on τ; Ia_1 joins ZZ_1 behind a revolute joint 1
      if (j === 0 && link.type === 'R') {
        const J = kept.J;
        kept = {
          ...kept,
          J: symmetric((r, c) => (r === 2 && c === 2 ? F.add(J[2][2], ia1) : J[r]![c]!)),
        };
        actuatorInZZ1 = true;
      }
      bodies[j] = Q ? turned(F, Q, kept) : kept;
      continue;
    }
    bodies[j] = Q ? turned(F, Q, kept) : kept;
    bodies[link.parent] = addBodies(F, bodies[link.parent]!, moveBody(F, moved, R, link.origin()));
  }
  return { bodies, actuatorInZZ1 };
}

/** The body's axes turned by R (about its origin): MS' = R MS, J' = R J Rᵀ. */
function turned<T>(F: Field<T>, R: Mat3<T>, b: BodyAtOrigin<T>): BodyAtOrigin<T> {
  return { M: b.M, MS: vec3Ops(F).apply(R, b.MS), J: congruence(F, R, b.J) };
}

/**
 * The frame whose z is axis 0 (x) or 1 (y) of the link's, its axes a cyclic permutation of
 * the link's (a rotation): columns (y, z, x) for x, (z, x, y) for y.
 */
function cyclicAxes<T>(F: Field<T>, axis: 0 | 1): Mat3<T> {
  const [o, l] = [F.zero, F.one];
  return axis === 0
    ? [
        [o, o, l],
        [l, o, o],
        [o, l, o],
      ]
    : [
        [o, l, o],
        [o, o, l],
        [l, o, o],
      ];
}
