/**
 * Identified standard parameters back into the robot's own links (issue 23 part 4): each
 * link's π = (XX … ZZ about the identification frame's origin, MX MY MZ, M, Ia, Fv, Fc), in
 * the frame standard-params.ts uses (the link's own frame for modified DH and urdf joints;
 * for standard DH its joint frame, frame i = joint frame · Tx(a_i) Rx(α_i)), as the
 * robot's mass, centre of mass and inertia about it in the link's frame:
 *
 *   c = MS / M,   I_c = J_O − M (|c|² E − c cᵀ)   (parallel axes),
 *   standard DH:  c_i = Rx(α)ᵀ (c − (a, 0, 0)),   I_i = Rx(α)ᵀ I_c Rx(α).
 *
 * The inverse of standardValues. A link needs a positive mass (a consistent fit's have).
 */
import type { NumericLink, NumericRobot } from '../numeric/numeric-robot';
import { numberField } from '../spatial/field';
import { bodyOfParameters, congruence, inertiaAboutCom } from '../spatial/inertia';
import { vec3Ops, type Mat3, type Vec3 } from '../spatial/vec3';
import type { IdentificationModel } from './standard-params';

export class IdentifiedRobotError extends Error {
  override readonly name = 'IdentifiedRobotError';
}

export function identifiedRobot(
  idm: IdentificationModel,
  robot: NumericRobot,
  standard: readonly number[],
): NumericRobot {
  const value = (link: number, key: string) => {
    const k = idm.params.findIndex((p) => p.link === link && p.key === key);
    return k < 0 ? undefined : standard[k]!;
  };
  const links = robot.links.map((l, j): NumericLink => {
    const v = (key: string) => value(j, key) ?? 0;
    const m = v('M');
    if (!(m > 0))
      throw new IdentifiedRobotError(
        `link ${j + 1}'s identified mass is ${m}: a URDF needs a body (use the consistent fit)`,
      );
    const { com: c, inertiaCom: I } = bodyInLinkFrame(
      idm,
      l,
      ['XX', 'XY', 'XZ', 'YY', 'YZ', 'ZZ', 'MX', 'MY', 'MZ', 'M'].map(v),
    );
    return {
      ...l,
      mass: m,
      com: c,
      inertiaCom: I,
      Ia: value(j, 'Ia') ?? l.Ia,
      viscous: value(j, 'Fv') ?? l.viscous,
      coulomb: value(j, 'Fc') ?? l.coulomb,
    };
  });
  return { ...robot, links };
}

/**
 * A body's 10 standard parameters (XX … ZZ about the frame's origin, MX MY MZ, M) about its
 * centre of mass, axes of the same frame (spatial/inertia.ts's map and parallel-axis move);
 * a massless body's centre is put at the origin.
 */
export function aboutCom(body: readonly number[]): {
  mass: number;
  com: Vec3<number>;
  inertiaCom: Mat3<number>;
} {
  const b = bodyOfParameters(body);
  const com = b.M !== 0 ? vec3Ops(numberField).scale(b.MS, 1 / b.M) : ([0, 0, 0] as const);
  return { mass: b.M, com, inertiaCom: inertiaAboutCom(numberField, b.MS, com, b.J) };
}

/**
 * A body's 10 standard parameters (XX XY XZ YY YZ ZZ about the identification frame's origin,
 * MX MY MZ, M) as its centre of mass and inertia about it in link l's own frame (see above).
 */
export function bodyInLinkFrame(
  idm: IdentificationModel,
  l: NumericLink,
  body: readonly number[],
): { mass: number; com: Vec3<number>; inertiaCom: Mat3<number> } {
  const { mass, com, inertiaCom } = aboutCom(body);
  if (idm.model.convention !== 'standard' || l.origin) return { mass, com, inertiaCom };
  // frame i = joint frame · Tx(a) Rx(α): c_i = Rx(α)ᵀ (c − (a, 0, 0)), I_i = Rx(α)ᵀ I Rx(α)
  const V = vec3Ops(numberField);
  const [s, k] = [Math.sin(l.alpha), Math.cos(l.alpha)];
  const RxT: Mat3<number> = [
    [1, 0, 0],
    [0, k, s],
    [0, -s, k],
  ];
  return {
    mass,
    com: V.apply(RxT, [com[0] - l.a, com[1], com[2]]),
    inertiaCom: congruence(numberField, RxT, inertiaCom),
  };
}
