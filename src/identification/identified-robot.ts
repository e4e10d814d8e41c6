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
import type { Mat3, Vec3 } from '../spatial/vec3';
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
 * A body's 10 standard parameters (XX XY XZ YY YZ ZZ about the identification frame's origin,
 * MX MY MZ, M) as its centre of mass and inertia about it in link l's own frame (see above).
 */
export function bodyInLinkFrame(
  idm: IdentificationModel,
  l: NumericLink,
  body: readonly number[],
): { mass: number; com: Vec3<number>; inertiaCom: Mat3<number> } {
  const [xx, xy, xz, yy, yz, zz, mx, my, mz, m] = body as [
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
  ];
  let c: Vec3<number> = [mx / m, my / m, mz / m];
  const r2 = c[0] ** 2 + c[1] ** 2 + c[2] ** 2;
  const J: Mat3<number> = [
    [xx, xy, xz],
    [xy, yy, yz],
    [xz, yz, zz],
  ];
  let I = J.map((row, a) =>
    row.map((x, b) => x - m * ((a === b ? r2 : 0) - c[a]! * c[b]!)),
  ) as unknown as Mat3<number>;
  if (idm.model.convention === 'standard' && !l.origin) {
    const s = Math.sin(l.alpha);
    const k = Math.cos(l.alpha);
    // Rx(α) = [[1, 0, 0], [0, k, −s], [0, s, k]]; Rx(α)ᵀ x
    const RT = (x: readonly number[]): [number, number, number] => [
      x[0]!,
      k * x[1]! + s * x[2]!,
      -s * x[1]! + k * x[2]!,
    ];
    c = RT([c[0] - l.a, c[1], c[2]]);
    // Rᵀ I R: the columns, then the rows
    const cols = [0, 1, 2].map((b) => RT([I[0][b]!, I[1][b]!, I[2][b]!]));
    const RI = [0, 1, 2].map((a) => [cols[0]![a]!, cols[1]![a]!, cols[2]![a]!]);
    I = RI.map((row) => RT(row)) as unknown as Mat3<number>;
  }
  return { mass: m, com: c, inertiaCom: I };
}
