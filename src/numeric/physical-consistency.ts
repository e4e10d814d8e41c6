/**
 * Inertials that no body can have (issue 20, part 5): a mass ≤ 0, a tensor about the
 * centre of mass with a negative principal moment, or principal moments that fail the
 * triangle inequality I_a ≤ I_b + I_c (for a body, I_a + I_b − I_c = 2∫z² dm ≥ 0 in its
 * principal axes; Traversaro, Brossette, Escande & Nori 2016, "Identification of fully
 * physical consistent inertial parameters", §III).
 *
 * Accepted as physical: a massless link with no tensor (a virtual link of a DH model) and
 * a zero tensor (a point mass). The derivation still runs on the others (people study such
 * cases); identification and simulation name them as why their results may be meaningless.
 */
import { RobotConfigError, type RobotModel } from '../robot/types';
import { numericRobot, type Mat3n, type NumericRobot } from './numeric-robot';

export interface PhysicalIssue {
  /** 0-based link index */
  readonly link: number;
  /** the robot document's field: `links[2].mass` or `links[2].inertia` */
  readonly path: string;
  /** one sentence naming the link: `link 3: …` */
  readonly message: string;
}

/** Relative tolerance of the checks (rounding of 12 printed digits, CAD exports). */
const TOLERANCE = 1e-9;

/**
 * The eigenvalues of a symmetric 3×3 matrix, ascending (the trigonometric solution of the
 * characteristic cubic: Smith 1961, "Eigenvalues of a symmetric 3 × 3 matrix", CACM 4(4)).
 */
export function symmetricEigenvalues(A: Mat3n): [number, number, number] {
  const p1 = A[0][1] ** 2 + A[0][2] ** 2 + A[1][2] ** 2;
  const q = (A[0][0] + A[1][1] + A[2][2]) / 3;
  if (p1 === 0)
    return [A[0][0], A[1][1], A[2][2]].sort((x, y) => x - y) as [number, number, number];
  const p2 = (A[0][0] - q) ** 2 + (A[1][1] - q) ** 2 + (A[2][2] - q) ** 2 + 2 * p1;
  const p = Math.sqrt(p2 / 6);
  const B = A.map((row, i) => row.map((x, j) => (x - (i === j ? q : 0)) / p));
  const det =
    B[0]![0]! * (B[1]![1]! * B[2]![2]! - B[1]![2]! * B[2]![1]!) -
    B[0]![1]! * (B[1]![0]! * B[2]![2]! - B[1]![2]! * B[2]![0]!) +
    B[0]![2]! * (B[1]![0]! * B[2]![1]! - B[1]![1]! * B[2]![0]!);
  const r = Math.min(1, Math.max(-1, det / 2));
  const phi = Math.acos(r) / 3;
  const e1 = q + 2 * p * Math.cos(phi);
  const e3 = q + 2 * p * Math.cos(phi + (2 * Math.PI) / 3);
  const e2 = 3 * q - e1 - e3;
  return [e3, e2, e1];
}

const fmt = (x: number) => Number(x.toPrecision(6)).toString();

/**
 * `labels[i]`: what the messages call link i (a URDF's link name, `link "panda_link3"`);
 * by default `link 3`.
 */
export function physicalIssuesOfNumeric(
  robot: NumericRobot,
  labels: readonly string[] = [],
  /** the citation of a set kept as published (RobotModel.published): said after each issue */
  published?: string,
): PhysicalIssue[] {
  const out: PhysicalIssue[] = [];
  const asPublished = published ? `, as published (${published})` : '';
  robot.links.forEach((l, i) => {
    const name = labels[i] ?? `link ${i + 1}`;
    const I = l.inertiaCom;
    const zeroTensor = I.every((row) => row.every((x) => x === 0));
    if (l.mass < 0 || (l.mass === 0 && !zeroTensor))
      out.push({
        link: i,
        path: `links[${i}].mass`,
        message: `${name}: mass ${fmt(l.mass)} is not positive${l.mass === 0 ? ' but the link has an inertia tensor' : ''}${asPublished}`,
      });
    if (zeroTensor) return;
    const [a, b, c] = symmetricEigenvalues(I);
    // the scale of the moments, and of the parallel-axis move that made them from a tensor
    // about the origin (its round-off must not read as a negative moment)
    const c2 = l.com[0] ** 2 + l.com[1] ** 2 + l.com[2] ** 2;
    const scale = Math.max(Math.abs(a), Math.abs(b), Math.abs(c), Math.abs(l.mass) * c2);
    const tol = TOLERANCE * scale;
    if (Math.max(Math.abs(a), Math.abs(c)) <= tol) return; // a point mass
    const moments = `${fmt(a)}, ${fmt(b)}, ${fmt(c)}`;
    if (a < -tol)
      out.push({
        link: i,
        path: `links[${i}].inertia`,
        message: `${name}: the inertia tensor is not positive definite (principal moments ${moments})${asPublished}`,
      });
    // ascending: the largest is the only one that can exceed the sum of the other two
    else if (c > a + b + tol)
      out.push({
        link: i,
        path: `links[${i}].inertia`,
        message: `${name}: the principal moments ${moments} fail the triangle inequality (${fmt(c)} > ${fmt(a)} + ${fmt(b)}): no body has this tensor${asPublished}`,
      });
  });
  return out;
}

/**
 * The issues of a robot whose parameters are numbers; none where some are symbols. A link
 * whose joint has a name is called `link 3 (joint "elbow")`, unless `labels` say otherwise.
 */
export function physicalIssues(model: RobotModel, labels?: readonly string[]): PhysicalIssue[] {
  let robot: NumericRobot;
  try {
    robot = numericRobot(model);
  } catch (e) {
    if (e instanceof RobotConfigError) return []; // symbols without values: nothing to check
    throw e;
  }
  return physicalIssuesOfNumeric(
    robot,
    labels ??
      model.links.map((l, i) =>
        l.name !== undefined ? `link ${i + 1} (joint "${l.name}")` : `link ${i + 1}`,
      ),
    model.published,
  );
}
